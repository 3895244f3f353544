//! The DEM stages of `magbed oracle stage` (`contacts`, `dipoles`, `dem_step`;
//! src/oracle/dem_stage.rs, docs/ORACLE.md) against the particle engine's own step, and their
//! refusals of bad inputs.
//!
//! The bed: the embedded default case (60 A's field on, non-interacting dipoles, forward
//! Euler) with 300 beads, its engine stepped alone 300 steps from the close pack, so that the
//! beads have settled onto the floor and each other: contacts with tangential springs (some
//! sliding), beads on the walls, dipole forces. To the state S of that engine a seeded
//! external force, torque and implicit drag coefficient are given (what the fluid hands to a
//! sub-step). The oracle is given S as .npy files through the `magbed` binary. Tolerance:
//! none — the same code on the same numbers, the .npy files carrying every f64's bits; a
//! difference of one bit fails.

use std::path::Path;

use magbed::Vec3;
use magbed::case::Case;
use magbed::integrators::Integrator;
use magbed::oracle::npy::{self, Array};
use magbed::particles::{Domain, Engine, SplitMix64, state::random_without_overlap};

mod common;
use common::stage::{
    bits, dir, rows, run_stage, stage, vbits, vectors, write_bead_state, write_case,
};

fn case(integrator: Integrator) -> Case {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.method.integrator = integrator;
    case
}

/// The default case's engine stepped alone `steps` steps from its start, with a seeded
/// external force (half the body force against it, and ±1 µN), torque (±0.1 nN·m) and
/// implicit drag coefficient (0 … 1 mN·s/m) set on it.
fn settled(case: &Case, steps: u64) -> Engine {
    let mut engine = magbed::run::build(case, Path::new("."))
        .unwrap()
        .into_parts()
        .0;
    engine.run(steps).unwrap();
    let body = engine.body_force();
    let mut rng = SplitMix64::new(17);
    let mut r = || rng.next_f64() - 0.5;
    let (f, t) = engine.external_mut();
    for (f, t) in f.iter_mut().zip(t.iter_mut()) {
        *f = -0.5 * body + Vec3::new(r(), r(), r()) * 2e-6;
        *t = Vec3::new(r(), r(), r()) * 2e-10;
    }
    let mut rng = SplitMix64::new(18);
    for k in engine.implicit_drag_mut() {
        *k = 1e-3 * rng.next_f64();
    }
    engine
}

/// Writes the state of `engine` (positions, velocities, spins, histories, and for dem_step
/// the external force, torque and drag coefficient) into `input`.
fn write_state(input: &Path, case: &Case, engine: &mut Engine) {
    write_bead_state(input, case, engine);
    let k = engine.implicit_drag_mut().to_vec();
    let (f, t) = engine.external_mut();
    npy::write(input, "external_force", &vectors(f)).unwrap();
    npy::write(input, "external_torque", &vectors(t)).unwrap();
    npy::write(input, "implicit_drag", &Array::new(&[k.len()], k)).unwrap();
}

/// The engine advanced until its next step does not rebuild the lists (a rebuild re-sorts
/// the beads, so the run's own step would then sum in another order than the state's; the
/// stages keep the order given): returns that state and the engine after that step.
fn state_before_a_step_without_rebuild(mut engine: Engine) -> (Engine, Engine) {
    for _ in 0..50 {
        let mut next = engine.clone();
        if !next.step().unwrap().rebuilt {
            return (engine, next);
        }
        engine.step().unwrap();
    }
    panic!("every step rebuilt the lists");
}

