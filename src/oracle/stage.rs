//! `magbed oracle stage NAME --in DIR --out DIR`: one stage of the coupled step on arrays
//! (docs/ORACLE.md). The stage runs in a [`Coupled`] assembled from the folder's
//! `case.toml` on the direct path, its state set from the arrays, through the same methods a
//! run's sub-step calls ([`Coupled::stage_voidage`], [`Coupled::stage_interpolation`],
//! [`crate::coupling::fluid_force_composed`], [`Coupled::stage_reaction`], the fluid's
//! [`crate::fluid::FluidSolver::step`] and [`crate::fluid::FluidSolver::step_systems`]; the
//! whole coupled step through [`Coupled::fluid_step`] itself), so its outputs are the run's,
//! bit for bit.

use std::path::{Path, PathBuf};

use super::npy::{self, Array, ArrayError, Expect};
use crate::Vec3;
use crate::case::{Case, CaseError};
use crate::coupling::{BeadInFluid, CouplingPath, ParticleBoundary, fluid_force_composed};
use crate::run::coupled::{Coupled, ReactionInput, RunError};

/// The stages served.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
#[value(rename_all = "snake_case")]
pub enum Stage {
    /// Stage 1: the voidage field of a pack.
    Voidage,
    /// Stage 2: u, ε and ∇×u at the beads.
    Interpolation,
    /// Stage 3: drag, lift and torque on each bead.
    FluidForces,
    /// Stage 4, the DEM's contacts: contact forces and torques with their histories.
    Contacts,
    /// Stage 4, the DEM's magnetic dipoles: moments and dipole–dipole forces.
    Dipoles,
    /// Stage 4: one DEM step (contacts, dipoles, body and external forces, the integrator).
    DemStep,
    /// Stage 5: the beads' reactions on the fluid's momentum nodes.
    Reaction,
    /// Stage 6, its assembly: the momentum (Tables 4.1–4.3) and pressure-correction
    /// (Table 4.4) systems of the fluid step's first SIMPLE pass.
    Coefficients,
    /// Stage 6: one fluid step (SIMPLE) with the particles' force and coefficients.
    FluidStep,
    /// Stages 1–6 together: one coupled fluid step (`DTRATIO` sub-steps of voidage,
    /// interpolation, fluid forces, DEM step and reaction, then the fluid step), from a bed's
    /// state and the fluid's fields at the start of the step.
    CoupledStep,
}

impl Stage {
    /// Every stage, in App. B.2's order.
    pub const ALL: [Stage; 10] = [
        Stage::Voidage,
        Stage::Interpolation,
        Stage::FluidForces,
        Stage::Contacts,
        Stage::Dipoles,
        Stage::DemStep,
        Stage::Reaction,
        Stage::Coefficients,
        Stage::FluidStep,
        Stage::CoupledStep,
    ];

    /// The stage's name on the command line and in a suite's folders.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Voidage => "voidage",
            Stage::Interpolation => "interpolation",
            Stage::FluidForces => "fluid_forces",
            Stage::Contacts => "contacts",
            Stage::Dipoles => "dipoles",
            Stage::DemStep => "dem_step",
            Stage::Reaction => "reaction",
            Stage::Coefficients => "coefficients",
            Stage::FluidStep => "fluid_step",
            Stage::CoupledStep => "coupled_step",
        }
    }

    /// The stage of a name.
    pub fn from_name(name: &str) -> Option<Stage> {
        Stage::ALL.into_iter().find(|s| s.name() == name)
    }

    /// The input arrays the stage reads (besides `case.toml`); the DEM stages and
    /// `coupled_step` also read `moments` with interacting dipoles, and `dem_step` and
    /// `coupled_step` the previous step's arrays with Adams–Bashforth 2 (docs/ORACLE.md).
    pub fn inputs(self) -> &'static [&'static str] {
        match self {
            Stage::Voidage => &["positions"],
            Stage::Interpolation => &["positions", "u_x", "u_y", "u_z", "eps_old", "eps"],
            Stage::FluidForces => &[
                "voidage",
                "fluid_velocity",
                "fluid_vorticity",
                "velocities",
                "spins",
            ],
            Stage::Contacts => &CONTACT_INPUTS,
            Stage::Dipoles => &["positions"],
            Stage::DemStep => &DEM_STEP_INPUTS,
            Stage::Reaction => &[
                "positions",
                "drag",
                "lift",
                "voidage",
                "fluid_velocity",
                "velocities",
            ],
            Stage::Coefficients | Stage::FluidStep => &FLUID_STEP_INPUTS,
            Stage::CoupledStep => &COUPLED_STEP_INPUTS,
        }
    }

    /// The output arrays the stage writes (besides `parameters.json`).
    pub fn outputs(self) -> &'static [&'static str] {
        match self {
            Stage::Voidage => &["eps"],
            Stage::Interpolation => &["voidage", "fluid_velocity", "fluid_vorticity"],
            Stage::FluidForces => &["drag", "lift", "torque"],
            Stage::Contacts => &["force", "torque", "pairs", "springs", "wall_springs"],
            Stage::Dipoles => &["force", "moments"],
            Stage::DemStep => &DEM_STEP_OUTPUTS,
            Stage::Reaction => &[
                "force_x",
                "force_y",
                "force_z",
                "coefficient_x",
                "coefficient_y",
                "coefficient_z",
            ],
            Stage::Coefficients => &COEFFICIENT_OUTPUTS,
            Stage::FluidStep => &["p", "u_x", "u_y", "u_z", "clock"],
            Stage::CoupledStep => &COUPLED_STEP_OUTPUTS,
        }
    }
}

