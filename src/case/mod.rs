//! Case input: a TOML case file mirroring the sections of Particle-X's input (App. B.4), the
//! Particle-X INI-style input itself ([`particlex`]) and timelines (App. B.5, [`timeline`]).
//!
//! Every reader reports an unknown key, a wrong type or an out-of-range value as a
//! [`CaseError`] naming the file, the key, the value and what is allowed.
//! `fixtures/cases/thesis_sample.toml` is the sample input of App. B.4 converted;
//! `fixtures/particlex/` holds the sample input and timeline as the thesis prints them.

pub mod check;
pub mod error;
pub mod particlex;
pub mod reference;
pub mod timeline;

use serde::{Deserialize, Serialize};

pub use error::{CaseError, Place};
pub use timeline::{Event, EventKind, Timeline, Variable};

pub use crate::fluid::Formulation;
use crate::integrators::Integrator;

/// A complete case: what Particle-X reads from its input file and timeline.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// A label for outputs.
    #[serde(default)]
    pub name: String,
    /// Method choices (`[Method Choices]`).
    #[serde(default)]
    pub method: Method,
    /// The column and its grid (`[Column]`).
    pub column: Column,
    /// Time stepping (`[Control Parameters]`).
    pub control: Control,
    /// Iteration caps of the linear solves (`MAXITER*`).
    #[serde(default)]
    pub iterations: Iterations,
    /// Residual tolerances (`[Absolute …]`, `[Normalized Residual Tolerances]`).
    #[serde(default)]
    pub tolerances: Tolerances,
    /// Relaxation factors (`[Relaxation Parameters]`).
    #[serde(default)]
    pub relaxation: Relaxation,
    /// Output frame rate and progress reporting (`[Bolitas]`, `PROGRESSTIMER`).
    #[serde(default)]
    pub output: Output,
    /// Gravity vector, m/s² (`[Gravity]`).
    #[serde(default = "Gravity::earth")]
    pub gravity: Gravity,
    /// The beads (`[Particles]`).
    pub particles: Particles,
    /// The liquid (`[Fluid]`).
    pub fluid: FluidProps,
    /// The applied field (`[Magnetic Field]`).
    #[serde(default)]
    pub magnetic_field: MagneticField,
    /// Contact parameters (`[P-W …]`, `[P-P collision parameters]`).
    pub collision: Collisions,
    /// Timeline events (App. B.5).
    #[serde(default)]
    pub timeline: Vec<Event>,
    /// Run-time invariant checks (not in Particle-X).
    #[serde(default)]
    pub checks: Checks,
}

/// How often the run checks its invariants (`[checks]`): the solid volume on the grid equals
/// `N V_p`, the force given to the fluid equals the force taken from the particles, every
/// particle is inside the column, every fluid field is finite (see
/// [`crate::run::invariants`]). Each check costs O(N + cells), less than one sub-step.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Checks {
    /// Fluid steps between checks; 0 turns them off. Default 1 (every fluid step).
    pub every: usize,
}

impl Default for Checks {
    fn default() -> Self {
        Checks { every: 1 }
    }
}

/// How particles are first placed (`CHOICEPARTICLEPOSITION`, App. B.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum InitialPositions {
    /// 1: packed near the settled state (less fall time).
    #[default]
    ClosePack,
    /// 2 (`ATOTVOLMTHD`, "using full bed volume"): random, non-overlapping, seeded by
    /// `method.seed`, over the column's cross-section up to `height`; the beads then fall.
    Random {
        /// Top of the region the beads are placed in, m (default: the column's height).
        /// A lower region shortens the fall; random sequential addition jams near a solid
        /// fraction of 0.38, so the region must hold the beads below that.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        height: Option<f64>,
    },
    /// 3: read from a file (Particle-X's `INPUTPARTLOC.TXT`).
    File {
        /// Path of the positions file.
        path: String,
    },
}

fn yes() -> bool {
    true
}

