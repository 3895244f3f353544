//! Soft-sphere collisions (Ch. 2.2.7): what a contact returns, against closed forms.
//!
//! Model under test: Eq. 2.2-22 `F_c = F_cn + F_ct`, Eq. 2.2-23 torques, Eq. 2.2-24 dashpot
//! from restitution (with the K-6 effective mass), Eq. 2.2-25 normal force, Eq. 2.2-26 overlap,
//! Eq. 2.2-27 relative velocity, Eq. 2.2-28 normal, Eq. 2.2-29 sticking force, Eq. 2.2-30 slip
//! velocity, Eq. 2.2-31 sliding force, Eq. 2.2-32 its direction, Eq. 2.2-33 history (K-7).
//! Bodies are advanced by semi-implicit Euler, `v ← v + a Δt`, `x ← x + v Δt` (ω likewise).
//! Beads are the thesis's (d_p 2.63 mm, ρ_P 1181 kg/m³, `Particle::thesis()`), law parameters
//! the thesis's (k_n 80, k_t 8 N/m, e 0.9, γ 0.3, App. B.4) unless a test says otherwise.
//!
//! # Expectations
//!
//! **Head-on impact (normal force only).** The relative overlap obeys
//! `m_eff δ'' + η_n δ' + k_n δ = 0`, ω0 = √(k_n/m_eff), ζ = η_n/(2√(k_n m_eff)). Started at
//! δ = 0 it separates after `t_c = π/ω_d`, `ω_d = ω0√(1−ζ²)`, with speed ratio
//! `exp(−ζπ/√(1−ζ²))`, which Eq. 2.2-24 makes equal to e. Time stepping changes this at first
//! order in h = ω0 Δt. Leading-order analysis of the scheme (the discrete overlaps are samples
//! of `C e^{−σt} sin Ωt` with `σ = ζω0(1 + ζh + …)`, `Ω = ω_d(1 + c_Ω ζh + …)`,
//! `c_Ω = (1 − 2ζ²)/(2(1 − ζ²))`; the measured in/out speeds are finite differences across the
//! entry and exit steps, offset from the crossings by u_in, u_out ∈ [−½, ½] steps):
//! ```text
//! e_meas/e − 1 = ζh [−L(1 − c_Ω) − 2(u_out − u_in)] + O(h²),   L = −ln e
//! t_meas/t_c − 1 = −c_Ω ζh − h²/24 + …
//! ```
//! The restitution tolerance is therefore `e ζ h M (1 + h) + h³/10`, with M = max(a, 2 − a),
//! a = L(1−c_Ω), when the contact starts exactly on a step (u_in = ½, as in `head_on`), and
//! M = 2 + a for an arbitrary entry phase; the factor (1 + h) covers the next order (relative
//! O(h)) and h³/10 the third-order error of the undamped case (≈ h³/16, e = 1). The duration
//! tolerance is `(ζ|c_Ω| h + h²/24)(1 + h)` relative. The discrete dynamics also has an exact
//! closed form (2×2 linear recurrence, eigenvalues ρ e^{±iθ}), which `head_on` must reproduce to
//! round-off.
//!
//! **K-6.** Eq. 2.2-24 as printed uses m_P; for two equal beads m_eff = m_P/2, so the dashpot's
//! true damping ratio is ζ' = η_n/(2√(k_n m_P/2)) = √2 ζ and the pair returns
//! `exp(−ζ'π/√(1−ζ'²))` ≈ 0.8615 for e = 0.9, not 0.9.
//!
//! **Oblique impacts.** Coulomb: |F_ct| ≤ γ|F_cn| at every step (up to the round-off of a unit
//! vector). Linear momentum is conserved to round-off (the forces on i and j are opposite).
//! Total angular momentum changes, per step, by exactly `δ_n n̂ × F_ct Δt` (the tangential force
//! acts at distance r from each centre while the centres are r_i + r_j − δ_n apart) — an
//! identity that holds only if the torque on j has the same sign as on i. Kinetic energy
//! (translational + rotational) does not increase across a collision with the thesis's law.
//! Sticking turns into sliding at the step at which `k_t |δ_t| + η_t |V_ct|` first exceeds
//! γ|F_cn|; the history is dropped on separation and rotated with the contact frame.
//!
//! **Finding (not in the catalogue).** With a stiffer tangential spring and more friction
//! (k_t 20 N/m, γ 0.7) the sliding reset `δ_t = γ|F_cn|/k_t t̂` lets the spring grow faster
//! than the slip while the normal force rises, and an oblique impact gains kinetic energy.
//!
//! **Bouncing bead** (floor, gravity, vacuum). After k bounces the apex is
//! `(h0 − r) e^{2k} + r`, changed by gravity acting during contact, to first order
//! `v_out = e v_in − (1 + e) η_n g/k_n` (expansion in ε = g/(ω0 v_in); the remainder, −0.11 ε²
//! for e = 0.9 by a fine RK4 integration, is allowed as ε²/4), and by time stepping (bound
//! above, arbitrary entry phase, plus 2gΔt/v for the half-step offsets of the ballistic flight).
//!
//! **Sliding bead** (launched at v0 without spin on the floor): friction γ m g decelerates it
//! and spins it up until `v = r|ω|` at `t = 2 v0/(7 γ g)`, then it rolls at 5/7 v0.
//! `m v r − I ω_z` is conserved exactly by the scheme (the friction force and its torque
//! balance), hence `v − 5v0/7 = (2/7) V_ct` at all times; after the slip V_ct is a damped
//! oscillation of the tangential spring with mass 2m/7.

use std::f64::consts::PI;

use magbed::Vec3;
use magbed::collision::{
    Body, ContactForce, ContactLaw, ContactState, Wall, damping, effective_mass, head_on,
    pair_contact, try_pair_contact, try_wall_contact, wall_contact,
};
use magbed::constants::G;
use magbed::error::ModelError;
use magbed::oracle::eval_value;
use magbed::properties::Particle;
use proptest::prelude::*;
use rstest::rstest;

const EPS: f64 = f64::EPSILON;
const K_N: f64 = 80.0;
const K_T: f64 = 8.0;
const GAMMA: f64 = 0.3;

/// Mass, radius and moment of inertia of the thesis's bead.
fn bead() -> (f64, f64, f64) {
    let p = Particle::thesis();
    (p.mass(), p.radius(), p.inertia())
}

#[derive(Clone, Copy, Debug)]
struct Sphere {
    body: Body,
    m: f64,
    inertia: f64,
}

impl Sphere {
    fn at(x: Vec3, v: Vec3, omega: Vec3) -> Self {
        let (m, r, inertia) = bead();
        Sphere {
            body: Body { x, v, omega, r },
            m,
            inertia,
        }
    }
    fn kinetic_energy(&self) -> f64 {
        0.5 * self.m * self.body.v.norm_squared()
            + 0.5 * self.inertia * self.body.omega.norm_squared()
    }
    fn angular_momentum(&self) -> Vec3 {
        self.m * self.body.x.cross(&self.body.v) + self.inertia * self.body.omega
    }
}

