//! A case file turned into a coupled run, and the run with its outputs.
//!
//! [`build`] maps every section of a [`Case`] onto the particle engine, the fluid solver and
//! the coupling; [`run`] advances it to the end time, writing into the output folder:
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

use serde::{Deserialize, Serialize};

use super::checkpoint::{self, Checkpoint, RunCounters};
use super::coupled::{Coupled, CoupledConfig, RunError};
use super::invariants;
use crate::Vec3;
use crate::analysis::{RadialMap, bed_height};
use crate::case::{Case, InitialPositions};
use crate::collision::{ContactLaw, effective_mass};
use crate::coupling::{FluidForceModel, drag_factor_for_field};
use crate::drag::DragCorrection;
use crate::fluid::{
    Field, FluidConfig, FluidSolver, FluidState, Grid, Inlet, InletFactor, sor::SorSettings,
};
use crate::output::{OutputError, vtk};
use crate::particles::state::BedFile;
use crate::particles::{BedMagnetics, DipoleModel, Domain, Engine, EngineConfig, ParticleState};
use crate::properties::{Fluid, Particle};

/// An output file's I/O error as a [`RunError::Output`] naming the file.
fn io_error(path: &Path, e: impl std::fmt::Display) -> RunError {
    RunError::Output(OutputError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    })
}

/// Builds the coupled bed of a case. `base` is the folder relative paths in the case (a
/// positions file) are read from.
pub fn build(case: &Case, base: &Path) -> Result<Coupled, RunError> {
    let bed = initial_bed(case, base)?;
    let mut coupled = assemble(case, bed.positions)?;
    if let Some(v) = bed.velocities {
        let st = coupled.engine.state_mut();
        if v.len() != st.len() {
            return Err(RunError::Setup(format!(
                "the bed file gives {} velocities for {} beads",
                v.len(),
                st.len()
            )));
        }
        st.velocities_mut().copy_from_slice(&v);
    }
    Ok(coupled)
}

/// Random close packing of equal spheres: solid fraction ≈ 0.64, voidage ≈ 0.36 (Scott and
/// Kilgour 1969; the frictionless jamming point of Silbert 2010). A settled bed of frictional
/// spheres is looser (ε 0.36–0.45 from μ → 0 to μ → ∞, Silbert 2010).
pub const RANDOM_CLOSE_PACKING_VOIDAGE: f64 = 0.36;

/// The initial bed of a case (`method.initial_positions`, App. B.2 `CHOICEPARTICLEPOSITION`):
/// positions (m) and, from a file that gives them, velocities (m/s).
pub fn initial_bed(case: &Case, base: &Path) -> Result<BedFile, RunError> {
    let p = &case.particles;
    let d_p = 2.0 * p.radius;
    let c = &case.column;
    let domain = Domain::new(Vec3::zeros(), Vec3::new(c.width, c.height, c.depth))?;
    let positions = match &case.method.initial_positions {
        InitialPositions::ClosePack => {
            crate::particles::state::close_pack(&domain, p.count, d_p, 0.01)?
        }
        InitialPositions::Random { height } => {
            let region = Domain::new(
                Vec3::zeros(),
                Vec3::new(c.width, height.unwrap_or(c.height), c.depth),
            )?;
            crate::particles::state::random_without_overlap(
                &region,
                p.count,
                d_p,
                case.method.seed,
            )?
        }
        InitialPositions::File { path } => {
            return Ok(crate::particles::state::read_bed(&base.join(path))?);
        }
    };
    Ok(BedFile {
        positions,
        velocities: None,
    })
}

/// The bed height of beads at `positions` (m) as the time series reads it: per column of
/// 2 × 2 fluid cells of the case the height below which 95 % of its beads lie, averaged over
/// the columns ([`bed_height`]); 0 without beads.
pub fn bed_height_95(positions: &[Vec3], case: &Case) -> Result<f64, RunError> {
    let c = &case.column;
    if positions.is_empty() {
        return Ok(0.0);
    }
    let columns = [c.cells[0].div_ceil(2).max(1), c.cells[2].div_ceil(2).max(1)];
    Ok(bed_height(positions, c.width, c.depth, columns, 0.95)?)
}

/// `1 − N V_p/(A H)`: the voidage of `n` beads of volume `v_p` (m³) in the case's column up to
/// `height` (m); 1 for a bed of no height.
fn voidage_below(n: usize, v_p: f64, case: &Case, height: f64) -> f64 {
    let c = &case.column;
    if height > 0.0 {
        1.0 - n as f64 * v_p / (c.width * c.depth * height)
    } else {
        1.0
    }
}

/// The volume of one of the case's beads, `π d_p³/6` (m³), as [`Particle::volume`] gives it.
fn bead_volume(case: &Case) -> f64 {
    Particle {
        d_p: 2.0 * case.particles.radius,
        rho_p: case.particles.density,
        chi_p: case.particles.susceptibility,
    }
    .volume()
}

/// The voidage of a bed from its height as the time series reads it (`1 − N V_p/(A H)`, H
/// from [`bed_height_95`]).
pub fn voidage_from_height(positions: &[Vec3], case: &Case) -> Result<f64, RunError> {
    let h = bed_height_95(positions, case)?;
    Ok(voidage_below(positions.len(), bead_volume(case), case, h))
}

