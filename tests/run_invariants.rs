//! The run-time invariants (issue 7, item 4; `magbed::run::invariants`).
//!
//! 1. On a real coupled run (the small default case: 300 beads, field on, 5 fluid steps)
//!    every invariant holds at every fluid step, and the measured slack is printed: the
//!    solid volume on the grid equals `N V_p` and the force the fluid's momentum CVs receive
//!    equals the particles' reactions, each within its round-off bound (the module's
//!    `16 N ε` and `16 M ε Σ|f|`), for the explicit and the implicit-drag coupling.
//! 2. Each invariant, broken on purpose, is reported as its own typed error carrying the
//!    numbers: one particle's volume missing, a force that did not arrive, a NaN in a
//!    fluid field at a known node.

use std::path::Path;

use magbed::case::Case;
use magbed::run::{InvariantViolation, build, invariants};

fn small_case(implicit: bool) -> Case {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.method.implicit_drag = implicit;
    case
}

#[rstest::rstest]
#[case::explicit(false)]
#[case::implicit_drag(true)]
fn the_invariants_hold_on_a_coupled_run(#[case] implicit: bool) {
    let mut run = build(&small_case(implicit), Path::new(".")).unwrap();
    let n = run.engine().state().len();
    let v_p = run.engine().state().species().volume();
    let (mut worst_volume, mut worst_force): (f64, f64) = (0.0, 0.0);
    for step in 1..=5 {
        let report = run.fluid_step().unwrap();
        invariants::check(&run, &report, step).unwrap();
        let eps = f64::EPSILON;
        let tol_v = 16.0 * n as f64 * eps * n as f64 * v_p;
        worst_volume = worst_volume.max((report.solid_volume - n as f64 * v_p).abs() / tol_v);
        let tol_f = 16.0 * report.force_terms as f64 * eps * report.force_scale;
        let d = (report.force_in_fluid - report.force_on_fluid).abs().max();
        worst_force = worst_force.max(d / tol_f);
        // The exchange is not trivially zero: the fluid pushes on the beads.
        assert!(report.force_scale > 1e-6, "{}", report.force_scale);
    }
    eprintln!(
        "implicit = {implicit}: worst |ΔV|/tol = {worst_volume:.2e}, worst |ΔF|/tol = {worst_force:.2e}"
    );
}

#[test]
fn each_broken_invariant_is_reported_with_its_numbers() {
    let mut run = build(&small_case(false), Path::new(".")).unwrap();
    let report = run.fluid_step().unwrap();
    let v_p = run.engine().state().species().volume();

    let mut lost = report.clone();
    lost.solid_volume -= v_p;
    match invariants::check(&run, &lost, 1) {
        Err(InvariantViolation::SolidVolume {
            step: 1,
            grid,
            expected,
            tol,
        }) => {
            assert!(
                ((expected - grid) / v_p - 1.0).abs() < 1e-9,
                "one bead short"
            );
            assert!(
                tol < 1e-6 * v_p,
                "the tolerance is round-off, not a bead: {tol}"
            );
        }
        other => panic!("{other:?}"),
    }

    let mut leaked = report.clone();
    leaked.force_in_fluid.y += 1e-3 * report.force_scale;
    match invariants::check(&run, &leaked, 1) {
        Err(e @ InvariantViolation::MomentumExchange { .. }) => {
            assert!(
                e.to_string().contains("fluid step 1: the fluid received"),
                "{e}"
            );
        }
        other => panic!("{other:?}"),
    }

    let dims = run.fluid().state.p.dims;
    let node = [2, 5, 3];
    run.fluid_mut().state.p.data[(node[0] * dims[1] + node[1]) * dims[2] + node[2]] = f64::NAN;
    match invariants::check(&run, &report, 1) {
        Err(InvariantViolation::NonFiniteField {
            field: "p",
            node: at,
            ..
        }) => assert_eq!(at, node),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_case_can_turn_the_checks_off_or_space_them() {
    let text = toml::to_string(&Case::default_case()).unwrap();
    assert!(text.contains("[checks]\nevery = 1\n"), "{text}");
    let off = text.replace("[checks]\nevery = 1\n", "[checks]\nevery = 0\n");
    assert_eq!(Case::from_toml(&off, "off.toml").unwrap().checks.every, 0);
    assert_eq!(Case::default_case().checks.every, 1);
    let bad = text.replace("[checks]\nevery = 1\n", "[checks]\nevery = -1\n");
    let e = Case::from_toml(&bad, "bad.toml").unwrap_err().to_string();
    assert!(e.starts_with("bad.toml") && e.contains("every"), "{e}");
}
