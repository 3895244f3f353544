//! The `magbed` command line.

use std::io::{BufRead, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};
use magbed::bed::conditions::{self, Prediction};
use magbed::bed::experiment;
use magbed::bed::steady::{self, BedProperties, Correction};
use magbed::fluid_forces::drag::DragCorrection;
use magbed::properties::{Fluid, Particle};
use serde_json::json;

/// magbed: a verification-first CFD-DPM reference for liquid-solid magnetofluidized beds.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the coupled CFD-DPM simulation: the embedded default case (a reduced 8 LPM / 60 A
    /// bed), a TOML case, or Particle-X input (--particlex, --timeline).
    Run(RunArgs),
    /// Pour the case's beads at random into the liquid at rest and let them settle (the
    /// case's own coupled model with the inlet closed); write the settled bed as a bed file
    /// (x y z vx vy vz) for method.initial_positions = { kind = "file" }, or as Particle-X's
    /// INPUTPARTLOC.TXT beside its input.
    Settle(SettleArgs),
    /// The steady-bed model: the 56 conditions of Table 5.1, or one condition (--u0, --b0).
    Bed(BedArgs),
    /// The regressions of Tables 5.2–5.4 (Eqs. 5.2-1, 5.2-2, 5.2-3) from Table 5.1.
    Regress {
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Check a case without running it: read a TOML case (or Particle-X input with
    /// --particlex and an optional --timeline), print it as TOML with its warnings.
    Check {
        /// The case file (TOML, or Particle-X input with --particlex).
        file: PathBuf,
        /// Read FILE as Particle-X's INI-style input (App. B.4).
        #[arg(long)]
        particlex: bool,
        /// A Particle-X timeline file (App. B.5), with --particlex.
        #[arg(long, requires = "particlex")]
        timeline: Option<PathBuf>,
    },
    /// Draw a run's pictures into RUN_DIR/plots/ (done at the end of every run): bed height,
    /// voidage from the height and from the probe, pressure drop against time; the probe's
    /// profile at the last frame; the radial map (App. E). Or, given a CSV file and --x and
    /// --y, one column against another as a PNG (rows with an empty cell left out).
    Plot {
        /// The run folder (holding timeseries.csv), or a CSV file with --x and --y.
        run_dir: PathBuf,
        /// The CSV column along x.
        #[arg(long, value_name = "COLUMN", requires = "y")]
        x: Option<String>,
        /// The CSV column along y.
        #[arg(long, value_name = "COLUMN", requires = "x")]
        y: Option<String>,
        /// A CSV column of y's error bars (± the value).
        #[arg(long, value_name = "COLUMN", requires = "x")]
        err: Option<String>,
        /// The caption (default: the file's name).
        #[arg(long, requires = "x")]
        title: Option<String>,
        /// The PNG to write (default: beside the CSV, <its name>_<y column>.png).
        #[arg(long, value_name = "PNG", requires = "x")]
        out: Option<PathBuf>,
    },
    /// App. E's radial distribution map of a run's checkpoints (each one frame, all of one
    /// case), with the axis and box of the run's own map but a chosen reach: writes
    /// OUT/radial_map.csv, OUT/radial_map.png and OUT/radial_summary.json (with the chain
    /// signature: the contact shell's density along the field over across it).
    Radial {
        /// The checkpoints (.mbck) of one case.
        checkpoints: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// The map's reach in particle radii (radial sectors of r_p/4; at least 2.5, a
        /// multiple of 0.25).
        #[arg(long, value_name = "R", default_value_t = 8.0)]
        extent: f64,
    },
    /// Print an embedded case as commented TOML, to start a case of one's own from
    /// (`magbed case default > my_case.toml`), or the reference of every case key.
    Case {
        /// Which case (or `reference`).
        #[arg(value_enum)]
        which: EmbeddedCase,
    },
    /// Sweeps over the conditions of Table 5.1 as self-contained jobs any batch engine runs
    /// (GNU parallel, a Slurm job array): plan, run one job, status, report (docs/SWEEP.md).
    Sweep {
        #[command(subcommand)]
        action: SweepAction,
    },
    /// The model-function oracle for other implementations: closed forms, and stages of the
    /// coupled step on NumPy arrays (docs/ORACLE.md).
    Oracle {
        #[command(subcommand)]
        action: OracleAction,
    },
    /// A suite of small cases with reference outputs and tolerances per stage, and the check
    /// of another implementation's outputs against it (docs/ORACLE.md).
    Conformance {
        #[command(subcommand)]
        action: ConformanceAction,
    },
}

#[derive(Subcommand)]
enum ConformanceAction {
    /// Write the suite: DIR/suite.json, DIR/<case>/<stage>/input/ and reference/.
    Write {
        /// The suite's folder (created).
        dir: std::path::PathBuf,
    },
    /// Compare a candidate's OUT/<case>/<stage>/<output>.npy with the suite; exit status 1
    /// when an output is outside its tolerance or refused, or nothing was given.
    Check {
        /// The suite's folder.
        dir: std::path::PathBuf,
        /// The candidate's outputs.
        #[arg(long)]
        candidate: std::path::PathBuf,
        /// Where the JSON report goes (default: CANDIDATE/conformance_report.json).
        #[arg(long)]
        report: Option<std::path::PathBuf>,
    },
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct RunArgs {
    /// A TOML case file (or Particle-X input with --particlex); the embedded default if absent.
    case: Option<PathBuf>,
    /// Read CASE as Particle-X's INI-style input (App. B.4).
    #[arg(long, requires = "case")]
    particlex: bool,
    /// A Particle-X timeline file (App. B.5), with --particlex.
    #[arg(long, requires = "particlex")]
    timeline: Option<PathBuf>,
    /// Output folder [default: runs/<case file name>, or runs/default].
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Override the case's end time, s.
    #[arg(long, value_name = "SECONDS")]
    end_time: Option<f64>,
    /// Override the case's frame rate (output.frame_rate, App. B.4 BOLFPS), frames per
    /// simulated second; 0 writes only the first and the last frame. A particle frame of the
    /// thesis's 48 750 beads is ≈ 10 MB.
    #[arg(long, value_name = "PER_SECOND")]
    frame_rate: Option<f64>,
    /// Treat the particles' drag on the fluid implicitly (method.implicit_drag = true; not
    /// the thesis's explicit coupling, which diverges on the sample input: DEVIATIONS R-11).
    #[arg(long)]
    implicit_drag: bool,
    /// Treat only the fluid's side of the drag exchange implicitly (method.implicit_drag =
    /// true, method.implicit_drag_particles = false): the particles keep App. B.2's
    /// explicit drag (DEVIATIONS R-11).
    #[arg(long, conflicts_with = "implicit_drag")]
    implicit_drag_fluid: bool,
    /// Run the coupled step's per-bead stages bead by bead with the model functions
    /// themselves (method.coupling_path = "direct"): the reference the default blocked
    /// path is checked against; the same state bit for bit, more slowly.
    #[arg(long)]
    reference: bool,
    /// Write a checkpoint (the complete state) every this many simulated seconds into
    /// OUT/checkpoints/, and one at the end.
    #[arg(long, value_name = "SECONDS")]
    checkpoint_every: Option<f64>,
    /// Periodic checkpoints kept (the newest).
    #[arg(long, value_name = "K", default_value_t = 3)]
    keep_checkpoints: usize,
    /// Continue a run from a checkpoint; the case is the one stored in it (a CASE given too
    /// must be the same case; only the end time may change, and must lie after the
    /// checkpoint's time). OUT defaults to the run folder that holds the checkpoints/ folder,
    /// whose frames from the checkpoint on are written again.
    #[arg(long, value_name = "FILE")]
    restart: Option<PathBuf>,
    /// Remove the outputs of an earlier run from the output folder before running (without
    /// it, a folder holding another run's outputs is refused).
    #[arg(long)]
    overwrite: bool,
    /// The frames' format (output.vtk_format): legacy .vtk, or VTK XML (.vtu, .vtr; binary,
    /// zlib-compressed).
    #[arg(long, value_name = "FORMAT", value_parser = ["legacy", "xml"])]
    vtk_format: Option<String>,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct SettleArgs {
    /// A TOML case file (or Particle-X input with --particlex); the embedded default if absent.
    case: Option<PathBuf>,
    /// Read CASE as Particle-X's INI-style input (App. B.4).
    #[arg(long, requires = "case")]
    particlex: bool,
    /// The bed file to write [default: runs/<case file name>/settled_bed.txt].
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// At rest when the kinetic energy per bead stays below this many m g' d_p.
    #[arg(long, default_value_t = 1e-6)]
    tolerance: f64,
    /// Fluid steps the energy must stay below the tolerance.
    #[arg(long, default_value_t = 10)]
    hold: usize,
    /// Give up (an error) after this many simulated seconds.
    #[arg(long, value_name = "SECONDS", default_value_t = 30.0)]
    max_time: f64,
    /// Pour from a random fill up to this height, m [default: the case's random-start
    /// height, or the column's height].
    #[arg(long, value_name = "METRES")]
    fill_height: Option<f64>,
    /// Go on settling from a bed file (e.g. one a stopped settling wrote) instead of pouring
    /// afresh; the fluid and the contacts' tangential springs start afresh.
    #[arg(long, value_name = "FILE", conflicts_with = "fill_height")]
    from: Option<PathBuf>,
}

#[derive(Args)]
#[command(allow_negative_numbers = true)]
struct BedArgs {
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Superficial velocity u0, m/s: predict one condition instead of the table (needs --b0).
    #[arg(long, requires = "b0")]
    u0: Option<f64>,
    /// Applied field B0, T (with --u0).
    #[arg(long, requires = "u0")]
    b0: Option<f64>,
    /// Particle diameter, m [default: 2.63e-3].
    #[arg(long)]
    d_p: Option<f64>,
    /// Particle density, kg/m³ [default: 1181].
    #[arg(long)]
    rho_p: Option<f64>,
    /// Particle susceptibility χ_P [default: 0.264].
    #[arg(long)]
    chi_p: Option<f64>,
    /// Liquid density, kg/m³ [default: 997].
    #[arg(long)]
    rho_f: Option<f64>,
    /// Liquid viscosity, Pa·s [default: 0.000894].
    #[arg(long)]
    mu_f: Option<f64>,
    /// Gravity, m/s² [default: 9.81].
    #[arg(long)]
    g: Option<f64>,
    /// Write PNG plots (parity plot, Д vs Б per flow rate) into this folder.
    #[arg(long, value_name = "DIR", conflicts_with = "u0")]
    plot: Option<PathBuf>,
}

/// The cases built into magbed.
#[derive(Clone, Copy, clap::ValueEnum)]
enum EmbeddedCase {
    /// The embedded default case of `magbed run` (a reduced 8 LPM / 60 A bed).
    Default,
    /// The thesis's sample input (App. B.4 with the timeline of App. B.5).
    ThesisSample,
    /// Not a case: the reference of every case key (unit, default, allowed values,
    /// Particle-X key, meaning) as Markdown, docs/CASE.md.
    Reference,
}

#[derive(Subcommand)]
enum SweepAction {
    /// Write a sweep's jobs from a spec: DIR/<job>/case.toml per run, DIR/beds/ with the
    /// settling cases, DIR/settle_jobs.txt (run it first), DIR/jobs.txt (one resumable
    /// command a line: `parallel -j N < DIR/jobs.txt`), DIR/slurm.sh and DIR/plan.md.
    Plan {
        /// The sweep spec (TOML; docs/SWEEP.md lists its keys).
        spec: PathBuf,
        /// The sweep's folder.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// The magbed binary the command lines call [default: this one].
        #[arg(long, value_name = "PATH")]
        magbed: Option<PathBuf>,
    },
    /// Run one job of a sweep, resumably: nothing when its summary says completed; from
    /// its newest checkpoint when it has one; else afresh. A failed job is reported, not
    /// repeated, unless --retry.
    Job {
        /// The job's folder (holding its case.toml).
        folder: PathBuf,
        /// Simulated seconds between checkpoints.
        #[arg(long, value_name = "SECONDS", default_value_t = 0.5)]
        checkpoint_every: f64,
        /// Resume a failed job from its newest checkpoint (its last good state).
        #[arg(long)]
        retry: bool,
    },
    /// Each job's state (not started, running, interrupted, failed with its error,
    /// completed) and the simulated time it reached, with counts.
    Status {
        /// The sweep's folder.
        dir: PathBuf,
    },
    /// The window means of every run with their standard errors beside the steady-bed
    /// model and Table 5.1, as DIR/report/report.csv, report.md and PNG plots.
    Report {
        /// The sweep's folder.
        dir: PathBuf,
    },
}

#[derive(Subcommand)]
enum OracleAction {
    /// Print (JSON) every function served: name, equation ids, inputs with units, outputs.
    List,
    /// Read JSON Lines requests `{"fn": NAME, "args": {...}}` on stdin; answer one line each.
    Eval,
    /// Run one stage of the coupled step on the arrays of --in (docs/ORACLE.md): a case.toml
    /// and .npy inputs; writes the .npy outputs and parameters.json into --out.
    Stage {
        /// The stage.
        #[arg(value_enum)]
        name: magbed::oracle::stage::Stage,
        /// The folder of case.toml and the input arrays.
        #[arg(long = "in")]
        input: std::path::PathBuf,
        /// The folder the outputs go to (created).
        #[arg(long = "out")]
        output: std::path::PathBuf,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => match run_case(&args) {
            Ok(()) => Ok(()),
            Err(f) => {
                eprintln!("magbed: {}", f.message);
                return ExitCode::from(f.code);
            }
        },
        Command::Settle(args) => settle(&args),
        Command::Bed(args) => bed(&args),
        Command::Regress { json } => regress(json),
        Command::Check {
            file,
            particlex,
            timeline,
        } => check(&file, particlex, timeline.as_deref()),
        Command::Plot {
            run_dir,
            x: Some(x),
            y: Some(y),
            err,
            title,
            out,
        } => {
            let out = out.unwrap_or_else(|| {
                run_dir.with_file_name(format!(
                    "{}_{y}.png",
                    run_dir
                        .file_stem()
                        .map_or_else(String::new, |s| s.to_string_lossy().into_owned())
                ))
            });
            let plot = magbed::output::csv_plot::CsvPlot { x, y, err, title };
            magbed::output::csv_plot::plot_csv(&run_dir, &plot, &out)
                .map(|()| eprintln!("wrote {}", out.display()))
                .map_err(|e| e.to_string())
        }
        Command::Plot { run_dir, .. } => plot_run(&run_dir),
        Command::Radial {
            checkpoints,
            out,
            extent,
        } => radial(&checkpoints, extent, &out),
        Command::Case { which } => {
            say(match which {
                EmbeddedCase::Default => magbed::case::DEFAULT_TOML.to_string(),
                EmbeddedCase::ThesisSample => magbed::case::THESIS_SAMPLE_TOML.to_string(),
                EmbeddedCase::Reference => magbed::case::reference::markdown(),
            }
            .trim_end());
            Ok(())
        }
        Command::Sweep { action } => match sweep(action) {
            Ok(()) => Ok(()),
            Err(f) => {
                eprintln!("magbed: {}", f.message);
                return ExitCode::from(f.code);
            }
        },
        Command::Oracle { action } => match action {
            OracleAction::List => {
                let text = serde_json::to_string_pretty(&magbed::oracle::list())
                    .map_err(|e| e.to_string());
                text.map(|t| say(&t))
            }
            OracleAction::Eval => oracle_eval(),
            OracleAction::Stage {
                name,
                input,
                output,
            } => magbed::oracle::stage::run(name, &input, &output)
                .map(|files| {
                    say(&format!(
                        "oracle stage {}: wrote {} files into {}",
                        name.name(),
                        files.len(),
                        output.display()
                    ))
                })
                .map_err(|e| e.to_string()),
        },
        Command::Conformance { action } => match conformance(action) {
            Ok(()) => Ok(()),
            Err(f) => {
                eprintln!("magbed: {}", f.message);
                return ExitCode::from(f.code);
            }
        },
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("magbed: {msg}");
            ExitCode::FAILURE
        }
    }
}

/// Prints a line; a closed pipe (`| head`) ends the output quietly instead of panicking.
fn conformance(action: ConformanceAction) -> Result<(), Failure> {
    use magbed::oracle::conformance;
    let fail = |e: conformance::ConformanceError| Failure {
        message: e.to_string(),
        code: 2,
    };
    match action {
        ConformanceAction::Write { dir } => {
            let suite = conformance::write(&dir).map_err(fail)?;
            let stages: usize = suite.cases.iter().map(|c| c.stages.len()).sum();
            say(&format!(
                "conformance: wrote {} cases, {} stages into {} (suite.json lists them with their tolerances)",
                suite.cases.len(),
                stages,
                dir.display()
            ));
            Ok(())
        }
        ConformanceAction::Check {
            dir,
            candidate,
            report,
        } => {
            let r = conformance::check(&dir, &candidate).map_err(fail)?;
            let path = report.unwrap_or_else(|| candidate.join("conformance_report.json"));
            let mut text = serde_json::to_string_pretty(&r).map_err(|e| Failure {
                message: e.to_string(),
                code: 2,
            })?;
            text.push('\n');
            std::fs::write(&path, text).map_err(|e| Failure {
                message: format!("{}: {e}", path.display()),
                code: 2,
            })?;
            print!("{}", conformance::report_text(&r));
            say(&format!("report: {}", path.display()));
            if r.passed {
                Ok(())
            } else {
                Err(Failure {
                    message: "conformance check failed (the lines above name each output)".into(),
                    code: 1,
                })
            }
        }
    }
}

fn say(text: &str) {
    let _ = writeln!(std::io::stdout(), "{text}");
}

fn read_case(
    file: &std::path::Path,
    particlex: bool,
    timeline: Option<&std::path::Path>,
) -> Result<magbed::case::Case, String> {
    use magbed::case::{Case, Timeline, particlex::read_input_file};
    if particlex {
        let read = read_input_file(file).map_err(|e| e.to_string())?;
        for note in &read.notes {
            eprintln!("note: {note}");
        }
        let mut case = read.case;
        if let Some(t) = timeline {
            case.timeline = Timeline::from_particlex(&read_text(t)?, &t.display().to_string())
                .map_err(|e| e.to_string())?
                .events;
        }
        Ok(case)
    } else {
        Case::from_toml_file(file).map_err(|e| e.to_string())
    }
}

fn settle(args: &SettleArgs) -> Result<(), String> {
    use magbed::run::settle::{SettleOptions, settle, settled_header};
    let (case, base, label) = match &args.case {
        Some(file) => (
            read_case(file, args.particlex, None)?,
            file.parent().map(PathBuf::from).unwrap_or_default(),
            file.file_stem()
                .map_or("case".into(), |s| s.to_string_lossy().to_string()),
        ),
        None => (
            magbed::case::Case::default_case(),
            PathBuf::from("."),
            "default".to_string(),
        ),
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("runs").join(&label).join("settled_bed.txt"));
    let options = SettleOptions {
        tolerance: args.tolerance,
        hold: args.hold,
        max_time: args.max_time,
        fill_height: args.fill_height,
        from: args.from.as_ref().map(|f| {
            std::path::absolute(f)
                .unwrap_or_else(|_| f.clone())
                .display()
                .to_string()
        }),
    };
    eprintln!(
        "magbed settle: {} beads poured into the liquid at rest, at rest below {:e} m g' d_p for {} fluid steps (at most {} s); the bed goes to {}",
        case.particles.count,
        options.tolerance,
        options.hold,
        options.max_time,
        out.display()
    );
    let interval = case.output.progress_interval;
    let mut last = std::time::Instant::now();
    let mut progress = |s: &magbed::run::settle::SettleStep| {
        if last.elapsed().as_secs_f64() >= interval {
            eprintln!(
                "t = {:.2} s: kinetic energy {:.3e} m g' d_p per bead, ε from height {:.4}, fastest bead {:.2e} m/s at y = {:.4} m",
                s.time, s.kinetic, s.voidage_from_height, s.fastest.0, s.fastest.1
            );
            last = std::time::Instant::now();
        }
    };
    let stop = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_usize(signal, std::sync::Arc::clone(&stop), signal as usize)
            .map_err(|e| format!("cannot handle signal {signal}: {e}"))?;
    }
    let (run, report) = settle(&case, &base, &options, Some(&stop), &mut progress)
        .map_err(|e| format!("settle: {e}"))?;
    let st = run.engine().state();
    let text = magbed::particles::state::format_bed(
        st.positions(),
        st.velocities(),
        &settled_header(&case, &options, &report),
    );
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    magbed::output::write_atomically(&out, text.as_bytes()).map_err(|e| e.to_string())?;
    say(&serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?);
    if let magbed::run::settle::SettleStatus::Interrupted(signal) = report.status {
        return Err(format!(
            "settle: stopped by signal {signal} at t = {} s before the bed was at rest (kinetic energy {:.3e} m g' d_p per bead); the bed reached is in {}",
            report.time,
            report.kinetic,
            out.display()
        ));
    }
    Ok(())
}

/// Progress of a run: a bar with ETA on a terminal, a plain line every
/// `output.progress_interval` seconds otherwise.
struct RunProgress {
    bar: Option<indicatif::ProgressBar>,
    interval: f64,
    last: std::time::Instant,
    /// Warnings the run gave, repeated under an error.
    warnings: Vec<String>,
    /// The run's own account of why it stopped ([`magbed::run::Progress::failed`]).
    failure: Option<String>,
}

impl magbed::run::Progress for RunProgress {
    fn update(&mut self, time: f64, end: f64, row: &magbed::run::SeriesRow) {
        let message = format!(
            "bed height {:.4} m, ε {:.3}, Δp {:.1} Pa",
            row.bed_height, row.voidage_from_height, row.pressure_drop
        );
        match &self.bar {
            Some(bar) => {
                bar.set_position((1000.0 * time / end).round() as u64);
                bar.set_message(message);
            }
            None => {
                if self.last.elapsed().as_secs_f64() >= self.interval {
                    eprintln!("t = {time:.3} / {end} s: {message}");
                    self.last = std::time::Instant::now();
                }
            }
        }
    }
    fn finish(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish();
        }
    }
    fn failed(&mut self, message: &str) {
        self.failure = Some(message.to_string());
    }
    fn warn(&mut self, message: &str) {
        self.warnings.push(message.to_string());
        match &self.bar {
            Some(bar) => bar.println(format!("warning: {message}")),
            None => eprintln!("warning: {message}"),
        }
    }
}

