//! The fluid's forces and torque on one particle, from the fluid state interpolated to it
//! (Fig. 4.1: drag with the optional Д correction, lift, torque; the body forces gravity and
//! buoyancy are the particle engine's).
//!
//! | part | model | when |
//! |---|---|---|
//! | drag | Di Felice, `Д C_D0 ε^−β ½ρf|u−v|(u−v)A` (Eqs. 2.2-10..12, 5.2-4) | always |
//! | Saffman lift with Mei's correction | Eqs. 2.2-13..17 | inside Mei's range `0.005 < Λ < 0.4`; outside it the lift is left out and the particle is counted ([`FluidForce::lift_skipped`]) — the source gives no value there, and a run must not stop on it |
//! | Magnus lift | Eqs. 2.2-18, 2.2-19 | always (zero without relative spin) |
//! | viscous torque | Eq. 2.2-20 for `Re_ω < 20`, Dennis (Eq. 2.2-21, K-5) for `20 ≤ Re_ω ≤ 1000` | beyond 1000 Dennis carried on, and the particle counted ([`FluidForce::torque_extrapolated`]) |
//!
//! The fluid receives the reaction `−(drag + lift)` ([`FluidForce::on_fluid`]).

use std::f64::consts::PI;

use crate::drag::{DragCorrection, drag_force};
use crate::lift::{magnus, relative_spin, rotation_reynolds, saffman_mei};
use crate::properties::{Fluid, Particle};
use crate::torque::ViscousTorque;
use crate::{ModelError, Result, Vec3};

/// Which fluid forces act besides drag, and the drag factor Д.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidForceModel {
    /// The drag factor Д (1 without the chaining correction), from [`drag_factor_for_field`].
    pub drag_factor: f64,
    /// Include the Saffman–Mei and Magnus lift.
    pub lift: bool,
    /// Include the viscous torque.
    pub torque: bool,
}

/// The drag factor of a run (Eq. 5.2-4): `Д = 1 − 0.56 Б^0.62` with the chain strength Б of
/// the applied field `b0` (T, Eq. 2.3-13), or 1 without the correction. The thesis applies one
/// Д to the whole bed, from the uniform applied field.
pub fn drag_factor_for_field(
    b0: f64,
    particle: &Particle,
    rho_f: f64,
    g: f64,
    correction: Option<DragCorrection>,
) -> Result<f64> {
    match correction {
        None => Ok(1.0),
        Some(c) => {
            let b = crate::bed::chain_strength(b0, particle, rho_f, g)?.chain_strength;
            c.factor(b)
        }
    }
}

/// The fluid's action on one particle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FluidForce {
    /// Drag, N.
    pub drag: Vec3,
    /// Saffman–Mei plus Magnus lift, N.
    pub lift: Vec3,
    /// Viscous torque, N·m.
    pub torque: Vec3,
    /// Particle Reynolds number (Eq. 2.2-8).
    pub re_p: f64,
    /// Whether the Saffman–Mei lift was left out because Λ was outside Mei's range.
    pub lift_skipped: bool,
    /// Whether Dennis's torque was used beyond its range (Re_ω > 1000).
    pub torque_extrapolated: bool,
}

impl FluidForce {
    /// The force the particle exerts on the fluid, `−(drag + lift)`, N.
    pub fn on_fluid(&self) -> Vec3 {
        -(self.drag + self.lift)
    }
}

/// The fluid's forces and torque on a particle.
///
/// * `fluid` — ρf (kg/m³), μf (Pa·s); `d_p` — particle diameter, m
/// * `eps` — voidage at the particle, 0 < ε ≤ 1
/// * `u` — interstitial fluid velocity at the particle, m/s; `curl_u` — its vorticity, 1/s
/// * `v`, `omega` — the particle's velocity (m/s) and spin (rad/s)
///
/// The result (every bit) and the error are those of composing the sub-models
/// ([`drag_force`], [`saffman_mei`], [`magnus`], [`rotation_reynolds`],
/// [`ViscousTorque::torque`]) as in the table above. The inputs are checked once, and the
/// formulas then evaluated along one straight path with the sub-models' floating-point
/// operations in their order; wherever a sub-model could refuse an input or take another
/// branch than the straight path (a non-finite value, `Re_p` outside Dallavalle's range,
/// ε, Д or a property out of range), the sub-models themselves are called, which give the
/// error. `tests/fluid_force_fast_path.rs` checks the equality bit for bit.
///
/// `#[inline]`: inlined into the coupled step's loop over the beads, the call's argument and
/// result copies (four `Vec3` and a `Result<FluidForce>` through memory) go away (callgrind:
/// 117 fewer instructions per bead and sub-step). Inlining changes no floating-point
/// operation: Rust neither contracts nor reassociates them.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn fluid_force(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    curl_u: Vec3,
    v: Vec3,
    omega: Vec3,
) -> Result<FluidForce> {
    match straight_path(model, fluid, d_p, eps, u, curl_u, v, omega) {
        Some(f) => Ok(f),
        None => composed(model, fluid, d_p, eps, u, curl_u, v, omega),
    }
}