/// One semi-implicit Euler step of two spheres under their mutual contact only.
fn step_pair(
    law: &ContactLaw,
    a: &mut Sphere,
    b: &mut Sphere,
    state: &mut ContactState,
    dt: f64,
) -> Option<ContactForce> {
    let f = pair_contact(law, &a.body, &b.body, state, dt);
    if let Some(c) = &f {
        a.body.v += c.force_on_i / a.m * dt;
        b.body.v -= c.force_on_i / b.m * dt;
        a.body.omega += c.torque_on_i / a.inertia * dt;
        b.body.omega += c.torque_on_j / b.inertia * dt;
    }
    a.body.x += a.body.v * dt;
    b.body.x += b.body.v * dt;
    f
}

/// Runs a pair until it separates after touching; calls `each` on every contact step.
/// Returns the number of steps taken.
fn collide(
    law: &ContactLaw,
    a: &mut Sphere,
    b: &mut Sphere,
    dt: f64,
    mut each: impl FnMut(&ContactForce, &ContactState, &Sphere, &Sphere),
) -> usize {
    let mut state = ContactState::default();
    let mut touched = false;
    for step in 0..100_000 {
        let (a0, b0) = (*a, *b);
        match step_pair(law, a, b, &mut state, dt) {
            Some(f) => {
                touched = true;
                each(&f, &state, &a0, &b0);
            }
            None if touched => {
                assert_eq!(
                    state.delta_t,
                    Vec3::zeros(),
                    "history dropped on separation"
                );
                return step;
            }
            None => {}
        }
    }
    panic!("no separation within 100000 steps");
}

/// ω0, ζ and t_c of a normal contact.
fn oscillator(law: &ContactLaw, m_eff: f64) -> (f64, f64, f64) {
    let omega0 = (law.k_n / m_eff).sqrt();
    let zeta = law.eta_n / (2.0 * (law.k_n * m_eff).sqrt());
    let t_c = PI / (omega0 * (1.0 - zeta * zeta).sqrt());
    (omega0, zeta, t_c)
}

fn c_omega(zeta: f64) -> f64 {
    (1.0 - 2.0 * zeta * zeta) / (2.0 * (1.0 - zeta * zeta))
}

/// Tolerance on |e_meas − e| (module doc); `on_step`: the contact starts exactly on a step.
fn restitution_tol(e: f64, zeta: f64, h: f64, on_step: bool) -> f64 {
    let a = -e.ln() * (1.0 - c_omega(zeta));
    let m = if on_step { a.max(2.0 - a) } else { 2.0 + a };
    e * zeta * h * m * (1.0 + h) + h.powi(3) / 10.0
}

/// Relative tolerance on the contact duration (module doc).
fn duration_tol(zeta: f64, h: f64) -> f64 {
    (zeta * c_omega(zeta).abs() * h + h * h / 24.0) * (1.0 + h)
}

/// Exact solution of the discrete head-on recurrence started on a step:
/// `δ_{n+1} = δ_n + (1 − 2ζh)(δ_n − δ_{n−1}) − h² δ_n`, δ_0 = 0 ⇒ δ_n ∝ ρⁿ sin nθ.
/// Returns (restitution, duration·ω0).
fn discrete_head_on(zeta: f64, h: f64) -> (f64, f64) {
    let rho = (1.0 - 2.0 * zeta * h).sqrt();
    let theta = ((1.0 - zeta * h - 0.5 * h * h) / rho).acos();
    let delta = |n: f64| rho.powf(n) * (n * theta).sin();
    let last = (PI / theta).ceil() - 1.0; // last n with sin nθ > 0
    let (d_n, d_next) = (delta(last), delta(last + 1.0));
    let e = -(d_next - d_n) / delta(1.0);
    let duration = (last + d_n / (d_n - d_next)) * h;
    (e, duration)
}

/// Head-on impact of two beads (or a bead on a wall) through `pair_contact`/`wall_contact`
/// with an arbitrary law, started just touching: (restitution, duration).
fn head_on_with(law: &ContactLaw, wall: bool, v: f64, dt: f64) -> (f64, f64) {
    let (m, r, _) = bead();
    let floor = Wall {
        point: Vec3::new(r, 0.0, 0.0),
        normal: -Vec3::x(),
    };
    let mut a = Sphere::at(Vec3::zeros(), Vec3::new(v, 0.0, 0.0), Vec3::zeros());
    let mut b = Sphere::at(Vec3::new(2.0 * r, 0.0, 0.0), Vec3::zeros(), Vec3::zeros());
    let mut state = ContactState::default();
    let mut prev = 0.0;
    let mut touched = false;
    for step in 0..100_000 {
        if wall {
            if let Some(f) = wall_contact(law, &a.body, &floor, &mut state, dt) {
                a.body.v += f.force_on_i / m * dt;
            }
            a.body.x += a.body.v * dt;
        } else {
            step_pair(law, &mut a, &mut b, &mut state, dt);
        }
        let overlap = if wall {
            a.body.x.x
        } else {
            2.0 * r - (b.body.x.x - a.body.x.x)
        };
        if overlap > 0.0 {
            touched = true;
        } else if touched {
            let v_out = a.body.v.x - b.body.v.x;
            return (-v_out / v, (step as f64 + prev / (prev - overlap)) * dt);
        }
        prev = overlap;
    }
    panic!("no separation");
}

// ---------------------------------------------------------------------------------------
// Eq. 2.2-24 and the effective mass (K-6)

