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
//! use magbed::lift::mei_factor;
//! // No spin: exp(0) = 1, so the factor is (1 − a) + a = 1 whatever Λ.
//! assert!((mei_factor(0.1, 0.0).unwrap() - 1.0).abs() < 1e-15);
//! assert!(mei_factor(0.5, 10.0).is_err()); // Λ outside 0.005 < Λ < 0.4
//! ```

use super::{relative_spin, rotation_reynolds, saffman};
use crate::elementary;
use crate::error::{finite, finite_vec, in_range, non_negative, positive};
use crate::properties::Fluid;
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
    const MODEL: &str = "Eq. 2.2-14 Mei correction";
    finite(MODEL, "Lambda", lambda)?;
    finite(MODEL, "Re_omega", re_omega)?;
    in_range(
        MODEL,
        "Lambda",
        lambda,
        "0.005 < Lambda < 0.4 (Eq. 2.2-15)",
        |l| l > 0.005 && l < 0.4,
    )?;
    non_negative(MODEL, "Re_omega", re_omega)?;
    let a = 0.3314 * lambda.sqrt();
    let factor = if re_omega <= 40.0 {
        (1.0 - a) * elementary::exp(-0.1 * re_omega) + a
    } else {
        0.0524 * (lambda * re_omega).sqrt()
    };
    finite(MODEL, "factor", factor)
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
    const MODEL: &str = "Eq. 2.2-15 shear parameter";
    positive(MODEL, "d_p", d_p)?;
    finite_vec(MODEL, "u", u)?;
    finite_vec(MODEL, "v", v)?;
    finite_vec(MODEL, "curl_u", curl_u)?;
    let slip = finite(MODEL, "|u-v|", (u - v).norm())?;
    if slip == 0.0 {
        return Err(ModelError::Undefined {
            model: MODEL,
            reason: "Lambda is unbounded for zero slip velocity u - v".to_string(),
        });
    }
    finite(MODEL, "Lambda", d_p * curl_u.norm() / (2.0 * slip))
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
