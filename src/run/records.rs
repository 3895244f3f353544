//! What a run records: the rows of `timeseries.csv` ([`SeriesRow`]), `summary.json`
//! ([`Summary`]) and the progress a run reports as it goes ([`Progress`]).

use serde::{Deserialize, Serialize};

use crate::case::Case;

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
    /// The voidage of the bed's interior ([`super::assemble::interior_voidage`]: the box two diameters in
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
    /// checkpoint's), as [`super::assemble::voidage_from_height`] reads it.
    pub start_voidage_from_height: f64,
    /// The voidage of the start's interior ([`super::assemble::interior_voidage`]), if it has one.
    pub start_voidage_interior: Option<f64>,
    /// The bed the run ended with (its last good state on a failure), as a bed file
    /// ([`crate::particles::state::BedFile`], Particle-X's WRITEPARTLOC) that `method.initial_positions = { kind =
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
    pub(super) fn of(case: &Case) -> Self {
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
pub(super) fn summary_units() -> std::collections::BTreeMap<&'static str, &'static str> {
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
