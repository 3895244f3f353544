//! Mei's correction of the Saffman lift (Eq. 2.2-14) and its shear parameter Λ (Eq. 2.2-15).
//!
//! **K-4.** Mei's correlation is usually written with the particle Reynolds number `Re_p`
//! (Eq. 2.2-8); the thesis writes the rotation Reynolds number `Re_ω` (Eq. 2.2-17). This file
//! implements the formula as the thesis writes it: [`mei_factor`] takes `Re_ω`, and
//! [`saffman_mei`] passes `Re_ω` of the relative spin. The usual reading is had by passing
//! `Re_p` as the second argument of [`mei_factor`]. `tests/lift_torque.rs` shows the two
//! readings differ (a non-spinning bead at `Re_p = 100` gets factor 1 as written).
//!
//! The two branches of Eq. 2.2-14 do not meet at `Re_ω = 40`: the lower branch exceeds the
//! upper by `e^-4 (1 − 0.3314 Λ^½) + (0.3314 − 0.0524·√40) Λ^½ ≈ 0.0183 (1 − 0.3314 Λ^½)`.
//!
//! ```
//! use magbed::fluid_forces::lift::mei_factor;
//! // No spin: exp(0) = 1, so the factor is (1 − a) + a = 1 whatever Λ.
//! assert!((mei_factor(0.1, 0.0).unwrap() - 1.0).abs() < 1e-15);
//! assert!(mei_factor(0.5, 10.0).is_err()); // Λ outside 0.005 < Λ < 0.4
//! ```

use super::{Shear, relative_spin, rotation_reynolds, saffman};
use crate::error::finite_vec;
use crate::fluid_forces::Slip;
use crate::properties::Fluid;
use crate::real::{Check, FirstError, Real, arr};
use crate::{ModelError, Result, Vec3};

/// Mei's correction factor `F_SL / F_SL,0`, Eq. 2.2-14 as the thesis writes it (K-4):
///
/// `(1 − 0.3314 Λ^½) exp(−0.1 Re_ω) + 0.3314 Λ^½` for `Re_ω ≤ 40`,
/// `0.0524 (Λ Re_ω)^½` for `Re_ω > 40`.
///
/// Symbols: `lambda` Λ the shear parameter (Eq. 2.2-15, dimensionless); `re_omega` the
/// rotation Reynolds number `Re_ω` (Eq. 2.2-17, dimensionless, ≥ 0). Returns a
/// dimensionless factor.
///
/// Range: `0.005 < Λ < 0.4` (Eq. 2.2-15), enforced; `Re_ω ≥ 0`, no upper bound stated.
/// The branches are discontinuous at `Re_ω = 40` (module docs). Errors: `OutOfRange`,
/// `NonFinite`.
pub fn mei_factor(lambda: f64, re_omega: f64) -> Result<f64> {
    let factor = mei_factor_eval(lambda, re_omega);
    let mut c = FirstError::new();
    mei_factor_check(&mut c, true, lambda, re_omega, factor);
    c.result()?;
    Ok(factor)
}

/// The formula of [`mei_factor`] (Eq. 2.2-14 as written, K-4) without its checks, over any
/// [`Real`]: both branches evaluated, the one of `re_omega` taken (`Re_ω ≤ 40` the first).
#[inline(always)]
pub fn mei_factor_eval<R: Real>(lambda: R, re_omega: R) -> R {
    let a = R::of(0.3314) * lambda.sqrt();
    let low = (R::of(1.0) - a) * (R::of(-0.1) * re_omega).exp() + a;
    let high = R::of(0.0524) * (lambda * re_omega).sqrt();
    R::select(re_omega.le(R::of(40.0)), low, high)
}

/// Whether Λ lies in Mei's range `0.005 < Λ < 0.4` (Eq. 2.2-15; false for NaN).
#[inline(always)]
pub fn mei_covers<R: Real>(lambda: R) -> R::Mask {
    lambda.gt(R::of(0.005)) & lambda.lt(R::of(0.4))
}

/// The tests of [`mei_factor`] where `gate` holds, in its order: Λ and `Re_ω` finite, Λ in
/// Mei's range ([`mei_covers`]), `Re_ω ≥ 0`, the factor ([`mei_factor_eval`]'s) finite.
#[inline(always)]
pub fn mei_factor_check<R: Real, C: Check<R>>(
    c: &mut C,
    gate: R::Mask,
    lambda: R,
    re_omega: R,
    factor: R,
) {
    const MODEL: &str = "Eq. 2.2-14 Mei correction";
    c.finite(gate, MODEL, "Lambda", lambda);
    c.finite(gate, MODEL, "Re_omega", re_omega);
    let allowed = "0.005 < Lambda < 0.4 (Eq. 2.2-15)";
    c.range(gate, MODEL, "Lambda", lambda, allowed, mei_covers(lambda));
    let inside = gate & mei_covers(lambda);
    let non_negative = re_omega.ge(R::of(0.0));
    c.range(inside, MODEL, "Re_omega", re_omega, ">= 0", non_negative);
    c.finite(inside, MODEL, "factor", factor);
}