/// The bead state of the DEM stages: positions, velocities, spins and contact histories.
const CONTACT_INPUTS: [&str; 6] = [
    "positions",
    "velocities",
    "spins",
    "pairs",
    "springs",
    "wall_springs",
];

const DEM_STEP_INPUTS: [&str; 9] = [
    CONTACT_INPUTS[0],
    CONTACT_INPUTS[1],
    CONTACT_INPUTS[2],
    CONTACT_INPUTS[3],
    CONTACT_INPUTS[4],
    CONTACT_INPUTS[5],
    "external_force",
    "external_torque",
    "implicit_drag",
];

const FLUID_STEP_INPUTS: [&str; 13] = [
    "p",
    "u_x",
    "u_y",
    "u_z",
    "eps",
    "eps_old",
    "force_x",
    "force_y",
    "force_z",
    "coefficient_x",
    "coefficient_y",
    "coefficient_z",
    "clock",
];

/// `dem_step`'s outputs: the bed after the step, the step's force and torque, the moments
/// and the contact history.
const DEM_STEP_OUTPUTS: [&str; 9] = [
    "positions",
    "velocities",
    "spins",
    "force",
    "torque",
    "moments",
    "pairs",
    "springs",
    "wall_springs",
];

/// `coupled_step`'s inputs: the bead state and the fluid's fields at the step's start (ε the
/// voidage the previous step left, which becomes ε_old; the particle force and coefficients
/// are the step's own, from its sub-steps).
const COUPLED_STEP_INPUTS: [&str; 12] = [
    CONTACT_INPUTS[0],
    CONTACT_INPUTS[1],
    CONTACT_INPUTS[2],
    CONTACT_INPUTS[3],
    CONTACT_INPUTS[4],
    CONTACT_INPUTS[5],
    "p",
    "u_x",
    "u_y",
    "u_z",
    "eps",
    "clock",
];

/// `coupled_step`'s outputs: the bed after the step (as `dem_step`'s) and the fluid after it
/// (ε of the last sub-step, the sub-steps' mean reaction and coefficients, p, u, the clock).
const COUPLED_STEP_OUTPUTS: [&str; 21] = [
    DEM_STEP_OUTPUTS[0],
    DEM_STEP_OUTPUTS[1],
    DEM_STEP_OUTPUTS[2],
    DEM_STEP_OUTPUTS[3],
    DEM_STEP_OUTPUTS[4],
    DEM_STEP_OUTPUTS[5],
    DEM_STEP_OUTPUTS[6],
    DEM_STEP_OUTPUTS[7],
    DEM_STEP_OUTPUTS[8],
    "eps",
    "force_x",
    "force_y",
    "force_z",
    "coefficient_x",
    "coefficient_y",
    "coefficient_z",
    "p",
    "u_x",
    "u_y",
    "u_z",
    "clock",
];

/// The systems of the `coefficients` stage, in its outputs' order: `<system>_<array>`.
pub const SYSTEMS: [&str; 4] = [
    "x_momentum",
    "y_momentum",
    "z_momentum",
    "pressure_correction",
];

/// The arrays of each system, as [`crate::fluid::Coefficients`] names them.
pub const SYSTEM_ARRAYS: [&str; 8] = ["a_p", "a_w", "a_e", "a_s", "a_n", "a_b", "a_f", "b"];

