//! The particle dynamics engine: the closed forms of [`crate::collision`],
//! [`crate::magnetics`], [`crate::body_forces`] and [`crate::integrators`] run over a whole bed
//! of N equal spheres (Ch. 2.2, Ch. 4.3 of the thesis).
//!
//! | part | where | ids | its tests |
//! |---|---|---|---|
//! | state of N spheres (SoA), initial positions | [`state`] | 2.2-1 .. 2.2-3 (initial `v = ω = 0`) | `tests/particle_state.rs` |
//! | O(N) cell list, Verlet skin | [`neighbours`] | collision partners within 2 r_p, IMF partners within 6 r_p | `tests/neighbours.rs` |
//! | contacts with per-pair history, six walls | [`contacts`] | 2.2-22 .. 2.2-33, K-6, K-7 | `tests/contact_history.rs` |
//! | magnetics over the bed | [`magnetic`] | 2.2-6, 2.2-43, 2.2-44, 2.2-49, 2.2-50, K-8 | `tests/particle_magnetics.rs`, `tests/particle_magnetic_pair.rs` |
//! | one time step, checks | [`engine`] | 4.2-21, 4.2-22, 4.2-23 (K-9) | `tests/particle_engine.rs` |
//!
//! The DEM benchmark (a settled bed of 10 000 and 50 000 beads, field off and on) is
//! `cargo run --release --bin bench_dem` (`src/bin/bench_dem.rs`).
//!
//! # Conventions
//! - Every particle has a permanent id (`0..N` in the order it was created). The arrays of
//!   the state may be re-sorted (by cell, for memory locality); everything that must survive a
//!   re-sort — the tangential history of a contact — is keyed by ids, never by array index.
//! - Errors that concern one particle ([`ParticleError`]) carry its id, its position and the
//!   step at which the problem was found.

pub mod contacts;
pub mod engine;
pub mod magnetic;
pub mod neighbours;
pub mod state;

pub use crate::collision::soft_sphere_force;
pub use contacts::{ContactBeads, ContactCounts, ContactList, ContactStep, ForceSums};
pub use engine::{Engine, EngineConfig, EngineSnapshot, PhaseTimes, StepReport};

pub use magnetic::{AppliedField, BedMagnetics, DipoleModel};
pub use neighbours::{AdaptiveSkin, CellGrid, NeighbourList, pairs_all_pairs, pairs_cell_list};
pub use state::{Domain, ParticleState, SplitMix64};

use thiserror::Error;

use crate::Vec3;
use crate::error::ModelError;

/// An error of the particle engine.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParticleError {
    /// A particle centre left the column (the box of [`state::Domain`]).
    #[error(
        "step {step}: particle {id} at ({}, {}, {}) m left the column",
        .position.x, .position.y, .position.z
    )]
    LeftDomain {
        /// The particle's permanent id.
        id: u32,
        /// Its position, m.
        position: Vec3,
        /// The step (number of completed steps when found).
        step: u64,
    },
    /// A particle's position, velocity, spin, force or torque became NaN or infinite.
    #[error(
        "step {step}: particle {id} at ({}, {}, {}) m: {quantity} is not finite",
        .position.x, .position.y, .position.z
    )]
    NonFinite {
        /// The particle's permanent id.
        id: u32,
        /// Which quantity (`"x"`, `"v"`, `"omega"`, `"F"`, `"T"`, `"m"`).
        quantity: &'static str,
        /// Its position, m (may itself be non-finite).
        position: Vec3,
        /// The step.
        step: u64,
    },
    /// A line of a positions file could not be read.
    #[error("{file}:{line}: {reason}")]
    PositionFile {
        /// The file name as given.
        file: String,
        /// 1-based line number (0 when the file itself could not be opened).
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// The initial positions cannot be generated as asked.
    #[error("initial positions: {reason}")]
    Placement {
        /// Why (e.g. the box cannot hold N spheres).
        reason: String,
    },
    /// A model function rejected its input (an invalid parameter, a magnetic solve that did
    /// not converge, ...).
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// Result type of the particle engine.
pub type Result<T> = std::result::Result<T, ParticleError>;
