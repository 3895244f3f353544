//! The exact volume of a sphere inside an axis-aligned box.
//!
//! The building block is the volume of the ball `|p| < R` in the *orthant* `x > a, y > b,
//! z > c` (coordinates relative to the sphere's centre), [`sphere_orthant_volume`]. A box
//! `[x0, x1] × [y0, y1] × [z0, z1]` is the inclusion–exclusion of the eight orthants at its
//! corners:
//!
//! `V_box = Σ_{i,j,k ∈ {0,1}} (−1)^(i+j+k) W(x_i, y_j, z_k)`.
//!
//! ## The orthant volume in closed form
//!
//! For `a, b, c ≥ 0` with `a² + b² + c² < R²`, slice at x: the disk of radius
//! `ρ = √(R² − x²)` cut by `y > b, z > c` has area
//!
//! `S(x) = ρ²(π/4 − ½ asin(b/ρ) − ½ asin(c/ρ)) − ½ b q_b − ½ c q_c + b c`,
//! `q_b = √(ρ² − b²)`, `q_c = √(ρ² − c²)`,
//!
//! and `W = ∫_a^{x_max} S dx`, `x_max = √(R² − b² − c²)`. Each term integrates in closed form:
//!
//! - `∫ ρ² dx = R² x − x³/3`
//! - `∫ q_b dx = ½ (x q_b + k_b² asin(x/k_b))`, `k_b² = R² − b²`
//! - `∫ ρ² asin(b/ρ) dx = (R² x − x³/3) asin(b/ρ) − J_b` (by parts), with
//!   `J_b = (2R³/3) atan(b x / (R q_b)) − b (3R² + b²)/6 · asin(x/k_b) − b x q_b / 6`,
//!   which follows from `x²(R² − x²/3)/(R² − x²) = ⅓(2R⁴/(R² − x²) − 2R² + x²)` and the
//!   standard `∫ dx/((R² − x²)√(k² − x²)) = atan(x √(R² − k²)/(R √(k² − x²))) / (R √(R² − k²))`.
//!
//! Negative bounds reflect: `{x > a} = ℝ − {−x > −a}` and the two halves of a symmetric slab
//! are equal, so `W(a, b, c) = 2 W(0, b, c) − W(−a, b, c)` for `a < 0`, likewise in b and c.
//! `tests/sphere_box_volume.rs` checks the result against caps, octants and an independent
//! numerical integration.

use std::f64::consts::PI;

use crate::Vec3;
use crate::error::{ModelError, Result, finite_vec, positive};

/// Volume of the ball of radius `r` (centred at the origin) in the orthant
/// `x > a, y > b, z > c`, m³.
///
/// * `a`, `b`, `c` — the orthant's corner relative to the sphere's centre, m (any finite
///   values; beyond ±r a bound cuts nothing or everything)
/// * `r` — sphere radius, m (> 0; not checked here, see [`sphere_box_volume`])
///
/// `W(−r, −r, −r)` is the whole ball `4πr³/3` (to round-off), `W(0, 0, 0)` an eighth of it.
pub fn sphere_orthant_volume(a: f64, b: f64, c: f64, r: f64) -> f64 {
    orthant_volume_with(a, b, c, r, &mut |a, b, c| positive_orthant(a, b, c, r))
}