const COEFFICIENT_OUTPUTS: [&str; 35] = [
    "x_momentum_a_p",
    "x_momentum_a_w",
    "x_momentum_a_e",
    "x_momentum_a_s",
    "x_momentum_a_n",
    "x_momentum_a_b",
    "x_momentum_a_f",
    "x_momentum_b",
    "y_momentum_a_p",
    "y_momentum_a_w",
    "y_momentum_a_e",
    "y_momentum_a_s",
    "y_momentum_a_n",
    "y_momentum_a_b",
    "y_momentum_a_f",
    "y_momentum_b",
    "z_momentum_a_p",
    "z_momentum_a_w",
    "z_momentum_a_e",
    "z_momentum_a_s",
    "z_momentum_a_n",
    "z_momentum_a_b",
    "z_momentum_a_f",
    "z_momentum_b",
    "pressure_correction_a_p",
    "pressure_correction_a_w",
    "pressure_correction_a_e",
    "pressure_correction_a_s",
    "pressure_correction_a_n",
    "pressure_correction_a_b",
    "pressure_correction_a_f",
    "pressure_correction_b",
    "u_x_star",
    "u_y_star",
    "u_z_star",
];

/// Why a stage could not run.
#[derive(Debug, thiserror::Error)]
pub enum StageError {
    /// The folder's `case.toml`.
    #[error(transparent)]
    Case(#[from] CaseError),
    /// An input array.
    #[error(transparent)]
    Array(#[from] ArrayError),
    /// Arrays of different bead counts.
    #[error(
        "{path}: array `{array}` has {found} rows; the case's particles.count is {expected} (every per-bead array has one row a bead)"
    )]
    Beads {
        /// The file.
        path: PathBuf,
        /// The array.
        array: String,
        /// Its rows.
        found: u64,
        /// The case's bead count.
        expected: usize,
    },
    /// An array of another row count than the one it goes with.
    #[error("{path}: array `{array}` has {found} rows; expected {expected}")]
    Rows {
        /// The file.
        path: PathBuf,
        /// The array.
        array: String,
        /// Its rows.
        found: u64,
        /// What it should have.
        expected: String,
    },
    /// A value outside what the array may hold (a bead index, a coefficient's sign).
    #[error("{path}: array `{array}` at index {index:?}: {reason}")]
    Value {
        /// The file.
        path: PathBuf,
        /// The array.
        array: String,
        /// The multi-index (or row) of the value.
        index: Vec<u64>,
        /// What is wrong with it.
        reason: String,
    },
    /// The stage itself (a model's range, a bead outside the column, a crowded cell).
    #[error("stage {stage}: {source}")]
    Run {
        /// The stage.
        stage: &'static str,
        /// The error.
        source: RunError,
    },
    /// The output folder.
    #[error("{path}: {reason}")]
    Output {
        /// The folder or file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

/// The case resolved to the numbers the stages use (`parameters.json`, SI units).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Parameters {
    /// Fluid cells `[LI, LJ, LK]`.
    pub cells: [usize; 3],
    /// Cell size `[Δx, Δy, Δz]`, m.
    pub spacing: [f64; 3],
    /// Fluid cells per voidage cell along each axis.
    pub cell_ratio: usize,
    /// Bead radius, m.
    pub radius: f64,
    /// ρf, kg/m³.
    pub fluid_density: f64,
    /// μf, Pa·s.
    pub fluid_viscosity: f64,
    /// Д (Eq. 5.2-4), 1 without the correction.
    pub drag_factor: f64,
    /// Saffman–Mei and Magnus lift on.
    pub lift: bool,
    /// Viscous torque on.
    pub torque: bool,
    /// `"zero-gradient"` or `"mirror"`.
    pub particle_boundary: String,
    /// The particle engine's numbers (the DEM stages').
    pub dem: DemParameters,
    /// The fluid solver's numbers (the fluid stages').
    pub fluid: FluidParameters,
}

/// The fluid solver's numbers of a case (SI units), in `parameters.json`'s `fluid`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FluidParameters {
    /// The fluid step Δt_f = `DT·DTRATIO`, s.
    pub dt: f64,
    /// Gravity g, m/s².
    pub gravity: [f64; 3],
    /// K-3: `"thesis"` (`ε∇P`, `ερf g`) or `"consistent"` (`∇P`, `ρf g`).
    pub formulation: String,
    /// The SOR of the x-, y-, z-momentum and the pressure-correction solves, in that order.
    pub sor: [SorParameters; 4],
    /// `RELAXP`: `P = P* + RELAXP·P'`.
    pub relax_p: f64,
    /// The outlet pressure P0, Pa, held in the outlet row `j = LJ` of a run's P.
    pub p0: f64,
    /// SIMPLE passes per step (1, the thesis).
    pub max_passes: usize,
    /// The superficial inlet velocity `u_y` of each inlet face at inlet factor 1, m/s, face
    /// `(i, k)` (interior cells `1..=LI`, `1..=LK`) at `(i−1)·LK + (k−1)`.
    pub inlet_profile: Vec<f64>,
    /// Whether the case's timeline scales the inlet in time (else the factor is 1).
    pub inlet_timeline: bool,
}