/// The packing of a bed's interior: the box two diameters in from the side walls, the floor
/// and the 95 % bed height ([`bed_height_95`], [`crate::run::settle::interior_box`]), solid
/// volumes cut exactly ([`crate::analysis::packing::packing_figures`]), with the box
/// (`lo`, `hi`, m); `None` for a bed too shallow or narrow to have one.
pub fn interior_packing(
    positions: &[Vec3],
    case: &Case,
) -> Result<Option<(crate::analysis::packing::PackingFigures, [Vec3; 2])>, RunError> {
    if positions.is_empty() {
        return Ok(None);
    }
    let c = &case.column;
    let h = bed_height_95(positions, case)?;
    let r = case.particles.radius;
    Ok(
        match crate::run::settle::interior_box(r, c.width, c.depth, h) {
            Some((lo, hi)) => Some((
                crate::analysis::packing::packing_figures(positions, r, lo, hi)?,
                [lo, hi],
            )),
            None => None,
        },
    )
}

/// The voidage of a bed's interior (the box of [`interior_packing`], solid volumes cut
/// exactly: [`crate::analysis::packing::box_voidage`]); `None` for a bed too shallow or
/// narrow to have one. A wall orders the beads beside it and loosens them, so in a narrow
/// column the bulk voidage from the height reads above the interior's.
pub fn interior_voidage(positions: &[Vec3], case: &Case) -> Result<Option<f64>, RunError> {
    if positions.is_empty() {
        return Ok(None);
    }
    interior_voidage_below(positions, case, bed_height_95(positions, case)?)
}

/// [`interior_voidage`] of a bed whose 95 % height ([`bed_height_95`]) is `height` (m).
fn interior_voidage_below(
    positions: &[Vec3],
    case: &Case,
    height: f64,
) -> Result<Option<f64>, RunError> {
    let c = &case.column;
    let r = case.particles.radius;
    match crate::run::settle::interior_box(r, c.width, c.depth, height) {
        Some((lo, hi)) if !positions.is_empty() => Ok(Some(crate::analysis::packing::box_voidage(
            positions, r, lo, hi,
        )?)),
        _ => Ok(None),
    }
}

/// The warning for a close-packed start denser than random close packing (a crystal: stiffer
/// than any settled bed), or `None`; `voidage` is the start's interior voidage
/// ([`interior_voidage`]), else its voidage from height ([`voidage_from_height`]).
pub fn dense_start_warning(case: &Case, voidage: f64) -> Option<String> {
    (matches!(case.method.initial_positions, InitialPositions::ClosePack)
        && voidage < RANDOM_CLOSE_PACKING_VOIDAGE)
        .then(|| {
            format!(
                "the close-packed start has a voidage of {voidage:.3}, below random close packing ({RANDOM_CLOSE_PACKING_VOIDAGE}): a crystal is denser and stiffer than any settled bed; `magbed settle` pours and settles the case's beads into a bed file for method.initial_positions = {{ kind = \"file\" }}"
            )
        })
}

/// The coupled bed of a case with the particles at `positions` (m), at rest.
pub(crate) fn assemble(case: &Case, positions: Vec<Vec3>) -> Result<Coupled, RunError> {
    let p = &case.particles;
    let species = Particle {
        d_p: 2.0 * p.radius,
        rho_p: p.density,
        chi_p: p.susceptibility,
    };
    let fluid = Fluid {
        rho_f: case.fluid.density,
        mu_f: case.fluid.viscosity,
    };
    let c = &case.column;
    let domain = column_domain(case)?;
    let m = species.mass();
    let law = |cp: &crate::case::ContactParameters, m_eff: f64| {
        ContactLaw::from_restitution(cp.k_n, cp.k_t, cp.restitution, cp.friction, m_eff)
    };
    let b0 = Vec3::from(case.magnetic_field.b0);
    let magnetics = (case.magnetic_field.enabled && case.magnetic_field.interparticle).then(|| {
        let mut mag = BedMagnetics::thesis(b0, species.d_p);
        mag.field.gradient =
            nalgebra::Matrix3::from_diagonal(&Vec3::from(case.magnetic_field.gradient));
        if case.method.interacting_dipoles {
            mag.model = DipoleModel::Interacting {
                tol: 1e-6,
                max_iter: 200,
            };
        }
        mag
    });
    let engine_config = EngineConfig {
        dt: case.control.dt,
        integrator: case.method.integrator,
        law_pp: law(&case.collision.pair, effective_mass(m, m))?,
        law_pw: law(&case.collision.wall, effective_mass(m, f64::INFINITY))?,
        gravity: Vec3::from(case.gravity.g),
        fluid: Some(fluid),
        domain,
        walls: true,
        magnetics,
        ..EngineConfig::thesis(&species, domain)?
    };
    let engine = Engine::new(ParticleState::at_rest(species, positions)?, engine_config)?;

    let grid = Grid::with_extent(c.cells, [c.width, c.height, c.depth])?;
    let it = &case.iterations;
    let tol = &case.tolerances;
    let r = &case.relaxation;
    let sor = |omega: f64, max_iter: usize, tol_abs: f64, tol_norm: f64| SorSettings {
        omega,
        max_iter,
        tol_abs,
        tol_norm,
        accept_cap: it.accept_cap,
    };
    let fluid_config = FluidConfig {
        fluid,
        gravity: case.gravity.g,
        dt: case.control.dt * case.control.dt_ratio as f64,
        formulation: case.method.formulation,
        sor_momentum: [
            sor(r.x, it.x, tol.absolute.ux, tol.normalized.ux),
            sor(r.y, it.y, tol.absolute.uy, tol.normalized.uy),
            sor(r.z, it.z, tol.absolute.uz, tol.normalized.uz),
        ],
        sor_pressure: sor(
            r.pc,
            it.pressure_correction,
            tol.absolute.mass,
            tol.normalized.mass,
        ),
        relax_p: r.p,
        ..FluidConfig::thesis()
    };
    let mut inlet = Inlet::uniform(&grid, c.u_inlet);
    if !case.timeline.is_empty() {
        inlet.factor = InletFactor::Timeline(case.timeline());
    }
    let solver = FluidSolver::new(
        grid,
        fluid_config,
        inlet,
        FluidState::at_rest(&grid, 0.0, |_| 1.0),
    )?;
    let b_mag = if case.magnetic_field.enabled {
        b0.norm()
    } else {
        0.0
    };
    let correction = case
        .method
        .drag_correction
        .then_some(DragCorrection::THESIS);
    let g = Vec3::from(case.gravity.g).norm();
    let forces = FluidForceModel {
        drag_factor: drag_factor_for_field(b_mag, &species, fluid.rho_f, g, correction)?,
        lift: case.method.lift,
        torque: true,
    };
    Coupled::new(
        engine,
        solver,
        CoupledConfig {
            dt_ratio: case.control.dt_ratio,
            cell_ratio: c.cell_ratio,
            forces,
            implicit_drag: case.method.implicit_drag,
            implicit_particle_drag: case.method.implicit_drag_particles,
            particle_boundary: case.method.particle_boundary,
            path: case.method.coupling_path,
        },
    )
}