/// Eq. 2.2-24 inverts the damped-oscillator restitution: with ζ = η/(2√(mk)),
/// exp(−ζπ/√(1−ζ²)) = e. Checked to 1e-14 (a few ulp of the ln/exp/sqrt chain); e = 1 gives
/// +0 exactly.
#[rstest]
fn damping_inverts_the_oscillator_restitution(
    #[values(0.01, 0.1, 0.5, 0.9, 0.99, 1.0)] e: f64,
    #[values(1.0e-5, 1.0)] mass: f64,
) {
    let eta = damping(mass, K_N, e).unwrap();
    let zeta = eta / (2.0 * (mass * K_N).sqrt());
    let back = (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp();
    assert!((back - e).abs() <= 1e-14, "e {e}: {back}");
    if e == 1.0 {
        assert!(eta == 0.0 && eta.is_sign_positive());
    }
}

/// K-6: m_eff is m/2 for equal beads and m for a wall (exact: m/(1 + 1) and m/(1 + 0));
/// η ∝ √m_eff, so the as-printed law (m_P) is √2 stronger than the effective-mass law for a
/// pair (relative 1e-15: one sqrt and one division) and identical for a wall.
#[test]
fn k6_effective_mass_and_the_printed_law() {
    let (m, _, _) = bead();
    assert_eq!(effective_mass(m, m), 0.5 * m);
    assert_eq!(effective_mass(m, f64::INFINITY), m);
    assert!((effective_mass(m, 1e300) - m).abs() <= m * EPS);
    assert!((effective_mass(2.0, 3.0) - 1.2).abs() <= 1.2 * 2.0 * EPS);
    let pp = ContactLaw::from_restitution(K_N, K_T, 0.9, GAMMA, effective_mass(m, m)).unwrap();
    let printed = ContactLaw::as_printed(K_N, K_T, 0.9, GAMMA, m).unwrap();
    assert!((printed.eta_n / pp.eta_n - 2f64.sqrt()).abs() <= 4.0 * EPS);
    assert!((printed.eta_t / pp.eta_t - 2f64.sqrt()).abs() <= 4.0 * EPS);
    let pw = ContactLaw::from_restitution(K_N, K_T, 0.9, GAMMA, effective_mass(m, f64::INFINITY))
        .unwrap();
    assert_eq!(pw, printed);
}

/// Range checks of Eq. 2.2-24 and the law: 0 < e ≤ 1, m > 0, k ≥ 0, γ ≥ 0; NaN → NonFinite.
#[test]
fn damping_rejects_out_of_range_inputs() {
    let out = |r: magbed::Result<f64>| matches!(r, Err(ModelError::OutOfRange { .. }));
    assert!(out(damping(1.0, 1.0, 0.0)));
    assert!(out(damping(1.0, 1.0, 1.0 + 1e-12)));
    assert!(out(damping(1.0, 1.0, -0.5)));
    assert!(out(damping(0.0, 1.0, 0.5)));
    assert!(out(damping(1.0, -1.0, 0.5)));
    assert_eq!(damping(1.0, 0.0, 0.5), Ok(0.0));
    assert!(matches!(
        damping(f64::NAN, 1.0, 0.5),
        Err(ModelError::NonFinite { .. })
    ));
    assert!(matches!(
        damping(1.0, 1.0, f64::INFINITY),
        Err(ModelError::NonFinite { .. })
    ));
    assert!(ContactLaw::from_restitution(K_N, K_T, 0.9, -0.1, 1.0).is_err());
    assert!(ContactLaw::from_restitution(0.0, K_T, 0.9, 0.3, 1.0).is_err());
    assert!(ContactLaw::from_restitution(K_N, K_T, 0.9, 0.3, f64::NAN).is_err());
}

// ---------------------------------------------------------------------------------------
// Head-on impacts: Eq. 2.2-24 with Eq. 2.2-25 returns e (K-6 reading)

/// `head_on` reproduces the exact solution of its discrete recurrence (module doc) to 1e-12
/// relative: round-off of ~100 steps, each a few ulp of δ (the radii are 10 peak overlaps,
/// so δ = 2r − |Δx| loses one decimal digit).
#[rstest]
fn head_on_equals_the_discrete_closed_form(
    #[values(0.1, 0.5, 0.9, 0.99, 1.0)] e: f64,
    #[values(false, true)] wall: bool,
    #[values(10.0, 37.0, 100.0)] steps_per_contact: f64,
) {
    let (m, _, _) = bead();
    let m_j = if wall { f64::INFINITY } else { m };
    let m_eff = effective_mass(m, m_j);
    let law = ContactLaw::from_restitution(K_N, 0.0, e, 0.0, m_eff).unwrap();
    let (omega0, zeta, t_c) = oscillator(&law, m_eff);
    let dt = t_c / steps_per_contact;
    let out = head_on(K_N, e, m, m_j, 0.3, dt).unwrap();
    let (e_exact, tau) = discrete_head_on(zeta, omega0 * dt);
    assert!(
        (out.restitution - e_exact).abs() <= 1e-12,
        "{} vs {e_exact}",
        out.restitution
    );
    assert!((out.duration * omega0 / tau - 1.0).abs() <= 1e-12);
}

/// Measured restitution equals the input e, p-p and p-w, within the first-order time-step
/// bound `e ζ h M (1 + h) + h³/10` (module doc), h = ω0 Δt with Δt = t_c/100 (h ≈ 0.031..0.039);
/// the contact duration equals t_c within `(ζ|c_Ω|h + h²/24)(1 + h)`.
#[rstest]
fn head_on_restitution_and_duration(
    #[values(0.1, 0.5, 0.9, 0.99)] e: f64,
    #[values(false, true)] wall: bool,
) {
    let (m, _, _) = bead();
    let m_j = if wall { f64::INFINITY } else { m };
    let m_eff = effective_mass(m, m_j);
    let law = ContactLaw::from_restitution(K_N, K_T, e, GAMMA, m_eff).unwrap();
    let (omega0, zeta, t_c) = oscillator(&law, m_eff);
    // t_c = π/√(k/m_eff − (η/2m_eff)²), as the brief states it
    let t_c_brief = PI / (K_N / m_eff - (law.eta_n / (2.0 * m_eff)).powi(2)).sqrt();
    assert!((t_c / t_c_brief - 1.0).abs() <= 4.0 * EPS);
    let dt = t_c / 100.0;
    let h = omega0 * dt;
    let out = head_on(K_N, e, m, m_j, 0.1, dt).unwrap();
    let tol = restitution_tol(e, zeta, h, true);
    assert!(
        (out.restitution - e).abs() <= tol,
        "e {e}: measured {} (tol {tol:e})",
        out.restitution
    );
    let tol_t = duration_tol(zeta, h);
    assert!(
        (out.duration / t_c - 1.0).abs() <= tol_t,
        "duration {} vs t_c {t_c} (tol {tol_t:e})",
        out.duration
    );
    // The same impact through the bodies' own loop (any law: here the K-6 one) agrees to
    // round-off with `head_on` (1e-12, as above).
    let (e_loop, t_loop) = head_on_with(&law, wall, 0.1, dt);
    assert!((e_loop - out.restitution).abs() <= 1e-12);
    assert!((t_loop / out.duration - 1.0).abs() <= 1e-12);
}

/// The restitution error is first order: at Δt = t_c/400 it stays within the same bound with
/// h four times smaller (for e = 0.9 the bound shrinks from 2.1e-3 to 5e-4).
#[rstest]
fn head_on_error_shrinks_with_the_step(#[values(0.1, 0.9)] e: f64) {
    let (m, _, _) = bead();
    let law = ContactLaw::from_restitution(K_N, 0.0, e, 0.0, m).unwrap();
    let (omega0, zeta, t_c) = oscillator(&law, m);
    let dt = t_c / 400.0;
    let out = head_on(K_N, e, m, f64::INFINITY, 0.1, dt).unwrap();
    assert!((out.restitution - e).abs() <= restitution_tol(e, zeta, omega0 * dt, true));
}

/// K-6 demonstrated: the as-printed law (Eq. 2.2-24 with m_P) on a pair of equal beads with
/// e = 0.9 returns `exp(−ζ'π/√(1−ζ'²))`, ζ' = η_n/(2√(k_n m_P/2)) — 0.8615 — within the
/// time-step bound; the K-6 law in the same loop returns 0.9; the difference (0.0385) is more
/// than 10 times the tolerance (≈ 2.6e-3 at Δt = t_c/100).
#[test]
fn k6_printed_mass_gives_0_86_for_a_pair() {
    let (m, _, _) = bead();
    let e = 0.9;
    let m_eff = effective_mass(m, m);
    let printed = ContactLaw::as_printed(K_N, K_T, e, GAMMA, m).unwrap();
    let (omega0, zeta_p, t_c) = oscillator(&printed, m_eff);
    let e_actual = (-zeta_p * PI / (1.0 - zeta_p * zeta_p).sqrt()).exp();
    assert!((e_actual - 0.8615).abs() < 5e-5, "{e_actual}"); // printed to 4 digits above
    let dt = t_c / 100.0;
    let tol = restitution_tol(e_actual, zeta_p, omega0 * dt, true);
    let (e_meas, _) = head_on_with(&printed, false, 0.1, dt);
    assert!((e_meas - e_actual).abs() <= tol, "{e_meas} vs {e_actual}");
    assert!((e - e_actual) > 10.0 * tol);

    let fixed = ContactLaw::from_restitution(K_N, K_T, e, GAMMA, m_eff).unwrap();
    let (omega0, zeta, t_c) = oscillator(&fixed, m_eff);
    let dt = t_c / 100.0;
    let (e_fixed, _) = head_on_with(&fixed, false, 0.1, dt);
    assert!((e_fixed - e).abs() <= restitution_tol(e, zeta, omega0 * dt, true));
}

/// `head_on` rejects what it cannot resolve or what is not an impact: Δt > T0/4 (a few steps
/// per contact, well inside the stability limit T0/π), v_rel ≤ 0, m_j ≤ 0, e outside (0, 1].
#[test]
fn head_on_rejects_invalid_inputs() {
    let (m, _, _) = bead();
    let period = 2.0 * PI * (0.5 * m / K_N).sqrt();
    assert!(head_on(K_N, 0.9, m, m, 0.1, 0.99 * period / 4.0).is_ok());
    let dt_range =
        |r: magbed::Result<_>| matches!(r, Err(ModelError::OutOfRange { quantity: "dt", .. }));
    assert!(dt_range(head_on(K_N, 0.9, m, m, 0.1, 1.01 * period / 4.0)));
    assert!(dt_range(head_on(K_N, 0.9, m, m, 0.1, period * 1e-9)));
    // The thesis's particle step DT = 2e-4 s (App. B.4) is above T0/10 for a bead pair
    // (T0/10 = 1.67e-4 s with m_eff = m/2) but can still be measured.
    assert!(2.0e-4 > period / 10.0);
    assert!(head_on(K_N, 0.9, m, m, 0.1, 2.0e-4).is_ok());
    assert!(head_on(K_N, 0.9, m, m, 0.0, 1e-6).is_err());
    assert!(head_on(K_N, 0.9, m, m, -0.1, 1e-6).is_err());
    assert!(head_on(K_N, 0.9, m, 0.0, 0.1, 1e-6).is_err());
    assert!(head_on(K_N, 0.9, m, f64::NAN, 0.1, 1e-6).is_err());
    assert!(head_on(K_N, 0.0, m, m, 0.1, 1e-6).is_err());
    assert!(head_on(K_N, 1.1, m, m, 0.1, 1e-6).is_err());
}

// ---------------------------------------------------------------------------------------
// Tangential force, history, torques (Eqs. 2.2-23, 2.2-29 .. 2.2-33, K-7)

/// Stick→slide and K-7, with imposed kinematics: a bead held on a wall at overlap δ_n = 10 µm
/// (v_n = 0, so |F_cn| = k_n δ_n) and dragged at V = 1 cm/s. Sticking, step n = 0, 1, … has
/// `F_ct = −(k_t (n+1) V Δt + η_t V) x̂` (history incremented before the force); the first step
/// with `k_t (n+1) V Δt + η_t V > γ k_n δ_n` slides with `F_ct = −γ k_n δ_n x̂` and leaves
/// `δ_t = γ|F_cn|/k_t x̂` (K-7; the printed γ|F_ct|/k_t would be γ times that). Stopping the drag
/// then sticks with exactly the sliding force (continuity, which only the K-7 reading gives).
/// Tolerances: 1e-12 relative (round-off of a sum of ~300 increments).
#[test]
fn stick_to_slide_transition_and_k7() {
    let (m, r, _) = bead();
    let law = ContactLaw::from_restitution(K_N, K_T, 0.9, GAMMA, m).unwrap();
    let floor = Wall {
        point: Vec3::zeros(),
        normal: Vec3::y(),
    };
    let (delta_n, v, dt) = (1.0e-5, 0.01, 1.0e-5);
    let mut p = Body {
        x: Vec3::new(0.0, r - delta_n, 0.0),
        v: Vec3::new(v, 0.0, 0.0),
        omega: Vec3::zeros(),
        r,
    };
    let f_n = K_N * (r - p.x.y); // the overlap as the code sees it (r − y, not exactly δ_n)
    let limit = GAMMA * f_n;
    let ratio = (limit - law.eta_t * v) / (K_T * v * dt);
    assert!(
        ratio.fract() > 0.05 && ratio.fract() < 0.95,
        "no tie at the switch"
    );
    let n_star = ratio.floor() as usize; // first n with n + 1 > ratio
    let mut state = ContactState::default();
    for n in 0..n_star + 5 {
        let f = wall_contact(&law, &p, &floor, &mut state, dt).unwrap();
        assert!((f.f_cn - Vec3::new(0.0, f_n, 0.0)).norm() <= 1e-12 * f_n);
        if n < n_star {
            let expected = -(K_T * (n + 1) as f64 * v * dt + law.eta_t * v);
            assert!(!f.sliding, "step {n} sticks");
            assert!((f.f_ct - Vec3::new(expected, 0.0, 0.0)).norm() <= 1e-12 * expected.abs());
        } else {
            assert!(f.sliding, "step {n} slides");
            assert!((f.f_ct - Vec3::new(-limit, 0.0, 0.0)).norm() <= 1e-12 * limit);
            let k7 = Vec3::new(limit / K_T, 0.0, 0.0);
            assert!((state.delta_t - k7).norm() <= 1e-12 * k7.norm());
            let printed = GAMMA * f.f_ct.norm() / K_T; // γ|F_ct|/k_t as Eq. 2.2-33 prints it
            assert!((state.delta_t.norm() - printed).abs() > 0.5 * k7.norm());
        }
    }
    // stop the drag: V_ct = 0, trial = −k_t δ_t = −γ|F_cn| x̂, not above the limit: sticks
    // (k_t = 8 is a power of two, so k_t (γ|F_cn|/k_t) = γ|F_cn| exactly: no round-off tie)
    p.v = Vec3::zeros();
    let f = wall_contact(&law, &p, &floor, &mut state, dt).unwrap();
    assert!(!f.sliding);
    assert!((f.f_ct - Vec3::new(-limit, 0.0, 0.0)).norm() <= 1e-12 * limit);
}

/// History reset on separation (Eq. 2.2-33 integrates "from the time of first contact"):
/// lifting the bead off returns None and zeroes δ_t; touching again starts afresh, the first
/// step's tangential force being that of one step of slip, `−(k_t Δt + η_t) V` (1e-12
/// relative, round-off).
#[test]
fn history_is_dropped_on_separation() {
    let (m, r, _) = bead();
    let law = ContactLaw::from_restitution(K_N, K_T, 0.9, GAMMA, m).unwrap();
    let floor = Wall {
        point: Vec3::zeros(),
        normal: Vec3::y(),
    };
    let v = Vec3::new(0.01, 0.0, 0.0);
    let down = Body {
        x: Vec3::new(0.0, r - 1.0e-5, 0.0),
        v,
        omega: Vec3::zeros(),
        r,
    };
    let mut state = ContactState::default();
    for _ in 0..10 {
        wall_contact(&law, &down, &floor, &mut state, 1e-5).unwrap();
    }
    assert!(state.delta_t.norm() > 0.0);
    let up = Body {
        x: Vec3::new(0.0, r + 1.0e-9, 0.0),
        ..down
    };
    assert!(wall_contact(&law, &up, &floor, &mut state, 1e-5).is_none());
    assert_eq!(state, ContactState::default());
    let f = wall_contact(&law, &down, &floor, &mut state, 1e-5).unwrap();
    let expected = -(K_T * 1e-5 + law.eta_t) * v;
    assert!((f.f_ct - expected).norm() <= 1e-12 * expected.norm());

    // the same for a pair
    let mut state = ContactState {
        delta_t: Vec3::new(0.0, 1e-6, 0.0),
    };
    let i = Body {
        x: Vec3::zeros(),
        ..down
    };
    let j = Body {
        x: Vec3::new(2.0 * r + 1e-9, 0.0, 0.0),
        ..down
    };
    assert!(pair_contact(&law, &i, &j, &mut state, 1e-5).is_none());
    assert_eq!(state, ContactState::default());
}

/// The history turns with the contact frame: δ_t = (0, a, 0) stored when n̂ was x̂, now
/// n̂ = (cos φ, sin φ, 0): it is projected and rescaled to a(−sin φ, cos φ, 0), so with V = 0 and
/// no dashpot `F_ct = −k_t a(−sin φ, cos φ, 0)`, and the state keeps it (1e-15 relative:
/// a few ulp of trigonometry and one normalisation).
#[test]
fn history_rotates_with_the_contact_frame() {
    let (_, r, _) = bead();
    let law = ContactLaw {
        k_n: K_N,
        k_t: K_T,
        eta_n: 0.0,
        eta_t: 0.0,
        gamma: GAMMA,
    };
    let phi: f64 = 0.5;
    let a = 1.0e-6;
    let n = Vec3::new(phi.cos(), phi.sin(), 0.0);
    let rest = |x: Vec3| Body {
        x,
        v: Vec3::zeros(),
        omega: Vec3::zeros(),
        r,
    };
    let i = rest(Vec3::zeros());
    let j = rest((2.0 * r - 1.0e-5) * n);
    let mut state = ContactState {
        delta_t: Vec3::new(0.0, a, 0.0),
    };
    let f = pair_contact(&law, &i, &j, &mut state, 1e-5).unwrap();
    let turned = a * Vec3::new(-phi.sin(), phi.cos(), 0.0);
    assert!(!f.sliding); // k_t a = 8e-6 N < γ k_n δ_n = 2.4e-4 N
    assert!((f.f_ct + K_T * turned).norm() <= 4e-15 * K_T * a);
    assert!((state.delta_t - turned).norm() <= 4e-15 * a);
}

/// Torques (Eq. 2.2-23) by hand: i at the origin, j on +x, i moving up at V relative to j,
/// fresh contact: F_ct = −c V ŷ on i, c = k_t Δt + η_t; T_i = r x̂ × F_ct = −r c V ẑ, and j —
/// pushed +ŷ at its −x side — turns the same way: T_j = T_i. Exact up to round-off (1e-15
/// relative).
#[test]
fn torque_on_j_has_the_same_sign_as_on_i() {
    let (m, r, _) = bead();
    let law = ContactLaw::from_restitution(K_N, K_T, 0.9, GAMMA, 0.5 * m).unwrap();
    let v = 0.01;
    let i = Body {
        x: Vec3::zeros(),
        v: Vec3::new(0.0, v, 0.0),
        omega: Vec3::zeros(),
        r,
    };
    let j = Body {
        x: Vec3::new(2.0 * r - 1e-5, 0.0, 0.0),
        v: Vec3::zeros(),
        ..i
    };
    let dt = 1e-5;
    let f = pair_contact(&law, &i, &j, &mut ContactState::default(), dt).unwrap();
    let c = K_T * dt + law.eta_t;
    let expected_t = Vec3::new(0.0, 0.0, -r * c * v);
    assert!(!f.sliding);
    assert!((f.f_ct - Vec3::new(0.0, -c * v, 0.0)).norm() <= 1e-15 * c * v);
    assert!((f.torque_on_i - expected_t).norm() <= 1e-15 * expected_t.norm());
    assert!((f.torque_on_j - expected_t).norm() <= 1e-15 * expected_t.norm());
}

/// Unequal radii (the generalisation of 2.2-26 and 2.2-30): spheres of radii r_i and r_j
/// counter-rotating like gears, ω_j = −(r_i/r_j) ω_i, have V_ct = r_i ω_i × n̂ + r_j ω_j × n̂ = 0,
/// so a fresh contact has no tangential force; spinning i alone gives
/// F_ct = −(k_t Δt + η_t) r_i ω_i × n̂ and torques in the ratio T_j/T_i = r_j/r_i; the overlap is r_i + r_j − |x_j − x_i|.
/// Tolerances: round-off (1e-15 relative).
#[test]
fn unequal_radii_generalise_the_equal_bead_formulas() {
    let law = ContactLaw::from_restitution(K_N, K_T, 0.9, GAMMA, 1e-5).unwrap();
    let (r_i, r_j, w) = (1.0e-3, 2.0e-3, 10.0);
    let i = Body {
        x: Vec3::zeros(),
        v: Vec3::zeros(),
        omega: Vec3::new(0.0, 0.0, w),
        r: r_i,
    };
    let j = Body {
        x: Vec3::new(2.9e-3, 0.0, 0.0),
        v: Vec3::zeros(),
        omega: Vec3::new(0.0, 0.0, -w * r_i / r_j),
        r: r_j,
    };
    let f = pair_contact(&law, &i, &j, &mut ContactState::default(), 1e-5).unwrap();
    assert!((f.overlap - 1.0e-4).abs() <= 1e-18);
    assert!(f.f_ct.norm() <= 1e-15 * law.eta_t * r_i * w);
    let c = K_T * 1e-5 + law.eta_t;
    let j_still = Body {
        omega: Vec3::zeros(),
        ..j
    };
    let f = pair_contact(&law, &i, &j_still, &mut ContactState::default(), 1e-5).unwrap();
    let expected = -c * r_i * Vec3::new(0.0, 0.0, w).cross(&Vec3::x());
    assert!((f.f_ct - expected).norm() <= 1e-15 * expected.norm());
    assert!((f.torque_on_j - (r_j / r_i) * f.torque_on_i).norm() <= 1e-15 * f.torque_on_j.norm());
}

/// Invalid contacts: NaN → NonFinite and coincident centres → Undefined from the `try_`
/// functions, state untouched; the loop-facing functions return None and reset the state.
#[test]
fn invalid_contacts_are_reported() {
    let law = ContactLaw::from_restitution(K_N, K_T, 0.9, GAMMA, 1e-5).unwrap();
    let b = Body {
        x: Vec3::zeros(),
        v: Vec3::zeros(),
        omega: Vec3::zeros(),
        r: 1e-3,
    };
    let kept = ContactState {
        delta_t: Vec3::new(1e-7, 0.0, 0.0),
    };
    let mut state = kept;
    let nan = Body {
        v: Vec3::new(f64::NAN, 0.0, 0.0),
        ..b
    };
    assert!(matches!(
        try_pair_contact(&law, &nan, &b, &mut state, 1e-5),
        Err(ModelError::NonFinite { .. })
    ));
    assert!(matches!(
        try_pair_contact(&law, &b, &b, &mut state, 1e-5),
        Err(ModelError::Undefined { .. })
    ));
    assert!(try_pair_contact(&law, &b, &b, &mut state, 0.0).is_err());
    let bad_law = ContactLaw { eta_n: -1.0, ..law };
    let j = Body {
        x: Vec3::new(1.9e-3, 0.0, 0.0),
        ..b
    };
    assert!(try_pair_contact(&bad_law, &b, &j, &mut state, 1e-5).is_err());
    let no_normal = Wall {
        point: Vec3::zeros(),
        normal: Vec3::zeros(),
    };
    assert!(try_wall_contact(&law, &b, &no_normal, &mut state, 1e-5).is_err());
    assert_eq!(state, kept);
    assert!(pair_contact(&law, &b, &b, &mut state, 1e-5).is_none());
    assert_eq!(state, ContactState::default());
    assert!(
        Wall::new(Vec3::zeros(), Vec3::new(0.0, 2.0, 0.0))
            .unwrap()
            .normal
            == Vec3::y()
    );
}

// ---------------------------------------------------------------------------------------
// Oblique impacts (proptest)

/// A random oblique impact of two thesis beads: direction, normal approach speed, tangential
/// velocity, spins, and a gap of up to three steps of travel before contact.
fn impact() -> impl Strategy<Value = (Vec3, f64, [f64; 2], [f64; 6], f64)> {
    (
        (0.0..2.0 * PI, -1.0..1.0f64),
        0.01..0.5f64,
        [-0.5..0.5f64, -0.5..0.5f64],
        [
            -200.0..200.0f64,
            -200.0..200.0f64,
            -200.0..200.0f64,
            -200.0..200.0f64,
            -200.0..200.0f64,
            -200.0..200.0f64,
        ],
        0.0..3.0f64,
    )
        .prop_map(|((az, cz), vn, vt, w, gap)| {
            let s = (1.0 - cz * cz).sqrt();
            (Vec3::new(s * az.cos(), s * az.sin(), cz), vn, vt, w, gap)
        })
}

fn setup((n, vn, vt, w, gap): (Vec3, f64, [f64; 2], [f64; 6], f64), dt: f64) -> (Sphere, Sphere) {
    let (_, r, _) = bead();
    let t1 = n.cross(&Vec3::new(0.3, 0.5, 0.7)).normalize();
    let t2 = n.cross(&t1);
    let v_rel = vn * n + vt[0] * t1 + vt[1] * t2;
    let a = Sphere::at(Vec3::zeros(), 0.5 * v_rel, Vec3::new(w[0], w[1], w[2]));
    let b = Sphere::at(
        (2.0 * r + gap * vn * dt) * n,
        -0.5 * v_rel,
        Vec3::new(w[3], w[4], w[5]),
    );
    (a, b)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(67), ..ProptestConfig::default() })]

    /// Coulomb (Eqs. 2.2-29, 2.2-31): |F_ct| ≤ γ|F_cn| at every step, over random impacts and
    /// random laws (k_t 1..80 N/m, γ 0..1, e 0.1..0.99). Tolerance 4ε relative: sticking returns
    /// a force that passed the test, sliding scales a unit vector (its norm is 1 ± 2ε). Also
    /// F_ct ⊥ n̂ and F_cn ∥ n̂ to 1e-12 (round-off of the projection).
    #[test]
    fn coulomb_bound_holds_at_every_step(
        geometry in impact(),
        k_t in 1.0..80.0f64,
        gamma in 0.0..1.0f64,
        e in 0.1..0.99f64,
    ) {
        let (m, _, _) = bead();
        let m_eff = effective_mass(m, m);
        let law = ContactLaw::from_restitution(K_N, k_t, e, gamma, m_eff).unwrap();
        let (_, _, t_c) = oscillator(&law, m_eff);
        let dt = t_c / 100.0;
        let (mut a, mut b) = setup(geometry, dt);
        collide(&law, &mut a, &mut b, dt, |f, _, a0, b0| {
            let n = (b0.body.x - a0.body.x).normalize();
            assert!(f.f_ct.norm() <= gamma * f.f_cn.norm() * (1.0 + 4.0 * EPS));
            assert!(f.f_ct.dot(&n).abs() <= 1e-12 * f.f_ct.norm().max(f.f_cn.norm()));
            assert!(f.f_cn.cross(&n).norm() <= 1e-12 * f.f_cn.norm());
            assert!((f.force_on_i - f.f_cn - f.f_ct).norm() <= 4.0 * EPS * f.force_on_i.norm());
        });
    }

    /// Conservation over random oblique impacts with the thesis's law (k_n 80, k_t 8 N/m,
    /// γ 0.3) and random e in 0.1..0.99: linear momentum to round-off (each step rounds each
    /// velocity component by ≤ ε|v|: tolerance 4 N ε m v_max over N steps, v_max = √(2 KE/m));
    /// angular momentum changes by exactly Σ δ_n n̂ × F_ct Δt (round-off: 8 N ε times the size
    /// m·3r·v_max + I ω_max of the terms); kinetic energy after ≤ before (1 + 1e-12): the law
    /// dissipates, at least 4e-4 of KE in a 3000-impact survey, far above round-off.
    #[test]
    fn momentum_and_energy_across_oblique_impacts(geometry in impact(), e in 0.1..0.99f64) {
        let (m, _, _) = bead();
        let m_eff = effective_mass(m, m);
        let law = ContactLaw::from_restitution(K_N, K_T, e, GAMMA, m_eff).unwrap();
        let (_, _, t_c) = oscillator(&law, m_eff);
        let dt = t_c / 100.0;
        let (mut a, mut b) = setup(geometry, dt);
        let p0 = a.m * a.body.v + b.m * b.body.v;
        let l0 = a.angular_momentum() + b.angular_momentum();
        let ke0 = a.kinetic_energy() + b.kinetic_energy();
        // no bead can move or spin faster than its share of the whole kinetic energy allows
        let v_max = (2.0 * ke0 / m).sqrt();
        let (_, r, inertia) = bead();
        let scale_l = m * 3.0 * r * v_max + inertia * (2.0 * ke0 / inertia).sqrt();
        let mut lever = Vec3::zeros();
        let steps = collide(&law, &mut a, &mut b, dt, |f, _, a0, b0| {
            let n = (b0.body.x - a0.body.x).normalize();
            lever += f.overlap * n.cross(&f.f_ct) * dt;
        });
        let n = steps as f64;
        let p1 = a.m * a.body.v + b.m * b.body.v;
        prop_assert!((p1 - p0).norm() <= 4.0 * n * EPS * m * v_max);
        let l1 = a.angular_momentum() + b.angular_momentum();
        prop_assert!(((l1 - l0) - lever).norm() <= 8.0 * n * EPS * scale_l);
        let ke1 = a.kinetic_energy() + b.kinetic_energy();
        prop_assert!(ke1 <= ke0 * (1.0 + 1e-12), "KE {} -> {}", ke0, ke1);
    }

    /// No panic on any input (NaN, ∞, zero radii…): the contact functions return None/Err.
    #[test]
    fn contact_functions_never_panic(
        x in prop::array::uniform3(prop::num::f64::ANY),
        v in prop::num::f64::ANY,
        r in prop::num::f64::ANY,
        dt in prop::num::f64::ANY,
        e in prop::num::f64::ANY,
    ) {
        let law = ContactLaw { k_n: K_N, k_t: K_T, eta_n: 1e-3, eta_t: 1e-3, gamma: GAMMA };
        let i = Body { x: Vec3::new(x[0], x[1], x[2]), v: Vec3::new(v, 0.0, 0.0), omega: Vec3::zeros(), r };
        let j = Body { x: Vec3::zeros(), v: Vec3::zeros(), omega: Vec3::new(0.0, v, 0.0), r: 1e-3 };
        let mut state = ContactState::default();
        let _ = pair_contact(&law, &i, &j, &mut state, dt);
        let wall = Wall { point: Vec3::zeros(), normal: Vec3::new(x[1], 1.0, x[2]) };
        let _ = wall_contact(&law, &i, &wall, &mut state, dt);
        let _ = damping(r, v, e);
        let _ = ContactLaw::from_restitution(v, r, e, 0.3, dt);
    }
}

