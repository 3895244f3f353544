//! Settling a case's beads into a bed (`magbed settle`): the start Particle-X's
//! `CHOICEPARTICLEPOSITION = 3` reads from `INPUTPARTLOC.TXT`, the positions an earlier run
//! left (App. B.2: `CALL READPARTLOC`, `CALL WRITEPARTLOC`).
//!
//! The beads are placed at random without overlap (`CHOICEPARTICLEPOSITION = 2`,
//! ATOTVOLMTHD, seeded by `method.seed`) and fall through the liquid at rest onto the
//! distributor: the case's own coupled model — gravity, buoyancy, drag, contacts, the
//! dipoles where the case sets a field — with the inlet closed (`u_inlet = 0` and no
//! timeline). The fluid solver runs: the liquid the falling beads displace flows back up
//! through the column as it does in the experiment's, so the beads settle hindered, as a
//! suspension does, and reach the bed at its speed rather than at a lone bead's terminal
//! speed. Under the thesis's explicit coupling (the case's `method`) a settling bed is mild:
//! its slip, and with it the exchange coefficient, falls to zero as it packs.
//!
//! The bed is settled when the beads' kinetic energy per bead has stayed below
//! `tolerance · m g' d_p` (g' = g (1 − ρf/ρp), the buoyancy-reduced gravity; d_p the
//! diameter: the energy a bead gains falling through one diameter) for `hold` consecutive
//! fluid steps.

use std::path::Path;
use std::time::Instant;

use super::assemble::{build, interior_packing, voidage_from_height};
use super::coupled::{Coupled, RunError};
use crate::Vec3;
use crate::analysis::packing::PackingFigures;
use crate::case::{Case, InitialPositions};

/// How a bed is settled ([`settle`]).
#[derive(Debug, Clone, PartialEq)]
pub struct SettleOptions {
    /// The kinetic energy per bead, over `m g' d_p`, below which the bed is at rest (> 0;
    /// default 1e-6: an rms speed of 1.4·10⁻³ √(g' d_p), 0.09 mm/s for the thesis's beads).
    pub tolerance: f64,
    /// Consecutive fluid steps the energy must stay below the tolerance (≥ 1; default 10,
    /// 0.1 s at the thesis's fluid step).
    pub hold: usize,
    /// Simulated seconds after which an unsettled bed is an error (> 0; default 30).
    pub max_time: f64,
    /// Top of the region the beads are poured from, m; `None` takes the case's
    /// `method.initial_positions.height` if it is a random start, else the column's height.
    pub fill_height: Option<f64>,
    /// Go on settling from this bed file (positions and velocities, as a stopped settling
    /// wrote it; relative to the case's folder) instead of pouring afresh. The contacts'
    /// tangential springs and the fluid start afresh from it: a settling stopped and resumed
    /// is not the same bits as one run through.
    pub from: Option<String>,
}

/// How a settling ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SettleStatus {
    /// At rest by the criterion.
    Settled,
    /// Stopped by a signal (its number) before it was at rest: the bed is the one reached.
    Interrupted(i32),
}

impl Default for SettleOptions {
    fn default() -> Self {
        SettleOptions {
            tolerance: 1e-6,
            hold: 10,
            max_time: 30.0,
            fill_height: None,
            from: None,
        }
    }
}

/// One fluid step of the settling, for progress output.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SettleStep {
    /// Simulated time, s.
    pub time: f64,
    /// Kinetic energy per bead over `m g' d_p`.
    pub kinetic: f64,
    /// The voidage from the bed's height ([`voidage_from_height`]).
    pub voidage_from_height: f64,
    /// The fastest bead's speed, m/s, and its height, m.
    pub fastest: (f64, f64),
}

/// What a settling reached ([`settle`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct SettleReport {
    /// At rest, or stopped before.
    pub status: SettleStatus,
    /// Simulated time at which the bed was found at rest, s.
    pub time: f64,
    /// Fluid steps taken.
    pub fluid_steps: usize,
    /// Kinetic energy per bead over `m g' d_p` at the end.
    pub kinetic: f64,
    /// The voidage from the bed's height ([`voidage_from_height`]).
    pub voidage_from_height: f64,
    /// The packing of the bed's interior ([`super::assemble::interior_box`]); `None` for a bed too shallow or
    /// narrow to have one.
    pub interior: Option<PackingFigures>,
    /// The interior box, m: `[lo, hi]`.
    pub interior_box: Option<[[f64; 3]; 2]>,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
}

/// The case as it settles: the inlet closed, the timeline dropped, the beads placed at
/// random (up to `fill_height`, see [`SettleOptions::fill_height`]); everything else is the
/// case's.
pub fn settling_case(case: &Case, fill_height: Option<f64>) -> Case {
    let mut c = case.clone();
    c.column.u_inlet = 0.0;
    c.timeline.clear();
    let height = fill_height.or(match case.method.initial_positions {
        InitialPositions::Random { height } => height,
        _ => None,
    });
    c.method.initial_positions = InitialPositions::Random { height };
    c
}

/// The kinetic energy per bead of a coupled bed over `m g' d_p`.
fn kinetic_ratio(run: &Coupled, case: &Case) -> f64 {
    let st = run.engine().state();
    if st.is_empty() {
        return 0.0;
    }
    let p = &case.particles;
    let g = Vec3::from(case.gravity.g).norm();
    let reduced = g * (1.0 - case.fluid.density / p.density);
    let v2: f64 = st.velocities().iter().map(|v| v.norm_squared()).sum();
    // ½ m v² / (m g' d_p), per bead.
    0.5 * v2 / st.len() as f64 / (reduced * 2.0 * p.radius)
}