/// One row of `timeseries.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeriesRow {
    /// Simulated time, s.
    #[serde(rename = "time_s")]
    pub time: f64,
    /// Inlet factor of the timeline.
    pub inlet_factor: f64,
    /// Bed height, m (95 % per column, averaged).
    #[serde(rename = "bed_height_m")]
    pub bed_height: f64,
    /// `1 − N V_p / (A H)`.
    pub voidage_from_height: f64,
    /// Pressure of the first cell row minus the top row on the centre line, Pa.
    #[serde(rename = "pressure_drop_pa")]
    pub pressure_drop: f64,
    /// The beads' fluid force along the vertical (drag and lift, averaged over the fluid
    /// step's sub-steps; the hydrostatic buoyancy is not in it) over their buoyant weight
    /// `N (ρp − ρf) V_p |g|`: 1 where the fluid carries the whole bed, below 1 where the
    /// floor carries part of it through contacts.
    pub weight_carried: f64,
    /// The dynamic pressure drop across the column, `pressure_drop − ρf |g| (y_top − y_1)`
    /// between the centre line's first and top rows, times the cross-section, over the beads'
    /// buoyant weight: the manometer's reading of the bed's weight. Under the consistent
    /// formulation (K-3, model B) a bed the fluid carries reads 1; under the thesis's form
    /// the dynamic gradient is `(1−ε)Δρg/ε`, so it reads about `1/ε` of the bed.
    pub dp_over_weight: f64,
    /// Voidage read by the virtual pressure probe as the experiment was read (Eq. 5.1-2 on
    /// the centre line, slope fitted in `output.probe_window`); empty where the slope gives
    /// no voidage in [0, 1] (as under the thesis's K-3 form in a dense bed).
    pub probe_voidage: Option<f64>,
    /// The probe's dynamic-pressure slope dP_d/dy, Pa/m; empty with fewer than two cells in
    /// the window.
    #[serde(rename = "probe_gradient_pa_per_m")]
    pub probe_gradient: Option<f64>,
    /// Particle-particle contacts at the last sub-step.
    pub contacts_pp: usize,
    /// Particle-wall contacts at the last sub-step.
    pub contacts_pw: usize,
    /// Mass residual `Σ |b|` of the pressure correction before the correction (first
    /// pass), m³/s.
    #[serde(rename = "mass_residual_m3_per_s")]
    pub mass_residual: f64,
    /// Mass residual `Σ |continuity|` after the correction (last pass), m³/s.
    #[serde(rename = "mass_residual_after_m3_per_s")]
    pub mass_residual_after: f64,
    /// x-momentum residual `Σ |Σ a_nb u_nb + b − a_P u_P|` of the last SOR sweep of the last
    /// pass (N; App. C.2 `FLUID.RESIDUAL.UX`).
    #[serde(rename = "residual_ux_n")]
    pub residual_ux: f64,
    /// y-momentum residual, as `residual_ux` (N; `FLUID.RESIDUAL.UY`).
    #[serde(rename = "residual_uy_n")]
    pub residual_uy: f64,
    /// z-momentum residual, as `residual_ux` (N; `FLUID.RESIDUAL.UZ`).
    #[serde(rename = "residual_uz_n")]
    pub residual_uz: f64,
    /// Pressure-correction SOR sweeps (last pass).
    pub pc_sweeps: usize,
    /// Particles whose lift was left out (Λ outside Mei's range of Eq. 2.2-15: slip or
    /// shear too small for the correlation), summed over the sub-steps of the fluid step.
    pub lift_skipped: usize,
    /// Particles whose torque used Dennis's law beyond Re_ω = 1000, summed over sub-steps.
    pub torque_extrapolated: usize,
    /// Particle sub-steps of this fluid step that rebuilt the neighbour lists.
    pub list_rebuilds: usize,
    /// With the explicit coupling: the stiffest cell's `Δt_f β/(ρf ε V)`, β its beads'
    /// linearised drag coefficients ([`super::CoupledReport::explicit_exchange`], R-11);
    /// empty with the implicit one.
    pub exchange_stiffness: Option<f64>,
    /// The voidage of that cell.
    pub exchange_voidage: Option<f64>,
    /// With the particles' drag explicit: the stiffest bead's `Δt K/m`
    /// ([`super::DragStiffness`], R-15; unstable beyond 2 under forward Euler); empty when
    /// it is implicit or no bead slips.
    pub drag_stiffness: Option<f64>,
    /// The voidage of the bed's interior ([`interior_voidage`]: the box two diameters in
    /// from the side walls, the floor and the 95 % height, solid volumes cut exactly); empty
    /// for a bed too shallow or narrow to have one.
    pub voidage_interior: Option<f64>,
}

