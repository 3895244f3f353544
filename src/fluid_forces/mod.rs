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

use crate::real::{Real, norm3, sub3};

/// A bead's velocity relative to the fluid at its centre, in lanes of a [`Real`]: the two
/// velocities the drag and lift laws take, with the slip `u − v` and its magnitude `|u − v|`
/// they share (Eq. 2.2-8's `|u − v|`; Eqs. 2.2-11, 2.2-13, 2.2-15, 2.2-18 use both).
#[derive(Debug, Clone, Copy)]
pub struct Slip<R> {
    /// Fluid velocity `u` at the centre (interstitial in a bed), m/s.
    pub u: [R; 3],
    /// The bead's velocity `v`, m/s.
    pub v: [R; 3],
    /// The slip velocity `u − v`, m/s.
    pub slip: [R; 3],
    /// Its magnitude `|u − v|`, m/s.
    pub speed: R,
}

impl<R: Real> Slip<R> {
    /// `u`, `v`, the slip `u − v` ([`sub3`]) and `|u − v|` (its [`norm3`]), in that order.
    #[inline(always)]
    pub fn new(u: [R; 3], v: [R; 3]) -> Self {
        let slip = sub3(u, v);
        Slip {
            u,
            v,
            slip,
            speed: norm3(slip),
        }
    }
}
