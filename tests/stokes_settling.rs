//! A single sphere released from rest in still liquid (ε = 1), integrated with Eq. 2.2-1 and
//! each integrator (Eq. 4.2-22 forward Euler, Eq. 4.2-23 Adams–Bashforth with K-9).
//!
//! Exact solutions:
//! - **Stokes law** (Table 2.1 Stokes, `C_D0 = 24/Re`, i.e. `F = 3π μf d_p w`, Eq. 2.2-9):
//!   `m_p dv/dt = −(ρp−ρf) V_p g − 3π μf d_p v`, so with `τ = ρp d_p²/(18 μf)` and the terminal
//!   velocity `v_t = (ρp−ρf) g d_p²/(18 μf)` the velocity is `v(t) = −v_t (1 − e^(−t/τ))`
//!   and the position `y(t) = y0 − v_t (t − τ (1 − e^(−t/τ)))`.
//!   (No added mass: the thesis neglects it, Ch. 2.2.6.)
//! - **Dallavalle** (Eq. 2.2-10) at Re ≈ 100: the terminal velocity is the root of the force
//!   balance `C_D0(Re) Re² = (4/3) Ar`, `Ar = ρf (ρp−ρf) g d³/μf²`; with
//!   `C_D0 = (0.632 + 4.8 Re^−½)²` this is a quadratic in `s = √Re`:
//!   `0.632 s² + 4.8 s − √(4Ar/3) = 0`, solved in closed form below.
//!
//! Measured: the error of v and y at t = 2τ for three step sizes Δt = τ/10, τ/20, τ/40, and the
//! observed order `log2(e(Δt)/e(Δt/2))`, which must be 1 for Euler and 2 for Adams–Bashforth.
//! Tolerance on an observed order: ±0.15. The leading error term dominates at these steps
//! (the next term is smaller by a factor Δt/τ ≤ 0.1, which moves the observed order by at
//! most ~0.1); a wrong scheme would be off by a whole order.

use approx::assert_relative_eq;
use magbed::Vec3;
use magbed::fluid_forces::drag::SingleSphere;
use magbed::fluid_forces::drag::di_felice::drag_force;
use magbed::integrators::{Integrator, Motion, adams_bashforth2, euler};
use magbed::properties::{Fluid, Particle};

const G: f64 = 9.81;

/// A 20 µm glass sphere in water: Re at terminal velocity ≈ 0.008 ≪ 1.
fn small_sphere() -> Particle {
    Particle {
        d_p: 20e-6,
        rho_p: 2500.0,
        chi_p: 0.0,
    }
}

fn stokes_terminal_velocity(p: &Particle, f: &Fluid) -> f64 {
    (p.rho_p - f.rho_f) * G * p.d_p * p.d_p / (18.0 * f.mu_f)
}

fn stokes_tau(p: &Particle, f: &Fluid) -> f64 {
    p.rho_p * p.d_p * p.d_p / (18.0 * f.mu_f)
}

/// Exact `(y, v)` of the Stokes settling problem at time t (y0 = 0, downward negative).
fn stokes_exact(t: f64, p: &Particle, f: &Fluid) -> (f64, f64) {
    let (vt, tau) = (stokes_terminal_velocity(p, f), stokes_tau(p, f));
    let decay = (-t / tau).exp();
    (-vt * (t - tau * (1.0 - decay)), -vt * (1.0 - decay))
}

/// Stokes drag from the Table 2.1 Stokes row through the definition of C_D (Eq. 2.2-7):
/// `F = C_D0 ½ ρf |w| w A`, w = u − v.
fn stokes_drag(p: &Particle, f: &Fluid, v: Vec3) -> Vec3 {
    let w = -v;
    let speed = w.norm();
    if speed == 0.0 {
        return Vec3::zeros();
    }
    let re = f.rho_f * p.d_p * speed / f.mu_f;
    let cd = SingleSphere::Stokes
        .cd0(re)
        .expect("Re ≪ 1 is inside the Stokes row");
    w * (cd * 0.5 * f.rho_f * speed * p.area())
}

/// Net acceleration: gravity and hydrostatic buoyancy (Eqs. 2.2-4, 2.2-5) plus drag.
fn acceleration(p: &Particle, f: &Fluid, drag: Vec3) -> Vec3 {
    let weight = Vec3::new(0.0, -(p.rho_p - f.rho_f) * G * p.volume(), 0.0);
    (weight + drag) / p.mass()
}