/// Whether all three components of `a` are finite: `x − x` is exactly +0 for a finite `x`
/// and NaN for ±∞ or NaN, so the sum is 0 exactly when every component is finite (one
/// comparison instead of three bit tests).
#[inline]
#[allow(clippy::eq_op)] // x − x is the test: not 0 for x = ±∞ or NaN
fn finite3(a: Vec3) -> bool {
    (a.x - a.x) + (a.y - a.y) + (a.z - a.z) == 0.0
}

/// Whether `x` is finite and strictly positive (false for NaN).
#[inline]
fn positive_finite(x: f64) -> bool {
    x > 0.0 && x <= f64::MAX
}

/// Whether `x` is finite, as [`finite3`] (false for ±∞ and NaN).
#[inline]
#[allow(clippy::eq_op)] // as in finite3
fn finite(x: f64) -> bool {
    x - x == 0.0
}

/// [`fluid_force`] evaluated without the sub-models' validation and `Result`s: the same
/// floating-point operations in the same order (the same `sqrt`, `log10`, `exp`, `powf`
/// calls with the same arguments, nalgebra's `norm` and `cross`), each shared quantity
/// (`|u−v|`, `|∇×u|`, `ω_r`, `|ω_r|`, `Re_ω`, `A`) computed once. `None` wherever
/// [`composed`] could err or branch otherwise; then the caller asks it.
///
/// The conditions, and the checks of the sub-models they stand for:
/// * ρf, μf, d_p finite and > 0; 0 < ε ≤ 1; 0 < Д ≤ 1; u, v finite (all sub-models);
/// * with lift or torque, ω and ∇×u finite (Saffman, Eq. 2.2-13; Saffman–Mei; Λ), and
///   `|ω_r|`, `Re_ω` finite (Eq. 2.2-17, Magnus, the torque);
/// * `|u−v|` finite; for `|u−v| > 0`: `0 < Re_p < 2·10⁵` (Dallavalle, Eq. 2.2-10; `log10`
///   of Eq. 2.2-12), `C_D0` and `C_D` finite (Eq. 2.2-10, 2.2-11), `F_D` finite;
/// * with lift: `|∇×u|` finite, `F_SL,0` and Λ finite (Eq. 2.2-13, 2.2-15), Mei's factor
///   finite (Eq. 2.2-14), `F_ML` finite (Eq. 2.2-18); with torque: `T` finite (2.2-20/21).
///
/// The branches are the sub-models' own: no Mei factor when `|∇×u| = 0` or `u = v`, Λ
/// outside `0.005 < Λ < 0.4` skips the Saffman–Mei lift (flagged), no Magnus lift when
/// `u = v` or `ω_r = 0`, no torque when `ω_r = 0`, the low-Re torque for `Re_ω < 20`,
/// Dennis's up to 1000 and beyond it (flagged).
#[inline]
#[allow(clippy::too_many_arguments)]
fn straight_path(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    curl_u: Vec3,
    v: Vec3,
    omega: Vec3,
) -> Option<FluidForce> {
    let rho_f = fluid.rho_f;
    let mu_f = fluid.mu_f;
    let drag_factor = model.drag_factor;
    let inputs_ok = positive_finite(rho_f)
        && positive_finite(mu_f)
        && positive_finite(d_p)
        && eps > 0.0
        && eps <= 1.0
        && drag_factor > 0.0
        && drag_factor <= 1.0
        && finite3(u)
        && finite3(v);
    if !inputs_ok {
        return None;
    }
    let mut out = FluidForce::default();

    // Drag, Eq. 2.2-11 with Dallavalle's C_D0 (Eq. 2.2-10), β of Eq. 2.2-12 and Д:
    // F_D = Д C_D0 ε^−β ½ ρf |u−v| (u−v) A, A = π d_p²/4 (m²), Re_p = ρf d_p |u−v| / μf.
    let slip = u - v;
    let speed = slip.norm();
    if !finite(speed) {
        return None;
    }
    let area = PI * d_p * d_p / 4.0;
    if speed != 0.0 {
        let re_p = rho_f * d_p * speed / mu_f;
        if !(re_p > 0.0 && re_p < 2.0e5) {
            return None;
        }
        let cd0 = (0.632 + 4.8 / re_p.sqrt()).powi(2);
        let x = 1.5 - re_p.log10();
        let beta = 3.7 - 0.65 * (-0.5 * x * x).exp();
        let c_d = cd0 * eps.powf(-beta);
        if !(finite(cd0) && finite(c_d)) {
            return None;
        }
        let cd = drag_factor * c_d;
        let drag = slip * (cd * 0.5 * rho_f * speed * area);
        if !finite3(drag) {
            return None;
        }
        out.drag = drag;
        out.re_p = re_p;
    }
    if !(model.lift || model.torque) {
        return Some(out);
    }

    // Relative spin ω_r = ω − ½∇×u (rad/s, Eq. 2.2-16) and Re_ω = ρf d_p² |ω_r| / (4 μf)
    // (Eq. 2.2-17).
    if !(finite3(omega) && finite3(curl_u)) {
        return None;
    }
    let omega_r = relative_spin(omega, curl_u);
    let spin = omega_r.norm();
    let re_omega = rho_f * d_p * d_p * spin / (4.0 * mu_f);
    if !(finite(spin) && finite(re_omega)) {
        return None;
    }

    if model.lift {
        // Saffman, Eq. 2.2-13: F_SL,0 = 1.61 d_p² (μf ρf / |∇×u|)^½ (u−v) × ∇×u (N), times
        // Mei's factor (Eq. 2.2-14 as written, K-4) of Λ = d_p |∇×u| / (2 |u−v|) (Eq. 2.2-15).
        let mut lift = Vec3::zeros();
        let vorticity = curl_u.norm();
        if !finite(vorticity) {
            return None;
        }
        if vorticity != 0.0 && speed != 0.0 {
            let scale = 1.61 * d_p * d_p * (mu_f * rho_f / vorticity).sqrt();
            let f0 = slip.cross(&curl_u) * scale;
            let lambda = d_p * vorticity / (2.0 * speed);
            if !(finite3(f0) && finite(lambda)) {
                return None;
            }
            if lambda > 0.005 && lambda < 0.4 {
                let a = 0.3314 * lambda.sqrt();
                let factor = if re_omega <= 40.0 {
                    (1.0 - a) * (-0.1 * re_omega).exp() + a
                } else {
                    0.0524 * (lambda * re_omega).sqrt()
                };
                if !finite(factor) {
                    return None;
                }
                lift += f0 * factor;
            } else {
                out.lift_skipped = true;
            }
        }
        // (With |∇×u| = 0 or u = v the sub-model adds a zero vector: no change, as `lift`
        // holds +0 there.)

        // Magnus, Eq. 2.2-18 with C_L = min(0.5, d_p |ω_r| / |u−v|) (Eq. 2.2-19):
        // F_ML = ½ ρf |u−v| C_L A ((u−v) × ω_r) / |ω_r| (N); zero for u = v or ω_r = 0 (then
        // adding it changes nothing: `lift` holds no −0 after `0 + F_SL`).
        if speed != 0.0 && spin != 0.0 {
            let c_l = (d_p * spin / speed).min(0.5);
            let f_ml = slip.cross(&omega_r) * (0.5 * rho_f * speed * c_l * area / spin);
            if !finite3(f_ml) {
                return None;
            }
            lift += f_ml;
        }
        out.lift = lift;
    }

    if model.torque && spin > 0.0 {
        // Eq. 2.2-20, T = −π μf d_p³ ω_r, for Re_ω < 20; Eq. 2.2-21 (Dennis, K-5),
        // T = −2.01 μf d_p³ ω_r (1 + 0.201 Re_ω^½), for 20 ≤ Re_ω ≤ 1000 and beyond (N·m).
        let base = mu_f * d_p.powi(3);
        let torque = if re_omega < 20.0 {
            omega_r * (-PI * base)
        } else {
            out.torque_extrapolated = re_omega > 1000.0;
            omega_r * (-2.01 * base * (1.0 + 0.201 * re_omega.sqrt()))
        };
        if !finite3(torque) {
            return None;
        }
        out.torque = torque;
    }
    Some(out)
}

