//! The steady, uniformly fluidized bed: the forward problem of Ch. 5.
//!
//! In a steady uniform bed every particle floats: the drag on a resting particle at the
//! bed's voidage balances its buoyant weight,
//!
//! `Д(Б) · F_D(ε, u0) = W`, `W = (ρ_p − ρ_f) g V_p`,
//!
//! with `F_D` the Di Felice drag (Eqs. 2.2-10..12) at the interstitial velocity `u0/ε`, and
//! Д the drag factor of Eq. 5.2-4 (or 1 without the correction). `F_D` falls monotonically
//! as ε grows (both the interstitial velocity and the voidage function `ε^−β` fall), so the
//! root is unique when it exists and a bisection on `[ε_packed, 1]` finds it to round-off.
//!
//! The inverse problem is the Д column of Table 5.1: [`implied_drag_factor`] is `W / F_D`
//! at the measured ε (VALIDATION.md item 3).

use crate::error::{ModelError, finite};
use crate::fluid_forces::drag::{DragCorrection, drag_force};
use crate::properties::{Fluid, Particle};
use crate::{Vec3, bed};

/// Everything the steady-bed balance needs: beads, liquid, gravity and the loosest packing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BedProperties {
    /// The beads (d_p m, ρ_p kg/m³, χ_P).
    pub particle: Particle,
    /// The liquid (ρ_f kg/m³, μ_f Pa·s).
    pub fluid: Fluid,
    /// Gravity magnitude, m/s².
    pub g: f64,
    /// The voidage of the packed bed, the lower end of the search: a bed whose drag at this
    /// voidage is below its weight does not fluidize. 0.36 (random close packing of spheres).
    pub packed_voidage: f64,
}

impl BedProperties {
    /// The thesis's beads in water with g = 9.81 m/s² (VALIDATION.md item 3).
    pub fn thesis() -> Self {
        BedProperties {
            particle: Particle::thesis(),
            fluid: Fluid::water(),
            g: crate::constants::G,
            packed_voidage: 0.36,
        }
    }

    /// Buoyant weight of one particle, `W = (ρ_p − ρ_f) g V_p`, N.
    pub fn buoyant_weight(&self) -> f64 {
        (self.particle.rho_p - self.fluid.rho_f) * self.g * self.particle.volume()
    }
}

/// Whether the drag is corrected for chaining.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Correction {
    /// Д = 1: the plain Di Felice drag.
    None,
    /// `Д = 1 − k1 Б^k2` (Eq. 5.2-3), [`DragCorrection::THESIS`] for Eq. 5.2-4.
    Chaining(DragCorrection),
}

/// Why a steady bed has no solution, with the numbers that show it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SteadyBedError {
    /// Even at the packed voidage the drag is below the buoyant weight: the bed stays packed.
    #[error(
        "u0 = {u0} m/s, B0 = {b0} T: the bed does not fluidize (drag {drag:e} N at the packed voidage {packed_voidage} is below the buoyant weight {weight:e} N)"
    )]
    NotFluidized {
        /// Superficial velocity, m/s.
        u0: f64,
        /// Field, T.
        b0: f64,
        /// Д · F_D at the packed voidage, N.
        drag: f64,
        /// Buoyant weight, N.
        weight: f64,
        /// The packed voidage searched from.
        packed_voidage: f64,
    },
    /// Even at ε = 1 the drag exceeds the buoyant weight: the particles are carried out.
    #[error(
        "u0 = {u0} m/s, B0 = {b0} T: the particles are carried out (drag {drag:e} N at ε = 1 exceeds the buoyant weight {weight:e} N)"
    )]
    CarriedOut {
        /// Superficial velocity, m/s.
        u0: f64,
        /// Field, T.
        b0: f64,
        /// Д · F_D at ε = 1, N.
        drag: f64,
        /// Buoyant weight, N.
        weight: f64,
    },
    /// A model function refused its input (e.g. Б outside the correlation's range).
    #[error("u0 = {u0} m/s, B0 = {b0} T: {source}")]
    Model {
        /// Superficial velocity, m/s.
        u0: f64,
        /// Field, T.
        b0: f64,
        /// The refusal.
        source: ModelError,
    },
}