/// One SOR solve's controls in `parameters.json` (`src/fluid/sor.rs`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SorParameters {
    /// ω.
    pub omega: f64,
    /// The sweep cap.
    pub max_iter: usize,
    /// The absolute tolerance on `Σ|residual|` (units of b).
    pub tol_abs: f64,
    /// The tolerance relative to the first sweep's `Σ|residual|`.
    pub tol_norm: f64,
    /// Whether a solve at its cap goes on (else the stage fails).
    pub accept_cap: bool,
}

/// The fluid parameters of `solver`.
fn fluid_parameters(solver: &crate::fluid::FluidSolver) -> FluidParameters {
    let cfg = &solver.config;
    let sor = |s: &crate::fluid::SorSettings| SorParameters {
        omega: s.omega,
        max_iter: s.max_iter,
        tol_abs: s.tol_abs,
        tol_norm: s.tol_norm,
        accept_cap: s.accept_cap,
    };
    FluidParameters {
        dt: cfg.dt,
        gravity: cfg.gravity,
        formulation: match cfg.formulation {
            crate::fluid::Formulation::Thesis => "thesis",
            crate::fluid::Formulation::Consistent => "consistent",
        }
        .to_string(),
        sor: [
            sor(&cfg.sor_momentum[0]),
            sor(&cfg.sor_momentum[1]),
            sor(&cfg.sor_momentum[2]),
            sor(&cfg.sor_pressure),
        ],
        relax_p: cfg.relax_p,
        p0: cfg.p0,
        max_passes: cfg.max_passes,
        inlet_profile: solver.inlet.profile.clone(),
        inlet_timeline: !matches!(
            solver.inlet.factor,
            crate::fluid::InletFactor::Constant(f) if f == 1.0
        ),
    }
}

/// The particle engine's numbers of a case (SI units), in `parameters.json`'s `dem`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DemParameters {
    /// Particle time step Δt, s.
    pub dt: f64,
    /// `"euler"` (Eq. 4.2-22) or `"adams-bashforth2"` (Eq. 4.2-23).
    pub integrator: String,
    /// Bead mass m_p, kg.
    pub mass: f64,
    /// Bead moment of inertia I_p = (2/5) m_p r_p², kg·m².
    pub inertia: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity: [f64; 3],
    /// The body force every bead's force starts from, `m_p g − V_p ρf g` (Eqs. 2.2-4,
    /// 2.2-5), N.
    pub body_force: [f64; 3],
    /// The bead–bead contact law (k_n, k_t N/m; η_n, η_t kg/s from Eq. 2.2-24 with the
    /// effective mass m_p/2, K-6; γ).
    pub law_pair: crate::collision::ContactLaw,
    /// The bead–wall contact law (η from the effective mass m_p).
    pub law_wall: crate::collision::ContactLaw,
    /// The column's low corner, m (the walls' planes with `domain_hi`).
    pub domain_lo: [f64; 3],
    /// The column's high corner, m.
    pub domain_hi: [f64; 3],
    /// Whether the column's six faces are contact walls.
    pub walls: bool,
    /// The magnetic model, `None` (null) with the field off or the interparticle force off.
    pub magnetics: Option<MagneticParameters>,
}

/// The magnetic numbers of `parameters.json`'s `dem.magnetics` (SI units).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MagneticParameters {
    /// B0 at `origin`, T.
    pub b0: [f64; 3],
    /// The constant gradient `∂B0_a/∂x_b`, row a, T/m.
    pub gradient: [[f64; 3]; 3],
    /// The reference point of `b0`, m.
    pub origin: [f64; 3],
    /// Centre distance below which two beads interact, m (6 r_p).
    pub cutoff: f64,
    /// α = χ_e V_p, m³ (Eqs. 2.2-48, 2.2-49); a moment is `(α/μ0) B`.
    pub polarizability: f64,
    /// μ0, T·m/A.
    pub mu0: f64,
    /// `"non-interacting"` (Eq. 2.2-50) or `"interacting"` (Eqs. 2.2-43, 2.2-49).
    pub model: String,
    /// The interacting solve's relative tolerance (0 for non-interacting).
    pub tol: f64,
    /// The interacting solve's sweep cap (0 for non-interacting).
    pub max_iter: usize,
}

