//! Helpers shared by the run-folder tests (`checkpoint_restart`, `sigterm_restart`,
//! `run_case`, `frame_fields`); each test crate uses some of them.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

use magbed::case::Case;

pub mod stage;

/// The embedded default case (reduced 8 LPM / 60 A) with 300 beads and 0.05 s of simulated
/// time (5 fluid steps of 50 particle steps) and 40 frames a second (frames at t = 0,
/// 0.025 and the final 0.05 s), so that it runs in seconds in debug.
pub fn small_case() -> Case {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.control.end_time = 0.05;
    case.output.frame_rate = 40.0;
    case
}

/// A fresh, empty output folder for the test `tag` of this process.
pub fn out_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-run-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Every output file of a run folder but `summary.json` (wall-clock figures), by name, with
/// its bytes: what two runs that must be identical are compared on.
pub fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .filter(|e| e.path().is_file())
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n != "summary.json")
        .map(|n| {
            let bytes = std::fs::read(dir.join(&n)).unwrap();
            (n, bytes)
        })
        .collect();
    files.sort();
    files
}

/// Asserts that two run folders hold the same files ([`outputs`]), byte for byte.
pub fn assert_same_outputs(a: &Path, b: &Path) {
    let (fa, fb) = (outputs(a), outputs(b));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>();
    assert_eq!(names(&fa), names(&fb), "the same files");
    for ((name, x), (_, y)) in fa.iter().zip(&fb) {
        assert!(x == y, "{name} differs between the runs");
    }
}

/// The rows of a numeric CSV file whose header must be `header`, each row parsed to numbers.
pub fn numeric_csv(path: &Path, header: &str) -> Vec<Vec<f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(header), "{}: header", path.display());
    lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect()
}