/// The final figures of a run (`summary.json`).
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// The case's name.
    pub case: String,
    /// Particles.
    pub particles: usize,
    /// Simulated time reached, s.
    pub time: f64,
    /// Fluid steps done.
    pub fluid_steps: usize,
    /// Particle steps done.
    pub particle_steps: u64,
    /// Final bed height, m.
    pub bed_height: f64,
    /// Final voidage from the bed height.
    pub voidage_from_height: f64,
    /// The voidage from the height of the bed the run started from (its initial bed, or the
    /// checkpoint's), as [`voidage_from_height`] reads it.
    pub start_voidage_from_height: f64,
    /// The voidage of the start's interior ([`interior_voidage`]), if it has one.
    pub start_voidage_interior: Option<f64>,
    /// The bed the run ended with (its last good state on a failure), as a bed file
    /// ([`BedFile`], Particle-X's WRITEPARTLOC) that `method.initial_positions = { kind =
    /// "file" }` starts another run from.
    pub final_bed: Option<String>,
    /// Drag factor Д applied.
    pub drag_factor: f64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// Particle-steps per wall-clock second.
    pub particle_steps_per_second: f64,
    /// Frames written.
    pub frames: usize,
    /// Pre-run warnings (time step, cell size).
    pub warnings: Vec<String>,
    /// `completed`, `failed` or `interrupted`.
    pub status: String,
    /// What stopped the run (which particle or node, which step, which residual), if it
    /// did not complete.
    pub error: Option<String>,
    /// The digest of the state the run ended with (its last good state on a failure, as
    /// `final_bed`): [`super::CoupledSnapshot::sha256`], SHA-256 of every particle's and every
    /// fluid field's numbers bit for bit, so that two runs can be compared from outside.
    pub state_sha256: String,
    /// The checkpoint written last (the final one on a failure or an interrupt: the last
    /// good state), if any.
    pub final_checkpoint: Option<String>,
    /// The checkpoint this run was restarted from, if any.
    pub restarted_from: Option<String>,
    /// The folder the run wrote into.
    pub output_folder: String,
    /// The case's main inputs, repeated (the whole case is in every checkpoint).
    pub inputs: SummaryInputs,
    /// The unit of every dimensional figure of this summary, by key (`inputs.` for those of
    /// `inputs`); the others are pure numbers or counts.
    pub units: std::collections::BTreeMap<&'static str, &'static str>,
}

/// The inputs `summary.json` repeats from the case.
#[derive(Debug, Clone, Serialize)]
pub struct SummaryInputs {
    /// Superficial inlet velocity u0, m/s (`column.u_inlet`, before the timeline's factor).
    pub u0: f64,
    /// The applied field's uniform part B0, T (zero when `magnetic_field.enabled` is off).
    pub b0: [f64; 3],
    /// Particles N.
    pub particles: usize,
    /// Particle radius, m.
    pub radius: f64,
    /// Column width, height and depth, m.
    pub column: [f64; 3],
    /// Fluid cells along x, y, z.
    pub cells: [usize; 3],
    /// Particle time step Δt, s.
    pub dt: f64,
    /// Particle steps per fluid step.
    pub dt_ratio: usize,
    /// End time, s.
    pub end_time: f64,
    /// `method.integrator`.
    pub integrator: crate::integrators::Integrator,
    /// `method.formulation`.
    pub formulation: crate::fluid::Formulation,
    /// `method.drag_correction`.
    pub drag_correction: bool,
    /// `method.implicit_drag`.
    pub implicit_drag: bool,
    /// `method.coupling_path`: `"blocked"` or `"direct"` (`magbed run --reference`).
    pub coupling_path: crate::coupling::CouplingPath,
    /// `method.interacting_dipoles`.
    pub interacting_dipoles: bool,
    /// `method.lift`.
    pub lift: bool,
}