/// Integrates the Stokes problem to `t_end` with `n` steps; returns the final (y, v).
fn settle_stokes(method: Integrator, n: usize, t_end: f64) -> (f64, f64) {
    let (p, f) = (small_sphere(), Fluid::water());
    let dt = t_end / n as f64;
    let mut m = Motion::at_rest(Vec3::zeros());
    for _ in 0..n {
        let a = acceleration(&p, &f, stokes_drag(&p, &f, m.v));
        m.advance(method, a, Vec3::zeros(), dt);
    }
    (m.x.y, m.v.y)
}

fn observed_orders(method: Integrator) -> ([f64; 2], [f64; 2]) {
    let (p, f) = (small_sphere(), Fluid::water());
    let tau = stokes_tau(&p, &f);
    let t_end = 2.0 * tau;
    let (y_ex, v_ex) = stokes_exact(t_end, &p, &f);
    let errs: Vec<(f64, f64)> = [20, 40, 80]
        .iter()
        .map(|&n| {
            let (y, v) = settle_stokes(method, n, t_end);
            ((y - y_ex).abs(), (v - v_ex).abs())
        })
        .collect();
    let order = |a: f64, b: f64| (a / b).log2();
    (
        [order(errs[0].1, errs[1].1), order(errs[1].1, errs[2].1)],
        [order(errs[0].0, errs[1].0), order(errs[1].0, errs[2].0)],
    )
}

#[test]
fn the_small_sphere_is_in_the_stokes_regime() {
    let (p, f) = (small_sphere(), Fluid::water());
    let re = f.rho_f * stokes_terminal_velocity(&p, &f) * p.d_p / f.mu_f;
    assert!(re < 0.01, "Re_t = {re}");
}

#[test]
fn stokes_terminal_velocity_is_reached_with_each_integrator() {
    let (p, f) = (small_sphere(), Fluid::water());
    let tau = stokes_tau(&p, &f);
    let vt = stokes_terminal_velocity(&p, &f);
    for method in [Integrator::Euler, Integrator::AdamsBashforth2] {
        // 30 τ: e^−30 ≈ 1e-13 of the transient remains; both schemes are stable at Δt = τ/10
        // and have the exact fixed point v = −v_t, so the relative error is round-off (1e-10
        // allows for the ~300 steps of accumulated rounding).
        let (_, v) = settle_stokes(method, 300, 30.0 * tau);
        assert_relative_eq!(-v, vt, max_relative = 1e-10);
    }
}

#[test]
fn euler_transient_converges_at_first_order() {
    let (v_orders, y_orders) = observed_orders(Integrator::Euler);
    for o in v_orders.iter().chain(y_orders.iter()) {
        assert!(
            (o - 1.0).abs() < 0.15,
            "Euler observed orders v {v_orders:?}, y {y_orders:?}"
        );
    }
}

#[test]
fn adams_bashforth_transient_converges_at_second_order() {
    let (v_orders, y_orders) = observed_orders(Integrator::AdamsBashforth2);
    for o in v_orders.iter().chain(y_orders.iter()) {
        assert!(
            (o - 2.0).abs() < 0.15,
            "AB2 observed orders v {v_orders:?}, y {y_orders:?}"
        );
    }
}

#[test]
fn adams_bashforth_transient_is_close_to_the_exponential() {
    // At Δt = τ/40 the AB2 error of v at 2τ is O((Δt/τ)²) ≈ 6e-4 of v_t times a constant
    // below one; 1e-3 v_t bounds it. Euler's first-order error at the same step is ~1e-2 v_t.
    let (p, f) = (small_sphere(), Fluid::water());
    let tau = stokes_tau(&p, &f);
    let vt = stokes_terminal_velocity(&p, &f);
    let (_, v_ex) = stokes_exact(2.0 * tau, &p, &f);
    let (_, v) = settle_stokes(Integrator::AdamsBashforth2, 80, 2.0 * tau);
    assert!((v - v_ex).abs() < 1e-3 * vt, "AB2 v {v} vs exact {v_ex}");
    let (_, v) = settle_stokes(Integrator::Euler, 80, 2.0 * tau);
    assert!(
        (v - v_ex).abs() > 1e-3 * vt,
        "Euler should be visibly first order"
    );
}

/// The thesis's bead density at d = 1.6 mm: Re_t ≈ 100 with Dallavalle.
fn re100_sphere() -> Particle {
    Particle {
        d_p: 1.6e-3,
        rho_p: 1181.0,
        chi_p: 0.0,
    }
}