/// Finding (not a catalogue item; for the deviations document): with k_t 20 N/m and γ 0.7 the
/// sliding reset of Eq. 2.2-33 (as K-7 reads it) lets the spring grow by `γ Δ|F_cn|/k_t` per
/// step while the contact slips only `|V_ct| Δt`, storing energy no work paid for; released in
/// the stick phase, it makes this wall impact (v = (0.175, −0.1, 0) m/s, no spin, e 0.9) leave
/// with more kinetic energy than it came with (+6 %; asserted > 3 %, far beyond round-off). The
/// same impact with the thesis's k_t 8 N/m, γ 0.3 loses energy.
#[test]
fn finding_sliding_reset_can_gain_energy() {
    let (m, r, inertia) = bead();
    let run = |k_t: f64, gamma: f64| {
        let law = ContactLaw::from_restitution(K_N, k_t, 0.9, gamma, m).unwrap();
        let floor = Wall {
            point: Vec3::zeros(),
            normal: Vec3::y(),
        };
        let mut p = Body {
            x: Vec3::new(0.0, r, 0.0),
            v: Vec3::new(0.175, -0.1, 0.0),
            omega: Vec3::zeros(),
            r,
        };
        let ke = |p: &Body| 0.5 * m * p.v.norm_squared() + 0.5 * inertia * p.omega.norm_squared();
        let ke0 = ke(&p);
        let mut state = ContactState::default();
        let mut touched = false;
        let mut unpaid_growth = false;
        let dt = 1e-5;
        for _ in 0..10_000 {
            let before = state.delta_t.norm();
            let v_ct = p.v - p.v.dot(&Vec3::y()) * Vec3::y() + r * p.omega.cross(&-Vec3::y());
            match wall_contact(&law, &p, &floor, &mut state, dt) {
                Some(f) => {
                    touched = true;
                    if f.sliding && state.delta_t.norm() - before > 1.01 * v_ct.norm() * dt {
                        unpaid_growth = true;
                    }
                    p.v += f.force_on_i / m * dt;
                    p.omega += f.torque_on_i / inertia * dt;
                }
                None if touched => break,
                None => {}
            }
            p.x += p.v * dt;
        }
        (ke(&p) / ke0, unpaid_growth)
    };
    let (gain, unpaid) = run(20.0, 0.7);
    assert!(unpaid, "the spring outgrew the slip");
    assert!(gain > 1.03, "kinetic energy ratio {gain}");
    let (ratio, _) = run(K_T, GAMMA);
    assert!(ratio < 1.0, "thesis law: ratio {ratio}");
}