/// Pours and settles the beads of `case` ([`settling_case`]) until they are at rest
/// ([`SettleOptions`]); returns the settled run and its report. `base` is the folder the
/// case's relative paths are read from; `progress` is called after every fluid step.
///
/// `stop`, when given, is read after every fluid step (a signal number set by a handler, 0
/// to go on): a non-zero value ends the settling there with [`SettleStatus::Interrupted`]
/// and the bed reached, so that a long settling can be stopped without losing it.
///
/// Errors: the options out of range, a case whose beads sink nowhere (gravity no heavier
/// than the liquid), any error of the coupled run, and a bed not at rest by
/// `max_time` ([`RunError::NotSettled`] with the energy it still had).
pub fn settle(
    case: &Case,
    base: &Path,
    options: &SettleOptions,
    stop: Option<&std::sync::atomic::AtomicUsize>,
    progress: &mut dyn FnMut(&SettleStep),
) -> Result<(Coupled, SettleReport), RunError> {
    if !(options.tolerance.is_finite() && options.tolerance > 0.0) {
        return Err(RunError::BadOption {
            option: "settle tolerance",
            value: options.tolerance.to_string(),
            allowed: "must be a finite number > 0",
        });
    }
    if options.hold == 0 {
        return Err(RunError::BadOption {
            option: "settle hold",
            value: "0".into(),
            allowed: "at least 1 fluid step",
        });
    }
    if !(options.max_time.is_finite() && options.max_time > 0.0) {
        return Err(RunError::BadOption {
            option: "settle max time",
            value: format!("{} s", options.max_time),
            allowed: "must be a finite number of seconds > 0",
        });
    }
    let g = Vec3::from(case.gravity.g).norm();
    if !(g > 0.0 && case.particles.density > case.fluid.density) {
        return Err(RunError::Buoyant {
            particle_density: case.particles.density,
            fluid_density: case.fluid.density,
            g,
        });
    }
    let mut settling = settling_case(case, options.fill_height);
    if let Some(path) = &options.from {
        settling.method.initial_positions = InitialPositions::File { path: path.clone() };
    }
    settling.validate("settle")?;
    let started = Instant::now();
    let mut run = build(&settling, base)?;
    let dt = run.fluid().config.dt;
    let mut below = 0usize;
    let mut steps = 0usize;
    let mut kinetic;
    let mut status = SettleStatus::Settled;
    loop {
        run.fluid_step()?;
        steps += 1;
        kinetic = kinetic_ratio(&run, &settling);
        let time = run.fluid().state.time;
        let st = run.engine().state();
        let voidage = voidage_from_height(st.positions(), &settling)?;
        let fastest =
            st.velocities()
                .iter()
                .zip(st.positions())
                .fold((0.0f64, 0.0f64), |(v, y), (u, p)| {
                    if u.norm() > v {
                        (u.norm(), p.y)
                    } else {
                        (v, y)
                    }
                });
        progress(&SettleStep {
            time,
            kinetic,
            voidage_from_height: voidage,
            fastest,
        });
        if let Some(signal) = stop.map(|s| s.load(std::sync::atomic::Ordering::SeqCst))
            && signal != 0
        {
            status = SettleStatus::Interrupted(signal as i32);
            break;
        }
        below = if kinetic <= options.tolerance {
            below + 1
        } else {
            0
        };
        if below >= options.hold {
            break;
        }
        if time >= options.max_time - 0.5 * dt {
            return Err(RunError::NotSettled {
                time,
                kinetic,
                tolerance: options.tolerance,
            });
        }
    }
    let st = run.engine().state();
    let voidage = voidage_from_height(st.positions(), &settling)?;
    let interior = interior_packing(st.positions(), &settling)?
        .map(|(f, [lo, hi])| (f, [[lo.x, lo.y, lo.z], [hi.x, hi.y, hi.z]]));
    let report = SettleReport {
        status,
        time: run.fluid().state.time,
        fluid_steps: steps,
        kinetic,
        voidage_from_height: voidage,
        interior: interior.map(|(f, _)| f),
        interior_box: interior.map(|(_, b)| b),
        wall_seconds: started.elapsed().as_secs_f64(),
    };
    Ok((run, report))
}

/// The header of a settled bed's file: what was settled, how, and what it reached.
pub fn settled_header(case: &Case, options: &SettleOptions, report: &SettleReport) -> String {
    let interior = match (&report.interior, &report.interior_box) {
        (Some(f), Some(b)) => format!(
            "interior box {b:?} m: voidage {:.4}, coordination {:.3} ({} beads, {} rattlers), mean overlap {:.2e} d_p, largest overlap in the bed {:.2e} d_p",
            f.voidage, f.coordination, f.beads, f.rattlers, f.mean_overlap, f.max_overlap
        ),
        _ => "no interior two diameters from the walls, the floor and the surface".to_string(),
    };
    let reached = match report.status {
        SettleStatus::Settled => "at rest after".to_string(),
        SettleStatus::Interrupted(signal) => {
            format!("NOT yet at rest: stopped by signal {signal} after")
        }
    };
    let start = match &options.from {
        Some(file) => format!("settled on from the bed file {file}"),
        None => format!("poured at random (seed {})", case.method.seed),
    };
    format!(
        "magbed settle: {} beads of radius {} m of case \"{}\", {start} into the liquid at rest\n\
         {reached} {} s ({} fluid steps): kinetic energy per bead {:.3e} m g' d_p (tolerance {:e} for {} fluid steps)\n\
         voidage from the 95 % height {:.4}; {interior}",
        case.particles.count,
        case.particles.radius,
        case.name,
        report.time,
        report.fluid_steps,
        report.kinetic,
        options.tolerance,
        options.hold,
        report.voidage_from_height,
    )
}
