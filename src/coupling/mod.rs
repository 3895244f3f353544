//! Fluid–particle coupling (Fig. 4.1): interpolation of the fluid fields to the particles and
//! the distribution of the particles' reaction forces back to the fluid.
//!
//! - [`fluid_fields`]: the lattices of the staggered fluid fields, velocity and voidage at a
//!   particle, the reaction force given back to the momentum control volumes, and the voidage
//!   field from the particles (with `CELLRATIO`).
//! - [`particle_forces`]: the fluid's drag, lift and torque on one particle and their
//!   reaction on the fluid.
//! - [`path`]: which implementation of the per-bead stages a run takes, blocked or direct.
//! - [`stability`]: the longest fluid step App. B.2's explicit exchange allows in a packed
//!   bed.
//! - [`trilinear`]: the stencil both directions share. Interpolation and distribution use the
//!   same eight weights, so the force a particle gives the fluid is exactly the reaction the
//!   interpolated fluid state produced, and the two phases exchange momentum to round-off.

pub mod fluid_fields;
pub mod particle_forces;
pub mod path;
pub mod stability;
pub mod trilinear;

pub use fluid_fields::{
    CentredFields, FluidLattices, FluidStencils, ParticleBoundary, Reactions, SharedStencils,
    StencilBlock, VoidageMap,
};
pub use particle_forces::{
    BeadInFluid, FluidForce, FluidForceModel, drag_factor_for_field, fluid_force,
    fluid_force_composed,
};
pub use path::CouplingPath;
pub use trilinear::{Lattice, Stencil};
