//! Sweeps (`magbed sweep plan|job|status|report`, docs/SWEEP.md):
//!
//! - every spec under `fixtures/sweep/good/` plans, and every case it writes passes the
//!   checks of `magbed check`; every spec under `fixtures/sweep/bad/` is refused with the
//!   error its first line states (naming the file, and for a value its line and key);
//! - the campaign spec's arithmetic: 104 runs of Table 5.1 on the reduced section, about
//!   10 CPU hours at the measured particle-steps per second;
//! - block averaging finds the error of a correlated series that the naive one misses;
//! - a CI-size campaign, end to end as a batch engine runs it: plan, the settle line and
//!   the job lines run by `sh -c`, one job interrupted by SIGTERM and resumed from its
//!   checkpoint, `status`, a job line run again doing nothing, `report`, and the trends of
//!   the thesis's Ch. 5.3 (see [`a_ci_size_campaign_runs_resumes_and_shows_the_trends`]).

use std::path::{Path, PathBuf};
use std::process::Command;

use magbed::sweep::{job, plan, report, spec};

const BIN: &str = env!("CARGO_BIN_EXE_magbed");

fn fixture(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(path)
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("magbed-sweep-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn files(dir: &str) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(fixture(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    found.sort();
    found
}

#[test]
fn good_specs_plan_and_their_cases_pass_the_case_checks() {
    let specs = files("fixtures/sweep/good");
    assert!(specs.len() >= 3, "{specs:?}");
    for path in specs {
        let resolved =
            spec::read_spec_file(&path).unwrap_or_else(|e| panic!("{}: {e:?}", path.display()));
        let p = plan::plan(&resolved).unwrap();
        assert!(!p.jobs.is_empty() && !p.beds.is_empty());
        let out = temp(&format!(
            "good-{}",
            path.file_stem().unwrap().to_string_lossy()
        ));
        let written = plan::write(&p, &out, Path::new(BIN)).unwrap();
        // Every job's case reads with every check of `magbed check`, and is the plan's.
        for j in &p.jobs {
            let case_file = out.join(&j.name).join("case.toml");
            let text = std::fs::read_to_string(&case_file).unwrap();
            let case = magbed::case::check::check_toml(&text, &j.name)
                .unwrap_or_else(|e| panic!("{}: {e:?}", case_file.display()));
            assert_eq!(case, j.case);
        }
        let jobs = std::fs::read_to_string(out.join("jobs.txt")).unwrap();
        assert_eq!(jobs.lines().count(), p.jobs.len());
        let settle = std::fs::read_to_string(out.join("settle_jobs.txt")).unwrap();
        assert_eq!(settle.lines().count(), p.beds.len());
        assert!(written.plan_md.contains("CPU h"));
        // Planned again into the same folder: nothing differs, nothing is refused.
        plan::write(&p, &out, Path::new(BIN)).unwrap();
        let _ = std::fs::remove_dir_all(&out);
    }
}

/// The expected error of a bad spec: its first line after `# expect:`.
fn expected_error(text: &str) -> String {
    let first = text.lines().next().unwrap_or("");
    first
        .trim_start_matches('#')
        .trim()
        .strip_prefix("expect:")
        .unwrap_or_else(|| panic!("bad spec lacks an 'expect:' first line: {first}"))
        .trim()
        .to_string()
}

#[test]
fn bad_specs_are_refused_with_their_stated_error() {
    let specs = files("fixtures/sweep/bad");
    assert!(specs.len() >= 10, "{specs:?}");
    for path in specs {
        let text = std::fs::read_to_string(&path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let errors = spec::read_spec(&text, &name, &fixture("fixtures/sweep/bad"))
            .expect_err(&format!("{name} must be refused"));
        let messages: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
        let expected = expected_error(&text);
        assert!(
            messages.iter().any(|m| m.contains(&expected)),
            "{name}: got {messages:#?}, expected one to contain «{expected}»"
        );
        for m in &messages {
            assert!(
                m.contains(&name),
                "{name}: the error must name the file: {m}"
            );
        }
    }
    // Through the command line: the error is printed and nothing is planned.
    let out = temp("bad-cli");
    let run = Command::new(BIN)
        .args(["sweep", "plan"])
        .arg(fixture("fixtures/sweep/bad/window_longer_than_run.toml"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!run.status.success());
    let err = String::from_utf8_lossy(&run.stderr);
    assert!(
        err.contains("window_longer_than_run.toml:3: window = 10 is not allowed"),
        "{err}"
    );
    assert!(!out.join("jobs.txt").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_campaign_spec_is_104_runs_in_about_ten_cpu_hours() {
    let resolved = spec::read_spec_file(&fixture("fixtures/sweep/good/campaign.toml")).unwrap();
    let p = plan::plan(&resolved).unwrap();
    let group = |name: &str| p.groups.iter().find(|g| g.section == name).unwrap().clone();
    let campaign = group("reduced");
    // 8 conditions without a field once, 48 with one twice.
    assert_eq!(campaign.runs, 8 + 2 * 48);
    // The thesis's beads per unit area on 0.04 × 0.02 m².
    assert_eq!(campaign.beads, 7800);
    assert_eq!(campaign.particle_steps, 7800.0 * 40_000.0);
    // 104 × 3.12e8 / 0.93e6 s = 9.69 h: "about 10 CPU hours" read as 8–11 h.
    let hours = campaign.cpu_s / 3600.0;
    assert!((8.0..=11.0).contains(&hours), "{hours} CPU h");
    // Two extra seeds at three conditions (8LPM 0A once, the two 60A ones twice each).
    assert_eq!(group("reduced, extra seeds").runs, 2 * (1 + 2 + 2));
    // The four full-section runs of the issue by the sample's explicit coupling, and two of
    // them again with the fluid's side of the drag implicit, each with its reduced
    // counterpart by that exchange.
    let full = group("full");
    assert_eq!((full.runs, full.beads), (6, 48_750));
    assert_eq!(group("reduced, another drag exchange").runs, 2);
    assert_eq!(p.beds.len(), 4);
    let by = |name: &str| p.jobs.iter().find(|j| j.name == name).unwrap();
    for name in [
        "reduced_8LPM_0A_on_implicit_fluid",
        "reduced_14LPM_60A_off_implicit_fluid",
        "full_8LPM_0A_on_implicit_fluid",
        "full_14LPM_60A_off_implicit_fluid",
    ] {
        let m = &by(name).case.method;
        assert!(m.implicit_drag && !m.implicit_drag_particles, "{name}");
        assert!(
            by(name)
                .case
                .name
                .ends_with(", drag exchange implicit-fluid"),
            "{name}"
        );
    }
    // The others keep the sample's explicit exchange and their names.
    for name in [
        "reduced_8LPM_0A_on",
        "full_8LPM_0A_on",
        "full_14LPM_60A_off",
    ] {
        assert!(!by(name).case.method.implicit_drag, "{name}");
    }
    assert_eq!(p.jobs.len(), 104 + 10 + 2 + 6);
    // The column: the thesis's 0.45 m (90 cells of 5 mm) except at 14 LPM, whose loosest
    // bed (0A, ε 0.824 measured) is 7800 · π (2.63 mm)³/6 / (0.04 · 0.02 m²) = 0.09287 m of
    // solid, 0.5277 m high, and needs 0.6208 m to fill at most 85 % of its column: 125
    // cells, 0.625 m. By hand, the tallest bed below 14 LPM is 10LPM 5A (ε 0.755): 0.3791 m,
    // 0.4460 m at 85 %, which the 0.45 m column holds.
    for j in &p.jobs {
        let (height, cells) = if j.condition.flow_lpm == 14 {
            (0.625, 125)
        } else {
            (0.45, 90)
        };
        assert_eq!(
            (j.case.column.height, j.case.column.cells[1]),
            (height, cells),
            "{}",
            j.name
        );
    }
    // The settled beds are poured in the thesis's column (the first job of each bed).
    for b in &p.beds {
        assert_eq!(b.case.column.height, 0.45, "{}", b.name);
    }
}

#[test]
fn max_fill_raises_the_column_only_where_a_measured_bed_would_not_fit() {
    // Without the limit (max_fill 1) a bed may fill its whole column: 14 LPM's 0.5277 m
    // needs 106 cells (0.53 m). A limit of 0.5 raises 10 LPM too (0.3791 m / 0.5 = 0.758 m:
    // 152 cells) and leaves 4 LPM (ε ≤ 0.53, 0.1976 m / 0.5 = 0.395 m) in the 0.45 m one.
    let height = |fill: f64, flow: u32| {
        let text = format!("[section]\nmax_fill = {fill}\n");
        let r = spec::read_spec(&text, "spec.toml", Path::new(".")).unwrap();
        plan::column_height(&r, flow, [0.04, 0.02], 7800)
    };
    assert!((height(1.0, 14) - 0.53).abs() < 1e-12);
    assert!((height(0.5, 10) - 0.76).abs() < 1e-12);
    assert_eq!(height(0.5, 4), 0.45);
    // A flow rate Table 5.1 does not hold keeps the spec's column.
    assert_eq!(height(0.5, 3), 0.45);
}

#[test]
fn block_averaging_sees_the_correlation_that_the_naive_error_misses() {
    // 8 plateaus of 16 rows alternating between +1 and −1: the naive standard error of
    // 128 rows is 1/√128 · sd ≈ 0.089, but the series holds only 8 independent values, so
    // the mean is uncertain by sd/√8 ≈ 0.378 (sd of ±1 over 8 blocks: √(8/7)).
    let series: Vec<f64> = (0..128)
        .map(|k| if (k / 16) % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let m = report::window_mean(&series).unwrap();
    assert_eq!(m.mean, 0.0);
    let expected = (8.0f64 / 7.0).sqrt() / 8.0f64.sqrt();
    assert!((m.se.unwrap() - expected).abs() < 1e-12, "{m:?}");
    // Uncorrelated ±1 alternating row by row: the block means of 2 or more rows are 0, and
    // the largest error is the row-by-row one, sd/√n.
    let alternating: Vec<f64> = (0..64)
        .map(|k| if k % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let m = report::window_mean(&alternating).unwrap();
    let naive = (64.0f64 / 63.0).sqrt() / 8.0;
    assert!((m.se.unwrap() - naive).abs() < 1e-12, "{m:?}");
    // Fewer rows than blocks: no standard error, never a NaN.
    assert_eq!(report::window_mean(&[1.0, 2.0]).unwrap().se, None);
}

#[test]
fn a_jobs_state_is_read_from_its_folder() {
    // The files a run leaves, written by hand into a planned job's folder, in the order a
    // run writes them: each state and what `magbed sweep job` does with it.
    let resolved = spec::read_spec_file(&fixture("fixtures/sweep/good/ci.toml")).unwrap();
    let p = plan::plan(&resolved).unwrap();
    let dir = temp("states");
    plan::write(&p, &dir, Path::new(BIN)).unwrap();
    let folder = dir.join(&p.jobs[0].name);
    let pause = || std::thread::sleep(std::time::Duration::from_millis(20));
    let st = job::status(&folder).unwrap();
    assert_eq!(st.state, job::State::NotStarted);
    assert_eq!(job::next_action(&st, false), job::Action::Fresh);
    // A series and no summary: running (or killed outright); no checkpoint, so afresh.
    std::fs::write(
        folder.join("timeseries.csv"),
        "time_s,bed_height_m\n0.01,0.01\n0.02,0.01\n",
    )
    .unwrap();
    let st = job::status(&folder).unwrap();
    assert_eq!(
        (st.state.clone(), st.time),
        (job::State::Running, Some(0.02))
    );
    assert_eq!(job::next_action(&st, false), job::Action::Fresh);
    // A checkpoint, then the summary of an interrupt: interrupted, resumed from it.
    std::fs::create_dir_all(folder.join("checkpoints")).unwrap();
    let ck = folder.join("checkpoints").join("checkpoint_00000002.mbck");
    std::fs::write(&ck, b"").unwrap();
    pause();
    std::fs::write(
        folder.join("summary.json"),
        r#"{"status": "interrupted", "time": 0.02}"#,
    )
    .unwrap();
    let st = job::status(&folder).unwrap();
    assert_eq!(st.state, job::State::Interrupted);
    assert_eq!(
        job::next_action(&st, false),
        job::Action::Resume(ck.clone())
    );
    // The resumed run appends to the series: running again.
    pause();
    std::fs::write(folder.join("timeseries.csv"), "time_s\n0.01\n0.02\n0.03\n").unwrap();
    assert_eq!(job::status(&folder).unwrap().state, job::State::Running);
    // A failure: told, not repeated, unless retried from the last good state.
    pause();
    std::fs::write(
        folder.join("summary.json"),
        r#"{"status": "failed", "time": 0.03, "error": "particle 7 left the column"}"#,
    )
    .unwrap();
    let st = job::status(&folder).unwrap();
    assert_eq!(
        st.state,
        job::State::Failed {
            error: "particle 7 left the column".into()
        }
    );
    assert_eq!(
        job::next_action(&st, false),
        job::Action::Failed("particle 7 left the column".into())
    );
    assert_eq!(job::next_action(&st, true), job::Action::Resume(ck));
    // Completed: nothing to do.
    pause();
    std::fs::write(
        folder.join("summary.json"),
        r#"{"status": "completed", "time": 0.6}"#,
    )
    .unwrap();
    let st = job::status(&folder).unwrap();
    assert_eq!(st.state, job::State::Completed);
    assert_eq!(job::next_action(&st, false), job::Action::Done(0.6));
    // A summary that is not one is an error naming the file.
    std::fs::write(folder.join("summary.json"), "{").unwrap();
    let err = job::status(&folder).unwrap_err().to_string();
    assert!(
        err.contains("summary.json") && err.contains("JSON"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Runs a job line as a shell would; returns (success, stderr).
fn sh(line: &str) -> (bool, String) {
    let out = Command::new("sh").arg("-c").arg(line).output().unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

/// `sh validation/campaign.sh one DIR/JOB` (a job to its end, then on by STEP s while its
/// bed drifts by more than DRIFT) with RUNS = `dir`, whose `bin/magbed` the campaign's
/// binary is, and `env` (DRIFT, STEP, MAX_TIME); returns (success, stderr).
fn campaign_one(dir: &Path, job: &str, env: &[(&str, &str)]) -> (bool, String) {
    let out = Command::new("sh")
        .arg(fixture("validation/campaign.sh"))
        .arg("one")
        .arg(dir.join(job))
        .env("RUNS", dir)
        .envs(env.iter().copied())
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

/// Asserts that the time series in `folder` has `rows` rows at strictly rising times: every
/// fluid step once (a restart cuts the series back to its checkpoint before going on).
fn assert_every_step_once(folder: &Path, rows: usize) {
    let series = std::fs::read_to_string(folder.join("timeseries.csv")).unwrap();
    let times: Vec<f64> = series
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert!(
        times.windows(2).all(|w| w[1] > w[0]),
        "{}",
        folder.display()
    );
    assert_eq!(times.len(), rows, "{}", folder.display());
}

fn line_of<'a>(lines: &'a [String], job: &str) -> &'a str {
    lines
        .iter()
        .find(|l| l.contains(&format!("/{job} ")))
        .unwrap_or_else(|| panic!("no line for {job}"))
}

/// Starts `line` as a shell would, waits until its job has written a checkpoint, and sends
/// SIGTERM to the shell's process (as a batch engine stopping a job does): the line's
/// `exec` made that process the run, which checkpoints and exits with 128 + 15.
fn interrupt_after_first_checkpoint(line: &str, folder: &Path) -> String {
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(line)
        .stderr(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let started = std::time::Instant::now();
    while job::status(folder).unwrap().checkpoint.is_none() {
        assert!(
            started.elapsed().as_secs() < 300,
            "no checkpoint within 300 s"
        );
        assert!(child.try_wait().unwrap().is_none(), "the job ended early");
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let killed = Command::new("kill")
        .args(["-TERM", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(killed.success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(143), "{out:?}");
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// The CI-size campaign (the spec `fixtures/sweep/good/ci.toml`: 8LPM 0A, and 8LPM 60A
/// with and without the correction, 300 beads on 0.02 × 0.02 m, SIM_TIME s each), end to
/// end. It asserts:
///
/// - the settle line and the job lines run by `sh -c` complete; `status` says so;
/// - a job stopped by SIGTERM after its first checkpoint is `interrupted`, and its line run
///   again resumes from the checkpoint and completes;
/// - a completed job's line run again does nothing (says `done`, leaves its summary as it
///   was);
/// - at 60 A the bed is higher without the correction than with it (the drag without
///   Eq. 5.2-4 lifts the chained bed more; the steady-bed model: ε 0.690 against 0.621);
/// - the no-field bed's voidage from the height within NO_FIELD_TOLERANCE of the
///   steady-bed model's 0.690 (see there).
#[test]
fn a_ci_size_campaign_runs_resumes_and_shows_the_trends() {
    let dir = temp("ci");
    let planned = Command::new(BIN)
        .args(["sweep", "plan"])
        .arg(fixture("fixtures/sweep/good/ci.toml"))
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(planned.status.success(), "{planned:?}");
    let printed = String::from_utf8_lossy(&planned.stdout);
    assert!(
        printed.contains("| reduced | 0.02 × 0.02 | 3 | 200 |"),
        "{printed}"
    );
    let settle = std::fs::read_to_string(dir.join("settle_jobs.txt")).unwrap();
    for line in settle.lines() {
        let (ok, err) = sh(line);
        assert!(ok, "{line}: {err}");
    }
    let lines: Vec<String> = std::fs::read_to_string(dir.join("jobs.txt"))
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(lines.len(), 3);
    let (plain, on, off) = (
        "reduced_8LPM_0A_on",
        "reduced_8LPM_60A_on",
        "reduced_8LPM_60A_off",
    );
    // Two at a time, as `parallel -j 2` would: the no-field job then the uncorrected one
    // on one side, the corrected one interrupted and resumed on the other. The uncorrected
    // one runs as the campaign runs a job (`campaign.sh one`, from no output at all), with a
    // drift bound of 100 % that no bed exceeds: its line only.
    std::fs::create_dir_all(dir.join("bin")).unwrap();
    std::os::unix::fs::symlink(BIN, dir.join("bin/magbed")).unwrap();
    let first = {
        let a = line_of(&lines, plain).to_string();
        let runs = dir.clone();
        std::thread::spawn(move || [sh(&a), campaign_one(&runs, off, &[("DRIFT", "1")])])
    };
    let stopped = interrupt_after_first_checkpoint(line_of(&lines, on), &dir.join(on));
    assert!(stopped.contains("starting afresh"), "{stopped}");
    let st = job::status(&dir.join(on)).unwrap();
    assert_eq!(st.state, job::State::Interrupted, "{stopped}");
    let reached = st.time.unwrap();
    let (ok, resumed) = sh(line_of(&lines, on));
    assert!(ok, "{resumed}");
    // The same case run by hand, uninterrupted, into a folder of its own: the job's
    // interrupted and resumed run writes the same series and the same final bed, byte for
    // byte.
    let by_hand = dir.join("by_hand");
    let hand = Command::new(BIN)
        .arg("run")
        .arg(dir.join(on).join("case.toml"))
        .arg("--out")
        .arg(&by_hand)
        .output()
        .unwrap();
    assert!(hand.status.success(), "{hand:?}");
    for name in ["timeseries.csv", "final_bed.txt"] {
        assert!(
            std::fs::read(dir.join(on).join(name)).unwrap()
                == std::fs::read(by_hand.join(name)).unwrap(),
            "{name}: the resumed job and the run by hand differ"
        );
    }
    assert!(
        resumed.contains("interrupted at t = ") && resumed.contains("resuming from"),
        "{resumed}"
    );
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join(on).join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed");
    assert!(summary["restarted_from"].is_string(), "{summary}");
    assert!(reached < summary["time"].as_f64().unwrap());
    for (ok, err) in first.join().unwrap() {
        assert!(ok, "{err}");
    }
    // Every fluid step once in the resumed series: the restart cut it back to its
    // checkpoint.
    assert_every_step_once(&dir.join(on), (SIM_TIME / 0.01).round() as usize);

    let status = Command::new(BIN)
        .args(["sweep", "status"])
        .arg(&dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&status.stdout);
    assert!(
        text.contains("3 jobs: 3 completed, 0 running, 0 interrupted, 0 failed, 0 not started"),
        "{text}"
    );

    // A completed job's line again: nothing run, nothing rewritten.
    let before = std::fs::read(dir.join(plain).join("summary.json")).unwrap();
    let (ok, again) = sh(line_of(&lines, plain));
    assert!(ok && again.contains("done (completed at t = "), "{again}");
    assert_eq!(
        std::fs::read(dir.join(plain).join("summary.json")).unwrap(),
        before
    );

    let reported = Command::new(BIN)
        .args(["sweep", "report"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(reported.status.success(), "{reported:?}");
    let r = report::report(&dir).unwrap();
    let row = |job: &str| r.rows.iter().find(|x| x.job == job).unwrap().clone();
    let eps = |job: &str| row(job).voidage_height.unwrap().mean;
    let height = |job: &str| row(job).bed_height.unwrap().mean;
    eprintln!(
        "CI campaign: ε from height 0A {:.4}, 60A on {:.4}, 60A off {:.4}; heights {:.4} {:.4} {:.4} m; model 0A {:.4}",
        eps(plain),
        eps(on),
        eps(off),
        height(plain),
        height(on),
        height(off),
        row(plain).voidage_model.unwrap()
    );
    assert!(
        height(off) > height(on),
        "at 60 A the bed without the correction ({} m) must stand higher than with it ({} m)",
        height(off),
        height(on)
    );
    // The no-field bed expanded from its settled start…
    let start: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join(plain).join("summary.json")).unwrap())
            .unwrap();
    let settled = start["start_voidage_from_height"].as_f64().unwrap();
    assert!(
        eps(plain) > settled + 0.05,
        "the no-field bed (ε {}) has not expanded from its settled start (ε {settled})",
        eps(plain)
    );
    // …its probe read the bed (the window lies inside it)…
    assert!(row(plain).voidage_probe.is_some());
    // …and lies within the stated distance of the steady-bed model.
    let model = row(plain).voidage_model.unwrap();
    assert!(
        (eps(plain) - model).abs() <= NO_FIELD_TOLERANCE,
        "no-field ε {} against the steady-bed model's {model}: more than {NO_FIELD_TOLERANCE} apart",
        eps(plain)
    );
    for name in [
        "report.csv",
        "report.md",
        "parity.png",
        "height_error_corrected.png",
        "height_error_uncorrected.png",
    ] {
        let path = dir.join("report").join(name);
        assert!(
            std::fs::metadata(&path).is_ok_and(|m| m.len() > 0),
            "{}",
            path.display()
        );
    }
    let csv = std::fs::read_to_string(dir.join("report/report.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");

    // The campaign's extension: with a drift bound of 0 every bed still drifts, so `one`
    // carries the completed corrected job on from its last checkpoint by STEP = 0.2 s at a
    // time up to MAX_TIME = 0.8 s (0.6 → 0.8; 1.0 would pass it), every fluid
    // step once in its series.
    let (ok, err) = campaign_one(
        &dir,
        on,
        &[("DRIFT", "0"), ("STEP", "0.2"), ("MAX_TIME", "0.8")],
    );
    assert!(ok, "{err}");
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join(on).join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["status"], "completed", "{err}");
    assert!(
        (summary["time"].as_f64().unwrap() - 0.8).abs() < 1e-9,
        "{summary}"
    );
    assert_every_step_once(&dir.join(on), 80);
    let _ = std::fs::remove_dir_all(&dir);
}

/// Simulated seconds of each CI run (the spec's `end_time`).
const SIM_TIME: f64 = 0.6;

/// How far the CI campaign's no-field bed may lie from the steady-bed model's voidage.
/// Measured: ε from the height 0.605 over the window against the model's 0.690 (0.085
/// below it; 0.563 when the beads read the fluid through the no-slip mirror, R-14). The
/// model is a uniform bed without walls; the CI bed is 7.6 diameters wide and about 4 high
/// (12 mm), the 95 % height of so few beads reads below their voidage by its definition
/// (centres, 95 %), and at 0.6 s the bed still expands. 0.12 admits that with a margin for
/// the bed's chaos, and still fails a bed that did not fluidize (its settled start, ε 0.457,
/// is 0.23 away), one the floor carries as the mirror's did, or one blown apart (ε above
/// 0.81); the reduced and full sections of the campaign are where the model is tested.
const NO_FIELD_TOLERANCE: f64 = 0.12;

/// A report row of `case` with only the figures the headline reads: the height ratios from
/// the 95 % height and the interior, and the drift.
fn headline_row(
    case: &str,
    correction: bool,
    ratios: (f64, f64),
    drift: f64,
) -> magbed::sweep::report::Row {
    magbed::sweep::report::Row {
        job: format!("reduced_{case}_{correction}"),
        case: case.into(),
        section: "reduced".into(),
        correction,
        seed: 2005,
        drag: magbed::sweep::spec::DragExchange::Explicit,
        flow_lpm: 8,
        u0: 0.027,
        b0: 0.0,
        chain_strength: 0.0,
        status: "completed".into(),
        partial: false,
        simulated_s: 8.0,
        window: [6.0, 8.0],
        voidage_measured: 0.68,
        voidage_model: None,
        voidage_height: None,
        voidage_interior: None,
        voidage_probe: None,
        weight_carried: None,
        bed_height: None,
        height_drift: Some(drift),
        height_ratio: Some(ratios.0),
        height_ratio_se: None,
        height_ratio_model: None,
        height_ratio_interior: Some(ratios.1),
    }
}

#[test]
fn the_headline_counts_the_interiors_agreement_and_the_runs_that_hold_still() {
    // Four corrected runs, by hand: A within 10 % by both estimators and still (drift
    // 0.5 %); B within by the interior only (0.95) and still (−1 %: the bound counts);
    // C within by the interior (1.09) but drifting (+3 %); D outside by both (0.85), still.
    // Two uncorrected runs: E +20 % by the interior, +12 % by the height; F +15 %, +18 %.
    let rows = vec![
        headline_row("A", true, (0.97, 1.01), 0.005),
        headline_row("B", true, (0.88, 0.95), -0.01),
        headline_row("C", true, (0.85, 1.09), 0.03),
        headline_row("D", true, (0.80, 0.85), 0.0),
        headline_row("E", false, (1.12, 1.20), 0.0),
        headline_row("F", false, (1.18, 1.15), 0.0),
    ];
    let h = report::headline(&rows, "reduced");
    assert_eq!((h.corrected, h.corrected_within), (4, 1));
    assert_eq!(h.interior_corrected_within, 3);
    assert_eq!(
        (h.steady_corrected, h.steady_interior_corrected_within),
        (3, 2)
    );
    let (v, c) = h.interior_largest_over_expansion.unwrap();
    assert!((v - 0.20).abs() < 1e-12 && c == "E");
    let (v, c) = h.largest_over_expansion.unwrap();
    assert!((v - 0.18).abs() < 1e-12 && c == "F");
    let md = report::markdown(&report::Report {
        rows,
        missing: vec![],
    });
    assert!(
        md.contains("3 of 4 completed conditions within 10 % of the measured bed height from the interior's voidage")
            && md.contains("2 of the 3 that hold still")
            && md.contains("from the 95 % height 1;")
            && md.contains("the largest over-expansion from the interior's voidage +20.0 % at E (from the 95 % height +18.0 % at F)"),
        "{md}"
    );
}

#[test]
fn the_trend_table_puts_each_condition_under_its_flow_rate_and_current() {
    // By hand: 8 LPM at 0 A (with the correction only, as Table 5.1 has no uncorrected
    // no-field run) and at 60 A both ways, one of them drifting; 10 LPM at 60 A with the
    // correction only.
    let at = |case: &str, flow: u32, correction: bool, interior: f64, drift: f64| {
        let mut r = headline_row(case, correction, (1.0, interior), drift);
        r.flow_lpm = flow;
        r
    };
    let rows = vec![
        at("8LPM 0A", 8, true, 0.96, 0.0),
        at("8LPM 60A", 8, true, 0.981, 0.002),
        at("8LPM 60A", 8, false, 1.149, 0.02),
        at("10LPM 60A", 10, true, 1.004, 0.0),
    ];
    let t = report::trend_table(&rows, "reduced");
    assert!(t.contains("| flow | 0 A | 60 A |"), "{t}");
    assert!(t.contains("| 8 LPM | 0.96 | 0.98 / 1.15* |"), "{t}");
    assert!(t.contains("| 10 LPM | – | 1.00 |"), "{t}");
    assert_eq!(report::trend_table(&rows, "full"), "");
}

#[test]
fn the_full_section_is_set_beside_the_reduced_runs_of_its_condition() {
    // By hand: the reduced section ran 8LPM 60A with the correction at three seeds, interior
    // ε 0.62, 0.63, 0.64 (sample sd 0.0100); the full section at the first seed reads 0.65
    // (+0.0300 on the reduced run of the same seed); 14LPM 60A without the correction ran
    // on the full section only (no counterpart: dashes); a full run not at its end is left out.
    let at = |section: &str, case: &str, seed: u64, interior: f64| {
        let mut r = headline_row(case, true, (1.0, 1.0), 0.0);
        r.section = section.into();
        r.seed = seed;
        r.voidage_interior = Some(report::Mean {
            mean: interior,
            se: Some(0.0008),
            n: 40,
        });
        r
    };
    let mut partial = at("full", "8LPM 0A", 2005, 0.7);
    partial.partial = true;
    let mut lone = at("full", "14LPM 60A", 2005, 0.75);
    lone.correction = false;
    let rows = vec![
        at("reduced", "8LPM 60A", 2005, 0.62),
        at("reduced", "8LPM 60A", 2006, 0.63),
        at("reduced", "8LPM 60A", 2007, 0.64),
        at("full", "8LPM 60A", 2005, 0.65),
        lone,
        partial,
    ];
    let t = report::section_table(&rows);
    assert!(
        t.contains(
            "| full | 8LPM 60A | true | explicit | 0.6500 ± 0.0008 | 0.6200 ± 0.0008 | +0.0300 | 0.0100 |"
        ),
        "{t}"
    );
    assert!(
        t.contains("| full | 14LPM 60A | false | explicit | 0.7500 ± 0.0008 | – | – | – |"),
        "{t}"
    );
    assert!(!t.contains("8LPM 0A"), "{t}");
    assert_eq!(report::section_table(&rows[..3]), "");
    let md = report::markdown(&report::Report {
        rows,
        missing: vec![],
    });
    assert!(md.contains("## What the reduced section moves"), "{md}");
}

#[test]
fn a_run_by_another_drag_exchange_is_compared_with_its_own_kind_only() {
    use magbed::sweep::spec::DragExchange;
    // By hand: the reduced section ran 8LPM 0A explicitly at three seeds (interior ε 0.680,
    // 0.681, 0.682: sample sd 0.0010) and once with the fluid's side implicit (0.690, height
    // ratio 1.30); the full section ran it with the fluid's side implicit (0.700). 8LPM 60A
    // ran on the reduced section with the fluid's side implicit only (ratio 1.30: the first
    // and only run of its condition, which a rule by order alone would count). The full run
    // is set beside the implicit reduced one (+0.0100), the seeds' sd is the explicit seeds'
    // and says so, and the headline, the trend and the seeds' table leave the reduced runs
    // by the other exchange out (the campaign's is the first reduced run's, explicit).
    let at = |section: &str, seed: u64, drag: DragExchange, interior: f64, ratio: f64| {
        let mut r = headline_row("8LPM 0A", true, (ratio, ratio), 0.0);
        r.section = section.into();
        r.seed = seed;
        r.drag = drag;
        r.voidage_interior = Some(report::Mean {
            mean: interior,
            se: Some(0.0005),
            n: 40,
        });
        r
    };
    let e = DragExchange::Explicit;
    let f = DragExchange::ImplicitFluid;
    let mut rows = vec![
        at("reduced", 2005, e, 0.680, 1.00),
        at("reduced", 2005, f, 0.690, 1.30),
        at("reduced", 2006, e, 0.681, 1.00),
        at("reduced", 2007, e, 0.682, 1.00),
        at("full", 2005, f, 0.700, 1.00),
    ];
    let mut only = at("reduced", 2005, f, 0.690, 1.30);
    only.case = "8LPM 60A".into();
    rows.push(only);
    let t = report::section_table(&rows);
    assert!(
        t.contains("| full | 8LPM 0A | true | implicit-fluid | 0.7000 ± 0.0005 | 0.6900 ± 0.0005 | +0.0100 | 0.0010 (explicit) |"),
        "{t}"
    );
    let h = report::headline(&rows, "reduced");
    assert_eq!((h.corrected, h.interior_corrected_within), (1, 1));
    let trend = report::trend_table(&rows, "reduced");
    assert!(trend.contains("| 8 LPM | 1.00 |"), "{trend}");
    let md = report::markdown(&report::Report {
        rows,
        missing: vec![],
    });
    assert!(
        md.contains("| reduced | 8LPM 0A | true | 3 | 0.6800, 0.6810, 0.6820 | 0.0010 |"),
        "{md}"
    );
}