/// Mei's shear parameter, Eq. 2.2-15:
///
/// `Λ = d_p |∇×u| / (2 |u − v|)`.
///
/// Symbols and SI units: `d_p` diameter (m, > 0); `u` fluid velocity (m/s); `v` particle
/// velocity (m/s); `curl_u` fluid vorticity (1/s). Returns the dimensionless Λ ≥ 0.
/// Mei's correlation is valid for `0.005 < Λ < 0.4`; that range is enforced by
/// [`mei_factor`], not here. Errors: `Undefined` when `u = v` (Λ unbounded), `NonFinite`,
/// `OutOfRange` for `d_p ≤ 0`.
pub fn shear_parameter(d_p: f64, u: Vec3, v: Vec3, curl_u: Vec3) -> Result<f64> {
    let slip = Slip::new(arr(u), arr(v));
    let shear = Shear::new(arr(curl_u));
    let lambda = shear_parameter_eval(d_p, shear.vorticity, slip.speed);
    let mut c = FirstError::new();
    shear_parameter_check(&mut c, true, d_p, &slip, &shear, lambda);
    c.result()?;
    if slip.speed == 0.0 {
        return Err(ModelError::Undefined {
            model: "Eq. 2.2-15 shear parameter",
            reason: "Lambda is unbounded for zero slip velocity u - v".to_string(),
        });
    }
    Ok(lambda)
}

/// The formula of [`shear_parameter`] (Eq. 2.2-15) over any [`Real`]:
/// `d_p |∇×u| / (2 |u − v|)` from `vorticity` = |∇×u| (1/s) and `speed` = |u − v| (m/s, > 0).
#[inline(always)]
pub fn shear_parameter_eval<R: Real>(d_p: f64, vorticity: R, speed: R) -> R {
    R::of(d_p) * vorticity / (R::of(2.0) * speed)
}

/// The tests of [`shear_parameter`] where `gate` holds: d_p finite and > 0; u, v, ∇×u and
/// `|u − v|` finite; for `|u − v| > 0`, Λ ([`shear_parameter_eval`]'s) finite. (`u = v`,
/// where Λ is unbounded, is [`shear_parameter`]'s `Undefined`, after these.) `slip` holds
/// u, v and `|u − v|`, `shear` ∇×u; d_p (m) is [`shear_parameter`]'s.
#[inline(always)]
pub fn shear_parameter_check<R: Real, C: Check<R>>(
    c: &mut C,
    gate: R::Mask,
    d_p: f64,
    slip: &Slip<R>,
    shear: &Shear<R>,
    lambda: R,
) {
    const MODEL: &str = "Eq. 2.2-15 shear parameter";
    let Slip { u, v, speed, .. } = *slip;
    let curl_u = shear.curl_u;
    c.positive(gate, MODEL, "d_p", R::of(d_p));
    c.finite_vec(gate, MODEL, "u", u);
    c.finite_vec(gate, MODEL, "v", v);
    c.finite_vec(gate, MODEL, "curl_u", curl_u);
    c.finite(gate, MODEL, "|u-v|", speed);
    c.finite(gate & speed.ne(R::of(0.0)), MODEL, "Lambda", lambda);
}

/// Saffman lift with Mei's correction, Eq. 2.2-13 times Eq. 2.2-14 (as written, K-4):
///
/// `F_SL = F_SL,0 · Mei(Λ, Re_ω)`, `Λ` from Eq. 2.2-15, `Re_ω` of `ω_r = ω − ½∇×u`
/// (Eq. 2.2-16, Eq. 2.2-17).
///
/// Symbols and SI units: `fluid` ρf (kg/m³), μf (Pa·s); `d_p` (m, > 0); `u` fluid and `v`
/// particle velocity (m/s); `omega` particle angular velocity (rad/s); `curl_u` fluid vorticity
/// (1/s). Returns newtons.
///
/// Range: zero (without evaluating Mei's factor) when `∇×u = 0` or `u = v`, where `F_SL,0`
/// vanishes; otherwise `0.005 < Λ < 0.4` is required (`OutOfRange`).
pub fn saffman_mei(
    fluid: &Fluid,
    d_p: f64,
    u: Vec3,
    v: Vec3,
    omega: Vec3,
    curl_u: Vec3,
) -> Result<Vec3> {
    const MODEL: &str = "Eq. 2.2-14 Saffman-Mei lift";
    finite_vec(MODEL, "omega", omega)?;
    let f0 = saffman(fluid, d_p, u, v, curl_u)?;
    if curl_u.norm() == 0.0 || (u - v).norm() == 0.0 {
        return Ok(f0);
    }
    let lambda = shear_parameter(d_p, u, v, curl_u)?;
    let re_omega = rotation_reynolds(fluid, d_p, relative_spin(omega, curl_u))?;
    Ok(f0 * mei_factor(lambda, re_omega)?)
}
