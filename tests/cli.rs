//! The command line as a user meets it: `magbed bed`, `bed --json`, `bed --u0 --b0`,
//! `bed --plot`, `regress --json`, `run`, and the errors on impossible conditions.
//!
//! These check the interface (keys, row count, exit codes, files written, messages), not the
//! numbers, which `table_5_1_predictions.rs` and `regressions.rs` pin.

use std::process::{Command, Output};

use serde_json::Value;

mod common;

fn magbed(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(args)
        .output()
        .expect("run magbed")
}

fn stdout_json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is one JSON document")
}

#[test]
fn bed_json_has_56_rows_with_the_documented_keys() {
    let doc = stdout_json(&magbed(&["bed", "--json"]));
    let rows = doc.as_array().expect("an array");
    assert_eq!(rows.len(), 56);
    let keys = [
        "case",
        "u0",
        "b0",
        "voidage_measured",
        "voidage_predicted",
        "voidage_uncorrected",
        "re_p",
        "chain_strength",
        "drag_factor",
        "drag_factor_computed",
    ];
    for row in rows {
        for k in keys {
            assert!(row.get(k).is_some(), "row {row} lacks '{k}'");
        }
    }
    assert_eq!(rows[0]["case"], "4LPM 0A");
}

#[test]
fn bed_table_prints_every_case_and_the_headline() {
    let out = magbed(&["bed"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("8LPM 60A") && text.contains("14LPM 0A"));
    assert!(text.contains("voidage error with correction"));
}

#[test]
fn one_condition_with_other_beads() {
    // Thesis beads at 10 LPM and 40 A, then a denser bead: a denser bead at the same flow
    // packs tighter (lower ε).
    let base = stdout_json(&magbed(&[
        "bed", "--u0", "0.037", "--b0", "0.0102", "--json",
    ]));
    let dense = stdout_json(&magbed(&[
        "bed", "--u0", "0.037", "--b0", "0.0102", "--rho-p", "1250", "--json",
    ]));
    let eps = |v: &Value| v["voidage_predicted"].as_f64().unwrap();
    assert!(eps(&dense) < eps(&base), "{base} vs {dense}");
    assert!(eps(&base) > 0.36 && eps(&base) < 1.0);
}

#[test]
fn impossible_conditions_are_errors_naming_the_condition() {
    // Б ≈ 6 at 50 mT: outside the correlation's 0 ≤ Б ≤ 0.58.
    let out = magbed(&["bed", "--u0", "0.02", "--b0", "0.05"]);
    assert!(!out.status.success());
    let msg = String::from_utf8_lossy(&out.stderr);
    assert!(msg.contains("B0 = 0.05") && msg.contains("0.58"), "{msg}");
    // 1 m/s carries 2.6 mm beads of 1181 kg/m³ out of the column.
    let out = magbed(&["bed", "--u0", "1.0", "--b0", "0"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("carried out"));
    // A trickle does not fluidize them.
    let out = magbed(&["bed", "--u0", "0.0001", "--b0", "0"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("does not fluidize"));
}

#[test]
fn regress_json_has_the_three_fits() {
    let doc = stdout_json(&magbed(&["regress", "--json"]));
    for (key, n_coef) in [("eq_5_2_1", 3), ("eq_5_2_2", 2), ("eq_5_2_3", 2)] {
        let est = doc[key]["fit"]["estimates"]
            .as_array()
            .unwrap_or_else(|| panic!("{key}: {doc}"));
        assert_eq!(est.len(), n_coef, "{key}");
        for e in est {
            for field in ["value", "se", "t", "p"] {
                assert!(e[field].is_number(), "{key}: {e}");
            }
        }
    }
}

#[test]
fn plots_are_written_as_png_files() {
    let dir = std::env::temp_dir().join(format!("magbed-plots-{}", std::process::id()));
    let out = magbed(&["bed", "--plot", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut names = vec!["parity.png".to_string()];
    names.extend([4, 5, 6, 7, 8, 9, 10, 14].map(|f| format!("drag_factor_{f}lpm.png")));
    for name in names {
        let bytes = std::fs::read(dir.join(&name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            bytes.starts_with(b"\x89PNG\r\n\x1a\n"),
            "{name} is not a PNG"
        );
        assert!(bytes.len() > 10_000, "{name} is suspiciously small");
    }
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn run_executes_the_default_case() {
    // One fluid step (0.01 s) of the embedded default case: the command runs, prints the
    // summary as JSON on stdout and writes the run folder.
    let dir = std::env::temp_dir().join(format!("magbed-cli-run-{}", std::process::id()));
    let out = magbed(&["run", "--end-time", "0.01", "--out", dir.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let summary: Value = serde_json::from_slice(&out.stdout).expect("summary JSON on stdout");
    assert_eq!(summary["particles"], 3000);
    assert_eq!(summary["fluid_steps"], 1);
    assert!(dir.join("timeseries.csv").exists() && dir.join("summary.json").exists());
    let _ = std::fs::remove_dir_all(dir);
    // A bad case file is refused with its key.
    let bad = format!(
        "{}/fixtures/cases/bad/negative_dt.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = magbed(&["run", &bad]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("control.dt"));
}

#[test]
fn run_frame_rate_overrides_the_case() {
    // The default case with 300 beads (`common::small_case`) over two fluid steps (0.02 s):
    // at 100 frames per second a frame at t = 0, 0.01 and the final 0.02 s; at 0, the first
    // and the last only (the case's own 40 per second is overridden either way). A negative
    // rate is refused, naming the option and the key.
    let dir = common::out_dir("cli-frames");
    let case_file =
        std::env::temp_dir().join(format!("magbed-cli-frames-{}.toml", std::process::id()));
    let mut case = common::small_case();
    case.control.end_time = 0.02;
    std::fs::write(&case_file, toml::to_string(&case).unwrap()).unwrap();
    let case_arg = case_file.to_str().unwrap();
    for (rate, frames) in [("100", 3), ("0", 2)] {
        let _ = std::fs::remove_dir_all(&dir);
        let out = magbed(&[
            "run",
            case_arg,
            "--frame-rate",
            rate,
            "--out",
            dir.to_str().unwrap(),
        ]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let written = std::fs::read_dir(&dir)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().starts_with("particles_"))
            .count();
        assert_eq!(written, frames, "--frame-rate {rate}");
    }
    let _ = std::fs::remove_dir_all(&dir);
    let out = magbed(&[
        "run",
        case_arg,
        "--frame-rate=-1",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--frame-rate") && err.contains("output.frame_rate"),
        "{err}"
    );
    assert!(!dir.exists(), "a refused case writes nothing");
    let _ = std::fs::remove_file(&case_file);
}
