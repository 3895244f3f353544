//! Time integration of the particle equations of motion (Ch. 4.3.2).
//!
//! Translation `m_p dv/dt = ΣF`, `dx/dt = v` (Eqs. 2.2-1, 2.2-3) and rotation
//! `I_p dω/dt = ΣT` (Eq. 2.2-2) are integrated with forward Euler (Eq. 4.2-22) or the
//! second-order Adams–Bashforth method (Eq. 4.2-23 with the ½ restored, K-9), started by one
//! Euler step. The thesis integrates the velocity first and then, "a second integration step
//! gives the particle position"; the reading implemented here:
//!
//! | method | velocity | position |
//! |---|---|---|
//! | [`Integrator::Euler`] | `v' = v + a Δt` | `x' = x + v' Δt` (the new velocity) |
//! | [`Integrator::AdamsBashforth2`] | `v' = v + (Δt/2)(3a − a₋)` | `x' = x + (Δt/2)(3v − v₋)` |
//!
//! Euler's position step uses the just-computed velocity (semi-implicit, or symplectic, Euler):
//! with the old velocity a spring-dashpot contact at the thesis's `Δt = Δt_max` (4.2-21) gains
//! energy every step and returns a restitution above one, which the thesis's runs did not show.
//! Both variants are first order; `tests/stokes_settling.rs` measures the orders.
//! Adams–Bashforth's position step applies the same two-step rule to `dx/dt = v`, which keeps
//! it second order (using `v'` in its place would make it first order).

use serde::{Deserialize, Serialize};

use crate::Vec3;

/// Forward Euler for `dy/dt = f`: `y(t+Δt) = y(t) + f(t) Δt` (Eq. 4.2-22).
///
/// `y` any SI quantity, `dydt` its rate (unit of y per s), `dt` the step (s, > 0).
pub fn euler(y: Vec3, dydt: Vec3, dt: f64) -> Vec3 {
    y + dydt * dt
}

/// Second-order Adams–Bashforth: `y(t+Δt) = y(t) + (Δt/2)(3 f(t) − f(t−Δt))`
/// (Eq. 4.2-23 with the factor ½ the thesis drops, K-9).
///
/// As printed, without the ½, the rule is inconsistent: for a constant rate it advances
/// `2 f Δt` per step instead of `f Δt` (`tests/stokes_settling.rs` shows it).
pub fn adams_bashforth2(y: Vec3, dydt: Vec3, dydt_prev: Vec3, dt: f64) -> Vec3 {
    y + (3.0 * dydt - dydt_prev) * (0.5 * dt)
}

/// Per-step amplification of a linear damped oscillator under an integrator (D-10): the
/// largest modulus of the step's eigenvalues for
///
/// ```text
/// δ'' = −ω² δ − 2ζω δ'      (a Hooke contact with its Eq. 2.2-24 dashpot)
/// ```
///
/// - [`Integrator::AdamsBashforth2`] (Eq. 4.2-23, K-9) on `y' = λy`, `λ = ω(−ζ ± i√(1−ζ²))`:
///   the larger root of `ρ² − (1 + 3z/2)ρ + z/2 = 0`, `z = λΔt`;
/// - [`Integrator::Euler`] (Eq. 4.2-22, semi-implicit as the engine runs it, R-1): the
///   eigenvalues of `[[1 − ω²Δt², Δt(1 − 2ζωΔt)], [−ω²Δt, 1 − 2ζωΔt]]`.
///
/// Above 1 the contact's oscillation grows every step. Symbols: `omega` ω = √(k_n/m_eff)
/// (rad/s, > 0), `zeta` ζ (1, in [0, 1)), `dt` Δt (s, > 0); errors outside these ranges.
///
/// ```
/// use magbed::integrators::{Integrator, oscillator_amplification};
/// // A thesis bead on a wall at the sample's step (tests/integrator_stability.rs):
/// let g = oscillator_amplification(Integrator::AdamsBashforth2, 2666.78, 0.033518, 2e-4).unwrap();
/// assert!((g - 1.0114).abs() < 1e-4);
/// ```
pub fn oscillator_amplification(
    integrator: Integrator,
    omega: f64,
    zeta: f64,
    dt: f64,
) -> crate::Result<f64> {
    const WHAT: &str = "oscillator amplification (D-10)";
    crate::error::positive(WHAT, "omega", omega)?;
    crate::error::positive(WHAT, "dt", dt)?;
    crate::error::finite(WHAT, "zeta", zeta)?;
    crate::error::in_range(WHAT, "zeta", zeta, "0 <= zeta < 1", |z| {
        (0.0..1.0).contains(&z)
    })?;
    use nalgebra::Complex;
    let lambda = Complex::new(-zeta * omega, (1.0 - zeta * zeta).sqrt() * omega);
    let roots = match integrator {
        Integrator::AdamsBashforth2 => {
            let z = lambda * dt;
            let b = -(Complex::new(1.0, 0.0) + 1.5 * z);
            let c = 0.5 * z;
            let d = (b * b - 4.0 * c).sqrt();
            [(-b + d) * 0.5, (-b - d) * 0.5]
        }
        Integrator::Euler => {
            let (w2, damp) = (omega * omega * dt * dt, 2.0 * zeta * omega * dt);
            // Trace and determinant of the step matrix.
            let (tr, det) = (2.0 - w2 - damp, 1.0 - damp);
            let d = Complex::new(tr * tr - 4.0 * det, 0.0).sqrt();
            [(d + tr) * 0.5, (-d + tr) * 0.5]
        }
    };
    Ok(roots[0].norm().max(roots[1].norm()))
}

