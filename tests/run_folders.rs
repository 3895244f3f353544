//! `magbed run` and its output folder: another run's outputs are refused unless
//! `--overwrite` (which removes them and nothing else), a restart continues its own folder
//! without the frames it writes again, a restart that would not advance is refused, an
//! interrupt names its checkpoint and the command that continues it, and a file that cannot
//! be written is named with the operating system's reason, leaving no temporary file and a
//! message that claims only what was saved.
//!
//! Each test runs the binary on a small case in a temporary folder of its own: the embedded
//! default with 300 beads and a few fluid steps of 0.01 s.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use magbed::case::Case;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-folders-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The small case written into `work/small.toml`: 300 beads, `end` s, `frame_rate` frames
/// a second.
fn small_case(work: &Path, end: f64, frame_rate: f64) -> PathBuf {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.control.end_time = end;
    case.output.frame_rate = frame_rate;
    let file = work.join("small.toml");
    std::fs::write(&file, toml::to_string(&case).unwrap()).unwrap();
    file
}

fn magbed(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(args)
        .output()
        .expect("run magbed")
}

fn text(p: &Path) -> String {
    p.display().to_string()
}

fn ok(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Every `*.tmp` file under `dir`.
fn temporaries(dir: &Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap().flatten() {
        let p = entry.path();
        if p.is_dir() {
            found.extend(temporaries(&p));
        } else if p.extension().is_some_and(|e| e == "tmp") {
            found.push(p);
        }
    }
    found
}

#[test]
fn another_runs_folder_is_refused_unless_overwrite_clears_its_outputs() {
    let work = dir("overwrite");
    let case = small_case(&work, 0.01, 0.0);
    let out = work.join("out");
    ok(&magbed(&["run", &text(&case), "--out", &text(&out)]));
    let series = std::fs::read(out.join("timeseries.csv")).unwrap();
    // A frame the first run did not write (as a longer earlier run would leave) and a file
    // that is no output.
    std::fs::write(out.join("particles_00009.vtk"), b"an older run's frame").unwrap();
    std::fs::write(out.join("notes.txt"), b"mine").unwrap();
    let again = magbed(&["run", &text(&case), "--out", &text(&out)]);
    let stderr = String::from_utf8_lossy(&again.stderr);
    assert_eq!(again.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!(
            "{}: holds the outputs of another run",
            out.display()
        )) && stderr.contains("--overwrite"),
        "{stderr}"
    );
    assert_eq!(std::fs::read(out.join("timeseries.csv")).unwrap(), series);
    ok(&magbed(&[
        "run",
        &text(&case),
        "--out",
        &text(&out),
        "--overwrite",
    ]));
    assert!(!out.join("particles_00009.vtk").exists());
    assert_eq!(std::fs::read(out.join("notes.txt")).unwrap(), b"mine");
    // The same case again: the same series, byte for byte.
    assert_eq!(std::fs::read(out.join("timeseries.csv")).unwrap(), series);
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn a_restart_continues_its_own_folder_and_must_advance() {
    // A run of 0.03 s with a frame per step and a checkpoint per step; restarted from the
    // first checkpoint (t = 0.01 s) to 0.02 s, the folder holds frames 0–2 only (the first
    // run's frame 3, at 0.03 s, belongs to a later state), and the index lists them.
    let work = dir("restart");
    let case = small_case(&work, 0.03, 100.0);
    let out = work.join("out");
    ok(&magbed(&[
        "run",
        &text(&case),
        "--out",
        &text(&out),
        "--checkpoint-every",
        "0.01",
    ]));
    assert!(out.join("particles_00003.vtk").exists());
    let first = out.join("checkpoints/checkpoint_00000001.mbck");
    let last = out.join("checkpoints/checkpoint_00000003.mbck");
    // At or before the checkpoint's time: refused, naming both times, nothing touched.
    let series = std::fs::read(out.join("timeseries.csv")).unwrap();
    for end in ["0.03", "0.02"] {
        let refused = magbed(&["run", "--restart", &text(&last), "--end-time", end]);
        let stderr = String::from_utf8_lossy(&refused.stderr);
        assert_eq!(refused.status.code(), Some(1), "{stderr}");
        assert!(
            stderr.contains("the checkpoint is at t = 0.03 s")
                && stderr.contains(&format!("the end time is {end} s")),
            "{stderr}"
        );
    }
    assert_eq!(std::fs::read(out.join("timeseries.csv")).unwrap(), series);
    assert!(out.join("particles_00003.vtk").exists());
    ok(&magbed(&[
        "run",
        "--restart",
        &text(&first),
        "--end-time",
        "0.02",
    ]));
    assert!(!out.join("particles_00003.vtk").exists());
    assert!(!out.join("probe_00003.csv").exists());
    let index: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("particles.vtk.series")).unwrap()).unwrap();
    let names: Vec<&str> = index["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f["name"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        [
            "particles_00000.vtk",
            "particles_00001.vtk",
            "particles_00002.vtk"
        ]
    );
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn sigint_names_the_checkpoint_and_the_restart_command_and_writes_the_radial_map() {
    // The default case's 3000 beads (a bed deep enough for the radial map, App. E) with 10
    // particle steps per fluid step, so a step takes about a second in a debug build; the
    // signal is sent once the first frame is written (the handler is in place by then).
    let work = dir("sigint");
    let mut case = Case::default_case();
    case.control.dt_ratio = 10;
    case.control.end_time = 1.0;
    case.output.frame_rate = 0.0;
    let file = work.join("deep.toml");
    std::fs::write(&file, toml::to_string(&case).unwrap()).unwrap();
    let out = work.join("out");
    let mut child = Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(["run", &text(&file), "--out", &text(&out)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let started = Instant::now();
    while !out.join("particles.vtk.series").exists() {
        assert!(started.elapsed() < Duration::from_secs(300), "no frame");
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(Duration::from_millis(20));
    }
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let done = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&done.stderr);
    assert_eq!(done.status.code(), Some(128 + 2), "{stderr}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "interrupted");
    let checkpoint = summary["final_checkpoint"].as_str().unwrap();
    assert!(Path::new(checkpoint).is_file());
    assert!(
        stderr.contains(&format!(
            "continue with: magbed run --restart {checkpoint}\n"
        )),
        "{stderr}"
    );
    assert!(
        out.join("radial_map.csv").is_file(),
        "the radial map so far"
    );
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn a_file_that_cannot_be_written_is_named_and_nothing_half_written_is_left() {
    // A directory where the second particle frame goes: writing it fails (the temporary
    // file cannot be renamed over a directory, for any user, root included) after the first
    // checkpoint (t = 0.01 s). The run must name the file and the OS's reason as an output
    // error, remove its temporary file, keep the checkpoint, write the failed summary, and
    // claim nothing it did not save.
    let work = dir("unwritable");
    let case = small_case(&work, 0.03, 100.0);
    let out = work.join("out");
    std::fs::create_dir_all(out.join("particles_00001.vtk")).unwrap();
    std::fs::write(out.join("particles_00001.vtk/in_the_way"), b"").unwrap();
    let failed = magbed(&[
        "run",
        &text(&case),
        "--out",
        &text(&out),
        "--checkpoint-every",
        "0.01",
    ]);
    let stderr = String::from_utf8_lossy(&failed.stderr);
    assert_eq!(failed.status.code(), Some(1), "{stderr}");
    let frame = out.join("particles_00001.vtk");
    assert!(
        stderr.contains(&format!("output: {}: cannot write: ", frame.display()))
            && stderr.contains("os error"),
        "{stderr}"
    );
    assert!(!stderr.contains("setup:"), "{stderr}");
    assert!(!stderr.contains("explicit drag"), "{stderr}");
    assert_eq!(temporaries(&out), Vec::<PathBuf>::new());
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "failed");
    let checkpoint = summary["final_checkpoint"].as_str().unwrap();
    magbed::run::Checkpoint::read(Path::new(checkpoint)).expect("a complete checkpoint");
    assert!(
        stderr.contains(&format!("continue with: magbed run --restart {checkpoint}")),
        "{stderr}"
    );
    assert!(
        stderr.contains(&format!(
            "written: {} (status failed)",
            out.join("summary.json").display()
        )),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&work);
}
