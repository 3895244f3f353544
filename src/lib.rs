//! # magbed
//!
//! A verification-first reference implementation of the CFD-DPM model of liquid-solid
//! magnetofluidized beds of the 2005 Particle-X thesis. Each model lives in a file named
//! after it; each cites the catalogue id (`../shared/spec/EQUATIONS.md`) it implements.
//!
//! | model | where | its test |
//! |---|---|---|
//! | single-sphere drag, Table 2.1 | [`fluid_forces::drag::single_sphere`] | `tests/drag_correlations.rs` |
//! | Di Felice drag, 2.2-11/12 | [`fluid_forces::drag::di_felice`] | `tests/drag_correlations.rs`, `tests/stokes_settling.rs` |
//! | drag correction, 5.2-4 | [`fluid_forces::drag::correction`] | `tests/drag_correlations.rs` |
//! | `exp`, `ln`, `log10`, `xʸ` of the drag and lift, `atan2` of the voidage (R-16) | [`elementary`] | `tests/elementary_functions.rs` |
//! | the numbers and range checks every model is written over, scalar or in lanes | [`real`] | `tests/fluid_force_fast_path.rs` |
//! | Saffman/Mei/Magnus lift, 2.2-13..19 | [`fluid_forces::lift`] | `tests/lift_torque.rs` |
//! | viscous torque, 2.2-20/21 | [`fluid_forces::torque`] | `tests/lift_torque.rs` |
//! | soft-sphere contacts, 2.2-22..33 | [`collision`] | `tests/collision_restitution.rs` |
//! | dipoles, 2.2-34..52 | [`magnetics`] | `tests/dipole_limits.rs` |
//! | body forces, 2.2-4..6 | [`body_forces`] | `tests/body_forces.rs` |
//! | dimensionless groups and the bed, Ch. 2.3/3/5 | [`bed`] | `tests/bed_numbers.rs` |
//! | time integration, 4.2-21..23 | [`integrators`] | `tests/stokes_settling.rs` |
//! | fluid solver, Tables 4.1–4.4, SIMPLE | [`fluid`] | `tests/hydrostatic.rs`, `tests/poiseuille_channel.rs`, `tests/manufactured_solution.rs`, … |
//! | voidage (exact sphere–box volume; a block of spheres) | [`voidage`] | `tests/sphere_box_volume.rs`, `tests/voidage_blocks.rs` |
//! | coupling stencil, fluid forces per block of beads | [`coupling`] | `tests/trilinear_coupling.rs`, `tests/coupling_fast_paths.rs`, `tests/fluid_force_fast_path.rs` |
//! | case input (App. B.4, B.5) | [`case`] | `tests/case_input.rs` |
//! | steady bed, Table 5.1; regressions | [`bed::steady`], [`regress`] | `tests/table_5_1_*.rs`, `tests/regressions.rs` |
//! | radial distribution map (App. E) | [`analysis`] | `tests/radial_distribution.rs` |
//! | kernel machinery: instruction-set dispatch (no physics) | [`kernels`] | `tests/contact_blocks.rs`, `tests/voidage_blocks.rs`, `tests/fluid_force_fast_path.rs` |
//! | particle engine: state, neighbours, contacts, bed magnetics | [`particles`] | `tests/neighbours.rs`, `tests/contact_history.rs`, `tests/particle_engine.rs`, `tests/particle_magnetics.rs` |

pub mod analysis;
pub mod bed;
pub mod body_forces;
pub mod case;
pub mod collision;
pub mod constants;
pub mod coupling;
pub mod elementary;
pub mod error;
pub mod fluid;
pub mod fluid_forces;
pub mod integrators;
pub mod kernels;
pub mod magnetics;
pub mod oracle;
pub mod output;
pub mod particles;
pub mod plot;
pub mod properties;
pub mod real;
pub mod regress;
pub mod run;
pub mod sweep;
pub mod timestep;
pub mod voidage;

/// A 3-vector in SI units; x is the bed width, y vertical (up), z the bed thickness.
pub type Vec3 = nalgebra::Vector3<f64>;

pub use error::{ModelError, Result};
