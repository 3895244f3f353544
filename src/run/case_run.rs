//! A case file turned into a coupled run, and the run with its outputs.
//!
//! [`build`] ([`super::assemble`]) maps every section of a [`Case`] onto the particle
//! engine, the fluid solver and the coupling; [`run`] (this file: the loop) advances it to
//! the end time, writing into the output folder ([`super::records`], [`super::frames`]):
//!
//! - `particles_NNNNN.vtk`, `fluid_NNNNN.vtk` — frames at `output.frame_rate` per simulated
//!   second, atomically written, their fields named after App. C.2's identifiers:
//!
//!   | frame | field | App. C.2 | unit |
//!   |---|---|---|---|
//!   | particles | points | 1321–1323 `PARTICLE.X/Y/Z` | m |
//!   | particles | `id` | — (the bead's index at the start; the engine re-sorts its beads) | — |
//!   | particles | `radius` | 1310 `PARTICLE.RADIUS` | m |
//!   | particles | `velocity` | 1331–1333 `PARTICLE.VELOCITY.*` | m/s |
//!   | particles | `angular_velocity` | 1361–1363 `PARTICLE.ANG.VEL.*` | rad/s |
//!   | particles | `force` | 1381–1383 `PARTICLE.FORCE.*` (all forces of the last step) | N |
//!   | particles | `torque` | 1391–1393 `PARTICLE.TORQUE.*` | N·m |
//!   | particles | `dipole` | 1451–1453 `PARTICLE.DIPOLE.*` | A·m² |
//!   | particles | `fluid_voidage` | 1701 `FLUID.2.PARTICLE.VOIDAGE` | — |
//!   | particles | `fluid_velocity` | 1711–1713 `FLUID.2.PARTICLE.U*` (interstitial) | m/s |
//!   | particles | `reynolds` | 1499 `PARTICLE.REYNOLDS` (Eq. 2.2-8) | — |
//!   | particles | `reynolds_rotation` | 1498 `PARTICLE.REYNOLDS.ROTATION` (Eq. 2.2-17) | — |
//!   | fluid (cells) | `voidage` | 1511 `FLUID.VOIDAGE` | — |
//!   | fluid (cells) | `pressure` | 1530 `FLUID.PRESSURE` | Pa |
//!   | fluid (cells) | `fluid_velocity` | 1520 `FLUID.U` (mean of the two faces) | m/s |
//!   | fluid (cells) | `residual_mass` | 1670 `FLUID.RESIDUAL.MASS` (Eq. 4.2-19) | m³/s |
//!
//!   `particles.vtk.series` and `fluid.vtk.series` list every numbered frame with its time
//!   ([`crate::output::series`]), which frames and CSV files show rounded to the decimals of
//!   the fluid step ([`crate::output::series::frame_time`]).
//!   The interpolated fluid and the Reynolds numbers are those of the frame's fields
//!   ([`Coupled::particle_fluid`]); the momentum residuals (1671–1673) are in the time series,
//!   summed over the nodes (their matrices are not kept between steps);
//! - `timeseries.csv` — one row per fluid step: time, inlet factor, bed height (95 % per
//!   column, averaged), the voidage that height implies `1 − N V_p/(A H)`, the bed pressure
//!   drop (centre-line pressure of the first row minus the top row), the voidage of the
//!   virtual pressure probe (Eq. 5.1-2 on the centre line; under the thesis's formulation the
//!   fluid's dynamic pressure gradient is `(1−ε)Δρg/ε`, so this reads low — K-3), p-p and p-w contacts,
//!   the mass residual before and after correction, the three momentum residuals (App. C.2
//!   `FLUID.RESIDUAL.UX/UY/UZ`), pressure-correction sweeps, lift skips, the share of the
//!   beads' weight the fluid carries (from the beads and from the pressure drop), and with
//!   the explicit coupling how stiff its exchange and the beads' drag are;
//! - `probe_NNNNN.csv` — with every frame, the virtual pressure probe's profile along the
//!   centre line: pressure and dynamic pressure (Eq. 5.1-1, D-11) per cell row, and which
//!   rows the Eq. 5.1-2 slope is fitted on (the time series' `probe_gradient`);
//! - `radial_map.csv` — App. E's radial distribution map of the bed (neighbours around
//!   each bead by distance and angle from the field), accumulated at every frame from
//!   `output.radial_start` (not written if no bead lies 8 r_p inside the bed; `magbed
//!   radial`, [`crate::run::radial`], maps a run's checkpoints with a shorter reach);
//! - `final_bed.txt` — the bed at the end (Particle-X's WRITEPARTLOC), a bed file that
//!   `method.initial_positions = { kind = "file", path = ... }` starts another run from;
//! - `summary.json` — the final figures and the throughput (particle-steps per second), the
//!   digest of the final state (`state_sha256`, [`super::CoupledSnapshot::sha256`]: two runs
//!   that end in the same state bit for bit, and only those, share it), the folder written,
//!   the main inputs and the units of the dimensional figures.
//!
//! Every CSV column with a unit names it in its header (`time_s`, `bed_height_m`,
//! `pressure_drop_pa`, `probe_gradient_pa_per_m`, `mass_residual_m3_per_s`,
//! `residual_ux_n`, …); the others are pure numbers or counts.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use super::checkpoint::{self, Checkpoint, RunCounters};
use super::coupled::{Coupled, CoupledSnapshot, RunError};
use super::invariants;
use crate::case::Case;
use crate::output::OutputError;

