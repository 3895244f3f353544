//! Magnus lift of a spinning particle, Eq. 2.2-18, with the lift coefficient of Tanaka et al.,
//! Eq. 2.2-19.
//!
//! ```
//! use magbed::{Vec3, fluid_forces::lift::magnus, properties::Fluid};
//! // Slip along +y, relative spin about +z: the lift is along (u − v) × ω_r = ŷ × ẑ = +x.
//! let f = magnus(&Fluid::water(), 2.63e-3, Vec3::new(0.0, 0.05, 0.0), Vec3::zeros(),
//!                Vec3::new(0.0, 0.0, 3.0)).unwrap();
//! assert!(f.x > 0.0 && f.y == 0.0 && f.z == 0.0);
//! ```

use std::f64::consts::PI;

use super::RelativeSpin;
use crate::error::{finite, finite_vec, positive};
use crate::fluid_forces::Slip;
use crate::properties::Fluid;
use crate::real::{Check, FirstError, Real, arr, cross3, scale3, vec3};
use crate::{ModelError, Result, Vec3};

/// Lift coefficient, Eq. 2.2-19 (a ramp capped at 0.5):
///
/// `C_L = min(0.5, d_p |ω_r| / |u − v|)`.
///
/// Symbols and SI units: `d_p` diameter (m, > 0); `slip` = u − v (m/s); `omega_r` relative
/// spin (rad/s, Eq. 2.2-16). Returns the dimensionless `C_L ∈ [0, 0.5]`. For `u = v` with
/// `ω_r ≠ 0` the ramp is unbounded and `C_L = 0.5` (the limit).
///
/// Errors: `Undefined` when both `slip` and `omega_r` are zero (0/0), `NonFinite`,
/// `OutOfRange` for `d_p ≤ 0`.
pub fn lift_coefficient(d_p: f64, slip: Vec3, omega_r: Vec3) -> Result<f64> {
    const MODEL: &str = "Eq. 2.2-19 lift coefficient";
    positive(MODEL, "d_p", d_p)?;
    finite_vec(MODEL, "slip", slip)?;
    finite_vec(MODEL, "omega_r", omega_r)?;
    let s = finite(MODEL, "|u-v|", slip.norm())?;
    let w = finite(MODEL, "|omega_r|", omega_r.norm())?;
    if s == 0.0 && w == 0.0 {
        return Err(ModelError::Undefined {
            model: MODEL,
            reason: "C_L = d_p |omega_r| / |u - v| is 0/0 for zero slip and zero spin".to_string(),
        });
    }
    if s == 0.0 {
        return Ok(0.5);
    }
    Ok(lift_coefficient_eval(d_p, s, w))
}

/// The ramp of [`lift_coefficient`] (Eq. 2.2-19) over any [`Real`]: `min(0.5, d_p w / s)`
/// from `s` = |u − v| (m/s, > 0) and `w` = |ω_r| (rad/s).
#[inline(always)]
pub fn lift_coefficient_eval<R: Real>(d_p: f64, s: R, w: R) -> R {
    (R::of(d_p) * w / s).min(R::of(0.5))
}

/// Magnus lift force, Eq. 2.2-18 with `C_L` from Eq. 2.2-19:
///
/// `F_ML = ½ ρf |u − v| C_L A ((u − v) × ω_r) / |ω_r|`, `A = π d_p²/4`.
///
/// Symbols and SI units: ρf (kg/m³) from `fluid` (μf is not used by 2.2-18/19 and not read);
/// `d_p` diameter (m, > 0); `u` fluid and `v` particle velocity (m/s); `omega_r` relative spin
/// ω_r = ω − ½∇×u (rad/s, Eq. 2.2-16). Returns newtons; zero when `ω_r = 0` or `u = v`.
///
/// Range: none stated. Errors: `NonFinite`, `OutOfRange` for `ρf ≤ 0` or `d_p ≤ 0`.
pub fn magnus(fluid: &Fluid, d_p: f64, u: Vec3, v: Vec3, omega_r: Vec3) -> Result<Vec3> {
    magnus_with_density(fluid.rho_f, d_p, u, v, omega_r)
}

/// [`magnus`] with the fluid density alone (the oracle serves it without μf).
pub(crate) fn magnus_with_density(
    rho_f: f64,
    d_p: f64,
    u: Vec3,
    v: Vec3,
    omega_r: Vec3,
) -> Result<Vec3> {
    let slip = Slip::new(arr(u), arr(v));
    let spin = RelativeSpin::new(arr(omega_r));
    let (s, w) = (slip.speed, spin.spin);
    let f = magnus_eval(rho_f, d_p, slip.slip, s, spin.omega_r, w);
    let mut c = FirstError::new();
    magnus_check(&mut c, true, rho_f, d_p, &slip, &spin, f);
    c.result()?;
    Ok(if s == 0.0 || w == 0.0 {
        Vec3::zeros()
    } else {
        vec3(f)
    })
}

/// The formula of [`magnus`] (Eq. 2.2-18 with Eq. 2.2-19's `C_L`) without its checks, over
/// any [`Real`]: `½ ρf |u−v| C_L A ((u−v) × ω_r) / |ω_r|` (N), `A = π d_p²/4`, from
/// `slip` = u − v and `s` = its norm (m/s), ω_r and `w` = its norm (rad/s); meaningful for
/// `s > 0` and `w > 0`.
#[inline(always)]
pub fn magnus_eval<R: Real>(
    rho_f: f64,
    d_p: f64,
    slip: [R; 3],
    s: R,
    omega_r: [R; 3],
    w: R,
) -> [R; 3] {
    let c_l = lift_coefficient_eval(d_p, s, w);
    let area = PI * d_p * d_p / 4.0;
    let scale = R::of(0.5 * rho_f) * s * c_l * R::of(area) / w;
    scale3(cross3(slip, omega_r), scale)
}

/// The tests of [`magnus`] where `gate` holds: ρf and d_p finite and > 0; u, v, ω_r, `s` =
/// |u − v| and `w` = |ω_r| finite; for `s > 0` and `w > 0`, `F_ML` ([`magnus_eval`]'s `f`)
/// finite. (Eq. 2.2-19's own tests hold there.) `slip` holds u, v and `s`, `spin` ω_r and
/// `w`; ρf (kg/m³) and d_p (m) are [`magnus`]'s.
#[inline(always)]
pub fn magnus_check<R: Real, C: Check<R>>(
    c: &mut C,
    gate: R::Mask,
    rho_f: f64,
    d_p: f64,
    slip: &Slip<R>,
    spin: &RelativeSpin<R>,
    f: [R; 3],
) {
    const MODEL: &str = "Eq. 2.2-18 Magnus lift";
    let Slip { u, v, speed: s, .. } = *slip;
    let RelativeSpin { omega_r, spin: w } = *spin;
    c.positive(gate, MODEL, "rho_f", R::of(rho_f));
    c.positive(gate, MODEL, "d_p", R::of(d_p));
    c.finite_vec(gate, MODEL, "u", u);
    c.finite_vec(gate, MODEL, "v", v);
    c.finite_vec(gate, MODEL, "omega_r", omega_r);
    c.finite(gate, MODEL, "|u-v|", s);
    c.finite(gate, MODEL, "|omega_r|", w);
    let spinning = gate & s.ne(R::of(0.0)) & w.ne(R::of(0.0));
    c.finite_vec(spinning, MODEL, "F_ML", f);
}