/// What a failed run command tells `main`: the message and the exit code.
struct Failure {
    message: String,
    code: u8,
}

impl From<String> for Failure {
    fn from(message: String) -> Self {
        Failure { message, code: 1 }
    }
}

fn run_case(args: &RunArgs) -> Result<(), Failure> {
    use magbed::run::{Checkpoint, RunError, RunOptions};
    use std::io::IsTerminal;
    use std::sync::Arc;
    use std::sync::atomic::AtomicUsize;
    let checkpoint = match &args.restart {
        Some(path) => Some(Checkpoint::read(path).map_err(|e| e.to_string())?),
        None => None,
    };
    let (mut case, base, label) = match (&args.case, &checkpoint, &args.restart) {
        (Some(file), _, _) => (
            read_case(file, args.particlex, args.timeline.as_deref())?,
            file.parent().map(PathBuf::from).unwrap_or_default(),
            file.file_stem()
                .map_or("case".into(), |s| s.to_string_lossy().to_string()),
        ),
        (None, Some(ck), Some(path)) => (
            ck.case(path).map_err(|e| e.to_string())?,
            PathBuf::from("."),
            "restart".to_string(),
        ),
        _ => (
            magbed::case::Case::default_case(),
            PathBuf::from("."),
            "default".to_string(),
        ),
    };
    if let Some(t) = args.end_time {
        case.control.end_time = t;
        case.validate("--end-time").map_err(|e| e.to_string())?;
    }
    if let Some(f) = args.frame_rate {
        case.output.frame_rate = f;
        case.validate("--frame-rate").map_err(|e| e.to_string())?;
    }
    if args.implicit_drag {
        case.method.implicit_drag = true;
    }
    if args.implicit_drag_fluid {
        case.method.implicit_drag = true;
        case.method.implicit_drag_particles = false;
    }
    if args.reference {
        case.method.coupling_path = magbed::coupling::CouplingPath::Direct;
    }
    if let Some(format) = &args.vtk_format {
        case.output.vtk_format = match format.as_str() {
            "xml" => magbed::output::vtk::VtkFormat::Xml,
            _ => magbed::output::vtk::VtkFormat::Legacy,
        };
    }
    for w in case.warnings() {
        eprintln!("warning: {w}");
    }
    let out = match (&args.out, &args.restart) {
        (Some(out), _) => out.clone(),
        (None, Some(path)) => {
            let dir = path.parent().filter(|d| d.ends_with("checkpoints"));
            match dir.and_then(|d| d.parent()) {
                Some(run) => run.to_path_buf(),
                None => {
                    return Err(format!(
                        "{}: not inside a run's checkpoints/ folder; give the run folder with --out",
                        path.display()
                    )
                    .into());
                }
            }
        }
        (None, None) => PathBuf::from("runs").join(&label),
    };
    eprintln!(
        "magbed run: {} — {} particles, {} × {} × {} cells, {} s, output in {}",
        if case.name.is_empty() {
            &label
        } else {
            &case.name
        },
        case.particles.count,
        case.column.cells[0],
        case.column.cells[1],
        case.column.cells[2],
        case.control.end_time,
        out.display()
    );
    match (&checkpoint, &args.restart) {
        (Some(ck), Some(path)) => {
            let dt_f = case.control.dt * case.control.dt_ratio as f64;
            let at = ck.state.fluid.time;
            if at >= case.control.end_time - 0.5 * dt_f {
                return Err(format!(
                    "{}: the checkpoint is at t = {at} s, and the end time is {} s: a restart needs an end time after the checkpoint's (--end-time)",
                    path.display(),
                    case.control.end_time
                )
                .into());
            }
            let own = path.parent().and_then(|d| d.parent());
            let same = |a: &std::path::Path, b: &std::path::Path| {
                a.canonicalize()
                    .ok()
                    .is_some_and(|a| b.canonicalize().ok() == Some(a))
            };
            if own.is_some_and(|own| same(own, &out)) {
                magbed::run::folder::prepare_restart(&out, ck.counters.frames)
                    .map_err(|e| e.to_string())?;
            } else {
                magbed::run::folder::prepare_new(&out, args.overwrite)
                    .map_err(|e| e.to_string())?;
            }
        }
        _ => magbed::run::folder::prepare_new(&out, args.overwrite).map_err(|e| e.to_string())?,
    }
    let stop = Arc::new(AtomicUsize::new(0));
    for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        signal_hook::flag::register_usize(signal, Arc::clone(&stop), signal as usize)
            .map_err(|e| format!("cannot handle signal {signal}: {e}"))?;
    }
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = indicatif::ProgressBar::new(1000);
        if let Ok(style) = indicatif::ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {percent}% eta {eta} {msg}",
        ) {
            bar.set_style(style);
        }
        bar
    });
    let mut progress = RunProgress {
        bar,
        interval: case.output.progress_interval,
        last: std::time::Instant::now(),
        warnings: Vec::new(),
        failure: None,
    };
    let options = RunOptions {
        checkpoint_every: args.checkpoint_every,
        keep_checkpoints: args.keep_checkpoints,
        stop: Some(stop),
    };
    let restart = checkpoint.as_ref().zip(args.restart.as_deref());
    let result = magbed::run::run_with(&case, &base, &out, &options, restart, &mut progress);
    // The run's pictures, whatever its outcome, from what it wrote.
    if out.join("timeseries.csv").is_file()
        && let Err(e) = magbed::output::plots::write_all(&out)
    {
        eprintln!("warning: {e}");
    }
    match result {
        Ok(summary) => {
            say(&serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())?);
            eprintln!(
                "magbed run: {} — outputs in {}, pictures in {}",
                summary.status,
                out.display(),
                out.join("plots").display()
            );
            Ok(())
        }
        Err(e) => {
            let code = match &e {
                RunError::Interrupted { signal, .. } => 128 + (*signal as u8 & 0x7f),
                _ => 1,
            };
            // What went wrong before the failure (e.g. an unstable explicit drag, R-11, R-15)
            // is repeated under the error, where it is read.
            let earlier: String = progress
                .warnings
                .iter()
                .map(|w| format!("\nwarning during the run: {w}"))
                .collect();
            // The run's account (summary.json's error: the error with what the run knows of
            // its cause, e.g. how stiff the explicit exchange became, R-11); a run that failed
            // before its loop gives none.
            let told = progress.failure.take().unwrap_or_else(|| e.to_string());
            Err(Failure {
                message: format!("{told}{earlier}\n{}", saved(&out)),
                code,
            })
        }
    }
}