impl SummaryInputs {
    fn of(case: &Case) -> Self {
        let m = &case.method;
        let c = &case.column;
        SummaryInputs {
            u0: c.u_inlet,
            b0: if case.magnetic_field.enabled {
                case.magnetic_field.b0
            } else {
                [0.0; 3]
            },
            particles: case.particles.count,
            radius: case.particles.radius,
            column: [c.width, c.height, c.depth],
            cells: c.cells,
            dt: case.control.dt,
            dt_ratio: case.control.dt_ratio,
            end_time: case.control.end_time,
            integrator: m.integrator,
            formulation: m.formulation,
            drag_correction: m.drag_correction,
            implicit_drag: m.implicit_drag,
            coupling_path: m.coupling_path,
            interacting_dipoles: m.interacting_dipoles,
            lift: m.lift,
        }
    }
}

/// The units of `summary.json`'s dimensional figures ([`Summary::units`]).
fn summary_units() -> std::collections::BTreeMap<&'static str, &'static str> {
    [
        ("time", "s"),
        ("bed_height", "m"),
        ("wall_seconds", "s"),
        ("particle_steps_per_second", "1/s"),
        ("inputs.u0", "m/s"),
        ("inputs.b0", "T"),
        ("inputs.radius", "m"),
        ("inputs.column", "m"),
        ("inputs.dt", "s"),
        ("inputs.end_time", "s"),
    ]
    .into_iter()
    .collect()
}

/// How progress is shown.
pub trait Progress {
    /// Called after every fluid step with the simulated time and the end time.
    fn update(&mut self, time: f64, end: f64, row: &SeriesRow);
    /// Called once at the end.
    fn finish(&mut self) {}
    /// A warning that arose during the run (it also goes into `summary.json`).
    fn warn(&mut self, _message: &str) {}
    /// Called once when the run stops early, with `summary.json`'s error: the error and
    /// what the run knows of its cause (e.g. how stiff the explicit exchange became, R-11).
    fn failed(&mut self, _message: &str) {}
}

/// No progress output.
pub struct Quiet;
impl Progress for Quiet {
    fn update(&mut self, _: f64, _: f64, _: &SeriesRow) {}
}

fn series_row(
    run: &Coupled,
    report: &super::CoupledReport,
    case: &Case,
) -> Result<SeriesRow, RunError> {
    let st = run.engine.state();
    let c = &case.column;
    let height = bed_height_of(run, case)?;
    let voidage = voidage_below(st.len(), st.species().volume(), case, height);
    let voidage_interior = interior_voidage_below(st.positions(), case, height)?;
    let centre = probe_pressures(run);
    let drop = centre[0].1 - centre[centre.len() - 1].1;
    let rho_f = case.fluid.density;
    let gmag = Vec3::from(case.gravity.g).norm();
    // P_d = P − P_h − ρf g (h − y) up to a constant (Eq. 5.1-1, D-11): the slope is all
    // Eq. 5.1-2 needs.
    let profile: Vec<(f64, f64)> = centre
        .iter()
        .map(|&(y, p)| (y, p + rho_f * gmag * y))
        .collect();
    let window = (case.output.probe_window[0], case.output.probe_window[1]);
    let probe_gradient = crate::bed::pressure::dynamic_pressure_slope(&profile, window).ok();
    let probe_voidage = probe_gradient.and_then(|slope| {
        crate::bed::voidage_from_gradient(slope, case.particles.density, rho_f, gmag).ok()
    });
    let passes = &report.fluid.passes;
    let counts = run.engine.last_report().counts;
    let buoyant_weight =
        st.len() as f64 * (case.particles.density - rho_f) * st.species().volume() * gmag;
    let up = -Vec3::from(case.gravity.g) / gmag;
    let (y_first, y_top) = (centre[0].0, centre[centre.len() - 1].0);
    let dynamic_drop = drop - rho_f * gmag * (y_top - y_first);
    let (weight_carried, dp_over_weight) = if buoyant_weight > 0.0 {
        (
            -report.force_on_fluid.dot(&up) / buoyant_weight,
            dynamic_drop * c.width * c.depth / buoyant_weight,
        )
    } else {
        (0.0, 0.0)
    };
    Ok(SeriesRow {
        // As the frames show it (the run's own time is unchanged).
        time: crate::output::series::frame_time(run.fluid.state.time, run.fluid.config.dt),
        inlet_factor: run.fluid.inlet.factor.at(run.fluid.state.time),
        bed_height: height,
        voidage_from_height: voidage,
        pressure_drop: drop,
        weight_carried,
        dp_over_weight,
        probe_voidage,
        probe_gradient,
        contacts_pp: counts.particle_particle,
        contacts_pw: counts.particle_wall,
        mass_residual: passes.first().map_or(0.0, |p| p.mass_residual),
        mass_residual_after: passes.last().map_or(0.0, |p| p.mass_residual_after),
        residual_ux: passes.last().map_or(0.0, |p| p.sor[0].residual),
        residual_uy: passes.last().map_or(0.0, |p| p.sor[1].residual),
        residual_uz: passes.last().map_or(0.0, |p| p.sor[2].residual),
        pc_sweeps: passes.last().map_or(0, |p| p.sor[3].iter),
        lift_skipped: report.lift_skipped,
        torque_extrapolated: report.torque_extrapolated,
        list_rebuilds: report.list_rebuilds,
        exchange_stiffness: report.explicit_exchange.map(|e| e.value),
        exchange_voidage: report.explicit_exchange.map(|e| e.voidage),
        drag_stiffness: report.explicit_drag.map(|d| d.value),
        voidage_interior,
    })
}