/// [`sphere_orthant_volume`] with the positive orthants (`a, b, c ≥ 0`, the integral of the
/// module doc) taken from `positive`: the caps, the whole ball and the reflections of
/// negative bounds are evaluated here, the expensive closed form by the caller, so that
/// [`OrthantMemo`] can reuse it. With `positive = positive_orthant` this is
/// [`sphere_orthant_volume`], operation for operation.
fn orthant_volume_with(
    a: f64,
    b: f64,
    c: f64,
    r: f64,
    positive: &mut impl FnMut(f64, f64, f64) -> f64,
) -> f64 {
    // A bound at or beyond +r leaves nothing; one at or below −r cuts nothing and is taken
    // as −r ("free").
    if a >= r || b >= r || c >= r {
        return 0.0;
    }
    let (a, b, c) = (a.max(-r), b.max(-r), c.max(-r));
    let free = |h: f64| h <= -r;
    // The cap beyond one plane, π (r − h)² (2r + h)/3 (−r ≤ h < r).
    let cap = |h: f64| PI * (r - h) * (r - h) * (2.0 * r + h) / 3.0;
    match (free(a), free(b), free(c)) {
        (true, true, true) => return 4.0 / 3.0 * PI * r * r * r,
        (_, true, true) => return cap(a),
        (true, _, true) => return cap(b),
        (true, true, _) => return cap(c),
        _ => {}
    }
    // A negative bound reflects: {x > a} is everything but {x < a} = {−x > −a} mirrored, so
    // W(a, b, c) = W(−r, b, c) − W(−a, b, c). Each reflection makes one bound free or
    // positive; at most four positive orthants are evaluated (three negative bounds).
    if a < 0.0 && !free(a) {
        return orthant_volume_with(-r, b, c, r, positive)
            - orthant_volume_with(-a, b, c, r, positive);
    }
    if b < 0.0 && !free(b) {
        return orthant_volume_with(a, -r, c, r, positive)
            - orthant_volume_with(a, -b, c, r, positive);
    }
    if c < 0.0 && !free(c) {
        return orthant_volume_with(a, b, -r, r, positive)
            - orthant_volume_with(a, b, -c, r, positive);
    }
    // Every bound is now ≥ 0 or free, at most one free: a free bound with the other two
    // ≥ 0 is twice the half ball's orthant (the ball is symmetric in that axis).
    if free(a) {
        2.0 * positive(0.0, b, c)
    } else if free(b) {
        2.0 * positive(a, 0.0, c)
    } else if free(c) {
        2.0 * positive(a, b, 0.0)
    } else {
        positive(a, b, c)
    }
}

/// The positive orthants of one sphere already evaluated, for [`SolidVolume`]'s corner
/// orthants (`super::SolidVolume`): the reflections of negative bounds (module doc) bring the
/// same positive orthant back at several corners, e.g. a sphere cut by three planes below its
/// centre needs `W(|a|, |b|, 0)`, `W(|a|, 0, |c|)`, `W(0, |b|, |c|)` at three corners and again
/// in the reflection of `W(a, b, c)`, 7 evaluations of 4 distinct orthants. Keys are the bits
/// of `(a, b, c)`; a stored value is the same function of the same arguments, so
/// [`OrthantMemo::volume`] returns [`sphere_orthant_volume`] bit for bit. Valid for one
/// radius: [`OrthantMemo::clear`] between spheres.
#[derive(Debug, Clone, PartialEq)]
pub struct OrthantMemo {
    keys: [[u64; 3]; MEMO_CAPACITY],
    values: [f64; MEMO_CAPACITY],
    len: usize,
}

/// Positive orthants kept per sphere; beyond that they are evaluated without being kept (a
/// sphere cut by at most one plane per axis needs at most 4).
const MEMO_CAPACITY: usize = 16;

impl Default for OrthantMemo {
    fn default() -> Self {
        OrthantMemo {
            keys: [[0; 3]; MEMO_CAPACITY],
            values: [0.0; MEMO_CAPACITY],
            len: 0,
        }
    }
}

impl OrthantMemo {
    /// Forgets every stored orthant (before the next sphere or radius).
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// [`sphere_orthant_volume`]`(a, b, c, r)`, reusing the positive orthants stored since
    /// the last [`OrthantMemo::clear`] (which must have been evaluated with the same `r`).
    pub fn volume(&mut self, a: f64, b: f64, c: f64, r: f64) -> f64 {
        orthant_volume_with(a, b, c, r, &mut |a, b, c| {
            let key = [a.to_bits(), b.to_bits(), c.to_bits()];
            if let Some(k) = self.keys[..self.len].iter().position(|k| *k == key) {
                return self.values[k];
            }
            let w = positive_orthant(a, b, c, r);
            if self.len < MEMO_CAPACITY {
                self.keys[self.len] = key;
                self.values[self.len] = w;
                self.len += 1;
            }
            w
        })
    }
}

/// [`sphere_orthant_volume`] for `a, b, c ≥ 0`.
fn positive_orthant(a: f64, b: f64, c: f64, r: f64) -> f64 {
    let r2 = r * r;
    let (a2, b2, c2) = (a * a, b * b, c * c);
    let top2 = r2 - b2 - c2;
    if top2 <= 0.0 || a2 >= top2 {
        return 0.0;
    }
    // The squared legs are formed from the inputs, not from a rounded x_max, because they
    // vanish at x_max where a square root would amplify their rounding: at the top
    // q_b² = c² and q_c² = b² exactly.
    let top = Slice {
        x: top2.sqrt(),
        qb2: c2,
        qc2: b2,
    };
    let bottom = Slice {
        x: a,
        qb2: r2 - b2 - a2,
        qc2: r2 - c2 - a2,
    };
    (antiderivative(&top, b, c, r) - antiderivative(&bottom, b, c, r)).max(0.0)
}