/// `magbed sweep …`.
fn sweep(action: SweepAction) -> Result<(), Failure> {
    use magbed::sweep::{job, plan, report, spec};
    match action {
        SweepAction::Plan { spec, out, magbed } => {
            let resolved = spec::read_spec_file(&spec).map_err(|errors| {
                for e in &errors {
                    eprintln!("error: {e}");
                }
                format!(
                    "{}: {} error(s); nothing planned",
                    spec.display(),
                    errors.len()
                )
            })?;
            let p = plan::plan(&resolved).map_err(|e| e.to_string())?;
            let exe = match magbed {
                Some(m) => std::path::absolute(&m).unwrap_or(m),
                None => std::env::current_exe()
                    .map_err(|e| format!("cannot name this magbed binary ({e}); give --magbed"))?,
            };
            let written = plan::write(&p, &out, &exe).map_err(|e| e.to_string())?;
            say(written
                .plan_md
                .split("## Jobs")
                .next()
                .unwrap_or("")
                .trim_end());
            eprintln!(
                "wrote {} job folders and {} into {}; run settle_jobs.txt first, then jobs.txt",
                p.jobs.len(),
                written
                    .files
                    .iter()
                    .filter_map(|f| f.file_name().map(|n| n.to_string_lossy().to_string()))
                    .collect::<Vec<_>>()
                    .join(", "),
                written.dir.display()
            );
            Ok(())
        }
        SweepAction::Job {
            folder,
            checkpoint_every,
            retry,
        } => {
            let st = job::status(&folder).map_err(|e| e.to_string())?;
            let case_path = folder.join("case.toml");
            let restart = match job::next_action(&st, retry) {
                job::Action::Done(t) => {
                    eprintln!(
                        "magbed sweep job: {}: done (completed at t = {t} s); nothing run",
                        st.name
                    );
                    return Ok(());
                }
                job::Action::Failed(error) => {
                    return Err(format!(
                        "sweep job: {}: failed earlier, not run again (the run is deterministic; --retry resumes it from its newest checkpoint): {error}",
                        st.name
                    )
                    .into());
                }
                job::Action::Resume(ck) => {
                    eprintln!(
                        "magbed sweep job: {}: {} at t = {} s; resuming from {}",
                        st.name,
                        st.state.word(),
                        st.time.map_or("?".into(), |t| t.to_string()),
                        ck.display()
                    );
                    Some(ck)
                }
                job::Action::Fresh => {
                    let case = job::case_of(&folder).map_err(|e| e.to_string())?;
                    if let magbed::case::InitialPositions::File { path } =
                        &case.method.initial_positions
                    {
                        let bed = folder.join(path);
                        if !bed.is_file() {
                            return Err(format!(
                                "sweep job: {}: its settled bed {} is not there: run the sweep's settle_jobs.txt first",
                                st.name,
                                bed.display()
                            )
                            .into());
                        }
                    }
                    eprintln!(
                        "magbed sweep job: {}: {}; starting afresh",
                        st.name,
                        match st.state {
                            job::State::NotStarted => "not started".to_string(),
                            _ => format!(
                                "{} without a checkpoint (its outputs are replaced)",
                                st.state.word()
                            ),
                        }
                    );
                    None
                }
            };
            let args = RunArgs {
                case: Some(case_path),
                particlex: false,
                timeline: None,
                out: Some(folder.clone()),
                end_time: None,
                frame_rate: None,
                implicit_drag: false,
                implicit_drag_fluid: false,
                reference: false,
                checkpoint_every: Some(checkpoint_every),
                keep_checkpoints: 3,
                overwrite: restart.is_none(),
                restart,
                vtk_format: None,
            };
            run_case(&args)
        }
        SweepAction::Status { dir } => {
            let folders = job::job_folders(&dir).map_err(|e| e.to_string())?;
            let mut counts: std::collections::BTreeMap<&'static str, usize> = Default::default();
            say(&format!(
                "{:<36} {:<12} {:>14}  error",
                "job", "state", "simulated s"
            ));
            for folder in &folders {
                let st = job::status(folder).map_err(|e| e.to_string())?;
                *counts.entry(st.state.word()).or_default() += 1;
                let error = match &st.state {
                    job::State::Failed { error } => error.lines().next().unwrap_or("").to_string(),
                    _ => String::new(),
                };
                say(&format!(
                    "{:<36} {:<12} {:>14}  {error}",
                    st.name,
                    st.state.word(),
                    format!(
                        "{} / {}",
                        st.time.map_or("–".into(), |t| format!("{t:.2}")),
                        st.end_time
                    )
                ));
            }
            say(&format!(
                "{} jobs: {}",
                folders.len(),
                [
                    "completed",
                    "running",
                    "interrupted",
                    "failed",
                    "not started"
                ]
                .iter()
                .map(|w| format!("{} {w}", counts.get(w).copied().unwrap_or(0)))
                .collect::<Vec<_>>()
                .join(", ")
            ));
            Ok(())
        }
        SweepAction::Report { dir } => {
            let r = report::report(&dir).map_err(|e| e.to_string())?;
            let written = report::write(&r, &dir).map_err(|e| e.to_string())?;
            say(report::markdown(&r)
                .split("## Runs")
                .next()
                .unwrap_or("")
                .trim_end());
            for path in written {
                eprintln!("wrote {}", path.display());
            }
            Ok(())
        }
    }
}