/// The DEM parameters of `engine`.
fn dem_parameters(engine: &crate::particles::Engine) -> DemParameters {
    use crate::particles::DipoleModel;
    let cfg = engine.config();
    let sp = engine.state().species();
    let a3 = |v: Vec3| [v[0], v[1], v[2]];
    DemParameters {
        dt: cfg.dt,
        integrator: cfg.integrator.name().to_string(),
        mass: sp.mass(),
        inertia: sp.inertia(),
        gravity: a3(cfg.gravity),
        body_force: a3(engine.body_force()),
        law_pair: cfg.law_pp,
        law_wall: cfg.law_pw,
        domain_lo: a3(cfg.domain.lo),
        domain_hi: a3(cfg.domain.hi),
        walls: cfg.walls,
        magnetics: cfg.magnetics.map(|m| {
            let (model, tol, max_iter) = match m.model {
                DipoleModel::NonInteracting => ("non-interacting", 0.0, 0),
                DipoleModel::Interacting { tol, max_iter } => ("interacting", tol, max_iter),
            };
            let g = m.field.gradient;
            MagneticParameters {
                b0: a3(m.field.b0),
                gradient: std::array::from_fn(|a| std::array::from_fn(|b| g[(a, b)])),
                origin: a3(m.field.origin),
                cutoff: m.cutoff,
                polarizability: engine.polarizability(),
                mu0: crate::constants::MU0,
                model: model.to_string(),
                tol,
                max_iter,
            }
        }),
    }
}

fn run_error(stage: Stage) -> impl Fn(RunError) -> StageError {
    move |source| StageError::Run {
        stage: stage.name(),
        source,
    }
}

fn model_error(stage: Stage) -> impl Fn(crate::ModelError) -> StageError {
    move |e| StageError::Run {
        stage: stage.name(),
        source: RunError::from(e),
    }
}

/// A stage's run: its coupled bed and what it was given.
pub struct StageRun {
    /// The case read.
    pub case: Case,
    /// The bed assembled from it on the direct path.
    pub coupled: Coupled,
    /// Its resolved parameters.
    pub parameters: Parameters,
}

/// The parameters of `coupled` (assembled from `case`).
pub fn parameters(case: &Case, coupled: &Coupled) -> Parameters {
    let g = coupled.fluid().grid;
    let forces = coupled.config().forces;
    Parameters {
        cells: g.cells,
        spacing: g.spacing,
        cell_ratio: coupled.config().cell_ratio,
        radius: case.particles.radius,
        fluid_density: coupled.fluid().config.fluid.rho_f,
        fluid_viscosity: coupled.fluid().config.fluid.mu_f,
        drag_factor: forces.drag_factor,
        lift: forces.lift,
        torque: forces.torque,
        particle_boundary: match coupled.config().particle_boundary {
            ParticleBoundary::ZeroGradient => "zero-gradient",
            ParticleBoundary::Mirror => "mirror",
        }
        .to_string(),
        dem: dem_parameters(coupled.engine()),
        fluid: fluid_parameters(coupled.fluid()),
    }
}

pub(super) fn vectors(a: &Array) -> Vec<Vec3> {
    a.data
        .chunks_exact(3)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect()
}

pub(super) fn flat(v: &[Vec3]) -> Vec<f64> {
    v.iter().flat_map(|x| [x[0], x[1], x[2]]).collect()
}

/// The array `name` of `dir` of shape `(n, rest...)`, `n` the case's bead count.
pub(super) fn per_bead(
    dir: &Path,
    name: &str,
    rest: &[u64],
    n: usize,
) -> Result<Array, StageError> {
    let expect = Expect::Rows(rest.to_vec());
    let a = npy::read(dir, name, &expect)?;
    if a.shape[0] != n as u64 {
        return Err(StageError::Beads {
            path: dir.join(format!("{name}.npy")),
            array: name.to_string(),
            found: a.shape[0],
            expected: n,
        });
    }
    Ok(a)
}

fn field(dir: &Path, name: &str, dims: [usize; 3]) -> Result<Array, StageError> {
    let expect = Expect::Exactly(dims.iter().map(|&n| n as u64).collect());
    Ok(npy::read(dir, name, &expect)?)
}

