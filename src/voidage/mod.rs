//! The voidage of the fluid cells: the volume fraction not occupied by particles, from the
//! exact volume of each sphere inside each cell (Ch. 4.1: "the calculation of the voidage as
//! the volume fraction of the cells not occupied by particles").
//!
//! - [`sphere_box`]: the exact volume of a sphere inside an axis-aligned box, in closed form
//!   (a sphere cut by one, two or three pairs of planes).
//! - [`field`]: the solid volume of every cell of a uniform grid from a set of spheres; the
//!   volumes of one sphere over the cells it touches telescope, so they sum to `V_p` to
//!   round-off.

pub mod field;
pub mod sphere_box;

pub use field::{SPHERE_LANES, SolidVolume, UniformGrid};
pub use sphere_box::{OrthantMemo, sphere_box_volume, sphere_orthant_volume};