// ---------------------------------------------------------------------------------------
// Classic checks with gravity

/// Bouncing bead (thesis bead and p-w law, floor y = 0, gravity, vacuum), dropped with its
/// bottom 1 cm above the floor: after k = 1, 2, 3 bounces the apex is `(h0 − r)e^{2k} + r`.
/// Tolerance: (apex_k − r) · 2 Σ_j ρ_j with the per-bounce relative speed error
/// `ρ_j = (1+e)η_n g/(k_n e v_j) + ε_j²/4 + restitution_tol/e + 2gΔt/v_j`: gravity in contact
/// (first order), its remainder, the time step (arbitrary entry phase) and the ballistic
/// half-step offsets, v_j the j-th impact speed; plus g Δt²/8 (sampling of the apex) and the
/// drop's own half-step offset gΔt/v_1. Δt = t_c/200.
#[test]
fn bouncing_bead_apex_heights() {
    let (m, r, _) = bead();
    let e = 0.9;
    let law = ContactLaw::from_restitution(K_N, K_T, e, GAMMA, m).unwrap();
    let (omega0, zeta, t_c) = oscillator(&law, m);
    let dt = t_c / 200.0;
    let h = omega0 * dt;
    let drop = 0.01;
    let floor = Wall {
        point: Vec3::zeros(),
        normal: Vec3::y(),
    };
    let mut p = Body {
        x: Vec3::new(0.0, r + drop, 0.0),
        v: Vec3::zeros(),
        omega: Vec3::zeros(),
        r,
    };
    let mut state = ContactState::default();
    let mut apexes = Vec::new();
    let mut in_flight_max = f64::NEG_INFINITY;
    let mut was_touching = false;
    let mut bounced = false;
    while apexes.len() < 3 {
        let f = wall_contact(&law, &p, &floor, &mut state, dt);
        let touching = f.is_some();
        let force = f.map_or(Vec3::zeros(), |f| f.force_on_i);
        p.v += (force / m + Vec3::new(0.0, -G, 0.0)) * dt;
        p.x += p.v * dt;
        if touching && !was_touching && bounced {
            apexes.push(in_flight_max);
        }
        if touching {
            bounced = true;
            in_flight_max = f64::NEG_INFINITY;
        } else {
            in_flight_max = in_flight_max.max(p.x.y);
        }
        was_touching = touching;
    }
    let v1 = (2.0 * G * drop).sqrt();
    let mut sum_rho = 0.0;
    for (k, apex) in apexes.iter().enumerate() {
        let v_j = v1 * e.powi(k as i32);
        let eps = G / (omega0 * v_j);
        sum_rho += (1.0 + e) * law.eta_n * G / (K_N * e * v_j)
            + eps * eps / 4.0
            + restitution_tol(e, zeta, h, false) / e
            + 2.0 * G * dt / v_j;
        let rise = drop * e.powi(2 * (k as i32 + 1));
        let classic = rise + r;
        let tol = rise * (2.0 * sum_rho + G * dt / v1) + G * dt * dt / 8.0;
        assert!(
            (apex - classic).abs() <= tol,
            "bounce {}: apex {apex} vs {classic} (tol {tol:e})",
            k + 1
        );
    }
}

