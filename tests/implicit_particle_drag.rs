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

/// The slip `|v − u|` after `n` steps of the explicit drag `K (u − v)` at `ΔtK/m = r`, with
/// the engine's integrator `integrator`, from `v0 = 0`; it stops early once the slip has
/// grown past 1 m/s (10³ of the start), before the bead could leave its box.
fn explicit_slip(integrator: magbed::integrators::Integrator, r: f64, n: usize) -> f64 {
    let (mut e, m) = engine();
    let mut cfg = *e.config();
    cfg.integrator = integrator;
    let state = e.state().clone();
    e = Engine::new(state, cfg).unwrap();
    let u = Vec3::new(0.0, 1e-3, 0.0);
    let k = r * m / 2e-4;
    for _ in 0..n {
        let v = e.state().velocities()[0];
        if (v - u).norm() > 1.0 {
            break;
        }
        e.external_mut().0[0] = k * (u - v);
        e.step().unwrap();
    }
    (e.state().velocities()[0] - u).norm()
}

/// `DragStiffness::limit` (the run's warning threshold, R-15) is where each integrator's
/// explicit drag turns from damping to growing: forward Euler (Eq. 4.2-22) at ΔtK/m = 2,
/// Adams–Bashforth 2 (Eq. 4.2-23, K-9) at 1 (its stability interval on the negative real
/// axis is (−1, 0)). Measured on the engine: within 200 steps at 0.9 × and 1.1 × the limit
/// the slip (initially u = 10⁻³ m/s) shrinks below 10⁻⁶ of it, or grows above 10³ of it. The
/// amplification per step there is 0.8 / 1.2 (Euler, `|1 − r|`) and 0.87 / 1.13 (AB2, the
/// larger root of `z² − (1 − 3r/2) z − r/2`), so 200 steps separate the cases by more than
/// ten orders of magnitude.
#[test]
fn the_explicit_drag_limit_is_each_integrators_stability_limit() {
    use magbed::integrators::Integrator;
    use magbed::run::DragStiffness;
    for integrator in [Integrator::Euler, Integrator::AdamsBashforth2] {
        let limit = DragStiffness::limit(integrator);
        let below = explicit_slip(integrator, 0.9 * limit, 200);
        let above = explicit_slip(integrator, 1.1 * limit, 200);
        assert!(
            below < 1e-9,
            "{integrator:?} at 0.9 × {limit}: slip {below}"
        );
        assert!(above > 1.0, "{integrator:?} at 1.1 × {limit}: slip {above}");
    }
}

/// Runs `case` into a fresh folder and returns its `summary.json` (the run may fail).
fn summary_of(case: &magbed::case::Case, tag: &str) -> serde_json::Value {
    let out = std::env::temp_dir().join(format!("magbed-r15-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let _ = magbed::run::run(
        case,
        std::path::Path::new("."),
        &out,
        &mut magbed::run::Quiet,
    );
    let text = std::fs::read_to_string(out.join("summary.json")).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    serde_json::from_str(&text).unwrap()
}

/// The run's warning: with the particles' drag explicit, the first fluid step whose
/// stiffest bead has `Δt K/m` above the integrator's limit is warned about in
/// `summary.json`, naming the bead. The bed: 40 beads of 0.1 mm (m = 6.2·10⁻¹⁰ kg) spread
/// in the default column, Δt 2·10⁻³ s: the Stokes coefficient `3πμd` alone gives
/// `Δt K/m ≈ 3.0`, and Dallavalle's `C_D0` at the slip a bead gains in one step of gravity
/// more, so forward Euler (limit 2) must warn. With `method.implicit_drag` the particles'
/// drag is implicit and nothing is measured, so no such warning appears.
#[test]
fn a_run_warns_when_a_beads_explicit_drag_is_unstable() {
    let mut case = magbed::case::Case::default_case();
    case.particles.count = 40;
    case.particles.radius = 5e-5;
    case.method.initial_positions = magbed::case::InitialPositions::Random { height: None };
    case.magnetic_field.enabled = false;
    case.control.dt = 2e-3;
    case.control.dt_ratio = 5;
    case.control.end_time = 0.02;
    case.timeline.clear();
    let stokes = 3.0 * std::f64::consts::PI * case.fluid.viscosity * 2.0 * case.particles.radius;
    let mass = case.particles.density * 4.0 / 3.0 * std::f64::consts::PI * 5e-5f64.powi(3);
    assert!(case.control.dt * stokes / mass > 2.0);

    let marker = "explicit particle drag is unstable: bead ";
    let explicit = summary_of(&case, "explicit");
    let warned: Vec<&str> = explicit["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|w| w.as_str())
        .filter(|w| w.contains(marker))
        .collect();
    assert_eq!(warned.len(), 1, "{explicit}");
    // "… has Δt K/m = X, above the integrator's limit 2, …" with X > 2.
    let value: f64 = warned[0]
        .split("Δt K/m = ")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("{}", warned[0]));
    assert!(
        value > 2.0 && warned[0].contains("limit 2,"),
        "{}",
        warned[0]
    );

    case.method.implicit_drag = true;
    let implicit = summary_of(&case, "implicit");
    assert!(
        implicit["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .all(|w| !w.as_str().unwrap().contains(marker)),
        "{implicit}"
    );
}
