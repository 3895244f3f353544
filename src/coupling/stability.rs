//! How long a fluid step App. B.2's explicit exchange allows in a packed bed (R-11).
//!
//! In App. B.2 the particles' averaged reaction enters the fluid momentum as a source
//! computed from the previous fluid velocity. Where the beads are held by contacts (a packed
//! bed) their velocity does not follow the fluid, and a small change δu of the fluid's
//! velocity in a cell changes that source by `−β δu`, β the cell's beads' linearised drag
//! coefficients `Σ n K` ([`crate::fluid_forces::drag::di_felice::drag_exponent`]). Updated explicitly,
//! against the cell's fluid inertia `ρf ε V/Δt_f`, the change is multiplied by
//! `1 − Δt_f β/(ρf ε V)` per fluid step, which grows in magnitude once
//! `Δt_f β/(ρf ε V) > 2`. In a uniform packing of voidage ε a cell of volume V holds
//! `(1 − ε) V/V_p` beads, so V cancels:
//!
//! `Δt_f < Δt_max = 2 ρf ε V_p / ((1 − ε) n K)`,
//!
//! with K and n at the interstitial velocity through the bed at rest, `u0/ε`. The fluid's
//! implicit viscous and convective terms and the pressure correction (which removes every
//! change that is not divergence-free) act too, so this is the bound of the exchange alone,
//! not of the scheme; beads that follow the fluid (a fluidized bed) do not feel it.

use crate::error::{Result, finite, positive, voidage};
use crate::fluid_forces::drag::di_felice::{drag_exponent, drag_force};
use crate::properties::{Fluid, Particle};
use crate::{ModelError, Vec3};

/// The longest fluid step for which App. B.2's explicit exchange alone does not amplify a
/// fluid-velocity disturbance in a packed bed: `Δt_max = 2 ρf ε V_p / ((1 − ε) n K)` (module
/// doc; R-11), s.
///
/// `fluid`: ρf (kg/m³), μf (Pa·s); `particle`: d_p (m), the beads at rest; `eps`: the bed's
/// voidage ε (`0 < ε < 1`); `u0`: the superficial velocity through it (m/s, > 0), so that
/// the beads see the interstitial `u0/ε`; `drag_factor`: Д (`0 < Д ≤ 1`). K and n are Di
/// Felice's (Eqs. 2.2-10..12) at that slip. Errors: `NonFinite` or `OutOfRange`.
///
/// ```
/// use magbed::coupling::stability::explicit_exchange_step_limit;
/// use magbed::properties::{Fluid, Particle};
/// // The thesis's beads packed at ε 0.40 under 9 LPM (u0 0.0328 m/s): ≈ 1.8 ms, a fifth
/// // of the sample's 10 ms fluid step.
/// let dt = explicit_exchange_step_limit(&Fluid::water(), &Particle::thesis(), 0.40, 0.0328, 1.0)
///     .unwrap();
/// assert!((dt - 1.77e-3).abs() < 0.02e-3);
/// ```
pub fn explicit_exchange_step_limit(
    fluid: &Fluid,
    particle: &Particle,
    eps: f64,
    u0: f64,
    drag_factor: f64,
) -> Result<f64> {
    const MODEL: &str = "explicit exchange step limit (R-11)";
    voidage(MODEL, eps)?;
    if eps >= 1.0 {
        return Err(ModelError::OutOfRange {
            model: MODEL,
            quantity: "ε",
            value: eps,
            allowed: "0 < ε < 1 (a bed)",
        });
    }
    positive(MODEL, "u0", u0)?;
    let u = u0 / eps;
    let f = drag_force(
        fluid,
        particle.d_p,
        eps,
        Vec3::new(0.0, u, 0.0),
        Vec3::zeros(),
        drag_factor,
    )?;
    let k = f.force.norm() / u;
    let n = drag_exponent(f.re_p, eps)?;
    finite(
        MODEL,
        "Δt_max",
        2.0 * fluid.rho_f * eps * particle.volume() / ((1.0 - eps) * n * k),
    )
}
