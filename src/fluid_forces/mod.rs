//! The fluid's forces on one particle (Ch. 2.2.3–2.2.5), each model in its own file:
//!
//! - [`drag`]: the single-sphere correlations of Table 2.1, Di Felice's voidage function
//!   (Eqs. 2.2-10..12) and the chaining correction Д (Eqs. 5.2-3, 5.2-4);
//! - [`lift`]: Saffman's shear lift with Mei's correction (Eqs. 2.2-13..17, K-4) and the
//!   Magnus lift (Eqs. 2.2-18, 2.2-19);
//! - [`torque`]: the viscous torque on a spinning particle (Eqs. 2.2-20, 2.2-21, K-5).
//!
//! What runs them in a coupled step: [`crate::coupling::fluid_force`] (one bead) and its
//! block kernel (`src/coupling/particle_forces.rs`); their tests are `tests/drag_correlations.rs`,
//! `tests/lift_torque.rs`, `tests/particle_fluid_forces.rs` and `tests/fluid_force_fast_path.rs`.

pub mod drag;
pub mod lift;
pub mod torque;