/// The bed height of the run's present state, m ([`bed_height_95`]).
fn bed_height_of(run: &Coupled, case: &Case) -> Result<f64, RunError> {
    bed_height_95(run.engine.state().positions(), case)
}

/// The run's radial map reaches 8 r_p (four diameters, the "multiples of the particle
/// radius" of Fig. E.2).
pub const RADIAL_EXTENT_RP: f64 = 8.0;

/// Sectors of the run's radial map: out to [`RADIAL_EXTENT_RP`], 32 radial sectors of r_p/4
/// and 18 polar sectors of 10°.
fn radial_map(case: &Case) -> Result<RadialMap, RunError> {
    radial_map_of(case, RADIAL_EXTENT_RP)
}

/// A radial map of the case's beads out to `extent_rp` particle radii, in radial sectors of
/// r_p/4 (so `4 extent_rp` of them; `extent_rp` a positive multiple of 1/4) and 18 polar
/// sectors of 10°: the run's sectors ([`RADIAL_EXTENT_RP`]) or any other reach.
pub fn radial_map_of(case: &Case, extent_rp: f64) -> Result<RadialMap, RunError> {
    let n_r = 4.0 * extent_rp;
    if !(n_r.is_finite() && n_r >= 1.0 && n_r.fract() == 0.0 && n_r <= 1e6) {
        return Err(RunError::Setup(format!(
            "the radial map's extent must be a positive multiple of 1/4 particle radius (sectors of r_p/4), not {extent_rp}"
        )));
    }
    Ok(RadialMap::new(
        extent_rp * case.particles.radius,
        n_r as usize,
        18,
    )?)
}

/// The polar axis of the case's radial map: the applied field b0, or y without a field.
pub fn radial_axis(case: &Case) -> Vec3 {
    let b0 = Vec3::from(case.magnetic_field.b0);
    if case.magnetic_field.enabled && b0.norm() > 0.0 {
        b0
    } else {
        Vec3::y()
    }
}

/// Adds the beads at `positions` (m) as one frame of the case's radial map: the polar axis
/// [`radial_axis`], the box the bed (the column `domain` up to the beads' 95 % bed height,
/// [`bed_height_95`]), so the number density is the bed's and no centre sits within r_max of
/// a wall, the floor or the bed's surface. A run adds its frames so; `magbed radial` adds a
/// checkpoint's beads so.
pub fn add_radial_frame_of(
    map: &mut RadialMap,
    positions: &[Vec3],
    case: &Case,
    domain: &Domain,
) -> Result<(), RunError> {
    let mut hi = domain.hi;
    let height = bed_height_95(positions, case)?;
    if height > domain.lo.y {
        hi.y = height.min(domain.hi.y);
    }
    map.add_frame(positions, radial_axis(case), domain.lo, hi)?;
    Ok(())
}

/// The column of the case as the particle engine's domain (`build`'s): from the origin to
/// (width, height, depth), m.
pub fn column_domain(case: &Case) -> Result<Domain, RunError> {
    let c = &case.column;
    Ok(Domain::new(
        Vec3::zeros(),
        Vec3::new(c.width, c.height, c.depth),
    )?)
}

/// Adds the present frame to the run's radial map if `output.radial_start` is reached
/// ([`add_radial_frame_of`]).
fn add_radial_frame(run: &Coupled, case: &Case, c: &mut RunCounters) -> Result<(), RunError> {
    if run.fluid.state.time < case.output.radial_start - 1e-12 {
        return Ok(());
    }
    let domain = run.engine.config().domain;
    add_radial_frame_of(&mut c.radial, run.engine.state().positions(), case, &domain)
}

/// Writes `radial_map.csv` of the run's map (atomically; [`write_radial_map_of`]); nothing
/// for a map without centres.
fn write_radial_map(map: &RadialMap, out: &Path) -> Result<(), RunError> {
    if map.centres == 0 {
        return Ok(());
    }
    write_radial_map_of(map, RADIAL_EXTENT_RP, out)
}

/// Writes `radial_map.csv` into the folder `out` (atomically): one row per sector, `r_lo`,
/// `r_hi` (in particle radii, the map reaching `extent_rp`), `theta_lo`, `theta_hi`
/// (degrees from the field axis), the mean neighbour count per particle (App. E's map) and
/// the count normalised by the sector volume and the bed's number density (1 for a random
/// bed; docs/DEVIATIONS.md R-8).
pub fn write_radial_map_of(map: &RadialMap, extent_rp: f64, out: &Path) -> Result<(), RunError> {
    let (counts, density) = (map.mean_counts(), map.density());
    let mut text = String::from("r_lo_rp,r_hi_rp,theta_lo_deg,theta_hi_deg,mean_count,density\n");
    let dr = extent_rp / map.n_r as f64;
    let dt = 180.0 / map.n_theta as f64;
    for ir in 0..map.n_r {
        for it in 0..map.n_theta {
            let k = ir * map.n_theta + it;
            text.push_str(&format!(
                "{},{},{},{},{},{}\n",
                ir as f64 * dr,
                (ir + 1) as f64 * dr,
                it as f64 * dt,
                (it + 1) as f64 * dt,
                counts[k],
                density[k]
            ));
        }
    }
    crate::output::write_atomically(&out.join("radial_map.csv"), text.as_bytes())?;
    Ok(())
}