/// A slice x = const of the ball with the squared legs `q_b² = R² − x² − b²` and
/// `q_c² = R² − x² − c²` of the module doc.
struct Slice {
    x: f64,
    qb2: f64,
    qc2: f64,
}

/// `∫ S(x) dx` of the module doc at the slice `s` (0 ≤ x ≤ x_max). The arcsines are
/// written as `atan2` of the two legs (`asin(h/ρ) = atan2(h, q_h)`,
/// `asin(x/k_h) = atan2(x, q_h)`), which stays accurate where the legs vanish.
fn antiderivative(s: &Slice, b: f64, c: f64, r: f64) -> f64 {
    let r2 = r * r;
    let x = s.x;
    let poly = r2 * x - x * x * x / 3.0;
    // ∫ ρ² asin(h/ρ) dx and ∫ q_h dx for a cutting plane at distance h ≥ 0, q_h² given.
    let plane = |h: f64, q2: f64| -> (f64, f64) {
        if h == 0.0 {
            return (0.0, 0.0);
        }
        let q = q2.max(0.0).sqrt();
        let k2 = r2 - h * h;
        let asin_xk = x.atan2(q);
        let asin_h = h.atan2(q);
        let j = (2.0 * r2 * r / 3.0) * (h * x).atan2(r * q)
            - h * (3.0 * r2 + h * h) / 6.0 * asin_xk
            - h * x * q / 6.0;
        (poly * asin_h - j, 0.5 * (x * q + k2 * asin_xk))
    };
    let (ib, qb) = plane(b, s.qb2);
    let (ic, qc) = plane(c, s.qc2);
    0.25 * PI * poly - 0.5 * ib - 0.5 * ic - 0.5 * b * qb - 0.5 * c * qc + b * c * x
}

/// The volume of a sphere inside an axis-aligned box, m³.
///
/// * `center` — the sphere's centre, m; `radius` — its radius, m (> 0)
/// * `lo`, `hi` — the box's lower and upper corners, m (`lo ≤ hi` componentwise)
///
/// Exact (closed form, [`sphere_orthant_volume`]) for any position of the box, including a
/// sphere cut by one, two or three pairs of planes. A box that contains the sphere returns
/// `4π r³/3` to round-off. Errors: non-finite input, `radius ≤ 0`, or `lo > hi`.
///
/// ```
/// use magbed::{Vec3, voidage::sphere_box_volume};
/// // A unit sphere cut through its centre by the plane x = 0: half of 4π/3.
/// let v = sphere_box_volume(Vec3::zeros(), 1.0, Vec3::new(0.0, -2.0, -2.0), Vec3::new(2.0, 2.0, 2.0)).unwrap();
/// assert!((v - 2.0 * std::f64::consts::PI / 3.0).abs() < 1e-14);
/// ```
pub fn sphere_box_volume(center: Vec3, radius: f64, lo: Vec3, hi: Vec3) -> Result<f64> {
    const MODEL: &str = "sphere-box overlap volume";
    finite_vec(MODEL, "center", center)?;
    finite_vec(MODEL, "lo", lo)?;
    finite_vec(MODEL, "hi", hi)?;
    positive(MODEL, "radius", radius)?;
    for k in 0..3 {
        if lo[k] > hi[k] {
            return Err(ModelError::OutOfRange {
                model: MODEL,
                quantity: "hi − lo",
                value: hi[k] - lo[k],
                allowed: "lo ≤ hi in every component",
            });
        }
    }
    let (l, h) = (lo - center, hi - center);
    Ok(box_volume_relative(l, h, radius))
}

/// Inclusion–exclusion of the eight corner orthants; `l`, `h` relative to the centre.
pub(crate) fn box_volume_relative(l: Vec3, h: Vec3, r: f64) -> f64 {
    let mut v = 0.0;
    for (i, x) in [(0, l.x), (1, h.x)] {
        for (j, y) in [(0, l.y), (1, h.y)] {
            for (k, z) in [(0, l.z), (1, h.z)] {
                let sign = if (i + j + k) % 2 == 0 { 1.0 } else { -1.0 };
                v += sign * sphere_orthant_volume(x, y, z, r);
            }
        }
    }
    v.max(0.0)
}