/// Method choices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Method {
    /// Particle integrator (Eq. 4.2-22 or 4.2-23).
    pub integrator: Integrator,
    /// Initial particle positions (`CHOICEPARTICLEPOSITION`, R-17): `{ kind = "close-pack" }`
    /// (1), `{ kind = "random", height = H }` (2: random without overlap up to H m, default
    /// the column's height), `{ kind = "file", path = "bed.txt" }` (3: a bed file, `x y z`
    /// in m and optionally `vx vy vz` in m/s per line, as `magbed settle` and every run's
    /// `final_bed.txt` write it; relative to the case file's folder).
    pub initial_positions: InitialPositions,
    /// Seed of the deterministic random placement (Particle-X's `RANDOMIZE = .TRUE.`, a
    /// time-based seed, is refused: runs must be reproducible).
    pub seed: u64,
    /// Apply the chaining drag correction `Д = 1 − 0.56 Б^0.62` (Eq. 5.2-4).
    pub drag_correction: bool,
    /// Use the interacting-dipole model (Eqs. 2.2-43, 2.2-49) instead of non-interacting
    /// dipoles (Eq. 2.2-50).
    pub interacting_dipoles: bool,
    /// Fluid formulation (K-3).
    pub formulation: Formulation,
    /// Treat the particles' drag on the fluid implicitly (off: the thesis's explicit
    /// coupling; docs/DEVIATIONS.md R-11).
    pub implicit_drag: bool,
    /// With `implicit_drag`: the particles' drag implicit too (with forward Euler; the
    /// default). `false` treats only the fluid's side of the exchange implicitly (the drag
    /// coefficient in the fluid's a_P) and keeps App. B.2's explicit particle drag
    /// (docs/DEVIATIONS.md ). Without `implicit_drag` it has no effect.
    #[serde(default = "yes")]
    pub implicit_drag_particles: bool,
    /// How the fluid is read beyond the column's faces at the beads:
    /// `"zero-gradient"` (the default: tangential velocities and ε as their interior
    /// neighbour, the interstitial velocity on the inlet face, the reactions given there
    /// added to the interior nodes) or `"mirror"` (the fluid solver's ghosts: no-slip
    /// mirror, superficial inlet, ε = 1 below the inlet; a fluidized bed then rests partly
    /// on the floor).
    pub particle_boundary: crate::coupling::ParticleBoundary,
    /// How the per-bead stages of the coupled step are computed: `"blocked"` (when absent:
    /// blocks of beads in vector instructions) or `"direct"` (bead by bead with the model
    /// functions themselves, the reference; `magbed run --reference`). Both give the same
    /// state bit for bit, the direct path more slowly.
    #[serde(skip_serializing_if = "crate::coupling::CouplingPath::is_blocked")]
    pub coupling_path: crate::coupling::CouplingPath,
    /// Apply the Saffman–Mei and Magnus lift forces (Eqs. 2.2-13..19) in the coupled run.
    pub lift: bool,
    /// Optional distributor-plate profile file (`INPUTDISTPLATE`); uniform when absent.
    pub distributor_plate: Option<String>,
}

impl Default for Method {
    fn default() -> Self {
        Method {
            integrator: Integrator::Euler,
            initial_positions: InitialPositions::ClosePack,
            seed: 2005,
            drag_correction: false,
            interacting_dipoles: false,
            formulation: Formulation::Thesis,
            implicit_drag: false,
            implicit_drag_particles: true,
            particle_boundary: crate::coupling::ParticleBoundary::ZeroGradient,
            coupling_path: crate::coupling::CouplingPath::Blocked,
            lift: true,
            distributor_plate: None,
        }
    }
}

/// The column (`[Column]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Column {
    /// Width along x, m (`COLUMNX`).
    pub width: f64,
    /// Height along y, m (`COLUMNY`).
    pub height: f64,
    /// Depth along z, m (`COLUMNZ`).
    pub depth: f64,
    /// Fluid cells along x, y, z (`LVI`, `LVJ`, `LVK`).
    pub cells: [usize; 3],
    /// Fluid cells per voidage cell along each axis (`CELLRATIO`), ≥ 1.
    #[serde(default = "one")]
    pub cell_ratio: usize,
    /// Superficial inlet velocity, m/s (`UINLET`), scaled by the timeline's inlet factor.
    pub u_inlet: f64,
}

fn one() -> usize {
    1
}

/// Time stepping (`[Control Parameters]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Control {
    /// Particle time step, s (`DT`).
    pub dt: f64,
    /// Particle steps per fluid step (`DTRATIO`), ≥ 1.
    pub dt_ratio: usize,
    /// Simulated time, s (`ENDTIME`).
    pub end_time: f64,
}