/// An output file's I/O error as a [`RunError::Output`] naming the file.
pub(super) fn io_error(path: &Path, e: impl std::fmt::Display) -> RunError {
    RunError::Output(OutputError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

pub use super::assemble::*;
pub use super::frames::*;
pub use super::records::*;

/// How a run is driven besides its case.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Simulated seconds between checkpoints; `None` writes only the final one of a failure
    /// or an interrupt. With checkpoints on, a completed run also ends with one, so that it
    /// can be extended (`--restart` with a later end time).
    pub checkpoint_every: Option<f64>,
    /// How many periodic checkpoints are kept (the newest; at least 1).
    pub keep_checkpoints: usize,
    /// A signal number set by a signal handler (0: go on). It is read after every fluid
    /// step; when set the run writes a checkpoint and a summary and stops with
    /// [`RunError::Interrupted`].
    pub stop: Option<Arc<AtomicUsize>>,
}

impl Default for RunOptions {
    fn default() -> Self {
        RunOptions {
            checkpoint_every: None,
            keep_checkpoints: 3,
            stop: None,
        }
    }
}

/// The words that mark the unstable-drag warning.
const UNSTABLE_DRAG: &str = "explicit particle drag is unstable";

/// The warning for the first fluid step whose stiffest explicit particle drag `s` exceeds
/// the integrator's `limit` ([`super::DragStiffness`]), at simulated time `time` (s).
fn unstable_drag_warning(s: &super::DragStiffness, limit: f64, time: f64) -> String {
    format!(
        "t = {time:.4} s: {UNSTABLE_DRAG}: bead {} at ({:.4}, {:.4}, {:.4}) m has Δt K/m = {:.3}, above the integrator's limit {limit}, so its slip grows instead of decaying (docs/DEVIATIONS.md R-15); method.implicit_drag = true (magbed run --implicit-drag) integrates it implicitly",
        s.particle, s.position.x, s.position.y, s.position.z, s.value
    )
}

/// Runs a case to its end time, writing the outputs into `out` (created if missing);
/// [`run_with`] with the default options and no restart.
pub fn run(
    case: &Case,
    base: &Path,
    out: &Path,
    progress: &mut dyn Progress,
) -> Result<Summary, RunError> {
    run_with(case, base, out, &RunOptions::default(), None, progress)
}

/// A writer that counts the bytes passed through it.
struct Counting<W> {
    inner: W,
    bytes: u64,
}

impl<W: Write> Write for Counting<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// The open time series, counting its bytes so that a checkpoint can record where the file
/// stands.
struct Series {
    path: PathBuf,
    rows: csv::Writer<Counting<BufWriter<File>>>,
}

impl Series {
    fn err(&self, e: impl std::fmt::Display) -> RunError {
        io_error(&self.path, e)
    }

    /// A new `timeseries.csv`, or the one of a restarted run cut back to `bytes`. A restart
    /// into a folder without a time series (another folder than the run's own) starts a new
    /// one there, from the restart on.
    fn open(out: &Path, restart_bytes: Option<u64>) -> Result<Series, RunError> {
        let path = out.join("timeseries.csv");
        let err = |e: std::io::Error| io_error(&path, e);
        let restart_bytes = restart_bytes.filter(|_| path.exists());
        let (file, bytes) = match restart_bytes {
            None => (File::create(&path).map_err(err)?, 0),
            Some(bytes) => {
                let mut file = std::fs::OpenOptions::new()
                    .read(true)
                    .write(true)
                    .open(&path)
                    .map_err(err)?;
                let len = file.metadata().map_err(err)?.len();
                if len < bytes {
                    return Err(RunError::SeriesShorter {
                        path: path.clone(),
                        len,
                        recorded: bytes,
                    });
                }
                file.set_len(bytes).map_err(err)?;
                file.seek(SeekFrom::End(0)).map_err(err)?;
                (file, bytes)
            }
        };
        let rows = csv::WriterBuilder::new()
            .has_headers(bytes == 0)
            .from_writer(Counting {
                inner: BufWriter::new(file),
                bytes,
            });
        Ok(Series { path, rows })
    }

    /// Bytes of the file so far (after [`Series::append`], all of them are with the file).
    fn bytes(&self) -> u64 {
        self.rows.get_ref().bytes
    }

    fn append(&mut self, row: &SeriesRow) -> Result<(), RunError> {
        self.rows.serialize(row).map_err(|e| self.err(e))?;
        // Hands the row to the file (and counts it); the csv writer keeps nothing back.
        self.rows.flush().map_err(|e| self.err(e))
    }

    fn flush(&mut self) -> Result<(), RunError> {
        self.rows.flush().map_err(|e| self.err(e))
    }
}

/// Writes the run's present bed to `out/final_bed.txt` (Particle-X's WRITEPARTLOC at the
/// end of a run, App. B.2) as a [`BedFile`] of positions and velocities; returns its path.
fn write_final_bed(
    coupled: &Coupled,
    case: &Case,
    status: &str,
    out: &Path,
) -> Result<PathBuf, RunError> {
    let st = coupled.engine().state();
    let path = out.join("final_bed.txt");
    let header = format!(
        "magbed bed file: {} beads of radius {} m at t = {} s ({status}) of case \"{}\"",
        st.len(),
        case.particles.radius,
        coupled.fluid().state.time,
        case.name
    );
    let text = crate::particles::state::format_bed(st.positions(), st.velocities(), &header);
    crate::output::write_atomically(&path, text.as_bytes())?;
    Ok(path)
}

/// Writes a checkpoint of the run's present state into `out/checkpoints/`; returns its path.
fn write_checkpoint(
    coupled: &Coupled,
    case: &Case,
    counters: &RunCounters,
    out: &Path,
) -> Result<PathBuf, RunError> {
    let dir = out.join("checkpoints");
    std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
    let path = dir.join(checkpoint::file_name(counters.fluid_steps));
    Checkpoint {
        magbed_version: checkpoint::MAGBED_VERSION.into(),
        case_hash: checkpoint::case_hash(case),
        case_toml: checkpoint::case_toml(case),
        counters: counters.clone(),
        state: coupled.snapshot(),
    }
    .write(&path)?;
    Ok(path)
}

/// What a failed run with the explicit coupling says of its stiffest exchange `s` (at
/// simulated time `time`, s): a fact for the reader, not a diagnosis. `Δt_f β/(ρf ε V)` is
/// what the exchange alone would do to the fluid's slip per fluid step; the fluid's implicit
/// terms and the pressure correction damp it (the embedded default case runs stably at 2.3),
/// the thesis's sample diverges after 10 (docs/DEVIATIONS.md R-11).
fn exchange_note(s: &super::ExchangeStiffness, time: f64) -> String {
    let [i, j, k] = s.cell;
    format!(
        "the explicit drag exchange of App. B.2 (R-11) reached Δt_f β/(ρf ε V) = {:.3} in fluid cell ({i}, {j}, {k}) (ε {:.3}) at t = {time:.4} s; method.implicit_drag = true (magbed run --implicit-drag) treats it implicitly",
        s.value, s.voidage
    )
}

/// Runs a case to its end time, writing the outputs into `out` (created if missing), from
/// its initial state or from a checkpoint (`restart`: the checkpoint and its path).
///
/// A restart refuses a checkpoint of another case ([`Checkpoint::check_case`]), cuts
/// `timeseries.csv` back to where it stood at the checkpoint and continues the frame
/// numbering: a run of 2T and a run of T restarted to 2T give the same files byte for
/// byte (`tests/checkpoint_restart.rs`). Restarted into another folder (one without a
/// `timeseries.csv`), the run writes its series there from the restart on, with a header,
/// and its frames with the numbers they would have had in the run's own folder.
///
/// On a failure (a particle leaving, a NaN, a fluid solve not converging beyond its cap, a
/// violated invariant) the last good state (before the failed fluid step) is put back and
/// written as a checkpoint and as `particles_last_good.vtk` / `fluid_last_good.vtk`; on an
/// interrupt ([`RunOptions::stop`]) the present state is checkpointed. Either way the time
/// series is flushed, `summary.json` says what happened, and the error is returned.
///
/// The first fluid step whose explicitly integrated particle drag is unstable (`Δt K/m`
/// above the integrator's limit, [`super::DragStiffness`], R-15) gives a warning through
/// [`Progress::warn`] and in `summary.json`, and an error after it says so.
pub fn run_with(
    case: &Case,
    base: &Path,
    out: &Path,
    options: &RunOptions,
    restart: Option<(&Checkpoint, &Path)>,
    progress: &mut dyn Progress,
) -> Result<Summary, RunError> {
    let every = checkpoint_interval(options)?;
    std::fs::create_dir_all(out).map_err(|e| io_error(out, e))?;
    let (coupled, counters, restarted_from) = start(case, base, every, restart)?;
    let mut run = Running::open(
        case,
        out,
        options,
        every,
        coupled,
        counters,
        restart.is_some(),
    )?;
    let at_start = run.start_figures(restart.is_none(), progress)?;
    let (failure, good) = run.advance(progress);
    let failure = failure.or_else(|| run.close_completed());
    let (status, error, outcome) = match failure {
        None => ("completed", None, Ok(())),
        Some((e, back)) => {
            let (status, message) = run.close_failed(&e, back.then_some(good), progress);
            (status, Some(message), Err(e))
        }
    };
    progress.finish();
    let summary = run.summary(status, error, &at_start, restarted_from)?;
    let mut json = serde_json::to_string_pretty(&summary).map_err(|e| RunError::Serialise {
        what: "the summary",
        reason: e.to_string(),
    })?;
    json.push('\n');
    let written = crate::output::write_atomically(&out.join("summary.json"), json.as_bytes());
    // A run that failed reports its own error (its summary may be what could not be written:
    // the caller finds no summary.json); a completed one, that its summary was not written.
    outcome?;
    written?;
    Ok(summary)
}

/// The checkpoint interval of `options` in simulated seconds (infinite: no periodic
/// checkpoints); an interval that is not a finite number of seconds > 0 is refused.
fn checkpoint_interval(options: &RunOptions) -> Result<f64, RunError> {
    if let Some(every) = options.checkpoint_every
        && !(every.is_finite() && every > 0.0)
    {
        return Err(RunError::BadOption {
            option: "checkpoint interval",
            value: format!("{every} s"),
            allowed: "must be a finite number of seconds > 0",
        });
    }
    Ok(options.checkpoint_every.unwrap_or(f64::INFINITY))
}

/// The start or the restart: the case built into a coupled bed with fresh counters (the
/// first periodic checkpoint `every` seconds on), or a checkpoint of this case put back
/// with its counters (the next periodic checkpoint `every` seconds on if it had none); and
/// the path of the checkpoint restarted from.
fn start(
    case: &Case,
    base: &Path,
    every: f64,
    restart: Option<(&Checkpoint, &Path)>,
) -> Result<(Coupled, RunCounters, Option<String>), RunError> {
    Ok(match restart {
        None => (
            build(case, base)?,
            RunCounters {
                fluid_steps: 0,
                frames: 0,
                next_frame: 0.0,
                next_checkpoint: every,
                series_bytes: 0,
                last_row: None,
                radial: radial_map(case)?,
            },
            None,
        ),
        Some((ck, path)) => {
            ck.check_case(case, path)?;
            let mut coupled = assemble(case, ck.state.engine.state().positions().to_vec())?;
            coupled.restore(&ck.state)?;
            let mut counters = ck.counters.clone();
            if !counters.next_checkpoint.is_finite() {
                counters.next_checkpoint = coupled.fluid().state.time + every;
            }
            (coupled, counters, Some(path.display().to_string()))
        }
    })
}

/// The error that stopped the loop, and whether the state must go back to the last good
/// one (the failed step left it partly advanced).
type Failure = (RunError, bool);

/// The state before the fluid step under way and its counters: what a failed step puts
/// back.
struct LastGood {
    state: CoupledSnapshot,
    counters: RunCounters,
}

/// What the summary keeps of the run's start: the voidages of the bed it starts from, when
/// it started and the particle steps done before (a restart's).
struct AtStart {
    voidage: f64,
    interior: Option<f64>,
    instant: Instant,
    step: u64,
}

/// A run under way: its case, folder and options, the coupled bed with its counters, the
/// open time series, and what the run gathers for its summary and its error.
struct Running<'a> {
    case: &'a Case,
    out: &'a Path,
    options: &'a RunOptions,
    /// Simulated seconds between periodic checkpoints (infinite: none).
    every: f64,
    /// The case's end time, s.
    end: f64,
    /// Simulated seconds between frames (infinite: none).
    frame_dt: f64,
    /// The integrator's limit of the explicit particle drag's `Δt K/m`.
    drag_limit: f64,
    coupled: Coupled,
    c: RunCounters,
    series: Series,
    /// Warnings that arose during the run; the first unstable explicit drag is one.
    warnings: Vec<String>,
    /// The checkpoint written last, if any (the summary's `final_checkpoint`).
    last_checkpoint: Option<PathBuf>,
    /// Whether the unstable-drag warning was given.
    drag_warned: bool,
    /// The stiffest explicit exchange so far and when, told with an error.
    stiffest_exchange: Option<(super::ExchangeStiffness, f64)>,
}

