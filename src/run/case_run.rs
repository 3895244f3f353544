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
use super::coupled::{Coupled, RunError};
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
    if let Some(every) = options.checkpoint_every
        && !(every.is_finite() && every > 0.0)
    {
        return Err(RunError::BadOption {
            option: "checkpoint interval",
            value: format!("{every} s"),
            allowed: "must be a finite number of seconds > 0",
        });
    }
    std::fs::create_dir_all(out).map_err(|e| io_error(out, e))?;
    let every = options.checkpoint_every.unwrap_or(f64::INFINITY);
    let (mut coupled, mut c, restarted_from) = match restart {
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
    };
    let mut series = Series::open(out, restart.map(|_| c.series_bytes))?;
    // Warnings that arose during the run; the first unstable explicit drag is one.
    let mut run_warnings: Vec<String> = Vec::new();
    let start_voidage = voidage_from_height(coupled.engine().state().positions(), case)?;
    let start_interior = interior_voidage(coupled.engine().state().positions(), case)?;
    if restart.is_none()
        && let Some(w) = dense_start_warning(case, start_interior.unwrap_or(start_voidage))
    {
        progress.warn(&w);
        run_warnings.push(w);
    }
    let started = Instant::now();
    let start_step = coupled.engine().step_count();
    let end = case.control.end_time;
    let frame_dt = if case.output.frame_rate > 0.0 {
        1.0 / case.output.frame_rate
    } else {
        f64::INFINITY
    };
    let dt = coupled.fluid().config.dt;
    let mut good = coupled.snapshot();
    let mut good_c = c.clone();
    let mut last_checkpoint: Option<PathBuf> = None;
    // The error that stopped the loop, and whether the state must go back to the last good
    // one (the failed step left it partly advanced).
    let mut failure: Option<(RunError, bool)> = None;
    let mut drag_warned = false;
    let drag_limit = super::DragStiffness::limit(case.method.integrator);
    // The stiffest explicit exchange so far and when, told with an error.
    let mut stiffest_exchange: Option<(super::ExchangeStiffness, f64)> = None;
    while coupled.fluid().state.time < end - 0.5 * dt {
        if coupled.fluid().state.time >= c.next_frame - 1e-12 {
            if let Err(e) = write_frames(&coupled, case, out, &c.frames.to_string())
                .and_then(|()| add_radial_frame(&coupled, case, &mut c))
            {
                failure = Some((e, false));
                break;
            }
            c.frames += 1;
            c.next_frame += frame_dt;
        }
        c.series_bytes = series.bytes();
        coupled.snapshot_into(&mut good);
        good_c.clone_from(&c);
        let report = match coupled.fluid_step() {
            Ok(r) => r,
            Err(e) => {
                failure = Some((e, true));
                break;
            }
        };
        c.fluid_steps += 1;
        if let Some(s) = report.explicit_drag
            && s.value > drag_limit
            && !drag_warned
        {
            let w = unstable_drag_warning(&s, drag_limit, coupled.fluid().state.time);
            progress.warn(&w);
            run_warnings.push(w);
            drag_warned = true;
        }
        if let Some(s) = report.explicit_exchange
            && stiffest_exchange
                .is_none_or(|(t, _): (super::ExchangeStiffness, f64)| s.value > t.value)
        {
            stiffest_exchange = Some((s, coupled.fluid().state.time));
        }
        if case.checks.every > 0
            && c.fluid_steps % case.checks.every == 0
            && let Err(v) = invariants::check(&coupled, &report, c.fluid_steps)
        {
            failure = Some((v.into(), true));
            break;
        }
        let row = match series_row(&coupled, &report, case).and_then(|row| {
            series.append(&row)?;
            Ok(row)
        }) {
            Ok(row) => row,
            Err(e) => {
                failure = Some((e, true));
                break;
            }
        };
        progress.update(coupled.fluid().state.time, end, &row);
        c.last_row = Some(row);
        c.series_bytes = series.bytes();
        if coupled.fluid().state.time >= c.next_checkpoint - 1e-12 {
            while c.next_checkpoint <= coupled.fluid().state.time + 1e-12 {
                c.next_checkpoint += every;
            }
            match series
                .flush()
                .and_then(|()| write_checkpoint(&coupled, case, &c, out))
            {
                Ok(path) => {
                    checkpoint::prune(&out.join("checkpoints"), options.keep_checkpoints);
                    last_checkpoint = Some(path);
                }
                Err(e) => {
                    failure = Some((e, false));
                    break;
                }
            }
        }
        if let Some(stop) = &options.stop {
            let signal = stop.load(Ordering::SeqCst);
            if signal != 0 {
                failure = Some((
                    RunError::Interrupted {
                        signal: signal as i32,
                        time: coupled.fluid().state.time,
                        fluid_step: c.fluid_steps,
                    },
                    false,
                ));
                break;
            }
        }
    }
    // The end: the final frame, the radial map and the final checkpoint. A failure to write
    // them is a failure of the run like any other (the state is good: nothing goes back).
    if failure.is_none() {
        let before_final_frame = c.clone();
        let finished = series
            .flush()
            .and_then(|()| write_frames(&coupled, case, out, &c.frames.to_string()))
            .and_then(|()| {
                let mut with_last = c.clone();
                add_radial_frame(&coupled, case, &mut with_last)?;
                write_radial_map(&with_last.radial, out)
            });
        match finished {
            Ok(()) => {
                c.frames += 1;
                if options.checkpoint_every.is_some() {
                    match write_checkpoint(&coupled, case, &before_final_frame, out) {
                        Ok(path) => last_checkpoint = Some(path),
                        Err(e) => failure = Some((e, false)),
                    }
                }
            }
            Err(e) => failure = Some((e, false)),
        }
    }
    let mut status = "completed";
    let mut error = None;
    let outcome = match failure {
        None => Ok(()),
        Some((e, back)) => {
            if back {
                // The snapshot was taken of this very bed, so it always fits.
                let _ = coupled.restore(&good);
                c = good_c;
            }
            status = if matches!(e, RunError::Interrupted { .. }) {
                "interrupted"
            } else {
                "failed"
            };
            let mut message = e.to_string();
            if drag_warned {
                message.push_str(&format!(
                    " (after the warning: {UNSTABLE_DRAG}; method.implicit_drag = true, magbed run --implicit-drag, treats the drag implicitly)"
                ));
            }
            if let Some((s, t)) = stiffest_exchange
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
            let _ = series.flush();
            // An interrupted run's radial map so far (a failed run's frames may not be).
            if matches!(e, RunError::Interrupted { .. })
                && let Err(w) = write_radial_map(&c.radial, out)
            {
                message.push_str(&format!("; the radial map could not be written: {w}"));
            }
            if back && let Err(w) = write_frames(&coupled, case, out, "last_good") {
                message.push_str(&format!("; the last good frames could not be written: {w}"));
            }
            match write_checkpoint(&coupled, case, &c, out) {
                Ok(path) => last_checkpoint = Some(path),
                Err(w) => {
                    message.push_str(&format!("; the final checkpoint could not be written: {w}"))
                }
            }
            progress.failed(&message);
            error = Some(message);
            Err(e)
        }
    };
    progress.finish();
    let wall = started.elapsed().as_secs_f64();
    let final_bed = write_final_bed(&coupled, case, status, out).ok();
    let particle_steps = coupled.engine().step_count();
    let n = coupled.engine().state().len();
    let last = c.last_row.as_ref();
    let state_sha256 = coupled.state_sha256()?;
    let summary = Summary {
        case: case.name.clone(),
        particles: n,
        time: coupled.fluid().state.time,
        fluid_steps: c.fluid_steps,
        particle_steps,
        bed_height: last.map_or(0.0, |r| r.bed_height),
        voidage_from_height: last.map_or(1.0, |r| r.voidage_from_height),
        start_voidage_from_height: start_voidage,
        start_voidage_interior: start_interior,
        final_bed: final_bed.map(|p| p.display().to_string()),
        drag_factor: coupled.config().forces.drag_factor,
        wall_seconds: wall,
        particle_steps_per_second: if wall > 0.0 {
            n as f64 * (particle_steps - start_step) as f64 / wall
        } else {
            0.0
        },
        frames: c.frames,
        warnings: case.warnings().into_iter().chain(run_warnings).collect(),
        status: status.into(),
        error,
        state_sha256,
        final_checkpoint: last_checkpoint.map(|p| p.display().to_string()),
        restarted_from,
        output_folder: out.display().to_string(),
        inputs: SummaryInputs::of(case),
        units: summary_units(),
    };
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