/// Iteration caps (`MAXITERX/Y/Z`, `MAXITERPC`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Iterations {
    /// SOR sweeps of the x-momentum solve.
    pub x: usize,
    /// SOR sweeps of the y-momentum solve.
    pub y: usize,
    /// SOR sweeps of the z-momentum solve.
    pub z: usize,
    /// SOR sweeps of the pressure-correction solve.
    pub pressure_correction: usize,
    /// Go on when a solve reaches its cap without meeting a tolerance (as Particle-X does;
    /// the residuals are in the time series), instead of stopping with `NotConverged`.
    pub accept_cap: bool,
}

impl Default for Iterations {
    fn default() -> Self {
        Iterations {
            x: 20,
            y: 20,
            z: 20,
            pressure_correction: 1000,
            accept_cap: true,
        }
    }
}

/// One residual tolerance per equation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Residuals {
    /// x-momentum.
    pub ux: f64,
    /// y-momentum.
    pub uy: f64,
    /// z-momentum.
    pub uz: f64,
    /// Mass (pressure correction).
    pub mass: f64,
}

/// Absolute and normalised residual tolerances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tolerances {
    /// Absolute (`TOLRES*`).
    pub absolute: Residuals,
    /// Normalised (`TOLNORMRES*`).
    pub normalized: Residuals,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            absolute: Residuals {
                ux: 1e-7,
                uy: 1e-7,
                uz: 1e-7,
                mass: 1e-7,
            },
            normalized: Residuals {
                ux: 0.01,
                uy: 0.01,
                uz: 0.01,
                mass: 0.05,
            },
        }
    }
}

/// Relaxation factors (`[Relaxation Parameters]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Relaxation {
    /// SOR factor of the x-momentum solve (`RELAXX`).
    pub x: f64,
    /// SOR factor of the y-momentum solve (`RELAXY`).
    pub y: f64,
    /// SOR factor of the z-momentum solve (`RELAXZ`).
    pub z: f64,
    /// Pressure under-relaxation `P = P* + RELAXP·P'` (`RELAXP`).
    pub p: f64,
    /// SOR factor of the pressure-correction solve (`RELAXPC`).
    pub pc: f64,
}

impl Default for Relaxation {
    fn default() -> Self {
        Relaxation {
            x: 0.9,
            y: 0.9,
            z: 0.9,
            p: 0.7,
            pc: 1.8,
        }
    }
}

/// Outputs (`BOLFPS`, `PROGRESSTIMER`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Output {
    /// Frames per simulated second written (`BOLFPS`); 0 writes none.
    pub frame_rate: f64,
    /// Wall-clock seconds between progress lines when not on a terminal (`PROGRESSTIMER`).
    pub progress_interval: f64,
    /// Heights (m) between which the virtual pressure probe fits the dynamic-pressure slope
    /// (Eq. 5.1-2): the thesis's region of uniform field, 0.05–0.25 m.
    pub probe_window: [f64; 2],
    /// Simulated time (s) from which each frame also goes into the run's radial
    /// distribution map (App. E, `radial_map.csv`); beyond the end time, no map.
    pub radial_start: f64,
    /// The frames' file format: `legacy` (`.vtk`; when absent) or `xml` (`.vtu` and
    /// `.vtr`, binary, zlib-compressed).
    #[serde(skip_serializing_if = "crate::output::vtk::VtkFormat::is_legacy")]
    pub vtk_format: crate::output::vtk::VtkFormat,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            frame_rate: 60.0,
            progress_interval: 7.0,
            probe_window: [0.05, 0.25],
            radial_start: 0.0,
            vtk_format: crate::output::vtk::VtkFormat::Legacy,
        }
    }
}

/// Gravity (`[Gravity]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gravity {
    /// (GX, GY, GZ), m/s².
    pub g: [f64; 3],
}

impl Gravity {
    fn earth() -> Self {
        Gravity {
            g: crate::constants::GRAVITY,
        }
    }
}

/// The beads (`[Particles]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Particles {
    /// Number of particles (`NP`).
    pub count: usize,
    /// Radius, m (`RP`).
    pub radius: f64,
    /// Density, kg/m³ (`ROP`).
    pub density: f64,
    /// Susceptibility χ_P (`XHIP`).
    pub susceptibility: f64,
}

/// The liquid (`[Fluid]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidProps {
    /// Viscosity, Pa·s (`MUF`).
    pub viscosity: f64,
    /// Density, kg/m³ (`ROF`).
    pub density: f64,
}

