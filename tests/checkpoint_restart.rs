//! Checkpoint and restart (issue 7, items 1, 2 and 5).
//!
//! Expectation: a checkpoint holds the complete state, so a run of 2T in one go and a run
//! of T followed by a restart for T write the same files **byte for byte** (every VTK frame
//! and `timeseries.csv`), and their final checkpoints hold the same state bit for bit. No
//! tolerance: anything but equality means some state was not carried over (a voidage
//! recomputed, a history dropped, a neighbour list rebuilt in another order).
//!
//! The bed: the embedded default case (reduced 8 LPM / 60 A, field on at 15.3 mT with
//! inter-particle dipole forces and the drag correction) with 300 beads, T = 0.04 s (4 fluid
//! steps of 50 particle steps), run both with the thesis's method (Euler, non-interacting
//! dipoles, explicit drag) and with the options that carry more history (Adams–Bashforth 2,
//! interacting dipoles warm-started from the previous moments, implicit drag; 150 beads,
//! Δt 10⁻⁴ s, T = 0.02 s).
//!
//! Refusals: a checkpoint of another case (any change but the end time), of another
//! format version or magbed version, or a truncated or altered file is refused with a
//! message naming the file and what differs.

mod common;

use std::path::{Path, PathBuf};

use magbed::case::Case;
use magbed::integrators::Integrator;
use magbed::run::checkpoint::{self, Checkpoint, CheckpointError};
use magbed::run::{Quiet, RunError, RunOptions, Summary, run_with};

fn small_case(history_heavy: bool) -> Case {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.control.end_time = 0.08;
    case.output.frame_rate = 50.0;
    if history_heavy {
        // AB2 needs a shorter particle step than the sample's 2·10⁻⁴ s with these contacts
        // (docs/DEVIATIONS.md D-10); the fluid step stays 0.01 s.
        case.control.dt = 1e-4;
        case.control.dt_ratio = 100;
        case.control.end_time = 0.04;
        case.particles.count = 150;
        case.method.integrator = Integrator::AdamsBashforth2;
        case.method.interacting_dipoles = true;
        case.method.implicit_drag = true;
    }
    case
}

fn out_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-ckpt-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn options(every: f64) -> RunOptions {
    RunOptions {
        checkpoint_every: Some(every),
        keep_checkpoints: 3,
        stop: None,
    }
}

fn go(case: &Case, out: &Path, opts: &RunOptions) -> Result<Summary, RunError> {
    run_with(case, Path::new("."), out, opts, None, &mut Quiet)
}

fn restart(case: &Case, out: &Path, opts: &RunOptions, file: &Path) -> Result<Summary, RunError> {
    let ck = Checkpoint::read(file).unwrap();
    run_with(
        case,
        Path::new("."),
        out,
        opts,
        Some((&ck, file)),
        &mut Quiet,
    )
}

