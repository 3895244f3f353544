//! Soft-sphere collisions (Ch. 2.2.7, the linear spring-dashpot-slider model of Cundall &
//! Strack), Eqs. 2.2-22 to 2.2-33, with the readings K-6 and K-7.
//!
//! | what | where | ids |
//! |---|---|---|
//! | dashpot from restitution, effective mass | [`damping()`], [`effective_mass`], [`ContactLaw`] | 2.2-24, K-6 |
//! | particle-particle contact force and torques | [`pair_contact`] | 2.2-22 .. 2.2-33, K-7 |
//! | particle-wall contact | [`wall_contact`] | the same, wall as the limit r_j, m_j → ∞ |
//! | measured restitution and duration of a head-on impact | [`head_on()`] | 2.2-24, 2.2-25 |
//!
//! # Conventions
//! - Particle i is the one the force is reported for; `n̂ = (x_j − x_i)/|x_j − x_i|` points from
//!   i to j (Eq. 2.2-28), `V = v_i − v_j` (Eq. 2.2-27), the overlap is
//!   `δ_n = r_i + r_j − |x_j − x_i|` (Eq. 2.2-26 with `2 r_p` generalised to `r_i + r_j`; the
//!   thesis's beads are all equal, for which both agree).
//! - The force on j is `−F_c` (Newton's third law). The torques are those of the tangential force
//!   acting at each sphere's surface point on the line of centres: `T_i = r_i n̂ × F_ct`
//!   (Eq. 2.2-23) and `T_j = (−r_j n̂) × (−F_ct) = r_j n̂ × F_ct` — the **same** sign as `T_i`,
//!   not the opposite as the thesis's prose ("forces and torque opposite") suggests. With this
//!   sign the pair's total angular momentum changes only by `δ_n n̂ × F_ct` per unit time (the
//!   lever arms are r_i, r_j while the centres are r_i + r_j − δ_n apart); with the opposite sign
//!   it would change by about `2 r_p n̂ × F_ct`.
//! - The tangential history is incremented before the force is computed (see
//!   [`try_pair_contact`]), which makes the tangential spring semi-implicit like the particle
//!   update `v ← v + aΔt, x ← x + vΔt`.
//! - A wall is a plane (a half-space solid behind it) whose normal points into the fluid domain;
//!   it is particle j with infinite radius and mass at rest, so `n̂ = −normal`, `V = v_i` and the
//!   slip velocity has only the particle's spin term.
//! - The normal force is the linear spring-dashpot exactly as Eq. 2.2-25 prints it, not clipped
//!   at zero: near the end of a damped contact it is slightly attractive. Clipping would change
//!   the restitution that Eq. 2.2-24 promises.

mod contact;
mod damping;
mod head_on;
mod wall;

pub use contact::{Stick, pair_contact, soft_sphere_force, stick_eval, try_pair_contact};
pub use damping::{ContactLaw, damping, effective_mass};
pub use head_on::{HeadOn, head_on};
pub use wall::{Wall, try_wall_contact, wall_contact};

use serde::{Deserialize, Serialize};

use crate::Vec3;

/// The tangential-displacement history of one contact (Eq. 2.2-33): the spring extension
/// `δ_t` (m), a vector in the tangent plane of the contact. One per touching pair (and per
/// particle-wall contact); [`Default`] is zero, the state of a fresh contact. The contact
/// functions reset it to zero when the bodies separate.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ContactState {
    /// Tangential displacement δ_t, m.
    pub delta_t: Vec3,
}

/// The result of one contact evaluation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContactForce {
    /// Total contact force on i, `F_c = F_cn + F_ct` (Eq. 2.2-22), N. The force on j is its
    /// negative.
    pub force_on_i: Vec3,
    /// Torque on i, `T_i = r_i n̂ × F_ct` (Eq. 2.2-23), N·m.
    pub torque_on_i: Vec3,
    /// Torque on j, `T_j = r_j n̂ × F_ct` (same sign as `T_i`, see the module doc), N·m; zero
    /// for a wall.
    pub torque_on_j: Vec3,
    /// Normal overlap δ_n > 0 (Eq. 2.2-26), m.
    pub overlap: f64,
    /// Whether the contact slid this step (Eq. 2.2-31 applied instead of Eq. 2.2-29).
    pub sliding: bool,
    /// Normal part `F_cn` of the force on i (Eq. 2.2-25), N.
    pub f_cn: Vec3,
    /// Tangential part `F_ct` of the force on i (Eq. 2.2-29 or 2.2-31), N.
    pub f_ct: Vec3,
}

/// A sphere's kinematic state: centre `x` (m), velocity `v` (m/s), angular velocity `omega`
/// (rad/s) and radius `r` (m).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Centre position, m.
    pub x: Vec3,
    /// Velocity, m/s.
    pub v: Vec3,
    /// Angular velocity ω, rad/s.
    pub omega: Vec3,
    /// Radius, m.
    pub r: f64,
}

/// The unit vector of `v`, computed without overflow or subnormal loss of precision; `None`
/// for a zero or non-finite vector.
pub(crate) fn unit(v: Vec3) -> Option<Vec3> {
    let s = v.amax();
    if !(s > 0.0 && s.is_finite()) {
        return None;
    }
    let u = v / s;
    Some(u / u.norm())
}