/// The stage's pairs and springs against the engine's list after its step: every pair the
/// stage gives has the engine's history bit for bit, and every non-zero history of the
/// engine is among them.
fn assert_histories(out: &Path, after: &Engine, what: &str) {
    let pairs = npy::read_any(out, "pairs").unwrap();
    let springs = rows(&npy::read_any(out, "springs").unwrap());
    let ids = after.state().ids();
    for (m, s) in springs.iter().enumerate() {
        let (i, j) = (pairs.data[2 * m] as usize, pairs.data[2 * m + 1] as usize);
        assert!(i < j, "{what}: pair {m} ({i}, {j}) not ordered");
        let h = after.contacts().history(ids, ids[i], ids[j]).unwrap();
        assert_eq!(vbits(&[h]), vbits(&[*s]), "{what}: spring of ({i}, {j})");
    }
    let nonzero = after
        .contacts()
        .histories()
        .iter()
        .filter(|h| **h != Vec3::zeros())
        .count();
    let given = springs.iter().filter(|h| **h != Vec3::zeros()).count();
    assert_eq!(given, nonzero, "{what}: the non-zero springs");
    let walls = npy::read_any(out, "wall_springs").unwrap();
    let w: Vec<Vec3> = after
        .state()
        .wall_histories()
        .iter()
        .flatten()
        .copied()
        .collect();
    assert_eq!(bits(&walls.data), vbits(&w), "{what}: wall springs");
}

/// `dem_step` on S against the engine's own step from S: positions, velocities, spins, the
/// step's force and torque, the moments, the contact and wall springs (and with AB2 the
/// previous step), bit for bit.
fn dem_step_is_the_engines_step(integrator: Integrator, steps: u64, tag: &str) {
    let case = case(integrator);
    let (mut before, after) = state_before_a_step_without_rebuild(settled(&case, steps));
    let root = dir(tag);
    let (input, out) = (root.join("in"), root.join("out"));
    write_state(&input, &case, &mut before);
    run_stage("dem_step", &input, &out);
    let st = after.state();
    for (name, want) in [
        ("positions", st.positions()),
        ("velocities", st.velocities()),
        ("spins", st.spins()),
        ("force", st.forces()),
        ("torque", st.torques()),
        ("moments", st.moments()),
    ] {
        let a = npy::read_any(&out, name).unwrap();
        assert_eq!(bits(&a.data), vbits(want), "{tag}: dem_step's {name}");
    }
    assert_histories(&out, &after, tag);
    if integrator == Integrator::AdamsBashforth2 {
        let (a, alpha, v) = st.previous_step().unwrap();
        for (name, want) in [
            ("previous_acceleration", a),
            ("previous_angular_acceleration", alpha),
            ("previous_velocity", v),
        ] {
            let got = npy::read_any(&out, name).unwrap();
            assert_eq!(bits(&got.data), vbits(want), "{tag}: {name}");
        }
    }
    // The comparison means something: contacts with springs, some sliding, beads on the
    // walls, dipole forces.
    let counts = after.last_report().counts;
    assert!(counts.particle_particle > 50, "{counts:?}");
    assert!(
        counts.particle_wall > 20 && counts.sliding > 0,
        "{counts:?}"
    );
    assert!(after.last_report().magnetic_pairs > 100);
    let springs = npy::read_any(&out, "springs").unwrap();
    assert!(springs.data.iter().any(|&s| s != 0.0));
    let _ = std::fs::remove_dir_all(root);
}

#[test]
fn dem_step_is_the_engines_own_step_bit_for_bit() {
    dem_step_is_the_engines_step(Integrator::Euler, 300, "euler");
}

#[test]
fn dem_step_with_adams_bashforth_is_the_engines_own_step_bit_for_bit() {
    // Adams–Bashforth 2 ignores the implicit drag coefficient; its previous step is given.
    // (Its lightly damped contacts grow, docs/DEVIATIONS.md D-10: 120 steps, not 300.)
    dem_step_is_the_engines_step(Integrator::AdamsBashforth2, 120, "ab2");
}

#[test]
fn contacts_are_the_engines_contact_forces_bit_for_bit() {
    // The engine's step with every other force off (no gravity, buoyancy, field, external
    // force or drag): its force and torque are the contacts' alone, summed from zero.
    let case = case(Integrator::Euler);
    let (mut before, _) = state_before_a_step_without_rebuild(settled(&case, 300));
    let root = dir("contacts");
    let (input, out) = (root.join("in"), root.join("out"));
    write_state(&input, &case, &mut before);
    run_stage("contacts", &input, &out);
    let mut cfg = *before.config();
    cfg.gravity = Vec3::zeros();
    cfg.fluid = None;
    cfg.magnetics = None;
    let mut only = Engine::new(before.state().clone(), cfg).unwrap();
    only.restore(&before.snapshot()).unwrap();
    {
        let (f, t) = only.external_mut();
        f.fill(Vec3::zeros());
        t.fill(Vec3::zeros());
    }
    only.implicit_drag_mut().fill(0.0);
    only.step().unwrap();
    let force = npy::read_any(&out, "force").unwrap();
    let torque = npy::read_any(&out, "torque").unwrap();
    assert_eq!(bits(&force.data), vbits(only.state().forces()), "force");
    assert_eq!(bits(&torque.data), vbits(only.state().torques()), "torque");
    assert_histories(&out, &only, "contacts");
    assert!(torque.data.iter().any(|&t| t != 0.0));
    let _ = std::fs::remove_dir_all(root);
}

