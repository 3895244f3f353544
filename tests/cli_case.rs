//! The command line's case handling: `magbed check` reports every bad key and value with its
//! file and line, `magbed case default` prints the embedded default case, and numeric options
//! take negative numbers (to be refused by the model with its reason, not by the parser).
//!
//! Each test writes its files into a temporary folder of its own.

use std::path::PathBuf;
use std::process::{Command, Output};

fn magbed(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(args)
        .output()
        .expect("run magbed")
}

fn temp_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-cli-case-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The embedded default case as written in the repository.
fn default_toml() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/cases/default.toml"
    ))
    .unwrap()
}

/// `text` with the first line starting with `from` replaced by `to`, and that line's 1-based
/// number (found here by searching the text, not by the code under test).
fn replace_line(text: &mut String, from: &str, to: &str) -> usize {
    let lines: Vec<&str> = text.lines().collect();
    let n = lines
        .iter()
        .position(|l| l.starts_with(from))
        .unwrap_or_else(|| panic!("no line starts with {from:?}"));
    let mut out: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
    out[n] = to.to_string();
    *text = out.join("\n") + "\n";
    n + 1
}

#[test]
fn check_reports_every_bad_value_with_file_line_value_and_what_is_allowed() {
    // Six values outside their ranges in six sections, and one misspelt key: each must be
    // reported on its own line, with the file and the line it is written on.
    let dir = temp_dir("check");
    let mut text = default_toml();
    let cells = replace_line(&mut text, "cells = [6, 24, 6]", "cells = [0, 24, 6]");
    let pc = replace_line(&mut text, "pc = 1.8", "pc = 2.8");
    let radius = replace_line(&mut text, "radius = 0.001315", "radius = -0.001315");
    let viscosity = replace_line(&mut text, "viscosity = ", "viscosity = 0.0");
    let restitution = replace_line(&mut text, "restitution = 0.9", "restitution = 1.5");
    let frame = replace_line(&mut text, "frame_rate = 10.0", "frame_rate = -1.0");
    let typo = replace_line(&mut text, "susceptibility = ", "susceptibilty = 0.264");
    // The misspelt key is refused by the schema, which stops the reading: fixed here, the
    // file then reads and its values are checked.
    let file = dir.join("bad.toml");
    std::fs::write(&file, &text).unwrap();
    let name = file.display().to_string();
    let out = magbed(&["check", &name]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains(&format!("line {typo}"))
            && stderr.contains("unknown field `susceptibilty`"),
        "the misspelt key with its line:\n{stderr}"
    );

    let fixed = text.replace("susceptibilty = ", "susceptibility = ");
    std::fs::write(&file, &fixed).unwrap();
    let out = magbed(&["check", &name]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    for (line, what) in [
        (
            cells,
            "column.cells[0] = 0 is not allowed; allowed: at least 1 cell",
        ),
        (pc, "relaxation.pc = 2.8 is not allowed; allowed: 0 < ω < 2"),
        (
            frame,
            "output.frame_rate = -1 is not allowed; allowed: ≥ 0 frames/s",
        ),
        (
            radius,
            "particles.radius = -0.001315 is not allowed; allowed: > 0 m",
        ),
        (
            viscosity,
            "fluid.viscosity = 0 is not allowed; allowed: > 0 Pa·s",
        ),
        (
            restitution,
            "collision.wall.restitution = 1.5 is not allowed; allowed: 0 < e ≤ 1",
        ),
    ] {
        let expected = format!("{name}:{line}: {what}");
        assert!(stderr.contains(&expected), "{expected}\nin:\n{stderr}");
    }
    assert!(stderr.contains(&format!("{name}: 6 errors")), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn check_reports_several_schema_errors_at_once() {
    // Two misspelt keys and a wrong type (of keys with defaults, so that each set aside
    // leaves a case that reads on): toml alone stops at the first.
    let dir = temp_dir("schema");
    let mut text = default_toml();
    let a = replace_line(&mut text, "seed = 2005", "sead = 2005");
    let b = replace_line(
        &mut text,
        "progress_interval = 7.0",
        "progress_intervall = 7.0",
    );
    let c = replace_line(&mut text, "lift = true", "lift = \"yes\"");
    let file = dir.join("schema.toml");
    std::fs::write(&file, &text).unwrap();
    let out = magbed(&["check", &file.display().to_string()]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    for (line, what) in [
        (a, "unknown field `sead`"),
        (b, "unknown field `progress_intervall`"),
        (c, "invalid type: string \"yes\", expected a boolean"),
    ] {
        let at = stderr
            .find(what)
            .unwrap_or_else(|| panic!("{what} in:\n{stderr}"));
        // toml's message names the line just before its text.
        assert!(
            stderr[..at].contains(&format!("line {line}")),
            "{what} on line {line}:\n{stderr}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn case_default_prints_the_embedded_case_with_its_comments() {
    // The embedded default is fixtures/cases/default.toml: printed byte for byte, it keeps
    // its comments, and `magbed check` accepts what was printed.
    let out = magbed(&["case", "default"]);
    assert!(out.status.success());
    let printed = String::from_utf8(out.stdout).unwrap();
    assert_eq!(printed, default_toml());
    assert!(printed.contains("# DT, s"));
    let dir = temp_dir("default");
    let file = dir.join("mine.toml");
    std::fs::write(&file, &printed).unwrap();
    let check = magbed(&["check", &file.display().to_string()]);
    assert!(
        check.status.success(),
        "{}",
        String::from_utf8_lossy(&check.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn numeric_options_take_negative_numbers() {
    // `--u0 -1` reaches the steady-bed model, which refuses it with the range; the parser
    // must not take "-1" for an option ("unexpected argument '-1'").
    let out = magbed(&["bed", "--u0", "-1", "--b0", "0"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(!stderr.contains("unexpected argument"), "{stderr}");
    assert!(stderr.contains("u0 = -1"), "{stderr}");
    let out = magbed(&["run", "--end-time", "-1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("control.end_time = -1 is not allowed; allowed: > 0 s"),
        "{stderr}"
    );
}
