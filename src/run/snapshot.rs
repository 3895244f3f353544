//! The evolving state of a coupled bed, as a checkpoint stores it and as its digest covers it.

use crate::fluid::FluidState;
use crate::particles::EngineSnapshot;

/// The evolving state of a coupled bed (a checkpoint's content besides the run's own
/// counters): the particle engine's snapshot and every fluid field of the current and the
/// previous step. The voidage is in `fluid` (`eps`, `eps_old`); the sub-step accumulators
/// and the vorticity are recomputed at the start of every fluid step, and the timeline is a
/// function of `fluid.time`, so nothing else carries over.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CoupledSnapshot {
    /// The particles.
    pub engine: EngineSnapshot,
    /// The fluid fields and the time.
    pub fluid: FluidState,
}

impl CoupledSnapshot {
    /// The state digest: the SHA-256 (64 lower-case hex digits) of the snapshot's postcard
    /// bytes, the very payload a checkpoint stores. It covers, bit for bit (postcard writes
    /// every `f64` as its 8 IEEE-754 bytes, little-endian): the species; every particle's id,
    /// position, velocity, spin, force, torque, external force and torque, magnetic moment,
    /// the previous step's accelerations and velocity (AB2), its wall contacts' tangential
    /// displacements; the contact list with every contact's history, the magnetic neighbour
    /// list, the Verlet bookkeeping, histories still to be matched after a restart, the step
    /// count and the last step's report (its contact counts); the fluid's time, step counter,
    /// pressure, voidage (now and at the previous step), the three velocity components, the
    /// particles' force and implicit drag coefficient on the fluid. Not covered: the
    /// per-step implicit drag coefficients the coupling sets before each particle step, the
    /// sub-step accumulators and the vorticity, which each fluid step recomputes (the
    /// snapshot's doc). Two states with the same digest restart into the same run.
    ///
    /// `summary.json`'s `state_sha256` and `bench_coupled`'s printed digest are this.
    pub fn sha256(&self) -> Result<String, postcard::Error> {
        Ok(super::sha256_hex(&postcard::to_stdvec(self)?))
    }
}
