//! Fluid–particle drag (Ch. 2.2.3) and the magnetic drag correction (Ch. 5.2).
//!
//! - [`single_sphere`]: the eight single-sphere correlations `C_D0(Re)` of Table 2.1, among
//!   them Dallavalle's (Eq. 2.2-10), the one the thesis uses.
//! - [`di_felice`]: the voidage function of Di Felice, `C_D = C_D0 ε^(−β)` (Eq. 2.2-11,
//!   Eq. 2.2-12), and the drag force on one particle.
//! - [`correction`]: the drag reduction factor of chained beads, `Д = 1 − k1 Б^k2`
//!   (Eq. 5.2-3, with the thesis's coefficients Eq. 5.2-4).
//!
//! This file holds the three definitions the correlations rest on: the drag coefficient
//! (Eq. 2.2-7), the particle Reynolds number (Eq. 2.2-8) and the Stokes limit (Eq. 2.2-9).

pub mod correction;
pub mod di_felice;
pub mod single_sphere;

pub use correction::DragCorrection;
pub use di_felice::{DragForce, beta, drag_coefficient, drag_force};
pub use single_sphere::SingleSphere;

use std::f64::consts::PI;

use crate::Result;
use crate::error::{finite, non_negative, positive};
use crate::properties::Fluid;
use crate::real::{Check, FirstError, Real};

/// Checks that both properties of `fluid` are finite and strictly positive.
pub(crate) fn check_fluid(model: &'static str, fluid: &Fluid) -> Result<()> {
    let mut c = FirstError::new();
    fluid_check(&mut c, true, model, fluid);
    c.result()
}

/// The test of [`check_fluid`] as a [`Check`] (ρf, then μf, finite and > 0, where `gate`
/// holds), for the models' checks over any [`Real`].
#[inline(always)]
pub(crate) fn fluid_check<R: Real, C: Check<R>>(
    c: &mut C,
    gate: R::Mask,
    model: &'static str,
    fluid: &Fluid,
) {
    c.positive(gate, model, "rho_f", R::of(fluid.rho_f));
    c.positive(gate, model, "mu_f", R::of(fluid.mu_f));
}

/// Drag coefficient from a measured drag force, the definition Eq. 2.2-7:
///
/// `C_D = |F_D| / (½ ρf |u−v|² A)`, `A = π d_p²/4`.
///
/// Symbols and SI units: `force_mag` = |F_D| (N, ≥ 0); `fluid` gives ρf (kg/m³) and μf
/// (Pa·s, only checked); `slip_speed` = |u−v| (m/s, > 0); `d_p` the particle diameter (m, > 0).
///
/// Range: a zero slip speed leaves `C_D` undefined ([`crate::ModelError::OutOfRange`]).
pub fn drag_coefficient_from_force(
    force_mag: f64,
    fluid: &Fluid,
    slip_speed: f64,
    d_p: f64,
) -> Result<f64> {
    const MODEL: &str = "Eq. 2.2-7 drag coefficient";
    non_negative(MODEL, "|F_D|", force_mag)?;
    check_fluid(MODEL, fluid)?;
    positive(MODEL, "|u-v|", slip_speed)?;
    positive(MODEL, "d_p", d_p)?;
    let area = PI * d_p * d_p / 4.0;
    finite(
        MODEL,
        "C_D",
        force_mag / (0.5 * fluid.rho_f * slip_speed * slip_speed * area),
    )
}

/// Particle Reynolds number, Eq. 2.2-8:
///
/// `Re_p = ρf d_p |u−v| / μf`.
///
/// Symbols and SI units: ρf fluid density (kg/m³) and μf viscosity (Pa·s) from `fluid`;
/// `d_p` diameter (m, > 0); `slip_speed` = |u−v| (m/s, ≥ 0), with `u` the interstitial
/// fluid velocity. Returns a dimensionless `Re_p ≥ 0`.
pub fn particle_reynolds(fluid: &Fluid, d_p: f64, slip_speed: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 2.2-8 particle Reynolds number";
    check_fluid(MODEL, fluid)?;
    positive(MODEL, "d_p", d_p)?;
    non_negative(MODEL, "|u-v|", slip_speed)?;
    finite(MODEL, "Re_p", fluid.rho_f * d_p * slip_speed / fluid.mu_f)
}

/// Stokes drag magnitude, the creeping-flow limit Eq. 2.2-9:
///
/// `|F_D| = 3π μf d_p |u−v|`, equivalent to `C_D0 → 24/Re_p` as `Re_p → 0` in Eq. 2.2-7.
///
/// Symbols and SI units: μf viscosity (Pa·s) from `fluid` (ρf is checked but not used);
/// `d_p` diameter (m, > 0); `slip_speed` = |u−v| (m/s, ≥ 0). Returns newtons.
///
/// Range: a limit for `Re_p ≪ 1`; the source gives no bound, so none is enforced here
/// (`Table 2.1 Stokes` in [`SingleSphere::Stokes`] carries the bound `Re < 1`).
pub fn stokes_drag(fluid: &Fluid, d_p: f64, slip_speed: f64) -> Result<f64> {
    const MODEL: &str = "Eq. 2.2-9 Stokes drag";
    check_fluid(MODEL, fluid)?;
    positive(MODEL, "d_p", d_p)?;
    non_negative(MODEL, "|u-v|", slip_speed)?;
    finite(MODEL, "|F_D|", 3.0 * PI * fluid.mu_f * d_p * slip_speed)
}
