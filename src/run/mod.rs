//! The coupled CFD-DPM simulation (Fig. 4.1, App. B.2).
//!
//! - [`coupled`]: one fluid step of the Particle-X loop: `DTRATIO` particle sub-steps, each
//!   computing the voidage, interpolating the fluid to the particles, applying the fluid's
//!   forces and advancing the particle engine, with the particles' reaction accumulated for
//!   the fluid; then the averaged reaction and one SIMPLE step of the fluid.
//! - [`assemble`]: a case turned into a coupled bed (the bed it starts from, the engine, the
//!   fluid, the coupling) and the measures of a bed a run reports (its 95 % height, the
//!   voidage of that height and of the interior).
//! - [`case_run`]: the run's loop: to its end time with frames, time series, summary,
//!   checkpoints, restarts and signals.
//! - [`records`]: what a run records: the time series' rows, the summary, progress.
//! - [`frames`]: what a run writes with its frames: VTK frames, the probe's profile, App. E's
//!   radial map.
//! - [`checkpoint`]: the checkpoint file (complete state, format version, case hash).
//! - [`radial`]: the radial map of a run's checkpoints (`magbed radial`), its chain
//!   signature.
//! - [`settle`]: the case's beads poured into the liquid at rest and settled into a bed
//!   file (`magbed settle`).
//! - [`folder`]: the output folder (another run's outputs refused or cleared, a restart's
//!   later frames removed).
//! - [`invariants`]: the run-time checks (solid volume, momentum exchange, containment,
//!   finite fields).

pub mod assemble;
pub mod case_run;
pub mod checkpoint;
pub mod coupled;
pub mod error;
pub mod folder;
pub mod frames;
pub mod invariants;
pub mod radial;
pub mod records;
pub mod settle;
pub mod snapshot;

pub use case_run::{Progress, Quiet, RunOptions, SeriesRow, Summary, build, run, run_with};
pub use checkpoint::{Checkpoint, CheckpointError};
pub use coupled::{
    Coupled, CoupledConfig, CoupledReport, CoupledSnapshot, CoupledTimes, DragStiffness,
    ExchangeStiffness, ParticleFluid, RunError,
};
pub use invariants::InvariantViolation;

/// The SHA-256 of `bytes` as 64 lower-case hex digits: the digest of the case in checkpoints
/// ([`checkpoint::case_hash`]) and of a run's final state ([`CoupledSnapshot::sha256`]).
pub(crate) fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}
