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
//! For `a, b, c ≥ 0` with the corner inside the ball (`a² + b² + c² < R²`; otherwise the
//! orthant misses the ball), the region Ω = ball ∩ orthant is bounded by three plane faces
//! and a spherical triangle. The divergence theorem with the field `p/3` (divergence 1,
//! `p·n = R` on the sphere, `−a` on the face x = a, …) gives
//!
//! `W = ⅓ (R A_s − a A_x − b A_y − c A_z)`.
//!
//! *Faces.* The face x = a is the disk of radius `ρ_a = √(R² − a²)` cut by `y > b, z > c`.
//! Its corners on the sphere are the triangle's vertices, at heights `z_ab = √(R² − a² − b²)`
//! and `y_ac = √(R² − a² − c²)`; its arc spans the angle
//! `Δ_x = π/2 − asin(b/ρ_a) − asin(c/ρ_a)`, so
//!
//! `A_x = ½ ρ_a² Δ_x − ½ b z_ab − ½ c y_ac + b c`, likewise `A_y`, `A_z`.
//!
//! *Sphere.* By Gauss–Bonnet on the sphere (curvature `1/R²`): the arc on x = a is a small
//! circle of geodesic curvature `a/(R ρ_a)` and length `ρ_a Δ_x`, and the interior angle at
//! the vertex `(a, b, z_ab)` between the circles x = a and y = b is
//! `θ_ab = atan2(R z_ab, a b)` (the angle between their tangents `(0, z_ab, −b)` and
//! `(z_ab, 0, −a)`), so
//!
//! `A_s = R² (θ_ab + θ_ac + θ_bc − π) − R (a Δ_x + b Δ_y + c Δ_z)`.
//!
//! The arcsines are taken as `asin(b/ρ_a) = atan2(b, z_ab)`, accurate where a leg vanishes. A
//! zero bound drops out: its face has no weight (`a A_x = a Δ_x = 0`), its arcsines are 0 and
//! the angles at it are π/2 (the plane is then a great circle meeting the others at right
//! angles). For the octant `W(0, 0, 0) = ⅓ R³ (3π/2 − π) = πR³/6`.
//!
//! *Cost.* The transcendental parts belong to pairs of planes: for the pair x = a, y = b,
//! the vertex height `z_ab`, `asin(b/ρ_a)`, `asin(a/ρ_b)` and `θ_ab` (`PlanePair`). A sphere
//! cut by one plane per axis needs the orthants `W(a, b, c)`, `W(a, b, 0)`, `W(a, 0, c)`,
//! `W(0, b, c)` (the reflections below), which share these: the voidage grid evaluates each
//! pair once, 9 `atan2` and 3 square roots for all of them. The `atan2` is magbed's own
//! ([`crate::elementary::atan2`], within 2 ulp of glibc's, R-16), inlined, so that the
//! volumes have the same bits on every platform.
//!
//! Negative bounds reflect: `{x > a} = ℝ − {−x > −a}` and the two halves of a symmetric slab
//! are equal, so `W(a, b, c) = 2 W(0, b, c) − W(−a, b, c)` for `a < 0`, likewise in b and c.
//! `tests/sphere_box_volume.rs` checks the result against caps, octants, an independent
//! closed form (the slice area integrated over x) and an independent numerical integration.

use std::f64::consts::{FRAC_PI_2, PI};

use crate::Vec3;
use crate::elementary;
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
    // The cap beyond one plane (−r ≤ h < r here).
    let cap = |h: f64| cap(h, r);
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

/// The positive orthants of one sphere already evaluated, for the corner lattice of a sphere
/// crossing several planes along an axis (`super::SolidVolume`): the reflections of negative
/// bounds (module doc) bring the same positive orthant back at several corners, e.g. a sphere cut by three planes below its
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

/// [`sphere_orthant_volume`] for `a, b, c ≥ 0` (the closed form of the module doc), by the
/// number of non-zero bounds.
fn positive_orthant(a: f64, b: f64, c: f64, r: f64) -> f64 {
    match (a != 0.0, b != 0.0, c != 0.0) {
        (true, true, true) => {
            let pairs = [
                PlanePair::new(b, c, r),
                PlanePair::new(a, c, r),
                PlanePair::new(a, b, r),
            ];
            corner_orthant([a, b, c], r, &pairs)
        }
        (true, true, false) => 0.5 * PlanePair::new(a, b, r).quarter_space(a, b, r),
        (true, false, true) => 0.5 * PlanePair::new(a, c, r).quarter_space(a, c, r),
        (false, true, true) => 0.5 * PlanePair::new(b, c, r).quarter_space(b, c, r),
        (true, false, false) => 0.25 * cap(a, r),
        (false, true, false) => 0.25 * cap(b, r),
        (false, false, true) => 0.25 * cap(c, r),
        (false, false, false) => PI * r * r * r / 6.0,
    }
}