/// The applied field (`[Magnetic Field]`): `B(x) = b0 + gradient ∘ x` componentwise
/// (`B_a = B_a0 + (∂B_a/∂x_a) x_a`, the thesis's `BXGRAD, BYGRAD, BZGRAD`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MagneticField {
    /// Field on (`EXTMAGFLD = 1`) or off (0). The thesis lists configurations 0–4 without
    /// describing 2–4; only 0 and 1 are accepted.
    pub enabled: bool,
    /// Uniform part (BX0, BY0, BZ0), T.
    pub b0: [f64; 3],
    /// Gradient of each component along its own axis (BXGRAD, BYGRAD, BZGRAD), T/m.
    pub gradient: [f64; 3],
    /// Interparticle magnetic forces on (`IMFSWITCH`).
    pub interparticle: bool,
}

impl Default for MagneticField {
    fn default() -> Self {
        MagneticField {
            enabled: false,
            b0: [0.0; 3],
            gradient: [0.0; 3],
            interparticle: false,
        }
    }
}

/// One soft-sphere contact parameter set.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactParameters {
    /// Restitution e (`RESTITUTION*`), 0 < e ≤ 1.
    pub restitution: f64,
    /// Sliding friction γ (`FRICTION*`), ≥ 0.
    pub friction: f64,
    /// Normal stiffness k_n, N/m (`STIFFNESS*N`).
    pub k_n: f64,
    /// Tangential stiffness k_t, N/m (`STIFFNESS*T`).
    pub k_t: f64,
}

/// Particle–wall and particle–particle contacts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Collisions {
    /// Particle–wall.
    pub wall: ContactParameters,
    /// Particle–particle.
    pub pair: ContactParameters,
}

/// The thesis's sample case (App. B.4 with the timeline of App. B.5), as TOML.
pub const THESIS_SAMPLE_TOML: &str = include_str!("../../fixtures/cases/thesis_sample.toml");

/// The embedded default case of `magbed run` (a reduced 8 LPM / 60 A bed), as TOML.
pub const DEFAULT_TOML: &str = include_str!("../../fixtures/cases/default.toml");

/// The errors [`Case::validate_all`] lists, in the order its steps find them, each placed
/// at `place` (the case's file, no line).
struct RangeErrors {
    place: Place,
    found: Vec<CaseError>,
}

impl RangeErrors {
    /// Checks one value: lists `key = value` as a [`CaseError::BadValue`] with the range
    /// `allowed` unless `ok` holds and the value is finite.
    fn check(&mut self, key: &str, value: f64, ok: bool, allowed: &str) {
        if !(ok && value.is_finite()) {
            self.found.push(CaseError::BadValue {
                place: self.place.clone(),
                key: key.to_string(),
                value: value.to_string(),
                allowed: allowed.to_string(),
            });
        }
    }
}

impl Case {
    /// Reads a TOML case; `file` names the source in errors. Unknown keys, wrong types and
    /// out-of-range values are errors.
    pub fn from_toml(text: &str, file: &str) -> Result<Case, CaseError> {
        let case: Case = toml::from_str(text).map_err(|e| CaseError::Toml {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        })?;
        case.validate(file)?;
        Ok(case)
    }

