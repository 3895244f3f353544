//! The elementary functions of the hot paths — `exp`, `ln`, `log10` and `x^y` for `x > 0` of
//! the fluid forces, `atan2` of the voidage — written out in IEEE-754 adds, multiplies, one
//! or two divisions, selects and integer operations on the bits, with no table and no
//! branch; and [`clamped_floor`], the cell of a coordinate for the coupling's stencils and
//! the voidage, for the same reason (a loop of it vectorises).
//!
//! # Why not the platform's libm
//! Two reasons, both about the oracle:
//! * **The same bits everywhere.** A libm's results are not specified to the last bit and
//!   differ between libraries and versions (glibc, musl, macOS, a GPU's). These functions are
//!   made only of correctly rounded operations in a fixed order, so they give the same bits on
//!   every IEEE-754 machine and compiler that does not contract `a * b + c` (Rust does not).
//!   A faster implementation can copy them and reproduce magbed's drag and voidage to the
//!   bit.
//! * **Many beads at once.** Without a branch or a table, a loop of them over a block of beads
//!   is compiled into vector instructions (two, four or eight lanes; `super::kernels::isa`),
//!   where a libm call handles one value at a time. The coupled step evaluates the drag of
//!   every bead at every particle sub-step (App. B.2), and these calls were ≈ 5 % of the
//!   thesis sample's run.
//!
//! # Accuracy
//! Measured against glibc's (which is within 1 ulp of the exact value) in
//! `tests/elementary_functions.rs`, with the bound asserted there: `exp` and `ln` within
//! 1 ulp, `log10` and `atan2` within 2 ulp; [`pow_positive`]`(x, y)` within `2 + 3 |y ln x|` ulp (the
//! rounding of `y ln x` becomes a relative error of the exponential): over a bed's voidages
//! and Di Felice's β, `ε^−β` is within 8 ulp of glibc's `powf` (a relative 1.8·10⁻¹⁵; glibc's
//! is correctly rounded to within 1 ulp, at the cost of extended precision and a branch).
//!
//! # Method
//! * `exp x`: `x = n ln 2 + r`, `|r| ≤ ½ ln 2`, with `n` rounded by the 1.5·2⁵² shift and
//!   `ln 2` split in two (Cody and Waite: the high part has 42 significant bits, so `n` times
//!   it is exact); `eʳ` by its Taylor series to `r¹³/13!` (the next term is < 2⁻⁵⁷ of the
//!   sum); `2ⁿ` applied as two exact powers of two so that neither overflows first and a
//!   subnormal result is rounded once.
//! * `ln x`: `x = 2ᵉ m` with `m` in `[√½, √2)`, `f = m − 1` (exact), `s = f/(2 + f)`, and
//!   `ln(1 + f) = 2 atanh s = f − (f²/2 − s (f²/2 + R))`, `R = Σₖ 2 s²ᵏ/(2k + 1)` to k = 10
//!   (the next term is < 2⁻⁶¹ of the sum), so that the exact `f` leads and only the small
//!   corrections carry rounding; subnormal `x` is first scaled by 2⁵⁴.
//! * `atan2(y, x)`: the angle of `(|x|, |y|)` is `atan t` or `π/2 − atan t` with
//!   `t = min/max` in `[0, 1]`; `atan t = atan c_k + atan((t − c_k)/(1 + c_k t))` with
//!   `c_k` the double nearest `tan(kπ/8)`, k = 0, 1, 2 by whether t is below `tan(π/16)`,
//!   `tan(3π/16)` or above, so that `|u| ≤ tan(π/16)`; `atan u` by its Taylor series to
//!   `u²³/23` (the next term is < 2⁻⁵⁹ of u); `atan c_k` as a double plus a small correction
//!   (for c₁, `π/8` plus the arctangent of the double's distance from `tan(π/8)`); then the
//!   quadrant: `atan t`, `π/2 ∓ atan t` or `π − atan t` by whether `|y| > |x|` and x < 0 (or
//!   x = −0), the large constant added last; the sign of y.

use std::f64::consts::{LN_2, LOG2_E, LOG10_E};

