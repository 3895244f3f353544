//! The elementary functions of `src/elementary.rs` (`exp`, `ln`, `log10`, `pow_positive`,
//! used by the Di Felice drag, Eqs. 2.2-11 and 2.2-12, and Mei's lift factor, Eq. 2.2-14;
//! `atan2`, used by the voidage's exact sphere–box volume) against the platform's libm.
//!
//! Measured: the distance from libm's result in units in the last place (ulp: adjacent
//! doubles are 1 apart), over fixed grids and a fixed-seed random sample spanning each
//! function's whole finite range and, densely, the range the drag uses. The platform's libm
//! (glibc here) is itself within about ½ ulp of the exact value, so the bounds below are the
//! accuracy claimed in the module doc plus that half. The bounds are the measured maxima,
//! not looser: a change of algorithm that loses accuracy fails here.
//!
//! Also: the special values (±0, ±∞, NaN, negative arguments, overflow, underflow and
//! subnormal results), exactness where the method is exact (`exp 0 = 1`, `ln 1 = 0`), and
//! monotonicity over the drag's range.

use magbed::elementary::{atan2, clamped_floor, exp, ln, log10, pow_positive};

/// Distance between two finite doubles of the same sign in ulp.
fn ulps(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    assert!(a.is_finite() && b.is_finite(), "{a} vs {b}");
    assert_eq!(a.is_sign_negative(), b.is_sign_negative(), "{a} vs {b}");
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

/// SplitMix64, for a reproducible sample.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

/// Points of `[lo, hi]`: a uniform grid of `n` and `n` random ones.
fn points(lo: f64, hi: f64, n: usize, seed: u64) -> Vec<f64> {
    let mut r = Rng(seed);
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .chain((0..n).map(|_| r.uniform(lo, hi)))
        .collect()
}

/// The largest ulp distance of `f` from `reference` over `xs`, skipping points whose
/// reference is not a normal double (handled by the special-value tests).
fn worst(xs: &[f64], f: impl Fn(f64) -> f64, reference: impl Fn(f64) -> f64) -> (u64, f64) {
    let mut w = (0, f64::NAN);
    for &x in xs {
        let r = reference(x);
        if !r.is_normal() && r != 0.0 {
            continue;
        }
        let d = ulps(f(x), r);
        if d > w.0 || w.1.is_nan() {
            w = (d, x);
        }
    }
    w
}

#[test]
fn exp_is_within_one_ulp_of_libm_over_its_normal_range() {
    // Whole normal range, and densely where the drag evaluates it: −0.5 x² of β (≤ 0) and
    // −0.1 Re_ω (Mei), and −β ln ε (0 … 5 for ε ≥ 0.26).
    let mut xs = points(-708.3, 709.7, 200_000, 1);
    xs.extend(points(-40.0, 6.0, 200_000, 2));
    xs.extend(points(-1e-3, 1e-3, 20_000, 3));
    let (d, at) = worst(&xs, exp, f64::exp);
    println!("exp: worst {d} ulp at x = {at:e}");
    assert!(d <= 1, "exp: {d} ulp from libm at x = {at:e}");
}

#[test]
fn ln_is_within_one_ulp_of_libm_from_subnormal_to_max() {
    // Log-uniform over every binade, and densely near 1 (where ln is small and the relative
    // error hardest to keep) and over the voidages and Reynolds numbers of a bed.
    let mut xs: Vec<f64> = points(-1074.0, 1023.99, 200_000, 4)
        .into_iter()
        .map(|e| e.exp2())
        .collect();
    xs.extend(points(0.5, 2.0, 200_000, 5));
    xs.extend(points(1.0 - 1e-6, 1.0 + 1e-6, 20_000, 6));
    xs.extend(points(0.2, 1.0, 100_000, 7));
    xs.extend(points(1e-3, 2e5, 100_000, 8));
    let (d, at) = worst(&xs, ln, f64::ln);
    println!("ln: worst {d} ulp at x = {at:e}");
    assert!(d <= 1, "ln: {d} ulp from libm at x = {at:e}");
}

#[test]
fn log10_is_within_two_ulp_of_libm() {
    let mut xs: Vec<f64> = points(-1074.0, 1023.99, 200_000, 9)
        .into_iter()
        .map(|e| e.exp2())
        .collect();
    xs.extend(points(1e-3, 2e5, 200_000, 10));
    let (d, at) = worst(&xs, log10, f64::log10);
    println!("log10: worst {d} ulp at x = {at:e}");
    assert!(d <= 2, "log10: {d} ulp from libm at x = {at:e}");
}

#[test]
fn pow_positive_of_the_voidage_factor_is_within_its_bound_of_libm() {
    // ε^−β for the voidages of a bed and β in [3.05, 3.7] (Eq. 2.2-12), and a wider range
    // of bases and exponents. The bound grows with |y ln x|: `ln x` is within 1 ulp and the
    // product adds ½, an absolute error of up to 1.5 |y ln x| 2⁻⁵² in the exponent, which
    // the exponential turns into a relative error, up to 3 |y ln x| ulp of the result (an
    // ulp is 2⁻⁵³ to 2⁻⁵² of it); plus 1 of `exp` and libm's ½.
    let mut r = Rng(11);
    let mut bed_worst = 0;
    for i in 0..400_000 {
        let bed = i % 2 == 0;
        let (x, y) = if bed {
            (r.uniform(0.2, 1.0), -r.uniform(3.05, 3.7))
        } else {
            (r.uniform(1e-3, 1e3), r.uniform(-30.0, 30.0))
        };
        let want = x.powf(y);
        if !want.is_normal() {
            continue;
        }
        let d = ulps(pow_positive(x, y), want);
        let bound = 2.0 + 3.0 * (y * x.ln()).abs();
        assert!(
            d as f64 <= bound,
            "{x}^{y}: {d} ulp from libm, bound {bound}"
        );
        if bed {
            bed_worst = bed_worst.max(d);
        }
    }
    println!("pow_positive: worst {bed_worst} ulp over the bed's ε and β");
    // Over the bed's range |y ln x| ≤ 3.7 ln 5 ≈ 6, so the bound there is about 20 ulp;
    // measured it is 8, a relative 1.8·10⁻¹⁵ (this assertion pins the measurement).
    assert!(bed_worst <= 8, "ε^−β: {bed_worst} ulp from libm");
}

#[test]
fn special_values_follow_ieee_conventions() {
    assert_eq!(exp(0.0).to_bits(), 1.0f64.to_bits());
    assert_eq!(exp(-0.0).to_bits(), 1.0f64.to_bits());
    assert_eq!(exp(f64::NEG_INFINITY), 0.0);
    assert_eq!(exp(f64::INFINITY), f64::INFINITY);
    assert!(exp(f64::NAN).is_nan());
    // Overflow just above ln(MAX), the largest finite result just below it.
    assert_eq!(exp(709.79), f64::INFINITY);
    assert!(exp(709.78).is_finite() && exp(709.78) > 1e308);
    // Subnormal results, and underflow to zero below ln(2^-1074) − ln 2 / 2.
    for x in [-709.0, -720.0, -740.0, -745.0] {
        let (a, b) = (exp(x), x.exp());
        assert!(a > 0.0 && !a.is_normal(), "exp({x}) = {a:e}");
        assert!(ulps(a, b) <= 1, "exp({x}) = {a:e}, libm {b:e}");
    }
    assert_eq!(exp(-745.2), 0.0);
    assert_eq!(exp(-1e300), 0.0);

    assert_eq!(ln(1.0).to_bits(), 0.0f64.to_bits());
    assert_eq!(ln(0.0), f64::NEG_INFINITY);
    assert_eq!(ln(-0.0), f64::NEG_INFINITY);
    assert_eq!(ln(f64::INFINITY), f64::INFINITY);
    assert!(ln(-1e-300).is_nan() && ln(-1.0).is_nan() && ln(f64::NEG_INFINITY).is_nan());
    assert!(ln(f64::NAN).is_nan());
    for x in [f64::from_bits(1), 1e-310, f64::MIN_POSITIVE, f64::MAX] {
        assert!(
            ulps(ln(x), x.ln()) <= 1,
            "ln({x:e}) = {}, libm {}",
            ln(x),
            x.ln()
        );
    }
    // Exact powers of two: e ln 2 from the split constant.
    for e in [-1074, -1022, -1, 1, 2, 10, 1023] {
        let x = 2f64.powi(e);
        assert!(ulps(ln(x), x.ln()) <= 1, "ln(2^{e})");
    }
    assert_eq!(log10(0.0), f64::NEG_INFINITY);
    assert!(log10(-2.0).is_nan());
    assert!(pow_positive(-0.5, 2.0).is_nan());
    assert_eq!(pow_positive(1.0, -3.7), 1.0);
    assert_eq!(pow_positive(f64::MIN_POSITIVE, -3.7), f64::INFINITY);
}

#[test]
fn the_drag_factors_are_monotone_where_the_model_uses_them() {
    // ε^−β decreases with ε at fixed β, exp increases: checked on adjacent grid points of
    // the bed's range, where a non-monotone step would show as a reversed sign.
    let mut prev = f64::INFINITY;
    for i in 0..=100_000 {
        let eps = 0.25 + 0.75 * i as f64 / 100_000.0;
        let p = pow_positive(eps, -3.4);
        assert!(p <= prev, "ε^−3.4 at ε = {eps}");
        prev = p;
    }
    let mut prev = 0.0;
    for i in 0..=100_000 {
        let x = -50.0 + 50.0 * i as f64 / 100_000.0;
        let e = exp(x);
        assert!(e >= prev, "exp({x})");
        prev = e;
    }
}

#[test]
fn atan2_is_within_two_ulp_of_libm_in_every_quadrant() {
    let mut r = Rng(12);
    let mut worst = (0, 0.0, 0.0);
    let mut check = |y: f64, x: f64| {
        let (a, b) = (atan2(y, x), y.atan2(x));
        let d = ulps(a, b);
        if d > worst.0 {
            worst = (d, y, x);
        }
    };
    // The voidage's arguments: lengths of a sphere's planes and vertices, both ≥ 0 and of
    // the bead's size, densely; ratios over many decades; then all four quadrants.
    for _ in 0..400_000 {
        check(r.uniform(0.0, 1.315e-3), r.uniform(0.0, 1.315e-3));
    }
    for _ in 0..200_000 {
        let (e1, e2) = (r.uniform(-30.0, 30.0), r.uniform(-30.0, 30.0));
        check(10f64.powf(e1), 10f64.powf(e2));
    }
    for _ in 0..200_000 {
        check(r.uniform(-1.0, 1.0), r.uniform(-1.0, 1.0));
    }
    // Across each reduction boundary, tan(π/16) and tan(3π/16), and the diagonal.
    for &t in &[0.198_912_367_379_658, 0.668_178_637_919_298_9, 1.0] {
        for k in -2000i64..=2000 {
            let y = t + k as f64 * 1e-15;
            check(y, 1.0);
            check(1.0, y);
        }
    }
    println!(
        "atan2: worst {} ulp at ({:e}, {:e})",
        worst.0, worst.1, worst.2
    );
    assert!(
        worst.0 <= 2,
        "atan2: {} ulp from libm at ({:e}, {:e})",
        worst.0,
        worst.1,
        worst.2
    );
}

#[test]
fn atan2_special_values_are_c99s() {
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
    let inf = f64::INFINITY;
    let cases = [
        (0.0, 0.0, 0.0),
        (-0.0, 0.0, -0.0),
        (0.0, -0.0, PI),
        (-0.0, -0.0, -PI),
        (0.0, -1.0, PI),
        (-0.0, -1.0, -PI),
        (1.0, 0.0, FRAC_PI_2),
        (1.0, -0.0, FRAC_PI_2),
        (-1.0, 0.0, -FRAC_PI_2),
        (inf, inf, FRAC_PI_4),
        (inf, -inf, 3.0 * FRAC_PI_4),
        (-inf, inf, -FRAC_PI_4),
        (-inf, -inf, -3.0 * FRAC_PI_4),
        (1.0, inf, 0.0),
        (1.0, -inf, PI),
        (inf, 1.0, FRAC_PI_2),
        (1.0, 1.0, FRAC_PI_4),
    ];
    for (y, x, want) in cases {
        let got = atan2(y, x);
        assert_eq!(
            got.to_bits(),
            want.to_bits(),
            "atan2({y}, {x}) = {got}, want {want}"
        );
        assert_eq!(
            got.to_bits(),
            y.atan2(x).to_bits(),
            "atan2({y}, {x}) against libm"
        );
    }
    assert!(atan2(f64::NAN, 1.0).is_nan() && atan2(1.0, f64::NAN).is_nan());
}

/// `clamped_floor` (the cells of the voidage and the base nodes of the coupling's stencils,
/// by the 2⁵² rounding) is exactly the truncation it replaces, `(s as usize).min(last)` for
/// `s ≥ 0` and 0 below or for NaN: at and one ulp either side of every integer up to 70, at
/// and around 2⁵², 2⁵³ and 2⁶⁴, at ±∞, and on a random sample of magnitudes (tolerance zero:
/// both are integers).
#[test]
fn clamped_floor_is_the_clamped_truncation() {
    let truncated = |s: f64, last: f64| {
        if s >= 0.0 {
            (s as usize).min(last as usize) as f64
        } else {
            0.0
        }
    };
    let mut s: Vec<f64> = vec![0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN];
    for k in 0..=70 {
        let k = k as f64;
        s.extend([k, k.next_up(), k.next_down(), -k, -k.next_up()]);
    }
    for p in [52, 53, 63, 64, 70] {
        let x = 2f64.powi(p);
        s.extend([x, x.next_up(), x.next_down(), x + 0.5, x - 0.5]);
    }
    let mut rng = Rng(7);
    for _ in 0..10_000 {
        let magnitude = 10f64.powi(rng.uniform(-4.0, 16.0) as i32);
        s.push(rng.uniform(0.0, 1.0) * magnitude);
    }
    for &x in &s {
        for last in [0.0, 1.0, 19.0, 89.0, 1e6] {
            let (got, want) = (clamped_floor(x, last), truncated(x, last));
            assert_eq!(got.to_bits(), want.to_bits(), "s = {x:e}, last = {last}");
        }
    }
}