/// `dipoles` on 200 beads placed at random without touching each other or the walls, against
/// the engine's step without gravity (so its force is the magnetic force alone).
fn dipoles_are_the_engines(interacting: bool, tag: &str) {
    let mut case = case(Integrator::Euler);
    case.particles.count = 200;
    case.gravity.g = [0.0; 3];
    // (The chaining correction of the drag needs gravity; the fluid plays no part here.)
    case.method.drag_correction = false;
    if interacting {
        // The interacting solve from the engine's present moments, in a field with a gradient
        // (Eq. 2.2-6).
        case.method.interacting_dipoles = true;
        case.magnetic_field.gradient = [0.0, 0.5, 0.0];
    }
    let r = case.particles.radius;
    let c = &case.column;
    let region = Domain::new(
        Vec3::new(0.1 * r, 0.1 * r, 0.1 * r),
        Vec3::new(c.width, 0.06, c.depth) - Vec3::new(0.1 * r, 0.1 * r, 0.1 * r),
    )
    .unwrap();
    let x = random_without_overlap(&region, 200, 2.0 * r, 5).unwrap();
    let mut engine = magbed::run::build(&case, Path::new("."))
        .unwrap()
        .into_parts()
        .0;
    engine.set_positions(&x).unwrap();
    engine.keep_order();
    let moments = engine.state().moments().to_vec();
    let root = dir(tag);
    let (input, out) = (root.join("in"), root.join("out"));
    write_case(&input, &case);
    npy::write(&input, "positions", &vectors(&x)).unwrap();
    if interacting {
        npy::write(&input, "moments", &vectors(&moments)).unwrap();
    }
    run_stage("dipoles", &input, &out);
    let report = engine.step().unwrap();
    assert_eq!(
        report.counts.particle_particle + report.counts.particle_wall,
        0
    );
    assert!(report.magnetic_pairs > 200, "{report:?}");
    let force = npy::read_any(&out, "force").unwrap();
    let m = npy::read_any(&out, "moments").unwrap();
    assert_eq!(
        bits(&force.data),
        vbits(engine.state().forces()),
        "{tag}: force"
    );
    assert_eq!(
        bits(&m.data),
        vbits(engine.state().moments()),
        "{tag}: moments"
    );
    assert!(force.data.iter().any(|&f| f.abs() > 1e-9));
    let _ = std::fs::remove_dir_all(root);
}

#[test]
fn dipoles_are_the_engines_magnetic_forces_bit_for_bit() {
    dipoles_are_the_engines(false, "dipoles");
}

#[test]
fn interacting_dipoles_in_a_gradient_are_the_engines_bit_for_bit() {
    dipoles_are_the_engines(true, "interacting");
}

/// A `contacts` (or `dem_step`) folder of four beads with `edit` applied to its arrays;
/// returns the stage's stderr (the stage must fail).
fn refused(tag: &str, name: &str, edit: impl FnOnce(&Path)) -> String {
    let root = dir(tag);
    let input = root.join("in");
    let mut case = case(Integrator::Euler);
    case.particles.count = 4;
    write_case(&input, &case);
    let x: Vec<Vec3> = (0..4)
        .map(|i| Vec3::new(0.01 + 0.0026 * i as f64, 0.02, 0.01))
        .collect();
    npy::write(&input, "positions", &vectors(&x)).unwrap();
    let z = vec![Vec3::zeros(); 4];
    for a in ["velocities", "spins", "external_force", "external_torque"] {
        npy::write(&input, a, &vectors(&z)).unwrap();
    }
    npy::write(&input, "implicit_drag", &Array::new(&[4], vec![0.0; 4])).unwrap();
    npy::write(
        &input,
        "pairs",
        &Array::new(&[2, 2], vec![0.0, 1.0, 2.0, 1.0]),
    )
    .unwrap();
    npy::write(&input, "springs", &Array::new(&[2, 3], vec![1e-7; 6])).unwrap();
    npy::write(
        &input,
        "wall_springs",
        &Array::new(&[4, 6, 3], vec![0.0; 72]),
    )
    .unwrap();
    // The folder as written is good.
    let (ok, err) = stage(name, &input, &root.join("good"));
    assert!(ok, "{tag}: the good folder was refused: {err}");
    edit(&input);
    let (ok, err) = stage(name, &input, &root.join("out"));
    assert!(!ok, "{tag}: a bad input was accepted");
    let _ = std::fs::remove_dir_all(root);
    err
}