/// Sliding bead: launched at v0 = 0.2 m/s along +x without spin, resting on the floor at its
/// equilibrium overlap m g/k_n (so |F_cn| = m g), thesis law. It slides — friction γ m g —
/// until the first non-sliding step, at `2 v0/(7γg)` within one step (V_ct falls by
/// (7/2)γ g Δt per step; a tie can shift the switch by a step); it never slides again; it ends
/// rolling at 5/7 v0 within (2/7) of the envelope of the damped tangential oscillation,
/// `|V_ct| ≤ √(2E_0/(m_t(1−ζ_t))) e^{−ζ_t ω_t t}` (the smallest eigenvalue of the energy form in
/// amplitude-phase variables is 1 − ζ_t), m_t = 2m/7, E_0 its energy when the slip ends; the
/// factor (1 + ω_t Δt) allows the scheme's O(h) change of the amplitude.
/// `m v r − I ω_z` is conserved to round-off throughout (4 N ε m v0 r over N steps).
#[test]
fn sliding_bead_ends_rolling_at_five_sevenths() {
    let (m, r, inertia) = bead();
    let law = ContactLaw::from_restitution(K_N, K_T, 0.9, GAMMA, m).unwrap();
    let floor = Wall {
        point: Vec3::zeros(),
        normal: Vec3::y(),
    };
    let v0 = 0.2;
    let dt = 1.0e-5;
    let mut p = Body {
        x: Vec3::new(0.0, r - m * G / K_N, 0.0),
        v: Vec3::new(v0, 0.0, 0.0),
        omega: Vec3::zeros(),
        r,
    };
    let invariant = |p: &Body| m * p.v.x * r - inertia * p.omega.z;
    let i0 = invariant(&p);
    let mut state = ContactState::default();
    let t_slip = 2.0 * v0 / (7.0 * GAMMA * G);
    let t_end = t_slip + 0.15;
    let steps = (t_end / dt).ceil() as usize;
    let mut t_stick = None;
    let mut e0 = 0.0;
    let m_t = 2.0 * m / 7.0;
    for n in 0..steps {
        let f = wall_contact(&law, &p, &floor, &mut state, dt).expect("stays on the floor");
        match (f.sliding, t_stick) {
            (false, None) => {
                t_stick = Some(n as f64 * dt);
                // the tangential oscillator's state as the force saw it: F_ct = −k_t s − η_t V_ct
                let v_ct = p.v.x + r * p.omega.z;
                let s = (f.f_ct.x + law.eta_t * v_ct) / K_T;
                e0 = 0.5 * K_T * s * s + 0.5 * m_t * v_ct * v_ct;
            }
            (true, Some(_)) => panic!("slid again at step {n}"),
            _ => {}
        }
        p.v += (f.force_on_i / m + Vec3::new(0.0, -G, 0.0)) * dt;
        p.omega += f.torque_on_i / inertia * dt;
        p.x += p.v * dt;
    }
    let t_stick = t_stick.expect("the slip ends");
    assert!(
        (t_stick - t_slip).abs() <= dt,
        "slip ends at {t_stick} vs {t_slip}"
    );
    let n = steps as f64;
    assert!((invariant(&p) - i0).abs() <= 4.0 * n * EPS * m * v0 * r);
    let omega_t = (K_T / m_t).sqrt();
    let zeta_t = law.eta_t / (2.0 * (K_T * m_t).sqrt());
    let t_final = n * dt;
    let envelope = (2.0 * e0 / (m_t * (1.0 - zeta_t))).sqrt()
        * (-zeta_t * omega_t * (t_final - t_stick)).exp()
        * (1.0 + omega_t * dt);
    let tol = 2.0 / 7.0 * envelope + 4.0 * n * EPS * v0;
    assert!(
        (p.v.x - 5.0 / 7.0 * v0).abs() <= tol,
        "v = {} vs {} (tol {tol:e})",
        p.v.x,
        5.0 / 7.0 * v0
    );
    assert!((p.v.x + r * p.omega.z).abs() <= envelope + 4.0 * n * EPS * v0);
}

