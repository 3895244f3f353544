//! `magbed oracle stage coupled_step` (src/oracle/stage.rs, docs/ORACLE.md) against the
//! run's own coupled fluid step.
//!
//! The run: the embedded default case (8 LPM / 60 A, the chaining correction, lift, App.
//! B.2's explicit coupling, forward Euler, `DTRATIO` 50) with 300 beads, advanced from its
//! start until its beads touch each other and the walls. From its state S (the beads'
//! positions, velocities, spins and contact springs; the fluid's p, u, ε and clock) the
//! oracle, given S as .npy files through the `magbed` binary, runs one whole coupled fluid
//! step: 50 sub-steps of voidage, interpolation, fluid forces, DEM step and reaction, then
//! the fluid's SIMPLE step. Its outputs must be the run's state after its own step.
//! Tolerance: none — the same code on the same numbers, the .npy files carrying every f64's
//! bits; a difference of one bit fails.
//!
//! A rebuild of the neighbour lists re-sorts a run's beads (so its sums go in another order
//! than the state's), and the stage keeps the order given: the first test takes a state
//! whose next step does not rebuild; the second runs a bed that keeps its order, as the
//! stage does, through steps that rebuild, and chains two stage calls (Adams–Bashforth 2
//! and the implicit drag).

use std::path::Path;

use magbed::case::Case;
use magbed::integrators::Integrator;
use magbed::oracle::npy::{self, Array};
use magbed::run::coupled::Coupled;

mod common;
use common::stage::{bits, run_stage, vbits, write_bead_state, write_case};

fn case(integrator: Integrator, implicit_drag: bool) -> Case {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.method.integrator = integrator;
    case.method.implicit_drag = implicit_drag;
    case
}

/// The coupled step's inputs of the state of `run` into `input`.
fn write_state(input: &Path, case: &Case, run: &Coupled) {
    write_bead_state(input, case, run.engine());
    let s = &run.fluid().state;
    let put = |name: &str, f: &magbed::fluid::Field| {
        npy::write(input, name, &Array::new(&f.dims, f.data.clone())).unwrap()
    };
    put("p", &s.p);
    put("eps", &s.eps);
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        put(&format!("u_{axis}"), &s.u[d]);
    }
    let clock = vec![s.time, s.step_origin, s.steps as f64];
    npy::write(input, "clock", &Array::new(&[3], clock)).unwrap();
}

/// The stage's outputs in `out` against the state of `run` after its step, bit for bit: the
/// bed (positions, velocities, spins, the last sub-step's force and torque, the moments; with
/// AB2 the previous step), the contact springs of the pairs overlapping at the new positions
/// and the wall springs, the fluid (ε of the last sub-step, the particle force and
/// coefficients, p, u, the clock).
fn assert_state(out: &Path, run: &Coupled, what: &str) {
    let engine = run.engine();
    let st = engine.state();
    let read = |name: &str| npy::read_any(out, name).unwrap();
    for (name, want) in [
        ("positions", st.positions()),
        ("velocities", st.velocities()),
        ("spins", st.spins()),
        ("force", st.forces()),
        ("torque", st.torques()),
        ("moments", st.moments()),
    ] {
        assert_eq!(bits(&read(name).data), vbits(want), "{what}: {name}");
    }
    if engine.config().integrator == Integrator::AdamsBashforth2 {
        let (a, alpha, v) = st.previous_step().unwrap();
        for (name, want) in [
            ("previous_acceleration", a),
            ("previous_angular_acceleration", alpha),
            ("previous_velocity", v),
        ] {
            assert_eq!(bits(&read(name).data), vbits(want), "{what}: {name}");
        }
    }
    let want = engine.overlapping_contacts(st.positions());
    let pairs = read("pairs");
    let springs = common::stage::rows(&read("springs"));
    assert_eq!(springs.len(), want.len(), "{what}: the overlapping pairs");
    for (m, (i, j, h)) in want.iter().enumerate() {
        assert_eq!(
            (pairs.data[2 * m], pairs.data[2 * m + 1]),
            (*i as f64, *j as f64),
            "{what}: pair {m}"
        );
        assert_eq!(vbits(&[springs[m]]), vbits(&[*h]), "{what}: spring {m}");
    }
    let w: Vec<_> = st.wall_histories().iter().flatten().copied().collect();
    assert_eq!(bits(&read("wall_springs").data), vbits(&w), "{what}: walls");
    let s = &run.fluid().state;
    assert_eq!(bits(&read("eps").data), bits(&s.eps.data), "{what}: ε");
    assert_eq!(bits(&read("p").data), bits(&s.p.data), "{what}: p");
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        for (name, f) in [
            (format!("u_{axis}"), &s.u[d]),
            (format!("force_{axis}"), &s.force[d]),
            (format!("coefficient_{axis}"), &s.drag[d]),
        ] {
            let a = read(&name);
            assert_eq!(a.shape, f.dims.map(|n| n as u64).to_vec(), "{what}: {name}");
            assert_eq!(bits(&a.data), bits(&f.data), "{what}: {name}");
        }
    }
    let clock = [s.time, s.step_origin, s.steps as f64];
    assert_eq!(bits(&read("clock").data), bits(&clock), "{what}: clock");
}