/// Closed-form Dallavalle terminal Reynolds number (see the module doc).
fn dallavalle_terminal_reynolds(p: &Particle, f: &Fluid) -> f64 {
    let ar = f.rho_f * (p.rho_p - f.rho_f) * G * p.d_p.powi(3) / (f.mu_f * f.mu_f);
    let c = (4.0 * ar / 3.0).sqrt();
    let s = (-4.8 + (4.8f64 * 4.8 + 4.0 * 0.632 * c).sqrt()) / (2.0 * 0.632);
    s * s
}

#[test]
fn dallavalle_terminal_velocity_at_re_100_is_the_force_balance_root() {
    let (p, f) = (re100_sphere(), Fluid::water());
    let re_t = dallavalle_terminal_reynolds(&p, &f);
    assert!(
        (80.0..120.0).contains(&re_t),
        "Re_t = {re_t}, meant to be ≈ 100"
    );
    let vt = re_t * f.mu_f / (f.rho_f * p.d_p);
    for method in [Integrator::Euler, Integrator::AdamsBashforth2] {
        let dt = 2e-4;
        let mut m = Motion::at_rest(Vec3::zeros());
        for _ in 0..5000 {
            // Eq. 2.2-11 at ε = 1 reduces to the single-sphere Dallavalle drag, Д = 1.
            let d = drag_force(&f, p.d_p, 1.0, Vec3::zeros(), m.v, 1.0).unwrap();
            m.advance(method, acceleration(&p, &f, d.force), Vec3::zeros(), dt);
        }
        // After 1 s (≈ 25 relaxation times v_t/g') the transient is gone; the fixed point of
        // either scheme is the exact balance, so only round-off and the remaining e^−25
        // transient are left: 1e-9 relative.
        assert_relative_eq!(-m.v.y, vt, max_relative = 1e-9);
    }
}

#[test]
fn k9_adams_bashforth_needs_the_half() {
    // For a constant rate f the exact update is y + f Δt. With the ½ restored (K-9),
    // Eq. 4.2-23 gives it exactly; the as-printed (3f − f) Δt gives 2 f Δt.
    let (y, f, dt) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(0.5, -1.0, 2.0), 0.1);
    let exact = y + f * dt;
    assert_eq!(adams_bashforth2(y, f, f, dt), exact);
    assert_eq!(euler(y, f, dt), exact);
    let as_printed = y + (3.0 * f - f) * dt;
    assert!((as_printed - exact).norm() > 0.5 * (f * dt).norm());
}

/// Spin-down of a sphere in still liquid under the low-Re viscous torque (Eq. 2.2-20),
/// integrated through Eq. 2.2-2 `I_p dω/dt = T`: exact `ω(t) = ω0 e^(−t/τ_ω)` with
/// `τ_ω = I_p / (π μf d_p³)`. ω_r = ω here (still liquid, Eq. 2.2-16). Measured: the spin
/// after 2 τ_ω at Δt = τ_ω/20 and τ_ω/40, and the observed order (±0.15, as above).
#[test]
fn spin_down_follows_the_exponential_eq_2_2_2() {
    use magbed::fluid_forces::torque::ViscousTorque;
    let (p, f) = (small_sphere(), Fluid::water());
    let tau = p.inertia() / (std::f64::consts::PI * f.mu_f * p.d_p.powi(3));
    let omega0 = Vec3::new(0.0, 0.0, 50.0);
    let exact = omega0.z * (-2.0f64).exp();
    for (method, expected_order) in [(Integrator::Euler, 1.0), (Integrator::AdamsBashforth2, 2.0)] {
        let spin_error = |n: usize| {
            let dt = 2.0 * tau / n as f64;
            let mut m = Motion::at_rest(Vec3::zeros());
            m.omega = omega0;
            for _ in 0..n {
                let t = ViscousTorque::LowReynolds
                    .torque(&f, p.d_p, m.omega)
                    .unwrap();
                m.advance(method, Vec3::zeros(), t / p.inertia(), dt);
            }
            // No force: the position (Eq. 2.2-3) must not move.
            assert_eq!(m.x, Vec3::zeros());
            (m.omega.z - exact).abs()
        };
        let order = (spin_error(40) / spin_error(80)).log2();
        assert!(
            (order - expected_order).abs() < 0.15,
            "{method:?}: order {order}"
        );
    }
}