/// The sticking spring is integrated like the positions (history incremented before the
/// force, Eq. 2.2-33): a bead stuck on the floor (gravity, equilibrium overlap) with no dashpots
/// (e = 1) and a tangential kick V0 = 0.1 mm/s oscillates with mass m_t = 2m/7 and
/// ω_t = √(k_t/m_t), h = ω_t Δt = 0.016. Semi-implicit Euler conserves a modified energy
/// (quadratic form with eigenvalues 1 ± h/2 in scaled variables), so max |V_ct| ≤ V0/√(1 − h/2)
/// over any number of steps; tolerance V0 (1 + h). It never slides (peak spring force
/// m_t V0 ω_t ≈ 5e-7 N ≪ γ m g ≈ 3e-5 N). Incrementing after the force (explicit Euler) would
/// grow the amplitude by e^{N h²/2} ≈ 12 over these N = 20 000 steps (≈ 50 periods).
#[test]
fn sticking_spring_keeps_its_amplitude_without_damping() {
    let (m, r, inertia) = bead();
    let law = ContactLaw::from_restitution(K_N, K_T, 1.0, GAMMA, m).unwrap();
    assert_eq!((law.eta_n, law.eta_t), (0.0, 0.0));
    let floor = Wall {
        point: Vec3::zeros(),
        normal: Vec3::y(),
    };
    let (v0, dt) = (1.0e-4, 1.0e-5);
    let mut p = Body {
        x: Vec3::new(0.0, r - m * G / K_N, 0.0),
        v: Vec3::new(v0, 0.0, 0.0),
        omega: Vec3::zeros(),
        r,
    };
    let mut state = ContactState::default();
    let mut v_max: f64 = 0.0;
    for _ in 0..20_000 {
        let f = wall_contact(&law, &p, &floor, &mut state, dt).expect("stays on the floor");
        assert!(!f.sliding);
        v_max = v_max.max((p.v.x + r * p.omega.z).abs());
        p.v += (f.force_on_i / m + Vec3::new(0.0, -G, 0.0)) * dt;
        p.omega += f.torque_on_i / inertia * dt;
        p.x += p.v * dt;
    }
    let h = (K_T / (2.0 * m / 7.0)).sqrt() * dt;
    assert!(v_max <= v0 * (1.0 + h), "max |V_ct| {v_max} vs V0 {v0}");
    assert!(v_max >= v0); // it did oscillate from V0
}