#[rstest::rstest]
#[case::thesis_method(false)]
#[case::ab2_interacting_implicit(true)]
fn a_run_of_2t_equals_a_run_of_t_restarted_for_t(#[case] heavy: bool) {
    let tag = if heavy { "heavy" } else { "thesis" };
    let (one, two) = (
        out_dir(&format!("one-{tag}")),
        out_dir(&format!("two-{tag}")),
    );
    let case = small_case(heavy);
    let t = case.control.end_time / 2.0;
    let steps = (2.0 * t / 0.01).round() as usize;
    let whole = go(&case, &one, &options(t)).unwrap();
    assert_eq!(whole.fluid_steps, steps);

    let mut first_half = case.clone();
    first_half.control.end_time = t;
    let half = go(&first_half, &two, &options(t)).unwrap();
    assert_eq!(half.fluid_steps, steps / 2);
    let at_t = PathBuf::from(half.final_checkpoint.clone().unwrap());
    // The restarted half starts from a bed in motion, in contact and magnetised: the
    // histories the checkpoint must carry are not trivially zero.
    let ck = Checkpoint::read(&at_t).unwrap();
    let row = ck.counters.last_row.clone().unwrap();
    assert!(row.contacts_pp >= 10 && row.contacts_pw >= 10, "{row:?}");
    let st = ck.state.engine.state();
    assert!(st.velocities().iter().any(|v| v.norm() > 1e-3));
    assert!(st.moments().iter().all(|m| m.norm() > 0.0));

    // Restarted into a folder of its own, the run writes the second half's rows there, after
    // a header: the same bytes as the uninterrupted run's rows after T.
    let branch = out_dir(&format!("branch-{tag}"));
    restart(&case, &branch, &options(t), &at_t).unwrap();
    let series = |d: &Path| std::fs::read_to_string(d.join("timeseries.csv")).unwrap();
    let (all, tail) = (series(&one), series(&branch));
    let header = all.lines().next().unwrap();
    let after_t: Vec<&str> = all.lines().skip(1 + steps / 2).collect();
    assert_eq!(tail.lines().next(), Some(header));
    assert_eq!(tail.lines().skip(1).collect::<Vec<_>>(), after_t);
    let _ = std::fs::remove_dir_all(branch);

    let rest = restart(&case, &two, &options(t), &at_t).unwrap();
    assert_eq!(rest.fluid_steps, steps);
    assert_eq!(rest.restarted_from.as_deref(), Some(at_t.to_str().unwrap()));
    common::assert_same_outputs(&one, &two);

    // The final checkpoints hold the same state and counters, bit for bit.
    let end_a = Checkpoint::read(Path::new(&whole.final_checkpoint.unwrap())).unwrap();
    let end_b = Checkpoint::read(Path::new(&rest.final_checkpoint.unwrap())).unwrap();
    assert!(end_a.state == end_b.state && end_a.counters == end_b.counters);
    assert_eq!(end_a.to_bytes().unwrap(), end_b.to_bytes().unwrap());
    for d in [one, two] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn only_the_newest_checkpoints_are_kept() {
    let out = out_dir("keep");
    let mut case = small_case(false);
    case.control.end_time = 0.06;
    let opts = RunOptions {
        keep_checkpoints: 2,
        ..options(0.01)
    };
    go(&case, &out, &opts).unwrap();
    let files = checkpoint::list(&out.join("checkpoints"));
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().to_string())
        .collect();
    // Six fluid steps, a checkpoint after each: the last two remain (the final one is the
    // one of step 6).
    assert_eq!(
        names,
        ["checkpoint_00000005.mbck", "checkpoint_00000006.mbck"]
    );
    let _ = std::fs::remove_dir_all(out);
}

/// A checkpoint of the small case after two fluid steps, and its folder.
fn a_checkpoint(tag: &str) -> (PathBuf, Checkpoint, Case) {
    let out = out_dir(tag);
    let mut case = small_case(false);
    case.control.end_time = 0.02;
    let s = go(&case, &out, &options(0.02)).unwrap();
    let path = PathBuf::from(s.final_checkpoint.unwrap());
    let ck = Checkpoint::read(&path).unwrap();
    (path, ck, case)
}