/// 1.5·2⁵²: adding it to a number of magnitude below 2⁵¹ rounds that number to an integer,
/// which is then the difference of the sum's bits and this constant's.
const SHIFT: f64 = 6_755_399_441_055_744.0;

/// `ln 2` with its low 11 significand bits cleared (42 significant bits): `n · LN2_HI` is
/// exact for `|n| < 2¹¹`.
const LN2_HI: f64 = f64::from_bits(LN_2.to_bits() & !0x7ff);

/// `ln 2 − LN2_HI`, including the part of `ln 2` beyond the double `LN_2`
/// (`ln 2 − LN_2 = 2.319046813846299558…·10⁻¹⁷`).
const LN2_LO: f64 = (LN_2 - LN2_HI) + 2.319_046_813_846_299_6e-17;

/// `1/k!` for k = 2..=13, the Taylor coefficients of `eʳ` beyond `1 + r`.
const EXP_TAYLOR: [f64; 12] = [
    1.0 / 2.0,
    1.0 / 6.0,
    1.0 / 24.0,
    1.0 / 120.0,
    1.0 / 720.0,
    1.0 / 5_040.0,
    1.0 / 40_320.0,
    1.0 / 362_880.0,
    1.0 / 3_628_800.0,
    1.0 / 39_916_800.0,
    1.0 / 479_001_600.0,
    1.0 / 6_227_020_800.0,
];

/// `2/(2k + 1)` for k = 1..=10, the series `R(z) = Σ 2 zᵏ/(2k + 1)`, `z = s²`.
const LN_SERIES: [f64; 10] = [
    2.0 / 3.0,
    2.0 / 5.0,
    2.0 / 7.0,
    2.0 / 9.0,
    2.0 / 11.0,
    2.0 / 13.0,
    2.0 / 15.0,
    2.0 / 17.0,
    2.0 / 19.0,
    2.0 / 21.0,
];

/// 2⁵²: for `0 ≤ s < 2⁵²`, `(s + 2⁵²) − 2⁵²` is `s` rounded to an integer, and the bits of
/// `n + 2⁵²` less those of 2⁵² are the integer `n` itself.
pub(crate) const TWO52: f64 = 4_503_599_627_370_496.0;

/// `⌊s⌋` clamped to `[0, last]` (`last` a whole number ≥ 0), as a double: the cell or base
/// node of a coordinate `s` in units of the spacing, for the coupling's stencils and the
/// voidage's cells. By the 2⁵² rounding instead of a conversion, so that a loop of it is
/// compiled into SSE2, AVX2 or AVX-512 instructions alike: for `0 ≤ s < 2⁵²` the rounded `t`
/// less 1 where it rounded up is `⌊s⌋`; beyond 2⁵² (and for +∞) `t ≥ s` is past any `last`,
/// as a saturating conversion is, and the clamp makes both `last`; `s < 0` and NaN give 0.
/// The same number as `(s as usize).min(last as usize)` for `s ≥ 0` (0 otherwise), which
/// `tests/elementary_functions.rs` checks.
#[inline(always)]
pub fn clamped_floor(s: f64, last: f64) -> f64 {
    if s >= 0.0 {
        let t = (s + TWO52) - TWO52;
        let floor = if t > s { t - 1.0 } else { t };
        floor.min(last)
    } else {
        0.0
    }
}

/// `2ⁿ` for an exponent `n` of a normal double (−1022 ≤ n ≤ 1023), built from its bits.
#[inline(always)]
fn two_to(n: i64) -> f64 {
    f64::from_bits(((n + 1023) as u64) << 52)
}