/// Reads `input/case.toml`, assembles its bed on the direct path with the beads at
/// `input/positions.npy` (where the stage reads positions) and checks the bead counts.
pub fn assemble(stage: Stage, input: &Path) -> Result<StageRun, StageError> {
    let mut case = Case::from_toml_file(&input.join("case.toml"))?;
    case.method.coupling_path = CouplingPath::Direct;
    if stage == Stage::Reaction {
        // One sub-step's reactions: the fluid step of one particle step.
        case.control.dt_ratio = 1;
    }
    let n = case.particles.count;
    let positions = if stage.inputs().contains(&"positions") {
        vectors(&per_bead(input, "positions", &[3], n)?)
    } else {
        // The stage reads no positions: the beads anywhere inside the column.
        let c = &case.column;
        vec![Vec3::new(c.width, c.height, c.depth) * 0.5; n]
    };
    let coupled = crate::run::case_run::assemble(&case, positions).map_err(run_error(stage))?;
    let parameters = parameters(&case, &coupled);
    Ok(StageRun {
        case,
        coupled,
        parameters,
    })
}

/// Runs `stage` on the folder `input`; returns its outputs by name, in
/// [`Stage::outputs`]' order, and the resolved parameters.
pub fn evaluate(
    stage: Stage,
    input: &Path,
) -> Result<(Vec<(String, Array)>, Parameters), StageError> {
    let mut run = assemble(stage, input)?;
    let n = run.case.particles.count;
    let c = &mut run.coupled;
    let grid = c.fluid().grid;
    let out = match stage {
        Stage::Voidage => {
            let (eps, _) = c.stage_voidage().map_err(run_error(stage))?;
            vec![("eps".to_string(), Array::new(&eps.dims, eps.data.clone()))]
        }
        Stage::Interpolation => {
            for (d, name) in ["u_x", "u_y", "u_z"].into_iter().enumerate() {
                c.fluid_mut().state.u[d].data = field(input, name, grid.face_dims(d))?.data;
            }
            c.fluid_mut().state.eps.data = field(input, "eps_old", grid.cell_dims())?.data;
            let mut eps = c.fluid().state.eps.clone();
            eps.data = field(input, "eps", grid.cell_dims())?.data;
            let beads = c.stage_interpolation(&eps).map_err(run_error(stage))?;
            let eps: Vec<f64> = beads.iter().map(|b| b.voidage).collect();
            let u: Vec<Vec3> = beads.iter().map(|b| b.velocity).collect();
            let curl: Vec<Vec3> = beads.iter().map(|b| b.vorticity).collect();
            vec![
                ("voidage".to_string(), Array::new(&[n], eps)),
                ("fluid_velocity".to_string(), Array::new(&[n, 3], flat(&u))),
                (
                    "fluid_vorticity".to_string(),
                    Array::new(&[n, 3], flat(&curl)),
                ),
            ]
        }
        Stage::FluidForces => {
            let eps = per_bead(input, "voidage", &[], n)?.data;
            let u = vectors(&per_bead(input, "fluid_velocity", &[3], n)?);
            let curl = vectors(&per_bead(input, "fluid_vorticity", &[3], n)?);
            let v = vectors(&per_bead(input, "velocities", &[3], n)?);
            let omega = vectors(&per_bead(input, "spins", &[3], n)?);
            let model = c.config().forces;
            let fluid = c.fluid().config.fluid;
            let d_p = 2.0 * run.case.particles.radius;
            let (mut drag, mut lift, mut torque) = (Vec::new(), Vec::new(), Vec::new());
            for i in 0..n {
                let bead = BeadInFluid {
                    eps: eps[i],
                    u: u[i],
                    curl_u: curl[i],
                    v: v[i],
                    omega: omega[i],
                };
                let f =
                    fluid_force_composed(&model, &fluid, d_p, &bead).map_err(model_error(stage))?;
                drag.push(f.drag);
                lift.push(f.lift);
                torque.push(f.torque);
            }
            vec![
                ("drag".to_string(), Array::new(&[n, 3], flat(&drag))),
                ("lift".to_string(), Array::new(&[n, 3], flat(&lift))),
                ("torque".to_string(), Array::new(&[n, 3], flat(&torque))),
            ]
        }
        Stage::Contacts => super::dem_stage::contacts(c.engine_mut(), input)?,
        Stage::Dipoles => super::dem_stage::dipoles(c.engine_mut(), input)?,
        Stage::DemStep => super::dem_stage::dem_step(c.engine_mut(), input)?,
        Stage::Reaction => {
            let x = vectors(&per_bead(input, "positions", &[3], n)?);
            let drag = vectors(&per_bead(input, "drag", &[3], n)?);
            let lift = vectors(&per_bead(input, "lift", &[3], n)?);
            let eps = per_bead(input, "voidage", &[], n)?.data;
            let u = vectors(&per_bead(input, "fluid_velocity", &[3], n)?);
            let v = vectors(&per_bead(input, "velocities", &[3], n)?);
            let beads: Vec<ReactionInput> = (0..n)
                .map(|i| ReactionInput {
                    position: x[i],
                    drag: drag[i],
                    lift: lift[i],
                    fluid_velocity: u[i],
                    velocity: v[i],
                    voidage: eps[i],
                })
                .collect();
            c.stage_reaction(&beads).map_err(run_error(stage))?;
            particle_force_outputs(&c.fluid().state)
        }
        Stage::Coefficients => {
            set_fluid_inputs(c, input, FluidInputs::Step)?;
            let systems = c
                .fluid()
                .step_systems()
                .map_err(|e| run_error(stage)(RunError::from(e)))?;
            let [mx, my, mz] = &systems.momentum;
            let mut out = Vec::new();
            for (name, sys) in SYSTEMS
                .into_iter()
                .zip([mx, my, mz, &systems.pressure_correction])
            {
                let arrays = [
                    &sys.a_p, &sys.a_w, &sys.a_e, &sys.a_s, &sys.a_n, &sys.a_b, &sys.a_f, &sys.b,
                ];
                for (part, f) in SYSTEM_ARRAYS.into_iter().zip(arrays) {
                    out.push((
                        format!("{name}_{part}"),
                        Array::new(&f.dims, f.data.clone()),
                    ));
                }
            }
            for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
                let f = &systems.u_star[d];
                out.push((
                    format!("u_{axis}_star"),
                    Array::new(&f.dims, f.data.clone()),
                ));
            }
            out
        }
        Stage::FluidStep => {
            set_fluid_inputs(c, input, FluidInputs::Step)?;
            c.fluid_mut()
                .step()
                .map_err(|e| run_error(stage)(RunError::from(e)))?;
            fluid_outputs(&c.fluid().state)
        }
        Stage::CoupledStep => {
            super::dem_stage::set_bed(c.engine_mut(), input, stage)?;
            set_fluid_inputs(c, input, FluidInputs::StepStart)?;
            c.fluid_step().map_err(run_error(stage))?;
            // The history the next step starts from: the pairs overlapping where the beads
            // are now (one that parted in the last sub-step is dropped by the next).
            let x = c.engine().state().positions().to_vec();
            let mut out = super::dem_stage::bed_outputs(c.engine(), &x);
            let s = &c.fluid().state;
            out.push((
                "eps".to_string(),
                Array::new(&s.eps.dims, s.eps.data.clone()),
            ));
            out.extend(particle_force_outputs(s));
            out.extend(fluid_outputs(s));
            out
        }
    };
    Ok((out, run.parameters))
}

