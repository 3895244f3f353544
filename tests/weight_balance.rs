//! The time series' weight balance (`weight_carried`, `dp_over_weight`): what share of the
//! beads' buoyant weight `N (ρp − ρf) V_p |g|` the fluid carries, from the beads' side (their
//! vertical drag and lift) and from the manometer's side (the dynamic pressure drop across the
//! column times its cross-section).
//!
//! Expected, where the answer is known without the code under test:
//! - a lone bead falling at its terminal velocity in liquid otherwise at rest: its drag
//!   equals its buoyant weight, so `weight_carried` = 1. Tolerance 2 %: the bead has fallen
//!   for 0.4 s, ≈ 10 relaxation times `v_t/g'`, and the liquid it drags along still
//!   accelerates slightly (measured 1.005);
//! - a bead at rest on the floor of liquid at rest: no drag, `weight_carried` = 0 (within
//!   1e-3: the liquid, started at P = 0 rather than hydrostatic, still stirs at 1e-5 m/s).
//!
//! `dp_over_weight` is not asserted for a lone bead: its weight over the column's section is
//! 0.02 Pa, below what the pressure correction resolves of a 1 kPa hydrostatic column that
//! starts from P = 0 (it read 12 after 0.4 s).

mod common;

use std::path::Path;

use magbed::case::{Case, InitialPositions};

fn last_row(out: &Path, column: &str) -> f64 {
    let text = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = header.iter().position(|h| *h == column).unwrap();
    let last = lines.last().unwrap();
    last.split(',').nth(k).unwrap().parse().unwrap()
}

fn still_liquid(count: usize) -> Case {
    let mut case = Case::default_case();
    case.particles.count = count;
    case.magnetic_field.enabled = false;
    case.method.drag_correction = false;
    case.column.u_inlet = 0.0;
    case.timeline.clear();
    case.output.frame_rate = 0.0;
    case
}

/// A lone bead at `position` (m) in liquid at rest for `end_time` s: the run folder.
fn one_bead(tag: &str, position: &str, end_time: f64) -> (std::path::PathBuf, std::path::PathBuf) {
    let mut case = still_liquid(1);
    let dir = common::out_dir(tag);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bead.txt"), format!("{position}\n")).unwrap();
    case.method.initial_positions = InitialPositions::File {
        path: "bead.txt".into(),
    };
    case.control.end_time = end_time;
    let out = dir.join("run");
    magbed::run::run(&case, &dir, &out, &mut magbed::run::Quiet).unwrap();
    (dir, out)
}

#[test]
fn a_bead_at_its_terminal_velocity_is_carried_whole() {
    let (dir, out) = one_bead("terminal-bed", "0.015 0.11 0.015", 0.4);
    let carried = last_row(&out, "weight_carried");
    let dp = last_row(&out, "dp_over_weight");
    assert!((carried - 1.0).abs() < 0.02, "weight_carried {carried}");
    assert!(dp.is_finite());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_bead_resting_on_the_floor_is_not_carried() {
    let (dir, out) = one_bead("resting-bead", "0.015 0.001315 0.015", 0.1);
    let carried = last_row(&out, "weight_carried");
    assert!(carried.abs() < 1e-3, "weight_carried {carried}");
    let _ = std::fs::remove_dir_all(dir);
}