/// Writes `particles_{label}.vtk` and `fluid_{label}.vtk` (the label a zero-padded frame
/// number, or `last_good`).
fn write_frames(run: &Coupled, case: &Case, out: &Path, label: &str) -> Result<(), RunError> {
    let label = match label.parse::<usize>() {
        Ok(frame) => format!("{frame:05}"),
        Err(_) => label.to_string(),
    };
    let st = run.engine.state();
    let time = crate::output::series::frame_time(run.fluid.state.time, run.fluid.config.dt);
    let title = format!("magbed t = {time} s");
    let radius = vec![st.species().radius(); st.len()];
    let at = run.particle_fluid()?;
    let particles = vtk::particles(
        &title,
        st.positions(),
        &[
            ("id", vtk::Field::Index(st.ids())),
            ("radius", vtk::Field::Scalar(&radius)),
            ("velocity", vtk::Field::Vector(st.velocities())),
            ("angular_velocity", vtk::Field::Vector(st.spins())),
            ("force", vtk::Field::Vector(st.forces())),
            ("torque", vtk::Field::Vector(st.torques())),
            ("dipole", vtk::Field::Vector(st.moments())),
            ("fluid_voidage", vtk::Field::Scalar(&at.voidage)),
            ("fluid_velocity", vtk::Field::Vector(&at.velocity)),
            ("reynolds", vtk::Field::Scalar(&at.reynolds)),
            (
                "reynolds_rotation",
                vtk::Field::Scalar(&at.reynolds_rotation),
            ),
        ],
    )?;
    let format = case.output.vtk_format;
    let (p_ext, g_ext) = format.extensions();
    let particles_file = format!("particles_{label}.{p_ext}");
    format.write(particles, &out.join(&particles_file))?;
    let g = run.fluid.grid;
    let s = &run.fluid.state;
    let interior = |f: &Field| -> Vec<f64> { interior_cells(&g, |c| f.at(c)) };
    let velocity = interior_cells(&g, |c| {
        let u = crate::fluid::interpolate::velocity_at_cell([&s.u[0], &s.u[1], &s.u[2]], c);
        Vec3::new(u[0], u[1], u[2])
    });
    // FLUID.RESIDUAL.MASS (App. C.2): each cell's continuity imbalance (Eq. 4.2-19, m³/s)
    // as the last correction left it; the outlet row, where P' = 0 (Table 4.4), is not part
    // of the pressure-correction system, and the time series' `mass_residual_after` sums
    // the magnitudes of the others.
    let residual = interior_cells(&g, |c| {
        crate::fluid::pressure::continuity(
            &g,
            &s.eps,
            &s.eps_old,
            [&s.u[0], &s.u[1], &s.u[2]],
            run.fluid.config.dt,
            c,
        )
    });
    let grid_frame = vtk::grid(
        &title,
        Vec3::zeros(),
        Vec3::new(g.spacing[0], g.spacing[1], g.spacing[2]),
        g.cells,
        &[
            ("voidage", vtk::Field::Scalar(&interior(&s.eps))),
            ("pressure", vtk::Field::Scalar(&interior(&s.p))),
            ("fluid_velocity", vtk::Field::Vector(&velocity)),
            ("residual_mass", vtk::Field::Scalar(&residual)),
        ],
    )?;
    let fluid_file = format!("fluid_{label}.{g_ext}");
    format.write(grid_frame, &out.join(&fluid_file))?;
    let probe = probe_csv(run, case)?;
    crate::output::write_atomically(&out.join(format!("probe_{label}.csv")), probe.as_bytes())?;
    // The numbered frames go into ParaView's time series; `last_good` is not one of them.
    if label.parse::<usize>().is_ok() {
        use crate::output::series::record;
        record(
            out,
            &format!("particles.{p_ext}.series"),
            &particles_file,
            time,
        )?;
        record(out, &format!("fluid.{g_ext}.series"), &fluid_file, time)?;
    }
    Ok(())
}

/// `value` at every interior cell `[i, j, k]` of `g`, in VTK's order (i fastest, then j, k).
fn interior_cells<T>(g: &crate::fluid::Grid, mut value: impl FnMut([usize; 3]) -> T) -> Vec<T> {
    let mut v = Vec::with_capacity(g.cells[0] * g.cells[1] * g.cells[2]);
    for k in 1..=g.cells[2] {
        for j in 1..=g.cells[1] {
            for i in 1..=g.cells[0] {
                v.push(value([i, j, k]));
            }
        }
    }
    v
}

/// The fluid cell `(i, k)` the virtual pressure probe reads along y: the centre column
/// (for an even count, the cell just below the centre plane).
fn probe_column(g: &crate::fluid::Grid) -> (usize, usize) {
    (g.cells[0].div_ceil(2), g.cells[2].div_ceil(2))
}

/// What the virtual pressure probe reads: `(y, P)` at each cell row of the centre column
/// ([`probe_column`]), bottom to top (m, Pa).
fn probe_pressures(run: &Coupled) -> Vec<(f64, f64)> {
    let g = run.fluid.grid;
    let (ic, kc) = probe_column(&g);
    let p = &run.fluid.state.p;
    (1..=g.cells[1])
        .map(|j| (g.cell_centre(1, j), p.at([ic, j, kc])))
        .collect()
}

