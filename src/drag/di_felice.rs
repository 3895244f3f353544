//! Di Felice's drag on a particle in a bed (Eq. 2.2-11, Eq. 2.2-12), with Dallavalle's
//! single-sphere coefficient (Eq. 2.2-10) and the magnetic drag factor Д (Eq. 5.2-4).
//!
//! `C_D = C_D0(Re_p) ε^(−β(Re_p))`, `F_D = Д C_D ½ ρf |u−v| (u−v) A`.
//!
//! **Which fluid velocity.** `u` is the *interstitial* fluid velocity (superficial velocity
//! divided by ε), both in `Re_p` (Eq. 2.2-8) and in the force: Di Felice's `C_D0` is "the drag
//! over a single particle subject to the same fluid interstitial velocity" (Ch. 2.2.3). With
//! this reading, `Д = W / F_D` at the measured voidage and `u = u0/ε` reproduces the Д column
//! of Table 5.1 within 0.002 (VALIDATION.md item 3); `tests/drag_correlations.rs` checks one
//! row. In the 3-D model, the cell's fluid velocity is already interstitial.
//!
//! ```
//! use magbed::{Vec3, drag::drag_force, properties::Fluid};
//! // A resting bead in an upward interstitial flow: the drag points up, along u − v.
//! let f = drag_force(&Fluid::water(), 2.63e-3, 0.669, Vec3::new(0.0, 0.0553, 0.0), Vec3::zeros(), 1.0)
//!     .unwrap();
//! assert!(f.force.y > 0.0 && f.force.x == 0.0 && f.force.z == 0.0);
//! ```

use std::f64::consts::PI;

use super::single_sphere::SingleSphere;
use super::{check_fluid, particle_reynolds};
use crate::elementary;
use crate::error::{finite, finite_vec, in_range, positive, voidage};
use crate::properties::Fluid;
use crate::{Result, Vec3};

/// Di Felice's voidage exponent, Eq. 2.2-12:
///
/// `β = 3.7 − 0.65 exp(−(1.5 − log10 Re_p)² / 2)`.
///
/// `re_p`: particle Reynolds number (Eq. 2.2-8, interstitial velocity), dimensionless, > 0.
/// The result lies in `[3.05, 3.7)`: its minimum 3.05 is at `log10 Re_p = 1.5`
/// (`Re_p ≈ 31.6`), and it tends to 3.7 as `Re_p → 0` or `∞`.
///
/// Range: Di Felice states "the full practical range of Re_p", with no numeric bound; only
/// `Re_p > 0` is required (log10). Errors: `NonFinite`, or `OutOfRange` for `re_p ≤ 0`.
pub fn beta(re_p: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 2.2-12 Di Felice beta";
    positive(MODEL, "Re_p", re_p)?;
    let x = 1.5 - elementary::log10(re_p);
    Ok(3.7 - 0.65 * elementary::exp(-0.5 * x * x))
}

/// Di Felice's drag coefficient in a bed, Eq. 2.2-11 with Dallavalle's `C_D0` (Eq. 2.2-10):
///
/// `C_D = C_D0,Dallavalle(Re_p) ε^(−β(Re_p))`, `C_D0 = (0.632 + 4.8 Re_p^-0.5)²`.
///
/// `re_p`: particle Reynolds number with the interstitial velocity (dimensionless,
/// `0 < Re_p < 2·10⁵`, the range of `Table 2.1 Dallavalle`); `eps`: voidage ε (dimensionless,
/// `0 < ε ≤ 1`). Errors: `NonFinite` or `OutOfRange`.
pub fn drag_coefficient(re_p: f64, eps: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 2.2-11 Di Felice drag coefficient";
    voidage(MODEL, eps)?;
    let cd0 = SingleSphere::Dallavalle.cd0(re_p)?;
    let b = beta(re_p)?;
    finite(MODEL, "C_D", cd0 * elementary::pow_positive(eps, -b))
}