/// The exponential `eˣ`, within 1 ulp (module doc).
///
/// `x`: any double. `eˣ` overflows to +∞ above ln(`f64::MAX`) ≈ 709.78 and is 0 below
/// ≈ −745.13 (subnormal between −745.13 and −708.40); `exp(NaN)` is NaN, `exp(−∞) = 0`.
///
/// ```
/// use magbed::elementary::exp;
/// assert_eq!(exp(0.0), 1.0);
/// assert!((exp(1.0) - std::f64::consts::E).abs() <= f64::EPSILON * 3.0);
/// assert_eq!(exp(-1.0e4), 0.0);
/// assert_eq!(exp(1.0e4), f64::INFINITY);
/// ```
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    // NaN passes the clamp and makes every value below NaN.
    let xc = x.clamp(-746.0, 710.0);
    let t = xc * LOG2_E + SHIFT;
    let n_f = t - SHIFT;
    let n = (t.to_bits() as i64).wrapping_sub(SHIFT.to_bits() as i64);
    let r = (xc - n_f * LN2_HI) - n_f * LN2_LO;
    let mut q = EXP_TAYLOR[11];
    for &c in EXP_TAYLOR[..11].iter().rev() {
        q = c + r * q;
    }
    let p = 1.0 + r * (1.0 + r * q);
    // n in [−1077, 1025]: each half is a normal exponent.
    let n1 = n >> 1;
    p * two_to(n1) * two_to(n - n1)
}

/// The natural logarithm `ln x`, within 1 ulp (module doc).
///
/// `x`: any double. `ln 0 = −∞`, `ln(+∞) = +∞`, NaN for `x < 0` or NaN; subnormal `x` is
/// exact in its scaling.
///
/// ```
/// use magbed::elementary::ln;
/// assert_eq!(ln(1.0), 0.0);
/// assert!((ln(std::f64::consts::E) - 1.0).abs() <= f64::EPSILON);
/// assert_eq!(ln(0.0), f64::NEG_INFINITY);
/// assert!(ln(-1.0).is_nan());
/// ```
#[inline(always)]
pub fn ln(x: f64) -> f64 {
    let tiny = x < f64::MIN_POSITIVE;
    let xs = if tiny {
        x * 18_014_398_509_481_984.0
    } else {
        x
    }; // 2⁵⁴
    let bits = xs.to_bits();
    let e0 = ((bits >> 52) & 0x7ff) as i64 - 1023 - if tiny { 54 } else { 0 };
    let m0 = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    let high = m0 > std::f64::consts::SQRT_2;
    let m = if high { m0 * 0.5 } else { m0 };
    let e = (e0 + i64::from(high)) as f64;
    let f = m - 1.0;
    let s = f / (2.0 + f);
    let z = s * s;
    let mut r = LN_SERIES[9];
    for &c in LN_SERIES[..9].iter().rev() {
        r = c + z * r;
    }
    let r = z * r;
    let hfsq = 0.5 * f * f;
    let y = e * LN2_HI + (f - (hfsq - (s * (hfsq + r) + e * LN2_LO)));
    // The special values, last: NaN and x < 0 give NaN, 0 gives −∞, +∞ gives +∞.
    if x == f64::INFINITY {
        x
    } else if x == 0.0 {
        f64::NEG_INFINITY
    } else if x > 0.0 {
        y
    } else {
        f64::NAN
    }
}

/// The decimal logarithm `log10 x = ln x · log10 e`, within 2 ulp (module doc); the special
/// values are those of [`ln`].
///
/// ```
/// use magbed::elementary::log10;
/// assert!((log10(1000.0) - 3.0).abs() <= 2.0 * 3.0 * f64::EPSILON);
/// ```
#[inline(always)]
pub fn log10(x: f64) -> f64 {
    ln(x) * LOG10_E
}

/// `xʸ = exp(y ln x)` for `x > 0` (the voidage factor `ε^−β` of Eq. 2.2-11), within
/// `2 + 3 |y ln x|` ulp (module doc; 8 ulp over a bed's ε and β). `x ≤ 0` or NaN gives NaN (the
/// callers have checked `x > 0`); overflow gives +∞ and underflow 0, as `exp`.
///
/// ```
/// use magbed::elementary::pow_positive;
/// let v = pow_positive(0.5, -3.7);
/// assert!((v / 0.5f64.powf(-3.7) - 1.0).abs() < 1e-15);
/// ```
#[inline(always)]
pub fn pow_positive(x: f64, y: f64) -> f64 {
    exp(y * ln(x))
}

/// `tan(π/16)` and `tan(3π/16)` (rounded: they only choose the reduction, any nearby value
/// is as exact).
const TAN_PI_16: f64 = 0.198_912_367_379_658;
const TAN_3PI_16: f64 = 0.668_178_637_919_298_9;

/// The double nearest `tan(π/8) = √2 − 1`.
const TAN_PI_8: f64 = 0.414_213_562_373_095_03;

