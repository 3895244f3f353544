//! Killing a running case with SIGTERM and restarting from its checkpoint reaches the same
//! final state as an uninterrupted run (issue 7, "done when").
//!
//! Expectation: `magbed run` (a child process) on SIGTERM finishes the fluid step it is in,
//! writes a checkpoint and `summary.json` with status `interrupted`, and exits with
//! 128 + 15; `magbed run --restart` of that checkpoint then completes the run, and every
//! output file equals, byte for byte, that of the same case run without interruption. No
//! tolerance: the restart must be exact.
//!
//! The case: the embedded default with 300 beads and 0.1 s (10 fluid steps), checkpoints
//! every 0.02 s. The signal is sent once the first checkpoint exists (after two of ten
//! fluid steps; the child needs seconds per step in a debug build), so the run is still
//! going when it arrives.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use magbed::case::Case;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-sigterm-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn sigterm_then_restart_equals_an_uninterrupted_run() {
    let work = dir("case");
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.control.end_time = 0.1;
    case.output.frame_rate = 20.0;
    let case_file = work.join("small.toml");
    std::fs::write(&case_file, toml::to_string(&case).unwrap()).unwrap();
    let exe = env!("CARGO_BIN_EXE_magbed");
    let run = |out: &Path| {
        let mut c = Command::new(exe);
        c.arg("run")
            .arg(&case_file)
            .arg("--out")
            .arg(out)
            .args(["--checkpoint-every", "0.02"]);
        c
    };

    let whole = work.join("whole");
    let status = run(&whole).output().unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );

    let cut = work.join("cut");
    let mut child = run(&cut)
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let first = cut.join("checkpoints").join("checkpoint_00000002.mbck");
    let started = Instant::now();
    while !first.exists() {
        assert!(
            started.elapsed() < Duration::from_secs(300),
            "no checkpoint within 300 s"
        );
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(20));
    }
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(128 + 15), "{stderr}");
    assert!(stderr.contains("interrupted by signal 15"), "{stderr}");

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(cut.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    let steps = summary["fluid_steps"].as_u64().unwrap();
    assert!(
        (2..10).contains(&steps),
        "stopped after {steps} fluid steps"
    );
    let last = summary["final_checkpoint"].as_str().unwrap().to_string();

    let resumed = Command::new(exe)
        .arg("run")
        .arg("--restart")
        .arg(&last)
        .args(["--checkpoint-every", "0.02"])
        .output()
        .unwrap();
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    common::assert_same_outputs(&whole, &cut);
    let end = |d: &Path| std::fs::read(d.join("checkpoints").join("checkpoint_00000010.mbck"));
    assert_eq!(end(&whole).unwrap(), end(&cut).unwrap(), "final state");
    let _ = std::fs::remove_dir_all(work);
}