/// The particles' force and implicit coefficients the fluid's momentum nodes hold in the
/// state `s`: `force_x`, `force_y`, `force_z`, then `coefficient_x`, `coefficient_y`,
/// `coefficient_z`.
fn particle_force_outputs(s: &crate::fluid::FluidState) -> Vec<(String, Array)> {
    let mut out = Vec::new();
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        out.push((
            format!("force_{axis}"),
            Array::new(&s.force[d].dims, s.force[d].data.clone()),
        ));
    }
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        out.push((
            format!("coefficient_{axis}"),
            Array::new(&s.drag[d].dims, s.drag[d].data.clone()),
        ));
    }
    out
}

/// The fluid step's outputs of the state `s`: `p`, `u_x`, `u_y`, `u_z` and `clock`
/// (`[time, step_origin, steps]`).
fn fluid_outputs(s: &crate::fluid::FluidState) -> Vec<(String, Array)> {
    let mut out = vec![("p".to_string(), Array::new(&s.p.dims, s.p.data.clone()))];
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        out.push((
            format!("u_{axis}"),
            Array::new(&s.u[d].dims, s.u[d].data.clone()),
        ));
    }
    out.push((
        "clock".to_string(),
        Array::new(&[3], vec![s.time, s.step_origin, s.steps as f64]),
    ));
    out
}

/// Which of the fluid's fields a stage reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FluidInputs {
    /// The fluid step's (`coefficients`, `fluid_step`): every field, the particle force and
    /// coefficients and ε_old included.
    Step,
    /// The coupled step's: `p`, `u_*`, `eps` and `clock` (the step makes ε_old, the particle
    /// force and the coefficients itself).
    StepStart,
}