impl<'a> Running<'a> {
    /// The run's outputs opened for the coupled bed and its counters: `timeseries.csv`, new
    /// or (`restarted`) cut back to where it stood at the checkpoint ([`Series::open`]).
    fn open(
        case: &'a Case,
        out: &'a Path,
        options: &'a RunOptions,
        every: f64,
        coupled: Coupled,
        c: RunCounters,
        restarted: bool,
    ) -> Result<Running<'a>, RunError> {
        let series = Series::open(out, restarted.then_some(c.series_bytes))?;
        Ok(Running {
            case,
            out,
            options,
            every,
            end: case.control.end_time,
            frame_dt: if case.output.frame_rate > 0.0 {
                1.0 / case.output.frame_rate
            } else {
                f64::INFINITY
            },
            drag_limit: super::DragStiffness::limit(case.method.integrator),
            coupled,
            c,
            series,
            warnings: Vec::new(),
            last_checkpoint: None,
            drag_warned: false,
            stiffest_exchange: None,
        })
    }

    /// The start's figures: the voidages of the bed the run starts from, with the warning of
    /// a close-packed start denser than random close packing (`fresh`: not on a restart),
    /// then the clock started and the particle steps done so far.
    fn start_figures(
        &mut self,
        fresh: bool,
        progress: &mut dyn Progress,
    ) -> Result<AtStart, RunError> {
        let voidage = voidage_from_height(self.coupled.engine().state().positions(), self.case)?;
        let interior = interior_voidage(self.coupled.engine().state().positions(), self.case)?;
        if fresh && let Some(w) = dense_start_warning(self.case, interior.unwrap_or(voidage)) {
            progress.warn(&w);
            self.warnings.push(w);
        }
        Ok(AtStart {
            voidage,
            interior,
            instant: Instant::now(),
            step: self.coupled.engine().step_count(),
        })
    }

    /// The loop: fluid steps ([`Running::step`]) until the end time or a failure; returns
    /// the failure, if any, and the last good state.
    fn advance(&mut self, progress: &mut dyn Progress) -> (Option<Failure>, LastGood) {
        let dt = self.coupled.fluid().config.dt;
        let mut good = LastGood {
            state: self.coupled.snapshot(),
            counters: self.c.clone(),
        };
        while self.coupled.fluid().state.time < self.end - 0.5 * dt {
            if let Err(failure) = self.step(&mut good, progress) {
                return (Some(failure), good);
            }
        }
        (None, good)
    }

    /// One iteration of the loop: the frame if one is due, the state kept as the last good
    /// one, the fluid step, its stiffness watched, the run-time checks if due, its row of the
    /// time series, the periodic checkpoint if due, and the stop signal.
    fn step(&mut self, good: &mut LastGood, progress: &mut dyn Progress) -> Result<(), Failure> {
        if self.coupled.fluid().state.time >= self.c.next_frame - 1e-12 {
            self.frame().map_err(|e| (e, false))?;
        }
        self.c.series_bytes = self.series.bytes();
        self.coupled.snapshot_into(&mut good.state);
        good.counters.clone_from(&self.c);
        let report = self.coupled.fluid_step().map_err(|e| (e, true))?;
        self.c.fluid_steps += 1;
        self.watch_stiffness(&report, progress);
        if self.case.checks.every > 0
            && self.c.fluid_steps.is_multiple_of(self.case.checks.every)
            && let Err(v) = invariants::check(&self.coupled, &report, self.c.fluid_steps)
        {
            return Err((v.into(), true));
        }
        self.record(&report, progress).map_err(|e| (e, true))?;
        self.checkpoint_if_due().map_err(|e| (e, false))?;
        self.check_stop().map_err(|e| (e, false))
    }

    /// The frame that is due: its files written, added to the radial map, and the next one
    /// set.
    fn frame(&mut self) -> Result<(), RunError> {
        write_frames(
            &self.coupled,
            self.case,
            self.out,
            &self.c.frames.to_string(),
        )
        .and_then(|()| add_radial_frame(&self.coupled, self.case, &mut self.c))?;
        self.c.frames += 1;
        self.c.next_frame += self.frame_dt;
        Ok(())
    }

    /// How stiff the explicit coupling of the step (`report`) was: the warning of the first
    /// unstable explicit particle drag, and the stiffest explicit exchange so far
    ///
    fn watch_stiffness(&mut self, report: &super::CoupledReport, progress: &mut dyn Progress) {
        if let Some(s) = report.explicit_drag
            && s.value > self.drag_limit
            && !self.drag_warned
        {
            let w = unstable_drag_warning(&s, self.drag_limit, self.coupled.fluid().state.time);
            progress.warn(&w);
            self.warnings.push(w);
            self.drag_warned = true;
        }
        if let Some(s) = report.explicit_exchange
            && self
                .stiffest_exchange
                .is_none_or(|(t, _): (super::ExchangeStiffness, f64)| s.value > t.value)
        {
            self.stiffest_exchange = Some((s, self.coupled.fluid().state.time));
        }
    }

    /// The step's row of the time series: appended to `timeseries.csv`, told to the
    /// progress, and kept in the counters with the file's length.
    fn record(
        &mut self,
        report: &super::CoupledReport,
        progress: &mut dyn Progress,
    ) -> Result<(), RunError> {
        let row = series_row(&self.coupled, report, self.case).and_then(|row| {
            self.series.append(&row)?;
            Ok(row)
        })?;
        progress.update(self.coupled.fluid().state.time, self.end, &row);
        self.c.last_row = Some(row);
        self.c.series_bytes = self.series.bytes();
        Ok(())
    }

    /// The periodic checkpoint if one is due: the next one set, the time series flushed, the
    /// checkpoint written and the older ones beyond [`RunOptions::keep_checkpoints`] removed.
    fn checkpoint_if_due(&mut self) -> Result<(), RunError> {
        if self.coupled.fluid().state.time >= self.c.next_checkpoint - 1e-12 {
            while self.c.next_checkpoint <= self.coupled.fluid().state.time + 1e-12 {
                self.c.next_checkpoint += self.every;
            }
            let path = self
                .series
                .flush()
                .and_then(|()| write_checkpoint(&self.coupled, self.case, &self.c, self.out))?;
            checkpoint::prune(&self.out.join("checkpoints"), self.options.keep_checkpoints);
            self.last_checkpoint = Some(path);
        }
        Ok(())
    }

    /// The stop signal ([`RunOptions::stop`]): once set, [`RunError::Interrupted`].
    fn check_stop(&self) -> Result<(), RunError> {
        if let Some(stop) = &self.options.stop {
            let signal = stop.load(Ordering::SeqCst);
            if signal != 0 {
                return Err(RunError::Interrupted {
                    signal: signal as i32,
                    time: self.coupled.fluid().state.time,
                    fluid_step: self.c.fluid_steps,
                });
            }
        }
        Ok(())
    }

    /// The end of a run that reached its end time: the final frame, the radial map and the
    /// final checkpoint. A failure to write them is a failure of the run like any other (the
    /// state is good: nothing goes back).
    fn close_completed(&mut self) -> Option<Failure> {
        let before_final_frame = self.c.clone();
        let finished = self
            .series
            .flush()
            .and_then(|()| {
                write_frames(
                    &self.coupled,
                    self.case,
                    self.out,
                    &self.c.frames.to_string(),
                )
            })
            .and_then(|()| {
                let mut with_last = self.c.clone();
                add_radial_frame(&self.coupled, self.case, &mut with_last)?;
                write_radial_map(&with_last.radial, self.out)
            });
        match finished {
            Ok(()) => {
                self.c.frames += 1;
                if self.options.checkpoint_every.is_some() {
                    match write_checkpoint(&self.coupled, self.case, &before_final_frame, self.out)
                    {
                        Ok(path) => self.last_checkpoint = Some(path),
                        Err(e) => return Some((e, false)),
                    }
                }
                None
            }
            Err(e) => Some((e, false)),
        }
    }

    /// The end of a run stopped by `e`: the last good state put back (`good`: the failed
    /// step left the state partly advanced), the time series flushed, an interrupted run's
    /// radial map, the last good frames and the final checkpoint written, and the message
    /// ([`Running::failure_message`], with what could not be written) told to the progress.
    /// Returns the run's status and the message.
    fn close_failed(
        &mut self,
        e: &RunError,
        good: Option<LastGood>,
        progress: &mut dyn Progress,
    ) -> (&'static str, String) {
        let back = good.is_some();
        if let Some(good) = good {
            // The snapshot was taken of this very bed, so it always fits.
            let _ = self.coupled.restore(&good.state);
            self.c = good.counters;
        }
        let status = if matches!(e, RunError::Interrupted { .. }) {
            "interrupted"
        } else {
            "failed"
        };
        let mut message = self.failure_message(e);
        let _ = self.series.flush();
        // An interrupted run's radial map so far (a failed run's frames may not be).
        if matches!(e, RunError::Interrupted { .. })
            && let Err(w) = write_radial_map(&self.c.radial, self.out)
        {
            message.push_str(&format!("; the radial map could not be written: {w}"));
        }
        if back && let Err(w) = write_frames(&self.coupled, self.case, self.out, "last_good") {
            message.push_str(&format!("; the last good frames could not be written: {w}"));
        }
        match write_checkpoint(&self.coupled, self.case, &self.c, self.out) {
            Ok(path) => self.last_checkpoint = Some(path),
            Err(w) => {
                message.push_str(&format!("; the final checkpoint could not be written: {w}"))
            }
        }
        progress.failed(&message);
        (status, message)
    }

    /// The message of the error `e` that stopped the run, with what the run knows of its
    /// cause: the unstable-drag warning given before it, and with an error of the
    /// beads, the fluid, the model or an invariant, the stiffest explicit exchange.
    fn failure_message(&self, e: &RunError) -> String {
        let mut message = e.to_string();
        if self.drag_warned {
            message.push_str(&format!(
                " (after the warning: {UNSTABLE_DRAG}; method.implicit_drag = true, magbed run --implicit-drag, treats the drag implicitly)"
            ));
        }
        if let Some((s, t)) = self.stiffest_exchange
            && matches!(
                e,
                RunError::Particles(_)
                    | RunError::Fluid(_)
                    | RunError::Model(_)
                    | RunError::Invariant(_)
            )
        {
            message.push_str(&format!("; {}", exchange_note(&s, t)));
        }
        message
    }

    /// The run's summary (its `status`, and the `error` of a run that stopped early): the
    /// wall-clock time since the start, the bed written to `final_bed.txt`, the final
    /// figures, the throughput and the digest of the final state.
    fn summary(
        self,
        status: &str,
        error: Option<String>,
        at_start: &AtStart,
        restarted_from: Option<String>,
    ) -> Result<Summary, RunError> {
        let (case, coupled, c) = (self.case, &self.coupled, &self.c);
        let wall = at_start.instant.elapsed().as_secs_f64();
        let final_bed = write_final_bed(coupled, case, status, self.out).ok();
        let particle_steps = coupled.engine().step_count();
        let n = coupled.engine().state().len();
        let last = c.last_row.as_ref();
        let state_sha256 = coupled.state_sha256()?;
        Ok(Summary {
            case: case.name.clone(),
            particles: n,
            time: coupled.fluid().state.time,
            fluid_steps: c.fluid_steps,
            particle_steps,
            bed_height: last.map_or(0.0, |r| r.bed_height),
            voidage_from_height: last.map_or(1.0, |r| r.voidage_from_height),
            start_voidage_from_height: at_start.voidage,
            start_voidage_interior: at_start.interior,
            final_bed: final_bed.map(|p| p.display().to_string()),
            drag_factor: coupled.config().forces.drag_factor,
            wall_seconds: wall,
            particle_steps_per_second: if wall > 0.0 {
                n as f64 * (particle_steps - at_start.step) as f64 / wall
            } else {
                0.0
            },
            frames: c.frames,
            warnings: case.warnings().into_iter().chain(self.warnings).collect(),
            status: status.into(),
            error,
            state_sha256,
            final_checkpoint: self.last_checkpoint.map(|p| p.display().to_string()),
            restarted_from,
            output_folder: self.out.display().to_string(),
            inputs: SummaryInputs::of(case),
            units: summary_units(),
        })
    }
}
