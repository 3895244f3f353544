//! Saffman's shear lift at low Reynolds number, Eq. 2.2-13.
//!
//! ```
//! use magbed::{Vec3, fluid_forces::lift::saffman, properties::Fluid};
//! // Shear flow u = (γ y, 0, 0) has ∇×u = (0, 0, −γ); a bead lagging the flow (u − v along +x)
//! // is lifted towards the faster fluid, +y.
//! let f = saffman(&Fluid::water(), 2.63e-3, Vec3::new(0.01, 0.0, 0.0), Vec3::zeros(),
//!                 Vec3::new(0.0, 0.0, -2.0)).unwrap();
//! assert!(f.y > 0.0 && f.x == 0.0 && f.z == 0.0);
//! ```

use super::Shear;
use crate::fluid_forces::Slip;
use crate::fluid_forces::drag::fluid_check;
use crate::properties::Fluid;
use crate::real::{Check, FirstError, Real, arr, cross3, scale3, vec3};
use crate::{Result, Vec3};

/// Saffman lift force `F_SL,0`, Eq. 2.2-13:
///
/// `F_SL = 1.61 d_p² (μf ρf / |∇×u|)^½ [(u − v) × (∇×u)]`.
///
/// Symbols and SI units: `fluid` ρf (kg/m³), μf (Pa·s); `d_p` diameter (m, > 0); `u` fluid
/// velocity at the particle (m/s); `v` particle velocity (m/s); `curl_u` fluid vorticity ∇×u
/// (1/s). Returns newtons. The magnitude is `1.61 d_p² (μf ρf)^½ |∇×u|^½ |u−v| sin θ`, so the
/// force is zero (and continuous) when `∇×u = 0` or `u = v`.
///
/// Range: Saffman's theory is for low `Re_p` and low shear Reynolds number (Ch. 2.2.4; no
/// numeric bound is stated, so none is enforced). For wider ranges multiply by Mei's factor
/// ([`super::mei_factor`], or use [`super::saffman_mei`]).
/// Errors: `NonFinite`, `OutOfRange` for non-positive properties or diameter.
pub fn saffman(fluid: &Fluid, d_p: f64, u: Vec3, v: Vec3, curl_u: Vec3) -> Result<Vec3> {
    let slip = Slip::new(arr(u), arr(v));
    let shear = Shear::new(arr(curl_u));
    let f = saffman_eval(fluid, d_p, slip.slip, shear.curl_u, shear.vorticity);
    let mut c = FirstError::new();
    saffman_check(&mut c, true, fluid, d_p, &slip, &shear, f);
    c.result()?;
    let sheared = shear.vorticity != 0.0 && slip.speed != 0.0;
    Ok(if sheared { vec3(f) } else { Vec3::zeros() })
}

/// The formula of [`saffman`] (Eq. 2.2-13) without its checks, over any [`Real`]:
/// `1.61 d_p² (μf ρf / |∇×u|)^½ (u − v) × ∇×u` (N) from `slip` = u − v (m/s), ∇×u (1/s) and
/// `vorticity` = |∇×u| (its [`norm3`](crate::real::norm3)); meaningful for `|∇×u| > 0` and
/// `u ≠ v`.
#[inline(always)]
pub fn saffman_eval<R: Real>(
    fluid: &Fluid,
    d_p: f64,
    slip: [R; 3],
    curl_u: [R; 3],
    vorticity: R,
) -> [R; 3] {
    let scale = R::of(1.61 * d_p * d_p) * (R::of(fluid.mu_f * fluid.rho_f) / vorticity).sqrt();
    scale3(cross3(slip, curl_u), scale)
}

/// The tests of [`saffman`] where `gate` holds: ρf, μf, d_p finite and > 0; u, v, ∇×u
/// finite; where `|∇×u| > 0` and `|u − v| > 0`, `F_SL` ([`saffman_eval`]'s `f`) finite.
/// `slip` holds u, v and `|u − v|`, `shear` ∇×u and `|∇×u|`; `fluid` and d_p (m) are
/// [`saffman`]'s.
#[inline(always)]
pub fn saffman_check<R: Real, C: Check<R>>(
    c: &mut C,
    gate: R::Mask,
    fluid: &Fluid,
    d_p: f64,
    slip: &Slip<R>,
    shear: &Shear<R>,
    f: [R; 3],
) {
    const MODEL: &str = "Eq. 2.2-13 Saffman lift";
    let Slip { u, v, speed, .. } = *slip;
    let Shear { curl_u, vorticity } = *shear;
    fluid_check(c, gate, MODEL, fluid);
    c.positive(gate, MODEL, "d_p", R::of(d_p));
    c.finite_vec(gate, MODEL, "u", u);
    c.finite_vec(gate, MODEL, "v", v);
    c.finite_vec(gate, MODEL, "curl_u", curl_u);
    let sheared = gate & vorticity.ne(R::of(0.0)) & speed.ne(R::of(0.0));
    c.finite_vec(sheared, MODEL, "F_SL", f);
}