/// The integrator choice of the thesis's input (`INTEGRATOR` in Particle-X).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Integrator {
    /// Forward Euler, Eq. 4.2-22 (position from the new velocity, see the module doc).
    Euler,
    /// Second-order Adams–Bashforth, Eq. 4.2-23 with K-9, started by one Euler step.
    AdamsBashforth2,
}

impl Integrator {
    /// Stable lower-case name: `"euler"` or `"adams-bashforth2"`.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::Euler => "euler",
            Integrator::AdamsBashforth2 => "adams-bashforth2",
        }
    }

    /// The integrator of a name as [`Integrator::name`] prints it.
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "euler" => Some(Integrator::Euler),
            "adams-bashforth2" => Some(Integrator::AdamsBashforth2),
            _ => None,
        }
    }
}

/// The kinematic state of one body with the history the multistep method needs.
///
/// `x` position (m), `v` velocity (m/s), `omega` spin (rad/s); `a_prev`, `alpha_prev`,
/// `v_prev` the linear acceleration, angular acceleration and velocity of the previous step
/// (`None` before the first step, so the first step is Euler, as Particle-X starts AB2).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Motion {
    /// Position x, m.
    pub x: Vec3,
    /// Velocity v, m/s.
    pub v: Vec3,
    /// Angular velocity ω, rad/s.
    pub omega: Vec3,
    /// Acceleration of the previous step, m/s².
    pub a_prev: Option<Vec3>,
    /// Velocity of the previous step, m/s.
    pub v_prev: Option<Vec3>,
    /// Angular acceleration of the previous step, rad/s².
    pub alpha_prev: Option<Vec3>,
}

impl Motion {
    /// A body at rest at `x` (the thesis's initial condition `v = ω = 0`, Ch. 4.3.2).
    pub fn at_rest(x: Vec3) -> Self {
        Motion {
            x,
            ..Default::default()
        }
    }

    /// Advances the body by `dt` under linear acceleration `a = ΣF/m_p` (Eq. 2.2-1) and
    /// angular acceleration `alpha = ΣT/I_p` (Eq. 2.2-2), with `dx/dt = v` (Eq. 2.2-3).
    ///
    /// Units: `a` m/s², `alpha` rad/s², `dt` s (> 0).
    pub fn advance(&mut self, method: Integrator, a: Vec3, alpha: Vec3, dt: f64) {
        let v_old = self.v;
        match (method, self.a_prev, self.alpha_prev, self.v_prev) {
            (Integrator::AdamsBashforth2, Some(a_prev), Some(alpha_prev), Some(v_prev)) => {
                self.v = adams_bashforth2(self.v, a, a_prev, dt);
                self.omega = adams_bashforth2(self.omega, alpha, alpha_prev, dt);
                self.x = adams_bashforth2(self.x, v_old, v_prev, dt);
            }
            _ => {
                // Euler, and the starting step of Adams–Bashforth.
                self.v = euler(self.v, a, dt);
                self.omega = euler(self.omega, alpha, dt);
                self.x = euler(self.x, self.v, dt);
            }
        }
        self.a_prev = Some(a);
        self.alpha_prev = Some(alpha);
        self.v_prev = Some(v_old);
    }
}