/// `atan(TAN_PI_8) − π/8`-as-a-double: the part of `π/8` beyond the double `FRAC_PI_8` plus
/// `(TAN_PI_8 − tan(π/8))/(1 + tan²(π/8))`, computed in 60-digit decimals.
const ATAN_C1_LO: f64 = 3.060_132_146_563_891e-18;

/// `π/4 −` the double `FRAC_PI_4`, `π/2 − FRAC_PI_2` and `π − PI`.
const PI_4_LO: f64 = 3.061_616_997_868_383e-17;
const PI_2_LO: f64 = 6.123_233_995_736_766e-17;
const PI_LO: f64 = 1.224_646_799_147_353_2e-16;

/// `(−1)ᵏ/(2k + 1)` for k = 1..=11, the Taylor series of `atan u` beyond u.
const ATAN_TAYLOR: [f64; 11] = [
    -1.0 / 3.0,
    1.0 / 5.0,
    -1.0 / 7.0,
    1.0 / 9.0,
    -1.0 / 11.0,
    1.0 / 13.0,
    -1.0 / 15.0,
    1.0 / 17.0,
    -1.0 / 19.0,
    1.0 / 21.0,
    -1.0 / 23.0,
];

/// The four-quadrant arctangent of `y/x`, in `[−π, π]` rad, within 2 ulp (module doc). The
/// voidage's closed form (`crate::voidage::sphere_box`) takes its angles from it.
///
/// `y`, `x`: any doubles; the special values are C99's: `atan2(±0, +0) = ±0`,
/// `atan2(±0, −0) = ±π`, `atan2(y ≠ 0, ±0) = ±π/2`, `atan2(±∞, ±∞)` the odd multiples of
/// `π/4`, NaN for a NaN argument.
///
/// ```
/// use magbed::elementary::atan2;
/// use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
/// assert_eq!(atan2(1.0, 1.0), FRAC_PI_4);
/// assert_eq!(atan2(1.0, 0.0), FRAC_PI_2);
/// assert_eq!(atan2(0.0, -1.0), PI);
/// assert_eq!(atan2(-0.0, 1.0).to_bits(), (-0.0f64).to_bits());
/// ```
#[inline(always)]
pub fn atan2(y: f64, x: f64) -> f64 {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_8, PI};
    let (ax, ay) = (x.abs(), y.abs());
    let swap = ay > ax;
    let (num, den) = if swap { (ax, ay) } else { (ay, ax) };
    // Both infinite: the ratio is taken as 1 (the diagonal); both zero: as 0.
    let both_inf = num == f64::INFINITY;
    let t = if both_inf {
        1.0
    } else if den == 0.0 {
        0.0
    } else {
        num / den
    };
    let (c, hi, lo) = if t <= TAN_PI_16 {
        (0.0, 0.0, 0.0)
    } else if t <= TAN_3PI_16 {
        (TAN_PI_8, FRAC_PI_8, ATAN_C1_LO)
    } else {
        (1.0, FRAC_PI_4, PI_4_LO)
    };
    let u = (t - c) / (1.0 + c * t);
    let z = u * u;
    let mut p = ATAN_TAYLOR[10];
    for &k in ATAN_TAYLOR[..10].iter().rev() {
        p = k + z * p;
    }
    // atan t = hi + a, a the small part (u and the series, plus atan c_k's correction).
    let a = u + (u * (z * p) + lo);
    // The angle of (|x|, |y|) or of (−|x|, |y|) (x < 0 or x = −0): by quadrant half,
    // `base + (base_lo ± a)` with the large constant first and the small terms together.
    let left = x.is_sign_negative();
    let (base, base_lo, a) = match (left, swap) {
        (false, false) => (hi, 0.0, a),
        (false, true) => (FRAC_PI_2 - hi, PI_2_LO, -a),
        (true, true) => (FRAC_PI_2 + hi, PI_2_LO, a),
        (true, false) => (PI - hi, PI_LO, -a),
    };
    let angle = base + (base_lo + a);
    // NaN in, NaN out; the sign of y (±0 included).
    if x.is_nan() || y.is_nan() {
        f64::NAN
    } else {
        angle.copysign(y)
    }
}