    /// Reads a TOML case file.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Case, CaseError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| CaseError::Io {
            file: file.clone(),
            reason: e.to_string(),
        })?;
        Case::from_toml(&text, &file)
    }

    /// The thesis's sample case (App. B.4, B.5).
    pub fn thesis_sample() -> Case {
        Case::from_toml(THESIS_SAMPLE_TOML, "fixtures/cases/thesis_sample.toml")
            .expect("the embedded thesis sample case is valid (tests/case_input.rs)")
    }

    /// The embedded default case of `magbed run`: a reduced 8 LPM / 60 A bed.
    pub fn default_case() -> Case {
        Case::from_toml(DEFAULT_TOML, "fixtures/cases/default.toml")
            .expect("the embedded default case is valid (tests/case_input.rs)")
    }

    /// Checks every value against its allowed range; the first value outside it is the error
    /// ([`Case::validate_all`] lists every one).
    pub fn validate(&self, file: &str) -> Result<(), CaseError> {
        match self.validate_all(file).into_iter().next() {
            Some(first) => Err(first),
            None => Ok(()),
        }
    }

    /// Checks every value against its allowed range and returns every value outside it, in
    /// the order of the case's sections (empty: the case is valid).
    pub fn validate_all(&self, file: &str) -> Vec<CaseError> {
        let mut errors = RangeErrors {
            place: Place {
                file: file.to_string(),
                line: None,
            },
            found: Vec::new(),
        };
        // Every step records what it finds and goes on; the list keeps the steps' order.
        self.check_column(&mut errors);
        self.check_control(&mut errors);
        self.check_solver(&mut errors);
        self.check_output(&mut errors);
        self.check_gravity(&mut errors);
        self.check_particles(&mut errors);
        self.check_fluid(&mut errors);
        self.check_magnetic_field(&mut errors);
        self.check_collision(&mut errors);
        self.check_timeline(&mut errors);
        self.check_method(&mut errors);
        errors.found
    }

    /// Checks `[column]`: positive sizes, at least one cell along each axis, a cell ratio
    /// of at least 1 that divides every cell count, and a non-negative inlet velocity.
    fn check_column(&self, errors: &mut RangeErrors) {
        let c = &self.column;
        errors.check("column.width", c.width, c.width > 0.0, "> 0 m");
        errors.check("column.height", c.height, c.height > 0.0, "> 0 m");
        errors.check("column.depth", c.depth, c.depth > 0.0, "> 0 m");
        for (k, n) in c.cells.iter().enumerate() {
            let key = ["column.cells[0]", "column.cells[1]", "column.cells[2]"][k];
            errors.check(key, *n as f64, *n >= 1, "at least 1 cell");
        }
        errors.check(
            "column.cell_ratio",
            c.cell_ratio as f64,
            c.cell_ratio >= 1 && c.cells.iter().all(|n| n % c.cell_ratio == 0),
            "≥ 1 and dividing every cell count",
        );
        errors.check("column.u_inlet", c.u_inlet, c.u_inlet >= 0.0, "≥ 0 m/s");
    }

    /// Checks `[control]`: a positive fluid step, a step ratio of at least 1 and a positive
    /// end time.
    fn check_control(&self, errors: &mut RangeErrors) {
        let t = &self.control;
        errors.check("control.dt", t.dt, t.dt > 0.0, "> 0 s");
        errors.check(
            "control.dt_ratio",
            t.dt_ratio as f64,
            t.dt_ratio >= 1,
            "≥ 1",
        );
        errors.check("control.end_time", t.end_time, t.end_time > 0.0, "> 0 s");
    }

    /// Checks the fluid solver's settings: `[iterations]` at least 1 each, every
    /// `[tolerances.absolute]` and `[tolerances.normalized]` value positive, the SOR
    /// factors of `[relaxation]` in (0, 2) and the pressure's relaxation in (0, 1].
    fn check_solver(&self, errors: &mut RangeErrors) {
        let it = &self.iterations;
        for (key, n) in [
            ("iterations.x", it.x),
            ("iterations.y", it.y),
            ("iterations.z", it.z),
            ("iterations.pressure_correction", it.pressure_correction),
        ] {
            errors.check(key, n as f64, n >= 1, "≥ 1");
        }
        for (prefix, r) in [
            ("tolerances.absolute", &self.tolerances.absolute),
            ("tolerances.normalized", &self.tolerances.normalized),
        ] {
            for (name, v) in [("ux", r.ux), ("uy", r.uy), ("uz", r.uz), ("mass", r.mass)] {
                errors.check(&format!("{prefix}.{name}"), v, v > 0.0, "> 0");
            }
        }
        let r = &self.relaxation;
        for (key, v) in [
            ("relaxation.x", r.x),
            ("relaxation.y", r.y),
            ("relaxation.z", r.z),
            ("relaxation.pc", r.pc),
        ] {
            errors.check(
                key,
                v,
                v > 0.0 && v < 2.0,
                "0 < ω < 2 (SOR converges only there)",
            );
        }
        errors.check(
            "relaxation.p",
            r.p,
            r.p > 0.0 && r.p <= 1.0,
            "0 < RELAXP ≤ 1",
        );
    }

    /// Checks `[output]`: a non-negative frame rate, a probe window `0 ≤ lo < hi`, a
    /// non-negative start of the radial statistics and a positive progress interval.
    fn check_output(&self, errors: &mut RangeErrors) {
        let o = &self.output;
        errors.check(
            "output.frame_rate",
            o.frame_rate,
            o.frame_rate >= 0.0,
            "≥ 0 frames/s",
        );
        errors.check(
            "output.probe_window[1]",
            o.probe_window[1],
            o.probe_window[0].is_finite()
                && o.probe_window[0] >= 0.0
                && o.probe_window[1] > o.probe_window[0],
            "0 ≤ probe_window[0] < probe_window[1], m",
        );
        errors.check(
            "output.radial_start",
            o.radial_start,
            o.radial_start >= 0.0,
            "≥ 0 s",
        );
        errors.check(
            "output.progress_interval",
            o.progress_interval,
            o.progress_interval > 0.0,
            "> 0 s",
        );
    }

    /// Checks `[gravity]`: every component finite.
    fn check_gravity(&self, errors: &mut RangeErrors) {
        for (k, g) in self.gravity.g.iter().enumerate() {
            errors.check(
                ["gravity.g[0]", "gravity.g[1]", "gravity.g[2]"][k],
                *g,
                true,
                "finite m/s²",
            );
        }
    }

    /// Checks `[particles]`: a positive radius and density and a non-negative
    /// susceptibility.
    fn check_particles(&self, errors: &mut RangeErrors) {
        let p = &self.particles;
        errors.check("particles.radius", p.radius, p.radius > 0.0, "> 0 m");
        errors.check("particles.density", p.density, p.density > 0.0, "> 0 kg/m³");
        errors.check(
            "particles.susceptibility",
            p.susceptibility,
            p.susceptibility >= 0.0,
            "≥ 0",
        );
    }

    /// Checks `[fluid]`: a positive viscosity and density.
    fn check_fluid(&self, errors: &mut RangeErrors) {
        let f = &self.fluid;
        errors.check(
            "fluid.viscosity",
            f.viscosity,
            f.viscosity > 0.0,
            "> 0 Pa·s",
        );
        errors.check("fluid.density", f.density, f.density > 0.0, "> 0 kg/m³");
    }

    /// Checks `[magnetic_field]`: every component of the field and of its gradient finite,
    /// axis by axis (the field's, then the gradient's).
    fn check_magnetic_field(&self, errors: &mut RangeErrors) {
        let m = &self.magnetic_field;
        for k in 0..3 {
            errors.check(
                [
                    "magnetic_field.b0[0]",
                    "magnetic_field.b0[1]",
                    "magnetic_field.b0[2]",
                ][k],
                m.b0[k],
                true,
                "finite T",
            );
            errors.check(
                [
                    "magnetic_field.gradient[0]",
                    "magnetic_field.gradient[1]",
                    "magnetic_field.gradient[2]",
                ][k],
                m.gradient[k],
                true,
                "finite T/m",
            );
        }
    }

    /// Checks `[collision.wall]` then `[collision.pair]`: a restitution in (0, 1], a
    /// non-negative friction, a positive normal and a non-negative tangential stiffness.
    fn check_collision(&self, errors: &mut RangeErrors) {
        for (prefix, cp) in [
            ("collision.wall", &self.collision.wall),
            ("collision.pair", &self.collision.pair),
        ] {
            errors.check(
                &format!("{prefix}.restitution"),
                cp.restitution,
                cp.restitution > 0.0 && cp.restitution <= 1.0,
                "0 < e ≤ 1",
            );
            errors.check(
                &format!("{prefix}.friction"),
                cp.friction,
                cp.friction >= 0.0,
                "≥ 0",
            );
            errors.check(&format!("{prefix}.k_n"), cp.k_n, cp.k_n > 0.0, "> 0 N/m");
            errors.check(&format!("{prefix}.k_t"), cp.k_t, cp.k_t >= 0.0, "≥ 0 N/m");
        }
    }

    /// Checks every `[[timeline]]` entry ([`Event::validate`]), each error keyed by the
    /// entry's index and its TOML keys.
    fn check_timeline(&self, errors: &mut RangeErrors) {
        for (k, e) in self.timeline.iter().enumerate() {
            // The event's checks name Particle-X's fields; in a TOML case name the entry of
            // the `[[timeline]]` array and its keys.
            let checked = e.validate(&errors.place).map_err(|err| match err {
                CaseError::BadValue {
                    place,
                    key,
                    value,
                    allowed,
                } => CaseError::BadValue {
                    place,
                    key: match key.as_str() {
                        "timeline START/END" => format!("timeline[{k}].start / end"),
                        "timeline PARAMETERS" => format!("timeline[{k}].parameters"),
                        other => format!("timeline[{k}] ({other})"),
                    },
                    value,
                    allowed,
                },
                other => other,
            });
            if let Err(err) = checked {
                errors.found.push(err);
            }
        }
    }

    /// Checks `method.initial_positions`: a random start's height lies between one bead
    /// diameter and the column's height ([`Case::random_height_error`]); a file start names
    /// a file.
    fn check_method(&self, errors: &mut RangeErrors) {
        errors.found.extend(self.random_height_error(&errors.place));
        if let InitialPositions::File { path } = &self.method.initial_positions
            && path.trim().is_empty()
        {
            errors.found.push(CaseError::BadValue {
                place: errors.place.clone(),
                key: "method.initial_positions.path".into(),
                value: path.clone(),
                allowed: "a file name".into(),
            });
        }
    }

    /// The error of a random start whose height is not finite or lies outside one bead
    /// diameter .. the column's height (`None`: no random start with a height, or one in
    /// range).
    fn random_height_error(&self, place: &Place) -> Option<CaseError> {
        let InitialPositions::Random {
            height: Some(height),
        } = self.method.initial_positions
        else {
            return None;
        };
        if height.is_finite()
            && height >= 2.0 * self.particles.radius
            && height <= self.column.height
        {
            return None;
        }
        Some(CaseError::BadValue {
            place: place.clone(),
            key: "method.initial_positions.height".into(),
            value: height.to_string(),
            allowed: format!(
                "a height in m from one bead diameter ({} m) to the column's height ({} m)",
                2.0 * self.particles.radius,
                self.column.height
            ),
        })
    }

    /// The warnings Particle-X gives before a run (App. B.2 `CHECK_DT`, `CHECK CELLSIZE`):
    /// a particle step above Δt_max (Eq. 4.2-21) with the softer of the two contacts, and
    /// fluid cells smaller than a particle diameter.
    pub fn warnings(&self) -> Vec<String> {
        let mut out = Vec::new();
        let p = &self.particles;
        let mass = p.density * 4.0 / 3.0 * std::f64::consts::PI * p.radius.powi(3);
        let k_n = self.collision.pair.k_n.max(self.collision.wall.k_n);
        if let Ok(Some(w)) = crate::timestep::timestep_warning(self.control.dt, mass, k_n) {
            out.push(w);
        }
        if self.method.integrator == Integrator::AdamsBashforth2 {
            for (what, law, m_eff) in [
                ("pair", &self.collision.pair, mass / 2.0),
                ("wall", &self.collision.wall, mass),
            ] {
                let omega = (law.k_n / m_eff).sqrt();
                let ln_e = law.restitution.ln();
                let zeta = -ln_e / (std::f64::consts::PI.powi(2) + ln_e * ln_e).sqrt();
                let growth = |dt: f64| {
                    crate::integrators::oscillator_amplification(
                        Integrator::AdamsBashforth2,
                        omega,
                        zeta,
                        dt,
                    )
                };
                if let Ok(g) = growth(self.control.dt)
                    && g > 1.0
                {
                    // The largest stable step, by bisection on (0, dt].
                    let (mut lo, mut hi) = (0.0, self.control.dt);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if growth(mid).is_ok_and(|g| g <= 1.0) {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    out.push(format!(
                        "method.integrator = adams-bashforth2 with control.dt = {:e} s: a {what} contact's oscillation grows by {g:.4} per step (AB2 is unstable for lightly damped contacts, docs/DEVIATIONS.md D-10); use dt below {lo:.3e} s or euler",
                        self.control.dt
                    ));
                    break;
                }
            }
        }
        let c = &self.column;
        let sizes = [
            c.width / c.cells[0] as f64,
            c.height / c.cells[1] as f64,
            c.depth / c.cells[2] as f64,
        ];
        let smallest = sizes.iter().cloned().fold(f64::INFINITY, f64::min);
        if smallest < 2.0 * p.radius {
            out.push(format!(
                "fluid cell size {smallest:e} m is below the particle diameter {:e} m: the voidage of a cell is then dominated by single particles",
                2.0 * p.radius
            ));
        }
        out
    }

    /// The timeline of the case.
    pub fn timeline(&self) -> Timeline {
        Timeline {
            events: self.timeline.clone(),
        }
    }
}