/// How steeply Di Felice's drag grows with the slip: the exponent
/// `n = d ln|F_D| / d ln|u−v|` of Eqs. 2.2-10..12, so that the linearised drag coefficient is
/// `∂|F_D|/∂|u−v| = n |F_D|/|u−v|` (the secant coefficient `K = |F_D|/|u−v|` times n).
///
/// With `F_D ∝ C_D0(Re_p) ε^(−β(Re_p)) |u−v|²` and `Re_p ∝ |u−v|`:
///
/// `n = 2 + d ln C_D0/d ln Re_p − ln ε · dβ/d ln Re_p`, where for Dallavalle's
/// `C_D0 = (0.632 + 4.8 Re_p^-0.5)²`: `d ln C_D0/d ln Re_p = −4.8 Re_p^-0.5 / (0.632 + 4.8 Re_p^-0.5)`,
/// and for Eq. 2.2-12 with `x = 1.5 − log10 Re_p`: `dβ/d ln Re_p = −0.65 x exp(−x²/2) / ln 10`.
///
/// n runs from 1 (Stokes, Re_p → 0, where the drag is linear) to 2 (Newton) at ε = 1; at
/// Re_p = 100 and ε = 0.4 it is 1.68. It is what an explicit update of the drag sees: the
/// exchange `−K_lin (u − v)` of a small change of slip, not `−K (u − v)`.
///
/// `re_p`: particle Reynolds number (Eq. 2.2-8, interstitial velocity), `0 < Re_p < 2·10⁵`;
/// `eps`: voidage ε, `0 < ε ≤ 1`. Errors: `NonFinite` or `OutOfRange`.
///
/// ```
/// use magbed::drag::di_felice::drag_exponent;
/// // Re_p = 100, ε = 0.4: 2 − 0.48/1.112 + 0.916 · 0.65 · 0.5 e^(−1/8) / ln 10 = 1.682.
/// assert!((drag_exponent(100.0, 0.4).unwrap() - 1.682).abs() < 1e-3);
/// ```
pub fn drag_exponent(re_p: f64, eps: f64) -> Result<f64> {
    const MODEL: &str = "Eqs. 2.2-10..12 Di Felice drag exponent";
    voidage(MODEL, eps)?;
    SingleSphere::Dallavalle.cd0(re_p)?;
    let root = 4.8 / re_p.sqrt();
    let d_cd0 = -root / (0.632 + root);
    let x = 1.5 - elementary::log10(re_p);
    let d_beta = -0.65 * x * elementary::exp(-0.5 * x * x) / std::f64::consts::LN_10;
    finite(MODEL, "n", 2.0 + d_cd0 - elementary::ln(eps) * d_beta)
}

/// The drag on one particle and the numbers it came from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragForce {
    /// Drag force `F_D` on the particle, N (the fluid receives `−F_D`).
    pub force: Vec3,
    /// Particle Reynolds number `Re_p` (Eq. 2.2-8), dimensionless; 0 when `u = v`.
    pub re_p: f64,
    /// The effective drag coefficient `Д C_D0 ε^(−β)`, so that `|F_D| = cd ½ ρf |u−v|² A`
    /// (Eq. 2.2-7); `None` when `|u−v| = 0` (then the force is zero and `C_D` undefined).
    pub cd: Option<f64>,
}

/// Drag force on a particle in a bed: Di Felice (Eq. 2.2-11, Eq. 2.2-12) with Dallavalle's
/// `C_D0` (Eq. 2.2-10) and the magnetic drag factor Д (Eq. 5.2-4):
///
/// `F_D = Д · C_D0(Re_p) ε^(−β(Re_p)) · ½ ρf |u−v| (u−v) A`, `A = π d_p²/4`,
/// `Re_p = ρf d_p |u−v| / μf` (Eq. 2.2-8).
///
/// Symbols and SI units: `fluid` ρf (kg/m³), μf (Pa·s); `d_p` diameter (m, > 0); `eps` local
/// voidage ε (1, `0 < ε ≤ 1`); `u` the **interstitial** fluid velocity (m/s); `v` the particle
/// velocity (m/s); `drag_factor` Д (1, `0 < Д ≤ 1`; 1 = no correction, otherwise e.g.
/// [`super::DragCorrection::factor`]). Validity: `Re_p < 2·10⁵` (Dallavalle's range).
///
/// Returns the force with `Re_p` and the effective `C_D`; for `u = v` the force is zero,
/// `re_p` 0 and `cd` `None`. Errors: `NonFinite` for non-finite inputs, `OutOfRange` otherwise.
pub fn drag_force(
    fluid: &Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    v: Vec3,
    drag_factor: f64,
) -> Result<DragForce> {
    const MODEL: &str = "Eq. 2.2-11 Di Felice drag force";
    check_fluid(MODEL, fluid)?;
    positive(MODEL, "d_p", d_p)?;
    voidage(MODEL, eps)?;
    in_range(
        MODEL,
        "drag_factor",
        drag_factor,
        "0 < drag_factor <= 1",
        |d| d > 0.0 && d <= 1.0,
    )?;
    finite_vec(MODEL, "u", u)?;
    finite_vec(MODEL, "v", v)?;
    let slip = u - v;
    let speed = finite(MODEL, "|u-v|", slip.norm())?;
    if speed == 0.0 {
        return Ok(DragForce {
            force: Vec3::zeros(),
            re_p: 0.0,
            cd: None,
        });
    }
    let re_p = particle_reynolds(fluid, d_p, speed)?;
    let cd = drag_factor * drag_coefficient(re_p, eps)?;
    let area = PI * d_p * d_p / 4.0;
    let force = finite_vec(MODEL, "F_D", slip * (cd * 0.5 * fluid.rho_f * speed * area))?;
    Ok(DragForce {
        force,
        re_p,
        cd: Some(cd),
    })
}