/// The virtual pressure probe's profile of a frame, as CSV (`probe_NNNNN.csv`): per cell row
/// of the centre column, bottom to top, `time` (s), `y` (the cell centre, m), `pressure`
/// (P, Pa), `p_dynamic` (Eq. 5.1-1 as D-11 reads it: `P_d = P − P_h − ρf g (h − y)`, Pa, with
/// h the bed height of the time series and P_h the centre-line pressure interpolated
/// linearly to y = h, so P_d(h) = 0) and `in_window` (1 where `output.probe_window` holds y,
/// the rows whose least-squares slope gives the time series' `probe_gradient` and, by
/// Eq. 5.1-2, `probe_voidage`; 0 elsewhere). The profiles of Figs. 5.1–5.4 and D.1–D.56.
fn probe_csv(run: &Coupled, case: &Case) -> Result<String, RunError> {
    let rows = probe_pressures(run);
    let h = bed_height_of(run, case)?;
    let p_h = match rows.iter().position(|&(y, _)| y >= h) {
        Some(0) => rows[0].1,
        None => rows[rows.len() - 1].1,
        Some(n) => {
            let ((y0, p0), (y1, p1)) = (rows[n - 1], rows[n]);
            p0 + (p1 - p0) * (h - y0) / (y1 - y0)
        }
    };
    let rho_f = case.fluid.density;
    let gmag = Vec3::from(case.gravity.g).norm();
    let [lo, hi] = case.output.probe_window;
    let t = crate::output::series::frame_time(run.fluid.state.time, run.fluid.config.dt);
    let mut text = String::from("time_s,y_m,pressure_pa,p_dynamic_pa,in_window\n");
    for (y, pressure) in rows {
        let p_d = crate::bed::dynamic_pressure(pressure, p_h, rho_f, gmag, y, h)?;
        let inside = u8::from(lo < y && y < hi);
        text.push_str(&format!("{t},{y},{pressure},{p_d},{inside}\n"));
    }
    Ok(text)
}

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
                    return Err(RunError::Setup(format!(
                        "{}: {len} bytes, but the checkpoint was written when it had {bytes}; restart into the run's own output folder",
                        path.display()
                    )));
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
    let st = coupled.engine.state();
    let path = out.join("final_bed.txt");
    let header = format!(
        "magbed bed file: {} beads of radius {} m at t = {} s ({status}) of case \"{}\"",
        st.len(),
        case.particles.radius,
        coupled.fluid.state.time,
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
        return Err(RunError::Setup(format!(
            "checkpoint interval {every} s: must be a finite number of seconds > 0"
        )));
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
                counters.next_checkpoint = coupled.fluid.state.time + every;
            }
            (coupled, counters, Some(path.display().to_string()))
        }
    };
    let mut series = Series::open(out, restart.map(|_| c.series_bytes))?;
    // Warnings that arose during the run; the first unstable explicit drag is one.
    let mut run_warnings: Vec<String> = Vec::new();
    let start_voidage = voidage_from_height(coupled.engine.state().positions(), case)?;
    let start_interior = interior_voidage(coupled.engine.state().positions(), case)?;
    if restart.is_none()
        && let Some(w) = dense_start_warning(case, start_interior.unwrap_or(start_voidage))
    {
        progress.warn(&w);
        run_warnings.push(w);
    }
    let started = Instant::now();
    let start_step = coupled.engine.step_count();
    let end = case.control.end_time;
    let frame_dt = if case.output.frame_rate > 0.0 {
        1.0 / case.output.frame_rate
    } else {
        f64::INFINITY
    };
    let dt = coupled.fluid.config.dt;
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
    while coupled.fluid.state.time < end - 0.5 * dt {
        if coupled.fluid.state.time >= c.next_frame - 1e-12 {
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
            let w = unstable_drag_warning(&s, drag_limit, coupled.fluid.state.time);
            progress.warn(&w);
            run_warnings.push(w);
            drag_warned = true;
        }
        if let Some(s) = report.explicit_exchange
            && stiffest_exchange
                .is_none_or(|(t, _): (super::ExchangeStiffness, f64)| s.value > t.value)
        {
            stiffest_exchange = Some((s, coupled.fluid.state.time));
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
        progress.update(coupled.fluid.state.time, end, &row);
        c.last_row = Some(row);
        c.series_bytes = series.bytes();
        if coupled.fluid.state.time >= c.next_checkpoint - 1e-12 {
            while c.next_checkpoint <= coupled.fluid.state.time + 1e-12 {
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
                        time: coupled.fluid.state.time,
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
                && !matches!(
                    e,
                    RunError::Interrupted { .. }
                        | RunError::Output(_)
                        | RunError::Checkpoint(_)
                        | RunError::Setup(_)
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
    let particle_steps = coupled.engine.step_count();
    let n = coupled.engine.state().len();
    let last = c.last_row.as_ref();
    let state_sha256 = coupled.state_sha256()?;
    let summary = Summary {
        case: case.name.clone(),
        particles: n,
        time: coupled.fluid.state.time,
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
    let mut json =
        serde_json::to_string_pretty(&summary).map_err(|e| RunError::Setup(e.to_string()))?;
    json.push('\n');
    let written = crate::output::write_atomically(&out.join("summary.json"), json.as_bytes());
    // A run that failed reports its own error (its summary may be what could not be written:
    // the caller finds no summary.json); a completed one, that its summary was not written.
    outcome?;
    written?;
    Ok(summary)
}