/// Sets the fluid's state of `c` from the fluid stages' inputs in `input` (`p`, `eps`,
/// `u_x`, `u_y`, `u_z`, `clock`, and with [`FluidInputs::Step`] `eps_old`, `force_*` and
/// `coefficient_*`), refusing, with the file, the array and the index, a shape other than the
/// grid's, a NaN or an infinity, an interior ε outside (0, 1], a negative coefficient K, and
/// a clock whose step count is not a whole number.
fn set_fluid_inputs(c: &mut Coupled, input: &Path, which: FluidInputs) -> Result<(), StageError> {
    let grid = c.fluid().grid;
    let cells = grid.cells;
    let value_error = |name: &str, dims: [usize; 3], k: usize, reason: String| {
        let shape: Vec<u64> = dims.iter().map(|&n| n as u64).collect();
        StageError::Value {
            path: input.join(format!("{name}.npy")),
            array: name.to_string(),
            index: npy::unravel(k as u64, &shape),
            reason,
        }
    };
    let p = field(input, "p", grid.cell_dims())?.data;
    let voidage = |name: &str| -> Result<Vec<f64>, StageError> {
        let dims = grid.cell_dims();
        let e = field(input, name, dims)?.data;
        for (k, &v) in e.iter().enumerate() {
            let (i, j, l) = (
                k / (dims[1] * dims[2]),
                (k / dims[2]) % dims[1],
                k % dims[2],
            );
            let interior = (1..=cells[0]).contains(&i)
                && (1..=cells[1]).contains(&j)
                && (1..=cells[2]).contains(&l);
            if interior && !(v > 0.0 && v <= 1.0) {
                return Err(value_error(
                    name,
                    dims,
                    k,
                    format!("the voidage of a fluid cell must be in (0, 1], not {v}"),
                ));
            }
        }
        Ok(e)
    };
    let eps = voidage("eps")?;
    let step = which == FluidInputs::Step;
    let eps_old = if step {
        Some(voidage("eps_old")?)
    } else {
        None
    };
    let mut faces = Vec::new();
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        let dims = grid.face_dims(d);
        let u = field(input, &format!("u_{axis}"), dims)?.data;
        if !step {
            faces.push((u, None));
            continue;
        }
        let f = field(input, &format!("force_{axis}"), dims)?.data;
        let name = format!("coefficient_{axis}");
        let k = field(input, &name, dims)?.data;
        if let Some(at) = k.iter().position(|&v| v < 0.0) {
            return Err(value_error(
                &name,
                dims,
                at,
                format!(
                    "the particles' implicit drag coefficient K must be ≥ 0 kg/s, not {}",
                    k[at]
                ),
            ));
        }
        faces.push((u, Some((f, k))));
    }
    let clock = npy::read(input, "clock", &Expect::Exactly(vec![3]))?.data;
    let steps = clock[2];
    if steps < 0.0 || steps.fract() != 0.0 || steps > 2f64.powi(53) {
        return Err(StageError::Array(ArrayError::Shape {
            path: input.join("clock.npy"),
            array: "clock".into(),
            found: vec![3],
            expected: format!(
                "[time, step_origin, steps] with steps a whole number ≥ 0, not {steps}"
            ),
        }));
    }
    let s = &mut c.fluid_mut().state;
    s.p.data = p;
    s.eps.data = eps;
    if let Some(e) = eps_old {
        s.eps_old.data = e;
    }
    for (d, (u, particles)) in faces.into_iter().enumerate() {
        s.u[d].data = u;
        if let Some((f, k)) = particles {
            s.force[d].data = f;
            s.drag[d].data = k;
        }
    }
    (s.time, s.step_origin, s.steps) = (clock[0], clock[1], steps as u64);
    Ok(())
}

/// The text of `parameters.json` (pretty JSON, fields in a fixed order, a final newline).
pub fn parameters_json(p: &Parameters) -> String {
    let mut s = serde_json::to_string_pretty(p).expect("parameters serialise");
    s.push('\n');
    s
}

/// `magbed oracle stage`: [`evaluate`], then the outputs and `parameters.json` into
/// `output` (created); returns the files written.
pub fn run(stage: Stage, input: &Path, output: &Path) -> Result<Vec<PathBuf>, StageError> {
    let (arrays, parameters) = evaluate(stage, input)?;
    std::fs::create_dir_all(output).map_err(|e| StageError::Output {
        path: output.to_path_buf(),
        reason: format!("cannot create the folder: {e}"),
    })?;
    let mut files = Vec::new();
    for (name, a) in &arrays {
        npy::write(output, name, a)?;
        files.push(output.join(format!("{name}.npy")));
    }
    let p = output.join("parameters.json");
    std::fs::write(&p, parameters_json(&parameters)).map_err(|e| StageError::Output {
        path: p.clone(),
        reason: e.to_string(),
    })?;
    files.push(p);
    Ok(files)
}
