//! the particles' side of `method.implicit_drag` (forward Euler).
//!
//! Textbook expectation. A particle of mass m under a linear drag `K (u − v)` alone relaxes
//! as `v − u ∝ exp(−K t/m)`. Forward Euler with the drag at the old velocity multiplies
//! `v − u` by `1 − ΔtK/m` each step: it oscillates for ΔtK/m > 1 and grows for ΔtK/m > 2
//! (what the thesis's sample bed does near its densest cells, where Di Felice's `ε^−β`
//! makes K large; docs/DEVIATIONS.md R-15). With the drag at the new velocity,
//! `m v' = m v + Δt K (u − v')`, the factor is `1/(1 + ΔtK/m)`: monotone decay for any step.
//!
//! Measured: the engine's velocity after n steps against `u + (v0 − u) q^n`, q the factor
//! above, with ΔtK/m = 3 (20 implicit steps, 10 explicit ones); tolerance 1e-12 relative
//! (one division and one multiply-add per step, each rounding by 1.1e-16).

use magbed::Vec3;
use magbed::particles::{Domain, Engine, EngineConfig, ParticleState};
use magbed::properties::Particle;

fn engine() -> (Engine, f64) {
    let bead = Particle::thesis();
    let domain = Domain::new(Vec3::zeros(), Vec3::new(1.0, 1.0, 1.0)).unwrap();
    let mut cfg = EngineConfig::thesis(&bead, domain).unwrap();
    cfg.gravity = Vec3::zeros();
    cfg.walls = false;
    let state = ParticleState::at_rest(bead, vec![Vec3::new(0.5, 0.5, 0.5)]).unwrap();
    (Engine::new(state, cfg).unwrap(), bead.mass())
}

#[test]
fn r15_implicit_drag_decays_monotonically_where_explicit_grows() {
    let u = Vec3::new(0.0, 0.1, 0.0);
    let dt = 2e-4;
    let n = 20;

    let (mut implicit, m) = engine();
    let k = 3.0 * m / dt; // ΔtK/m = 3
    for _ in 0..n {
        implicit.implicit_drag_mut()[0] = k;
        implicit.external_mut().0[0] = k * u; // the K u part; −K v' is the engine's
        implicit.step().unwrap();
    }
    let q: f64 = 1.0 / (1.0 + 3.0);
    let expected = u.y + (0.0 - u.y) * q.powi(n);
    let got = implicit.state().velocities()[0].y;
    assert!(
        ((got - expected) / u.y).abs() < 1e-12,
        "implicit: {got} vs {expected}"
    );
    // The reported force is the whole drag at the new velocity, K (u − v').
    let f = implicit.state().forces()[0].y;
    assert!(((f - k * (u.y - got)) / (k * u.y)).abs() < 1e-12, "{f}");

    // Ten explicit steps (the velocity doubles each, so the bead stays in its 1 m box).
    let n = 10;
    let (mut explicit, _) = engine();
    for _ in 0..n {
        let v = explicit.state().velocities()[0];
        explicit.external_mut().0[0] = k * (u - v);
        explicit.step().unwrap();
    }
    let q: f64 = 1.0 - 3.0;
    let expected = u.y + (0.0 - u.y) * q.powi(n);
    let got = explicit.state().velocities()[0].y;
    assert!(
        ((got - expected) / expected).abs() < 1e-12,
        "explicit: {got} vs {expected}"
    );
    assert!(
        (got - u.y).abs() > 1e3 * u.y,
        "the explicit drag grew: {got}"
    );
}
