//! Lift forces on a particle (Ch. 2.2.4): Saffman's shear lift with Mei's correction, and the
//! Magnus lift of a spinning particle.
//!
//! - [`saffman`](mod@saffman): Eq. 2.2-13, the low-Reynolds Saffman lift `F_SL,0`.
//! - [`mei`](mod@mei): Eq. 2.2-14 (Mei's correction, written with `Re_ω` as the thesis does, K-4) and
//!   the shear parameter Λ of Eq. 2.2-15.
//! - [`magnus`](mod@magnus): Eq. 2.2-18 and the lift coefficient Eq. 2.2-19.
//!
//! This file holds the two spin definitions shared with the viscous torque
//! ([`crate::fluid_forces::torque`]): the relative spin (Eq. 2.2-16) and its Reynolds number (Eq. 2.2-17).

pub mod magnus;
pub mod mei;
pub mod saffman;

pub use magnus::{lift_coefficient, magnus};
pub use mei::{mei_factor, saffman_mei, shear_parameter};
pub use saffman::saffman;

use crate::fluid_forces::drag::fluid_check;
use crate::properties::Fluid;
use crate::real::{Check, FirstError, Real, arr, norm3, vec3};
use crate::{Result, Vec3};

/// Relative spin of particle and fluid, Eq. 2.2-16:
///
/// `ω_r = ω − ½ ∇×u`.
///
/// `omega`: particle angular velocity ω (rad/s); `curl_u`: fluid vorticity ∇×u at the particle
/// (1/s). Returns ω_r in rad/s. No range; non-finite inputs give a non-finite result, which the
/// users of ω_r ([`rotation_reynolds`], [`magnus()`], the torque) reject.
pub fn relative_spin(omega: Vec3, curl_u: Vec3) -> Vec3 {
    vec3(relative_spin_eval(arr(omega), arr(curl_u)))
}

/// The formula of [`relative_spin`] (Eq. 2.2-16) over any [`Real`], component by component.
#[inline(always)]
pub fn relative_spin_eval<R: Real>(omega: [R; 3], curl_u: [R; 3]) -> [R; 3] {
    let half = R::of(0.5);
    [
        omega[0] - half * curl_u[0],
        omega[1] - half * curl_u[1],
        omega[2] - half * curl_u[2],
    ]
}

/// The fluid's vorticity at a bead's centre, in lanes of a [`Real`], with its magnitude: what
/// Saffman's lift (Eq. 2.2-13) and Mei's shear parameter (Eq. 2.2-15) take of the shear.
#[derive(Debug, Clone, Copy)]
pub struct Shear<R> {
    /// Fluid vorticity `∇×u` at the centre, 1/s.
    pub curl_u: [R; 3],
    /// Its magnitude `|∇×u|`, 1/s.
    pub vorticity: R,
}

impl<R: Real> Shear<R> {
    /// `∇×u` and `|∇×u|` (its [`norm3`]).
    #[inline(always)]
    pub fn new(curl_u: [R; 3]) -> Self {
        Shear {
            curl_u,
            vorticity: norm3(curl_u),
        }
    }
}

/// A bead's spin relative to the fluid (Eq. 2.2-16), in lanes of a [`Real`], with its
/// magnitude: what the Magnus lift (Eqs. 2.2-18, 2.2-19) takes of the spin.
#[derive(Debug, Clone, Copy)]
pub struct RelativeSpin<R> {
    /// Relative spin `ω_r = ω − ½∇×u`, rad/s.
    pub omega_r: [R; 3],
    /// Its magnitude `|ω_r|`, rad/s.
    pub spin: R,
}

impl<R: Real> RelativeSpin<R> {
    /// `ω_r` and `|ω_r|` (its [`norm3`]).
    #[inline(always)]
    pub fn new(omega_r: [R; 3]) -> Self {
        RelativeSpin {
            omega_r,
            spin: norm3(omega_r),
        }
    }
}

/// Rotation Reynolds number, Eq. 2.2-17:
///
/// `Re_ω = ρf d_p² |ω_r| / (4 μf)`.
///
/// Symbols and SI units: ρf (kg/m³) and μf (Pa·s) from `fluid`; `d_p` diameter (m, > 0);
/// `omega_r` relative spin ω_r (rad/s, Eq. 2.2-16). Returns the dimensionless `Re_ω ≥ 0`.
/// Errors: `NonFinite`, `OutOfRange` for non-positive properties or diameter.
pub fn rotation_reynolds(fluid: &Fluid, d_p: f64, omega_r: Vec3) -> Result<f64> {
    let omega_r = arr(omega_r);
    let re_omega = rotation_reynolds_eval(fluid, d_p, norm3(omega_r));
    let mut c = FirstError::new();
    rotation_reynolds_check(&mut c, true, fluid, d_p, omega_r, re_omega);
    c.result()?;
    Ok(re_omega)
}

/// The formula of [`rotation_reynolds`] (Eq. 2.2-17) over any [`Real`], from `spin` = |ω_r|
/// (rad/s, the [`norm3`] of ω_r).
#[inline(always)]
pub fn rotation_reynolds_eval<R: Real>(fluid: &Fluid, d_p: f64, spin: R) -> R {
    R::of(fluid.rho_f * d_p * d_p) * spin / R::of(4.0 * fluid.mu_f)
}

/// The tests of [`rotation_reynolds`] where `gate` holds: ρf, μf, d_p finite and > 0, ω_r
/// and `Re_ω` ([`rotation_reynolds_eval`]'s) finite.
#[inline(always)]
pub fn rotation_reynolds_check<R: Real, C: Check<R>>(
    c: &mut C,
    gate: R::Mask,
    fluid: &Fluid,
    d_p: f64,
    omega_r: [R; 3],
    re_omega: R,
) {
    const MODEL: &str = "Eq. 2.2-17 rotation Reynolds number";
    fluid_check(c, gate, MODEL, fluid);
    c.positive(gate, MODEL, "d_p", R::of(d_p));
    c.finite_vec(gate, MODEL, "omega_r", omega_r);
    c.finite(gate, MODEL, "Re_omega", re_omega);
}
