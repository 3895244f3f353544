//! `magbed run` end to end on a small version of the default case: the outputs exist, open,
//! and are identical between two runs (determinism: the same input gives bit-identical
//! output files).
//!
//! The case: the embedded default (reduced 8 LPM / 60 A) with 300 beads and 0.05 s of
//! simulated time (5 fluid steps of 50 particle steps), so it runs in seconds in debug
//! (`common::small_case`).

use std::path::Path;

use magbed::case::{Case, InitialPositions};
use magbed::run::{Quiet, run};

mod common;
use common::{out_dir, small_case};

#[test]
fn a_short_run_writes_every_output() {
    let out = out_dir("outputs");
    let summary = run(&small_case(), Path::new("."), &out, &mut Quiet).unwrap();
    assert_eq!(summary.fluid_steps, 5);
    assert_eq!(summary.particle_steps, 250);
    assert_eq!(summary.particles, 300);
    // Д of 15.3 mT with the correction: 1 − 0.56 · 0.5776^0.62 = 0.6015.
    assert!(
        (summary.drag_factor - 0.6015).abs() < 5e-5,
        "{}",
        summary.drag_factor
    );
    let series = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let lines: Vec<&str> = series.lines().collect();
    assert_eq!(lines.len(), 6, "header + one row per fluid step");
    assert!(lines[0].starts_with(
        "time_s,inlet_factor,bed_height_m,voidage_from_height,pressure_drop_pa,weight_carried,dp_over_weight,probe_voidage,"
    ));
    // The probe's voidage, where defined, is a voidage: an empty field otherwise, never NaN.
    for row in &lines[1..] {
        let field = row.split(',').nth(7).unwrap();
        if !field.is_empty() {
            let eps: f64 = field.parse().unwrap();
            assert!(eps > 0.0 && eps <= 1.0, "{row}");
        }
        assert!(!row.contains("NaN") && !row.contains("inf"), "{row}");
    }
    // Neighbour-list rebuilds per fluid step: the first step builds the lists at its first
    // sub-step, and no step rebuilds more often than it has sub-steps (DTRATIO 50).
    let col = lines[0]
        .split(',')
        .position(|h| h == "list_rebuilds")
        .unwrap();
    let rebuilds: Vec<usize> = lines[1..]
        .iter()
        .map(|r| r.split(',').nth(col).unwrap().parse().unwrap())
        .collect();
    assert!(rebuilds[0] >= 1, "{rebuilds:?}");
    assert!(rebuilds.iter().all(|&n| n <= 50), "{rebuilds:?}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["particles"], 300);
    // Frames at 40 per second over 0.05 s: t = 0, 0.025, then the final one.
    for name in [
        "particles_00000.vtk",
        "fluid_00000.vtk",
        "particles_00002.vtk",
        "fluid_00002.vtk",
    ] {
        let vtk = vtkio::Vtk::import(out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(vtk.title.starts_with("magbed t ="), "{name}");
    }
    assert!(!out.join("particles_00003.vtk").exists());
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn two_runs_of_the_same_case_write_identical_files() {
    let (a, b) = (out_dir("det-a"), out_dir("det-b"));
    let sa = run(&small_case(), Path::new("."), &a, &mut Quiet).unwrap();
    let sb = run(&small_case(), Path::new("."), &b, &mut Quiet).unwrap();
    // The same final state, so the same digest, and summary.json carries it.
    assert_eq!(sa.state_sha256, sb.state_sha256);
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["state_sha256"], sa.state_sha256.as_str());
    for name in ["timeseries.csv", "particles_00002.vtk", "fluid_00002.vtk"] {
        let (x, y) = (
            std::fs::read(a.join(name)).unwrap(),
            std::fs::read(b.join(name)).unwrap(),
        );
        assert!(x == y, "{name} differs between two runs");
    }
    let _ = std::fs::remove_dir_all(a);
    let _ = std::fs::remove_dir_all(b);
}

#[test]
fn the_embedded_cases_are_valid() {
    let d = Case::default_case();
    assert_eq!(d.particles.count, 3000);
    assert!(d.warnings().is_empty(), "{:?}", d.warnings());
    let t = Case::thesis_sample();
    assert_eq!(t.particles.count, 48_750);
}

#[test]
fn the_run_writes_app_e_radial_map_of_its_bed() {
    // App. E's map of the frames at t = 0 and at the end (0.01 s) of the default case's
    // 3000 beads, which start in a hexagonal close pack of spacing a = 2.02 r_p (gap 1 %):
    // every bead 8 r_p inside the bed has exactly 12 neighbours at a, and none closer than
    // the contact, the next shell being at √2 a = 2.86 r_p. In 0.01 s the pack moves as a
    // block by < 0.5 mm and compresses by the 1 % gap at most, far less than the 0.25 r_p
    // (0.33 mm) a neighbour must move to leave the 1.75–2.25 r_p shell: the count is 12 up
    // to the rounding of the printed CSV.
    let out = out_dir("radial");
    let mut case = Case::default_case();
    case.control.end_time = 0.01;
    case.output.frame_rate = 0.0;
    run(&case, Path::new("."), &out, &mut Quiet).unwrap();
    let rows = common::numeric_csv(
        &out.join("radial_map.csv"),
        "r_lo_rp,r_hi_rp,theta_lo_deg,theta_hi_deg,mean_count,density",
    );
    assert_eq!(rows.len(), 32 * 18, "r_p/4 × 10° sectors out to 8 r_p");
    let shell = |lo: f64, hi: f64| -> f64 {
        rows.iter()
            .filter(|r| r[0] >= lo - 1e-9 && r[1] <= hi + 1e-9)
            .map(|r| r[4])
            .sum()
    };
    assert_eq!(shell(0.0, 1.75), 0.0, "no neighbour inside the contact");
    let first = shell(1.75, 2.25);
    assert!((first - 12.0).abs() < 1e-9, "HCP coordination: {first}");
    assert_eq!(shell(2.25, 2.75), 0.0, "the next HCP shell is at 2.86 r_p");
    let _ = std::fs::remove_dir_all(out);
}

/// The state digest of `summary.json` tells runs apart that differ only in an input: the
/// small case from random positions (App. B.2's `CHOICEPARTICLEPOSITION = 2`) with seed 2005
/// twice, then 2006. The digest is a SHA-256 of every number of the final state bit for bit,
/// so any difference of one bit in one bead changes it (a collision of SHA-256 aside); the
/// two seeds place every bead elsewhere. It is 64 lower-case hex digits.
#[test]
fn the_state_digest_is_the_same_for_the_same_input_and_differs_with_the_seed() {
    let case = |seed: u64| {
        let mut c = small_case();
        c.method.initial_positions = InitialPositions::Random { height: None };
        c.method.seed = seed;
        c.control.end_time = 0.02;
        c
    };
    let digest = |seed: u64, tag: &str| {
        let out = out_dir(tag);
        let s = run(&case(seed), Path::new("."), &out, &mut Quiet).unwrap();
        let _ = std::fs::remove_dir_all(out);
        s.state_sha256
    };
    let (a, b, c) = (
        digest(2005, "seed-a"),
        digest(2005, "seed-b"),
        digest(2006, "seed-c"),
    );
    assert_eq!(a.len(), 64, "{a}");
    assert!(
        a.chars()
            .all(|ch| ch.is_ascii_hexdigit() && !ch.is_ascii_uppercase()),
        "{a}"
    );
    assert_eq!(a, b, "the same case twice");
    assert_ne!(a, c, "another seed");
}