/// The volume of the ball of radius `r` beyond one plane at signed distance `h` from its
/// centre (`h ≥ −r`), `π (r − h)² (2r + h)/3`, m³ (0 for `h ≥ r`).
#[inline(always)]
pub(crate) fn cap(h: f64, r: f64) -> f64 {
    // Evaluated, then selected (no branch, so that a loop of it vectorises).
    let v = PI * (r - h) * (r - h) * (2.0 * r + h) / 3.0;
    if h >= r { 0.0 } else { v }
}

/// The transcendental parts of the pair of planes `x_j = h_j`, `x_k = h_k` (`h_j, h_k ≥ 0`)
/// cutting a ball of radius r (module doc): their vertex on the sphere at height
/// `top = √(r² − h_j² − h_k²)` along the third axis, the arcsines `asin(h_k/ρ_j)` (on the
/// face `x_j = h_j`, towards the other plane) and `asin(h_j/ρ_k)`, and the angle θ between
/// the two circles at the vertex. A zero bound gives the arcsine 0 towards it and θ = π/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PlanePair {
    pub(crate) top: f64,
    pub(crate) asin_on_j: f64,
    pub(crate) asin_on_k: f64,
    pub(crate) theta: f64,
}

impl PlanePair {
    /// The pair `h_j`, `h_k` (m, ≥ 0) of a ball of radius `r` (m). Finite for any finite
    /// `h_j, h_k ≥ 0`, also where the corner lies outside the ball (`top` is then 0).
    #[inline(always)]
    pub(crate) fn new(hj: f64, hk: f64, r: f64) -> Self {
        // ≥ 0 when the pair's corner is inside the ball; the clamp keeps a rounding at the
        // surface from giving a NaN.
        let top = (r * r - hj * hj - hk * hk).max(0.0).sqrt();
        PlanePair {
            top,
            asin_on_j: elementary::atan2(hk, top),
            asin_on_k: elementary::atan2(hj, top),
            theta: elementary::atan2(r * top, hj * hk),
        }
    }

    /// The ball's volume beyond both planes (`x_j > h_j, x_k > h_k`, the third axis
    /// unbounded), `2 W(h_j, h_k, 0)`, m³: the closed form of the module doc with one bound 0
    /// (its face has no weight and the angles at it are π/2). 0 where the corner is outside
    /// the ball (evaluated, then selected: no branch).
    #[inline(always)]
    pub(crate) fn quarter_space(&self, hj: f64, hk: f64, r: f64) -> f64 {
        let r2 = r * r;
        let outside = hj * hj + hk * hk >= r2;
        let arc_j = FRAC_PI_2 - self.asin_on_j;
        let arc_k = FRAC_PI_2 - self.asin_on_k;
        let face_j = 0.5 * (r2 - hj * hj) * arc_j - 0.5 * hk * self.top;
        let face_k = 0.5 * (r2 - hk * hk) * arc_k - 0.5 * hj * self.top;
        let sphere = r2 * self.theta - r * (hj * arc_j + hk * arc_k);
        let v = 2.0 * ((r * sphere - hj * face_j - hk * face_k) / 3.0).max(0.0);
        if outside { 0.0 } else { v }
    }
}

/// `W(a, b, c)` for `h = (a, b, c) ≥ 0`, m³, the closed form of the module doc from the three
/// pairs of planes, indexed by the third axis: `pairs = [(b, c), (a, c), (a, b)]`. 0 where the
/// corner is outside the ball (evaluated, then selected: no branch).
#[inline(always)]
pub(crate) fn corner_orthant(h: [f64; 3], r: f64, pairs: &[PlanePair; 3]) -> f64 {
    let [a, b, c] = h;
    let r2 = r * r;
    let outside = a * a + b * b + c * c >= r2;
    let [p_bc, p_ac, p_ab] = pairs;
    // The arc of each face: π/2 less its arcsines towards the other two planes.
    let arc_a = FRAC_PI_2 - p_ab.asin_on_j - p_ac.asin_on_j;
    let arc_b = FRAC_PI_2 - p_ab.asin_on_k - p_bc.asin_on_j;
    let arc_c = FRAC_PI_2 - p_ac.asin_on_k - p_bc.asin_on_k;
    let face_a = 0.5 * (r2 - a * a) * arc_a - 0.5 * b * p_ab.top - 0.5 * c * p_ac.top + b * c;
    let face_b = 0.5 * (r2 - b * b) * arc_b - 0.5 * a * p_ab.top - 0.5 * c * p_bc.top + a * c;
    let face_c = 0.5 * (r2 - c * c) * arc_c - 0.5 * a * p_ac.top - 0.5 * b * p_bc.top + a * b;
    let sphere =
        r2 * (p_ab.theta + p_ac.theta + p_bc.theta - PI) - r * (a * arc_a + b * arc_b + c * arc_c);
    let v = ((r * sphere - a * face_a - b * face_b - c * face_c) / 3.0).max(0.0);
    if outside { 0.0 } else { v }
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
