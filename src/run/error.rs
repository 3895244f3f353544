//! Why a run stops: [`RunError`], each variant carrying its evidence, and the run-time
//! invariants' [`InvariantViolation`] ([`super::invariants`] checks them).

use crate::ModelError;
use crate::fluid::FluidError;
use crate::particles::ParticleError;

/// Why a coupled step stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The particle engine stopped (a particle left the column, a NaN, …).
    #[error("particles: {0}")]
    Particles(#[from] ParticleError),
    /// The fluid solver stopped (not converged, a NaN at a node, …).
    #[error("fluid: {0}")]
    Fluid(#[from] FluidError),
    /// A model function refused its input (e.g. a cell's voidage out of range).
    #[error("{0}")]
    Model(#[from] ModelError),
    /// An option of a run, a settling or a map is out of its range.
    #[error("{option} {value}: {allowed}")]
    BadOption {
        /// The option, as the command line or the API names it.
        option: &'static str,
        /// The value given, as written.
        value: String,
        /// What the option allows.
        allowed: &'static str,
    },
    /// The fluid grid and the particle domain do not cover the same box.
    #[error(
        "the fluid grid covers [0, {extent}] m along axis {axis}, the particle domain [{lo}, {hi}] m"
    )]
    DomainMismatch {
        /// The axis, 0 = x, 1 = y (the column's), 2 = z.
        axis: usize,
        /// The grid's extent along it, m.
        extent: f64,
        /// The particle domain's bounds along it, m.
        lo: f64,
        /// Upper bound, m.
        hi: f64,
    },
    /// The particle step times `DTRATIO` is not the fluid step (App. B.2), or `DTRATIO` is 0.
    #[error(
        "particle step {particle_dt} s × DTRATIO {dt_ratio} must equal the fluid step {fluid_dt} s (DTRATIO ≥ 1)"
    )]
    StepMismatch {
        /// The particle engine's step, s.
        particle_dt: f64,
        /// Particle sub-steps per fluid step.
        dt_ratio: usize,
        /// The fluid's step, s.
        fluid_dt: f64,
    },
    /// The four staggered lattices do not share their six 1-D bases.
    #[error("the staggered lattices do not share their 1-D bases")]
    LatticeBases,
    /// A field given to the run (a stage's voidage, a snapshot's field) has other dimensions
    /// than the grid's.
    #[error("{what} has dimensions {found:?} ({values} values), the grid needs {expected:?}")]
    FieldShape {
        /// Which field, and from where.
        what: String,
        /// Its dimensions.
        found: [usize; 3],
        /// The values it holds.
        values: usize,
        /// The grid's dimensions for it.
        expected: [usize; 3],
    },
    /// A bed file gives velocities for another number of beads than its positions.
    #[error("the bed file gives {velocities} velocities for {beads} beads")]
    BedVelocities {
        /// Velocities given.
        velocities: usize,
        /// Beads in the bed.
        beads: usize,
    },
    /// A snapshot's clock is not finite.
    #[error("snapshot: time {time} (counted as {step_origin} + {steps} fluid steps)")]
    SnapshotClock {
        /// The snapshot's time, s.
        time: f64,
        /// The time its step count starts from, s.
        step_origin: f64,
        /// Fluid steps since then.
        steps: u64,
    },
    /// A restart's time series is shorter than when its checkpoint was written: the restart
    /// is into another folder's series.
    #[error(
        "{}: {len} bytes, but the checkpoint was written when it had {recorded}; restart into the run's own output folder",
        path.display()
    )]
    SeriesShorter {
        /// The time series file.
        path: std::path::PathBuf,
        /// Its length now, bytes.
        len: u64,
        /// Its length when the checkpoint was written, bytes.
        recorded: u64,
    },
    /// Beads no heavier than the liquid (or no gravity): a bed cannot settle.
    #[error(
        "beads of {particle_density} kg/m³ in a liquid of {fluid_density} kg/m³ under |g| = {g} m/s² do not settle"
    )]
    Buoyant {
        /// ρ_p, kg/m³.
        particle_density: f64,
        /// ρ_f, kg/m³.
        fluid_density: f64,
        /// |g|, m/s².
        g: f64,
    },
    /// A settling bed still moves at its time limit.
    #[error(
        "the bed is not at rest after {time} s: its kinetic energy per bead is {kinetic:.3e} m g' d_p, above the tolerance {tolerance:e} (raise settle's --max-time, or its --tolerance)"
    )]
    NotSettled {
        /// Simulated time reached, s.
        time: f64,
        /// Kinetic energy per bead in units of m g' d_p.
        kinetic: f64,
        /// The tolerance it had to fall below, same units.
        tolerance: f64,
    },
    /// A case derived from the given one (the settling's) fails the case checks.
    #[error("{0}")]
    Case(Box<crate::case::CaseError>),
    /// A state or summary could not be serialised.
    #[error("{what} could not be serialised: {reason}")]
    Serialise {
        /// What was being serialised.
        what: &'static str,
        /// The serialiser's reason.
        reason: String,
    },
    /// An output file could not be written (which file, the operating system's reason).
    #[error("output: {0}")]
    Output(#[from] crate::output::OutputError),
    /// A run-time invariant does not hold ([`crate::run::invariants`]).
    #[error("invariant: {0}")]
    Invariant(#[from] InvariantViolation),
    /// A checkpoint could not be written, read or used.
    #[error("checkpoint: {0}")]
    Checkpoint(#[from] super::checkpoint::CheckpointError),
    /// A signal (Ctrl-C, SIGTERM) stopped the run after a fluid step.
    #[error("interrupted by signal {signal} at t = {time} s after fluid step {fluid_step}")]
    Interrupted {
        /// The signal number.
        signal: i32,
        /// Simulated time reached, s.
        time: f64,
        /// Fluid steps completed.
        fluid_step: usize,
    },
}

impl From<crate::case::CaseError> for RunError {
    fn from(e: crate::case::CaseError) -> Self {
        RunError::Case(Box::new(e))
    }
}

/// A run-time invariant that does not hold.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InvariantViolation {
    /// The solid volume on the voidage grid differs from `N V_p`.
    #[error(
        "fluid step {step}: solid volume on the grid {grid:e} m³ differs from N V_p = {expected:e} m³ by {:e} m³ (tolerance {tol:e} m³)",
        (.grid - .expected).abs()
    )]
    SolidVolume {
        /// Fluid step (count completed).
        step: usize,
        /// Solid volume summed over the cells, m³.
        grid: f64,
        /// `N V_p`, m³.
        expected: f64,
        /// Tolerance, m³.
        tol: f64,
    },
    /// The force the fluid received differs from the force the particles gave.
    #[error(
        "fluid step {step}: the fluid received ({}, {}, {}) N from the particles, the particles gave ({}, {}, {}) N (tolerance {tol:e} N per component)",
        .received[0], .received[1], .received[2], .given[0], .given[1], .given[2]
    )]
    MomentumExchange {
        /// Fluid step.
        step: usize,
        /// Σ over momentum CVs, N.
        received: [f64; 3],
        /// Σ over particles, N.
        given: [f64; 3],
        /// Tolerance per component, N.
        tol: f64,
    },
    /// A particle centre is outside the column.
    #[error(
        "fluid step {step}: particle {id} at ({}, {}, {}) m is outside the column",
        .position[0], .position[1], .position[2]
    )]
    Containment {
        /// Fluid step.
        step: usize,
        /// Particle id.
        id: u32,
        /// Its position, m.
        position: [f64; 3],
    },
    /// A fluid field is NaN or infinite at a node.
    #[error("fluid step {step}: fluid field {field} is {value} at node {node:?}")]
    NonFiniteField {
        /// Fluid step.
        step: usize,
        /// Which field (`p`, `eps`, `eps_old`, `u_x`, …, `force_x`, …).
        field: &'static str,
        /// Array node `[i, j, k]` (ghost layer included).
        node: [usize; 3],
        /// The value.
        value: f64,
    },
    /// A particle quantity is NaN or infinite.
    #[error("fluid step {step}: particle {id}: {quantity} is not finite")]
    NonFiniteParticle {
        /// Fluid step.
        step: usize,
        /// Particle id.
        id: u32,
        /// `x`, `v` or `omega`.
        quantity: &'static str,
    },
}