// ---------------------------------------------------------------------------------------
// Oracle entries

/// `collision.damping` equals `damping` exactly; `collision.head_on` equals `head_on` exactly,
/// a wall given as m_j = 1e300 agrees with m_j = ∞ to 1e-12 (m_eff differs by 1e-305 relative,
/// the rest is round-off); bad inputs give an error object, never a panic.
#[test]
fn oracle_entries() {
    let (m, _, _) = bead();
    let req = serde_json::json!({"fn": "collision.damping",
        "args": {"mass": m, "stiffness": K_N, "restitution": 0.9}});
    let ans = eval_value(&req);
    assert_eq!(
        ans["ok"]["eta"].as_f64().unwrap(),
        damping(m, K_N, 0.9).unwrap()
    );
    let dt = 1.0e-6;
    let req = serde_json::json!({"fn": "collision.head_on",
        "args": {"k_n": K_N, "restitution": 0.9, "m_i": m, "m_j": 1e300, "v_rel": 0.1, "dt": dt}});
    let ans = eval_value(&req);
    let wall = head_on(K_N, 0.9, m, f64::INFINITY, 0.1, dt).unwrap();
    let e = ans["ok"]["restitution"].as_f64().unwrap();
    let t = ans["ok"]["duration"].as_f64().unwrap();
    assert!((e - wall.restitution).abs() <= 1e-12);
    assert!((t / wall.duration - 1.0).abs() <= 1e-12);
    let req = serde_json::json!({"fn": "collision.head_on",
        "args": {"k_n": K_N, "restitution": 0.9, "m_i": m, "m_j": 0.0, "v_rel": 0.1, "dt": dt}});
    assert!(eval_value(&req).get("error").is_some());
    let req = serde_json::json!({"fn": "collision.damping",
        "args": {"mass": m, "stiffness": K_N, "restitution": 0.0}});
    assert!(eval_value(&req).get("error").is_some());
}