/// A steady-bed prediction for one condition.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyBed {
    /// Predicted voidage ε.
    pub voidage: f64,
    /// Particle Reynolds number at the predicted voidage (Eq. 2.3-10).
    pub re_p: f64,
    /// Chain strength Б of the field (Eq. 2.3-13).
    pub chain_strength: f64,
    /// Drag factor Д applied (1 without correction).
    pub drag_factor: f64,
}

/// Di Felice drag on a resting particle at voidage `eps` in a bed fluidized at superficial
/// velocity `u0` (interstitial velocity `u0/ε`, upward), without correction, N
/// (Eqs. 2.2-10..12). `u0` in m/s (> 0), `eps` in (0, 1].
pub fn resting_particle_drag(props: &BedProperties, u0: f64, eps: f64) -> crate::Result<f64> {
    let u = Vec3::new(0.0, u0 / eps, 0.0);
    let d = drag_force(&props.fluid, props.particle.d_p, eps, u, Vec3::zeros(), 1.0)?;
    Ok(d.force.y)
}

/// The drag factor that makes the measured voidage a steady bed (VALIDATION.md item 3, the
/// Д column of Table 5.1 before its capping rule): `Д = W / F_D(ε_measured, u0)`.
///
/// * `u0` — superficial velocity, m/s (> 0); `eps` — measured voidage, 0 < ε ≤ 1
pub fn implied_drag_factor(props: &BedProperties, u0: f64, eps: f64) -> crate::Result<f64> {
    let f = resting_particle_drag(props, u0, eps)?;
    finite(
        "steady bed: implied drag factor",
        "W/F_D",
        props.buoyant_weight() / f,
    )
}

/// Solves the steady-bed balance `Д(Б) F_D(ε, u0) = W` for the voidage ε.
///
/// * `u0` — superficial velocity, m/s (> 0)
/// * `b0` — applied field, T (≥ 0); Б from Eq. 2.3-13
/// * `correction` — [`Correction::None`] (Д = 1) or the chaining correction (Eq. 5.2-4)
///
/// The root is bracketed on `[props.packed_voidage, 1]` and bisected to adjacent floats
/// (at most 64 halvings), so the answer is deterministic to the last bit. No root is a typed
/// error: [`SteadyBedError::NotFluidized`] or [`SteadyBedError::CarriedOut`].
pub fn solve(
    props: &BedProperties,
    u0: f64,
    b0: f64,
    correction: Correction,
) -> Result<SteadyBed, SteadyBedError> {
    let model = |source| SteadyBedError::Model { u0, b0, source };
    crate::error::positive("steady bed", "u0", u0).map_err(model)?;
    let chain = bed::chain_strength(b0, &props.particle, props.fluid.rho_f, props.g)
        .map_err(model)?
        .chain_strength;
    let factor = match correction {
        Correction::None => 1.0,
        Correction::Chaining(c) => c.factor(chain).map_err(model)?,
    };
    let weight = props.buoyant_weight();
    let excess = |eps: f64| -> Result<f64, SteadyBedError> {
        Ok(factor * resting_particle_drag(props, u0, eps).map_err(model)? - weight)
    };
    let (mut lo, mut hi) = (props.packed_voidage, 1.0);
    let at_packed = excess(lo)?;
    if at_packed < 0.0 {
        return Err(SteadyBedError::NotFluidized {
            u0,
            b0,
            drag: at_packed + weight,
            weight,
            packed_voidage: lo,
        });
    }
    let at_one = excess(hi)?;
    if at_one > 0.0 {
        return Err(SteadyBedError::CarriedOut {
            u0,
            b0,
            drag: at_one + weight,
            weight,
        });
    }
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if excess(mid)? > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let voidage = 0.5 * (lo + hi);
    let re_p =
        bed::particle_reynolds(&props.fluid, u0, voidage, props.particle.d_p).map_err(model)?;
    Ok(SteadyBed {
        voidage,
        re_p,
        chain_strength: chain,
        drag_factor: factor,
    })
}

/// The height of the predicted bed relative to the measured one: the bed holds a fixed
/// solid volume, so `H ∝ 1/(1 − ε)` and `H_pred / H_meas = (1 − ε_meas)/(1 − ε_pred)`.
pub fn height_ratio(eps_measured: f64, eps_predicted: f64) -> crate::Result<f64> {
    finite(
        "steady bed: height ratio",
        "(1−ε_meas)/(1−ε_pred)",
        (1.0 - eps_measured) / (1.0 - eps_predicted),
    )
}