/// Draws the pictures of the run folder `dir` and says where they went.
fn radial(checkpoints: &[PathBuf], extent: f64, out: &std::path::Path) -> Result<(), String> {
    let summary =
        magbed::run::radial::write_radial(checkpoints, extent, out).map_err(|e| e.to_string())?;
    say(&format!("{}; written to {}", summary.line(), out.display()));
    Ok(())
}

fn plot_run(dir: &std::path::Path) -> Result<(), String> {
    let written = magbed::output::plots::write_all(dir).map_err(|e| e.to_string())?;
    for path in written {
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// What a run that stopped early left in `out`, as found there: its summary and the
/// checkpoint it names, with the command that continues from it.
fn saved(out: &std::path::Path) -> String {
    let summary_path = out.join("summary.json");
    let summary: Option<serde_json::Value> = std::fs::read(&summary_path)
        .ok()
        .and_then(|b| serde_json::from_slice(&b).ok());
    let checkpoint = summary
        .as_ref()
        .and_then(|s| s["final_checkpoint"].as_str().map(PathBuf::from))
        .filter(|p| p.is_file());
    let mut lines = Vec::new();
    match &summary {
        Some(s) => lines.push(format!(
            "written: {} (status {})",
            summary_path.display(),
            s["status"].as_str().unwrap_or("?")
        )),
        None => lines.push(format!("{} could not be written", summary_path.display())),
    }
    match checkpoint {
        Some(ck) => {
            let at = summary
                .as_ref()
                .and_then(|s| s["time"].as_f64())
                .map_or(String::new(), |t| format!(" (t = {t} s)"));
            lines.push(format!("the last good state{at}: {}", ck.display()));
            lines.push(format!(
                "continue with: magbed run --restart {}",
                ck.display()
            ));
        }
        None => lines.push("no checkpoint was written".to_string()),
    }
    lines.join("\n")
}

fn properties(args: &BedArgs) -> BedProperties {
    let thesis = BedProperties::thesis();
    BedProperties {
        particle: Particle {
            d_p: args.d_p.unwrap_or(thesis.particle.d_p),
            rho_p: args.rho_p.unwrap_or(thesis.particle.rho_p),
            chi_p: args.chi_p.unwrap_or(thesis.particle.chi_p),
        },
        fluid: Fluid {
            rho_f: args.rho_f.unwrap_or(thesis.fluid.rho_f),
            mu_f: args.mu_f.unwrap_or(thesis.fluid.mu_f),
        },
        g: args.g.unwrap_or(thesis.g),
        ..thesis
    }
}

fn table_predictions(props: &BedProperties) -> Result<Vec<Prediction>, String> {
    conditions::predict_all(&experiment::table_5_1(), props)
        .map_err(|(case, e)| format!("condition {case}: {e}"))
}

fn bed(args: &BedArgs) -> Result<(), String> {
    let props = properties(args);
    if let (Some(u0), Some(b0)) = (args.u0, args.b0) {
        return bed_one(&props, u0, b0, args.json);
    }
    let has_props = [
        args.d_p, args.rho_p, args.chi_p, args.rho_f, args.mu_f, args.g,
    ]
    .iter()
    .any(Option::is_some);
    if has_props {
        return Err(
            "property options (--d-p, --rho-p, ...) apply to one condition: give --u0 and --b0 too"
                .into(),
        );
    }
    let rows = table_predictions(&props)?;
    if let Some(dir) = &args.plot {
        let written = magbed::plot::write_all(&rows, &experiment::table_5_1(), 0.03, dir)
            .map_err(|e| e.to_string())?;
        for path in written {
            eprintln!("wrote {}", path.display());
        }
    }
    if args.json {
        say(&serde_json::to_string_pretty(&rows).map_err(|e| e.to_string())?);
    } else {
        print_table(&rows);
    }
    Ok(())
}

fn bed_one(props: &BedProperties, u0: f64, b0: f64, as_json: bool) -> Result<(), String> {
    let corrected = steady::solve(props, u0, b0, Correction::Chaining(DragCorrection::THESIS))
        .map_err(|e| e.to_string())?;
    let plain = steady::solve(props, u0, b0, Correction::None).map_err(|e| e.to_string())?;
    let reynolds_note = DragCorrection::check_reynolds(corrected.re_p).err();
    if as_json {
        let doc = json!({
            "u0": u0, "b0": b0,
            "voidage_predicted": corrected.voidage,
            "voidage_uncorrected": plain.voidage,
            "re_p": corrected.re_p,
            "re_p_uncorrected": plain.re_p,
            "chain_strength": corrected.chain_strength,
            "drag_factor": corrected.drag_factor,
            "warning": reynolds_note.as_ref().map(|e| e.to_string()),
        });
        say(&doc.to_string());
    } else {
        say(&format!("u0 = {u0} m/s, B0 = {b0} T"));
        say(&format!(
            "  chain strength Б = {:.4}, drag factor Д = {:.4} (Eq. 5.2-4)",
            corrected.chain_strength, corrected.drag_factor
        ));
        say(&format!(
            "  voidage with correction    ε = {:.4} (Re_p {:.1})",
            corrected.voidage, corrected.re_p
        ));
        say(&format!(
            "  voidage without correction ε = {:.4} (Re_p {:.1})",
            plain.voidage, plain.re_p
        ));
        if let Some(note) = reynolds_note {
            say(&format!("  warning: {note}"));
        }
    }
    Ok(())
}

fn print_table(rows: &[Prediction]) {
    say(&format!(
        "{:<10} {:>7} {:>8} {:>6} {:>7} {:>7} {:>6} {:>7} {:>6} {:>6}",
        "case", "u0", "B0", "ε_meas", "ε_pred", "ε_nocor", "Re_p", "Б", "Д", "Д_meas"
    ));
    say(&format!(
        "{:<10} {:>7} {:>8} {:>6} {:>7} {:>7} {:>6} {:>7} {:>6} {:>6}",
        "", "m/s", "T", "", "", "", "", "", "5.2-4", "calc"
    ));
    for r in rows {
        say(&format!(
            "{:<10} {:>7.4} {:>8.5} {:>6.3} {:>7.4} {:>7.4} {:>6.1} {:>7.4} {:>6.4} {:>6.4}",
            r.case,
            r.u0,
            r.b0,
            r.voidage_measured,
            r.voidage_predicted,
            r.voidage_uncorrected,
            r.re_p,
            r.chain_strength,
            r.drag_factor,
            r.drag_factor_computed
        ));
    }
    let h = conditions::headline(rows);
    say(&format!(
        "voidage error with correction:    worst {:.4}, RMS {:.4}; worst bed height error {:.1} %",
        h.worst_corrected,
        h.rms_corrected,
        100.0 * h.worst_height_error_corrected
    ));
    say(&format!(
        "voidage error without correction: worst {:.4}, RMS {:.4}; bed up to {:.1} % too high",
        h.worst_uncorrected,
        h.rms_uncorrected,
        100.0 * h.worst_height_excess_uncorrected
    ));
}

fn regress(as_json: bool) -> Result<(), String> {
    use magbed::regress::tables;
    let table = experiment::table_5_1();
    let three = tables::three_term_log_fit(&table).map_err(|e| e.to_string())?;
    let two = tables::two_term_log_fit(&table).map_err(|e| e.to_string())?;
    let power = tables::power_law_fit(&table).map_err(|e| e.to_string())?;
    if as_json {
        let doc = json!({
            "eq_5_2_1": { "model": "ln(1-D) = k1 + k2 ln B + k3 ln Re_p", "table": "5.2", "fit": three },
            "eq_5_2_2": { "model": "ln(1-D) = k1 + k2 ln B", "table": "5.3", "fit": two },
            "eq_5_2_3": { "model": "D = 1 - k1 B^k2", "table": "5.4", "fit": power },
        });
        say(&serde_json::to_string_pretty(&doc).map_err(|e| e.to_string())?);
        return Ok(());
    }
    let print = |title: &str, n: usize, est: &[magbed::regress::Estimate]| {
        say(&format!("{title} ({n} rows)"));
        say(&format!(
            "  {:<4} {:>10} {:>9} {:>8} {:>10} {:>9}",
            "", "estimate", "SE", "t", "p", "±95 %"
        ));
        for (k, e) in est.iter().enumerate() {
            say(&format!(
                "  k{:<3} {:>10.4} {:>9.4} {:>8.2} {:>10.3e} {:>9.4}",
                k + 1,
                e.value,
                e.se,
                e.t,
                e.p,
                e.ci95
            ));
        }
    };
    print(
        "Table 5.2, Eq. 5.2-1: ln(1−Д) = k1 + k2 ln Б + k3 ln Re_p",
        three.n,
        &three.estimates,
    );
    print(
        "Table 5.3, Eq. 5.2-2: ln(1−Д) = k1 + k2 ln Б",
        two.n,
        &two.estimates,
    );
    print(
        "Table 5.4, Eq. 5.2-3: Д = 1 − k1 Б^k2",
        power.n,
        &power.estimates,
    );
    Ok(())
}

fn read_text(path: &std::path::Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))
}

fn check(
    file: &std::path::Path,
    particlex: bool,
    timeline: Option<&std::path::Path>,
) -> Result<(), String> {
    let case = if particlex {
        read_case(file, particlex, timeline)?
    } else {
        let name = file.display().to_string();
        match magbed::case::check::check_toml(&read_text(file)?, &name) {
            Ok(case) => case,
            Err(errors) => {
                for e in &errors {
                    eprintln!("error: {e}");
                }
                return Err(match errors.len() {
                    1 => format!("{name}: 1 error"),
                    n => format!("{name}: {n} errors"),
                });
            }
        }
    };
    for w in case.warnings() {
        eprintln!("warning: {w}");
    }
    say(&toml::to_string(&case).map_err(|e| e.to_string())?);
    Ok(())
}

fn oracle_eval() -> Result<(), String> {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for (n, line) in stdin.lock().lines().enumerate() {
        let answer = match line {
            Ok(l) if l.trim().is_empty() => continue,
            Ok(l) => magbed::oracle::eval_line(&l),
            Err(e) => json!({ "error": format!("line {}: cannot read: {e}", n + 1) }),
        };
        if writeln!(out, "{answer}").is_err() {
            // The reader went away: stop quietly.
            return Ok(());
        }
    }
    Ok(())
}