/// `run` advanced `steps` fluid steps, then until its next step does not rebuild the
/// neighbour lists (the run restored to that state).
fn before_a_step_without_rebuild(run: &mut Coupled, steps: usize) {
    for _ in 0..steps {
        run.fluid_step().unwrap();
    }
    for _ in 0..40 {
        let before = run.snapshot();
        if run.fluid_step().unwrap().list_rebuilds == 0 {
            run.restore(&before).unwrap();
            return;
        }
    }
    panic!("every fluid step rebuilt the lists");
}

/// The explicit coupling of App. B.2 with forward Euler, from a state whose next step does
/// not rebuild the lists, against the run's own step (its beads re-sorted at rebuilds as any
/// run's are).
#[test]
fn coupled_step_is_the_runs_own_step_bit_for_bit() {
    let (integrator, implicit_drag, tag) = (Integrator::Euler, false, "euler");
    let case = case(integrator, implicit_drag);
    let mut run = magbed::run::build(&case, Path::new(".")).unwrap();
    before_a_step_without_rebuild(&mut run, 4);
    let root = common::stage::dir(tag);
    let (input, out) = (root.join("in"), root.join("out"));
    write_state(&input, &case, &run);
    run_stage("coupled_step", &input, &out);
    let report = run.fluid_step().unwrap();
    assert_eq!(report.list_rebuilds, 0);
    assert_state(&out, &run, tag);
    // The comparison means something: contacts with springs, beads on the walls, dipole
    // forces, the fluid's force on the beads and theirs on it.
    let counts = run.engine().last_report().counts;
    assert!(counts.particle_particle > 50, "{counts:?}");
    assert!(counts.particle_wall > 20, "{counts:?}");
    assert!(run.engine().last_report().magnetic_pairs > 100);
    assert!(report.force_on_fluid.norm() > 1e-4, "{report:?}");
    let _ = std::fs::remove_dir_all(root);
}