/// [`fluid_force`] composed of the sub-models, each validating its inputs: the path for the
/// inputs [`straight_path`] leaves to it, which gives the sub-models' errors.
#[cold]
#[inline(never)]
#[allow(clippy::too_many_arguments)]
fn composed(
    model: &FluidForceModel,
    fluid: &Fluid,
    d_p: f64,
    eps: f64,
    u: Vec3,
    curl_u: Vec3,
    v: Vec3,
    omega: Vec3,
) -> Result<FluidForce> {
    let d = drag_force(fluid, d_p, eps, u, v, model.drag_factor)?;
    let mut out = FluidForce {
        drag: d.force,
        re_p: d.re_p,
        ..FluidForce::default()
    };
    let omega_r = relative_spin(omega, curl_u);
    if model.lift {
        match saffman_mei(fluid, d_p, u, v, omega, curl_u) {
            Ok(f) => out.lift += f,
            Err(ModelError::OutOfRange {
                quantity: "Lambda", ..
            }) => out.lift_skipped = true,
            Err(e) => return Err(e),
        }
        out.lift += magnus(fluid, d_p, u, v, omega_r)?;
    }
    if model.torque && omega_r.norm() > 0.0 {
        let re_omega = rotation_reynolds(fluid, d_p, omega_r)?;
        out.torque = if re_omega < 20.0 {
            ViscousTorque::LowReynolds.torque(fluid, d_p, omega_r)?
        } else if re_omega <= 1000.0 {
            ViscousTorque::Dennis.torque(fluid, d_p, omega_r)?
        } else {
            out.torque_extrapolated = true;
            ViscousTorque::Dennis.torque_extrapolated(fluid, d_p, omega_r)?
        };
    }
    Ok(out)
}