#[test]
fn bad_history_arrays_are_refused_naming_the_file_the_array_and_the_index() {
    let e = refused("shape", "contacts", |d| {
        npy::write(d, "pairs", &Array::new(&[2, 3], vec![0.0; 6])).unwrap()
    });
    assert!(
        e.contains("pairs.npy") && e.contains("shape [2, 3]") && e.contains("(N, 2)"),
        "{e}"
    );
    let e = refused("nan", "contacts", |d| {
        let mut s = vec![1e-7; 6];
        s[4] = f64::NAN;
        npy::write(d, "springs", &Array::new(&[2, 3], s)).unwrap()
    });
    assert!(
        e.contains("springs.npy") && e.contains("NaN") && e.contains("[1, 1]"),
        "{e}"
    );
    let e = refused("range", "contacts", |d| {
        npy::write(d, "pairs", &Array::new(&[2, 2], vec![0.0, 1.0, 2.0, 4.0])).unwrap()
    });
    assert!(
        e.contains("pairs.npy") && e.contains("[1, 1]") && e.contains("4 is not a bead index"),
        "{e}"
    );
    let e = refused("fraction", "contacts", |d| {
        npy::write(d, "pairs", &Array::new(&[2, 2], vec![0.5, 1.0, 2.0, 1.0])).unwrap()
    });
    assert!(
        e.contains("pairs.npy") && e.contains("[0, 0]") && e.contains("0.5 is not"),
        "{e}"
    );
    let e = refused("itself", "contacts", |d| {
        npy::write(d, "pairs", &Array::new(&[2, 2], vec![0.0, 1.0, 2.0, 2.0])).unwrap()
    });
    assert!(
        e.contains("pairs.npy") && e.contains("[1]") && e.contains("bead 2 paired with itself"),
        "{e}"
    );
    let e = refused("twice", "dem_step", |d| {
        npy::write(d, "pairs", &Array::new(&[2, 2], vec![0.0, 1.0, 1.0, 0.0])).unwrap()
    });
    assert!(
        e.contains("pairs.npy") && e.contains("[1]") && e.contains("already row 0"),
        "{e}"
    );
    let e = refused("rows", "contacts", |d| {
        npy::write(d, "springs", &Array::new(&[3, 3], vec![0.0; 9])).unwrap()
    });
    assert!(
        e.contains("springs.npy") && e.contains("3 rows") && e.contains("per row of `pairs`"),
        "{e}"
    );
    let e = refused("walls", "contacts", |d| {
        npy::write(d, "wall_springs", &Array::new(&[4, 6, 2], vec![0.0; 48])).unwrap()
    });
    assert!(
        e.contains("wall_springs.npy") && e.contains("(N, 6, 3)"),
        "{e}"
    );
    let e = refused("drag", "dem_step", |d| {
        npy::write(
            d,
            "implicit_drag",
            &Array::new(&[4], vec![0.0, 0.0, -1e-3, 0.0]),
        )
        .unwrap()
    });
    assert!(
        e.contains("implicit_drag.npy") && e.contains("[2]") && e.contains("negative"),
        "{e}"
    );
    let e = refused("external", "dem_step", |d| {
        npy::write(d, "external_force", &vectors(&[Vec3::zeros(); 3])).unwrap()
    });
    assert!(
        e.contains("external_force.npy") && e.contains("3 rows"),
        "{e}"
    );
}