/// Adams–Bashforth 2 with the implicit drag, whose steps rebuild the lists:
/// the run keeps its beads' order, as the stage does, and two stage calls are chained (the
/// second given the first one's outputs), against the run's two steps, bit for bit. So the
/// outputs carry the whole state a next step needs.
#[test]
fn chained_coupled_steps_with_ab2_and_implicit_drag_are_the_runs_own_bit_for_bit() {
    let case = case(Integrator::AdamsBashforth2, true);
    let mut run = magbed::run::build(&case, Path::new(".")).unwrap();
    run.engine_mut().keep_order();
    for _ in 0..4 {
        run.fluid_step().unwrap();
    }
    let root = common::stage::dir("ab2");
    let (first, second) = (root.join("first"), root.join("second"));
    write_state(&first.join("in"), &case, &run);
    run_stage("coupled_step", &first.join("in"), &first.join("out"));
    let mut rebuilds = run.fluid_step().unwrap().list_rebuilds;
    assert_state(&first.join("out"), &run, "first step");
    // The second call's inputs: the first one's outputs, as they are.
    let input = second.join("in");
    write_case(&input, &case);
    for name in magbed::oracle::stage::Stage::CoupledStep
        .inputs()
        .iter()
        .chain(&[
            "previous_acceleration",
            "previous_angular_acceleration",
            "previous_velocity",
        ])
    {
        let a = npy::read_any(&first.join("out"), name).unwrap();
        npy::write(&input, name, &a).unwrap();
    }
    run_stage("coupled_step", &input, &second.join("out"));
    rebuilds += run.fluid_step().unwrap().list_rebuilds;
    assert_state(&second.join("out"), &run, "second step");
    // The steps rebuilt the lists (the stage's fresh lists are no shortcut), and the
    // comparison means something: contacts, walls, the implicit coefficients.
    assert!(rebuilds > 0, "no rebuild in the two steps");
    let counts = run.engine().last_report().counts;
    // (39 contacts, 28 on the walls, 37 sliding at the end of the second step.)
    assert!(
        counts.particle_particle > 20 && counts.sliding > 0,
        "{counts:?}"
    );
    assert!(counts.particle_wall > 20, "{counts:?}");
    assert!(run.fluid().state.drag[1].data.iter().any(|&k| k > 0.0));
    let _ = std::fs::remove_dir_all(root);
}

/// `coupled_step` refuses bad inputs naming the file and the array (and the index for a
/// value): a missing clock, a NaN in p, an ε of 0 in a fluid cell, a bead index out of
/// range in `pairs`. The unspoiled folder (the run's start) is accepted, so each refusal is
/// the spoiled array's.
#[test]
fn coupled_step_refuses_bad_inputs_naming_the_file_and_the_array() {
    let mut case = case(Integrator::Euler, false);
    case.particles.count = 20;
    let run = magbed::run::build(&case, Path::new(".")).unwrap();
    let refusal = |tag: &str, spoil: &dyn Fn(&Path)| -> Option<String> {
        let root = common::stage::dir(&format!("coupled-bad-{tag}"));
        write_state(&root.join("in"), &case, &run);
        spoil(&root.join("in"));
        let (ok, err) = common::stage::stage("coupled_step", &root.join("in"), &root.join("out"));
        let _ = std::fs::remove_dir_all(root);
        (!ok).then_some(err)
    };
    assert_eq!(refusal("good", &|_| {}), None, "the unspoiled folder");
    let e = refusal("clock", &|d| {
        std::fs::remove_file(d.join("clock.npy")).unwrap()
    })
    .unwrap();
    assert!(e.contains("clock.npy") && e.contains("`clock`"), "{e}");
    let spoil_field = |name: &'static str, at: usize, v: f64| {
        move |d: &Path| {
            let mut a = npy::read_any(d, name).unwrap();
            a.data[at] = v;
            npy::write(d, name, &a).unwrap();
        }
    };
    let e = refusal("nan", &spoil_field("p", 40, f64::NAN)).unwrap();
    assert!(e.contains("p.npy") && e.contains("`p`"), "{e}");
    // Cell (1, 1, 1) of the (LI+2, LJ+2, LK+2) cell arrays: an interior cell.
    let dims = run.fluid().state.eps.dims;
    let interior = (dims[1] + 1) * dims[2] + 1;
    let e = refusal("eps", &spoil_field("eps", interior, 0.0)).unwrap();
    assert!(e.contains("eps.npy") && e.contains("[1, 1, 1]"), "{e}");
    let e = refusal("pairs", &|d| {
        let pairs = Array::new(&[1, 2], vec![0.0, 20.0]);
        npy::write(d, "pairs", &pairs).unwrap();
        npy::write(d, "springs", &Array::new(&[1, 3], vec![0.0; 3])).unwrap();
    })
    .unwrap();
    assert!(e.contains("pairs.npy") && e.contains("bead index"), "{e}");
}