#[test]
fn a_checkpoint_of_another_case_is_refused() {
    let (path, ck, case) = a_checkpoint("other-case");
    // Only the end time may differ.
    let mut longer = case.clone();
    longer.control.end_time = 5.0;
    assert!(ck.check_case(&longer, &path).is_ok());
    let mut other = case.clone();
    other.collision.pair.k_n = 81.0;
    let err = ck.check_case(&other, &path).unwrap_err();
    assert!(matches!(err, CheckpointError::CaseMismatch { .. }));
    let msg = err.to_string();
    assert!(
        msg.contains(path.to_str().unwrap()) && msg.contains("another case"),
        "{msg}"
    );
    // run_with refuses it too, before touching the outputs.
    let out = path.parent().unwrap().parent().unwrap();
    let before = std::fs::read(out.join("timeseries.csv")).unwrap();
    let e = run_with(
        &other,
        Path::new("."),
        out,
        &RunOptions::default(),
        Some((&ck, &path)),
        &mut Quiet,
    )
    .unwrap_err();
    assert!(matches!(
        e,
        RunError::Checkpoint(CheckpointError::CaseMismatch { .. })
    ));
    assert_eq!(std::fs::read(out.join("timeseries.csv")).unwrap(), before);
    // The stored case is the case.
    assert_eq!(ck.case(&path).unwrap(), case);
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn other_versions_and_damaged_files_are_refused() {
    let (path, ck, _) = a_checkpoint("damaged");
    let bytes = std::fs::read(&path).unwrap();
    let p = Path::new("x.mbck");

    let mut v2 = bytes.clone();
    v2[8..12].copy_from_slice(&(checkpoint::FORMAT_VERSION + 1).to_le_bytes());
    let e = Checkpoint::from_bytes(&v2, p).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "x.mbck: checkpoint format version {}; this magbed reads version {}",
            checkpoint::FORMAT_VERSION + 1,
            checkpoint::FORMAT_VERSION
        )
    );

    let e = Checkpoint::from_bytes(&bytes[..bytes.len() / 2], p).unwrap_err();
    assert!(matches!(e, CheckpointError::Corrupt { .. }), "{e}");
    let mut flipped = bytes.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 1;
    let e = Checkpoint::from_bytes(&flipped, p).unwrap_err();
    assert!(e.to_string().contains("checksum mismatch"), "{e}");

    let e = Checkpoint::from_bytes(b"# a TOML case, not a checkpoint", p).unwrap_err();
    assert!(matches!(e, CheckpointError::NotACheckpoint { .. }), "{e}");

    let mut other = ck.clone();
    other.magbed_version = "0.0.0-elsewhere".into();
    let e = Checkpoint::from_bytes(&other.to_bytes().unwrap(), p).unwrap_err();
    assert!(
        e.to_string().contains("written by magbed 0.0.0-elsewhere"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(path.parent().unwrap().parent().unwrap());
}

#[test]
fn a_well_formed_checkpoint_with_an_inconsistent_state_is_refused_without_panic() {
    // A checkpoint that passes the checksum but whose state does not fit together (as one
    // made by hand could be) is refused by the restore checks, not by an index panic.
    let (path, ck, case) = a_checkpoint("inconsistent");
    let out = path.parent().unwrap().parent().unwrap().to_path_buf();
    let mut bad_fluid = ck.clone();
    bad_fluid.state.fluid.p.data.pop();
    let mut bad_dims = ck.clone();
    bad_dims.state.fluid.u[1].dims[1] += 1;
    for (what, bad) in [("pressure", bad_fluid), ("dimensions", bad_dims)] {
        let reread = Checkpoint::from_bytes(&bad.to_bytes().unwrap(), &path).unwrap();
        let e = run_with(
            &case,
            Path::new("."),
            &out,
            &RunOptions::default(),
            Some((&reread, &path)),
            &mut Quiet,
        )
        .unwrap_err();
        assert!(e.to_string().contains("snapshot"), "{what}: {e}");
    }
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn a_failed_run_writes_the_last_good_state_and_says_what_happened() {
    // The inlet jumps to 300 times its velocity at t = 0.03 s (a timeline event): the
    // beads are blown out of the column top within a few fluid steps, and the run stops
    // with the particle's id, position and step.
    let out = out_dir("failed");
    let mut case = small_case(false);
    case.control.end_time = 0.5;
    case.timeline = vec![
        toml::from_str(
            "var = 'inlet-factor'\nstart = 0.0\nend = 0.03\nkind = 'constant'\nparameters = [1.0]",
        )
        .unwrap(),
        toml::from_str(
            "var = 'inlet-factor'\nstart = 0.03\nend = 60.0\nkind = 'constant'\nparameters = [300.0]",
        )
        .unwrap(),
    ];
    let err = go(&case, &out, &RunOptions::default()).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("particle") && msg.contains("step"), "{msg}");

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    // The summary's error is the error, then (this case has the thesis's explicit coupling)
    // how stiff its drag exchange became, with the cell and the way out.
    let told = summary["error"].as_str().unwrap();
    let note = told
        .strip_prefix(&format!("{msg}; "))
        .unwrap_or_else(|| panic!("{told}"));
    assert!(
        note.starts_with(
            "the explicit drag exchange of App. B.2 (R-11) reached Δt_f β/(ρf ε V) = "
        ) && note.contains("in fluid cell (")
            && note.ends_with(
                "method.implicit_drag = true (magbed run --implicit-drag) treats it implicitly"
            ),
        "{note}"
    );
    let ck_path = PathBuf::from(summary["final_checkpoint"].as_str().unwrap());
    let ck = Checkpoint::read(&ck_path).unwrap();
    // The checkpoint is the state before the failed fluid step: its time is a whole number
    // of fluid steps, the summary's time, and every particle is inside the column.
    let steps = ck.counters.fluid_steps;
    assert_eq!(summary["fluid_steps"], steps);
    assert!((ck.state.fluid.time - steps as f64 * 0.01).abs() < 1e-12);
    let rows = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    assert_eq!(
        rows.lines().count(),
        steps + 1,
        "header + one row per good step"
    );
    for name in ["particles_last_good.vtk", "fluid_last_good.vtk"] {
        vtkio::Vtk::import(out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    // Restarting from it fails again in the same way: the run is deterministic.
    let again = restart(&case, &out, &RunOptions::default(), &ck_path).unwrap_err();
    assert_eq!(again.to_string(), msg);
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn the_checkpoint_layout_is_pinned_to_its_format_version() {
    // Postcard is not self-describing: a field added to any stored type changes the layout,
    // and an old file would then fail to decode as "corrupt" instead of being refused by its
    // version. This pins the bytes of a fixed small checkpoint (10 beads, no step taken)
    // together with FORMAT_VERSION: when the snapshot changes, bump FORMAT_VERSION (and
    // MAGBED_VERSION moves with the crate version) before accepting the new snapshot. Every
    // optional part is present (a last time-series row), so that a field added to it shows.
    use sha2::Digest;
    let mut case = Case::default_case();
    case.particles.count = 10;
    let run = magbed::run::build(&case, Path::new(".")).unwrap();
    let ck = Checkpoint {
        magbed_version: "pinned".into(),
        case_hash: checkpoint::case_hash(&case),
        case_toml: checkpoint::case_toml(&case),
        counters: checkpoint::RunCounters {
            fluid_steps: 0,
            frames: 0,
            next_frame: 0.0,
            next_checkpoint: f64::INFINITY,
            series_bytes: 0,
            last_row: Some(magbed::run::SeriesRow {
                time: 0.01,
                inlet_factor: 0.5,
                bed_height: 0.1,
                voidage_from_height: 0.4,
                pressure_drop: 3000.0,
                weight_carried: 0.98,
                dp_over_weight: 1.7,
                probe_voidage: Some(0.45),
                probe_gradient: Some(1700.0),
                contacts_pp: 7,
                contacts_pw: 3,
                mass_residual: 1e-4,
                mass_residual_after: 1e-6,
                residual_ux: 2e-7,
                residual_uy: 3e-7,
                residual_uz: 4e-7,
                pc_sweeps: 12,
                lift_skipped: 1,
                torque_extrapolated: 2,
                list_rebuilds: 5,
                exchange_stiffness: Some(3.5),
                exchange_voidage: Some(0.41),
                drag_stiffness: Some(0.02),
                voidage_interior: Some(0.39),
            }),
            radial: magbed::analysis::RadialMap::new(1e-2, 2, 2).unwrap(),
        },
        state: run.snapshot(),
    };
    // The voidage is the one value here from the C library's arctangent (its last bit may
    // differ between machines); the layout test must not depend on it.
    let mut ck = ck;
    for f in [&mut ck.state.fluid.eps, &mut ck.state.fluid.eps_old] {
        f.data.iter_mut().for_each(|e| *e = 1.0);
    }
    let bytes = ck.to_bytes().unwrap();
    let sum: String = sha2::Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    insta::assert_snapshot!(format!(
        "format version {}: {} bytes, sha256 {sum}",
        checkpoint::FORMAT_VERSION,
        bytes.len()
    ));
}
