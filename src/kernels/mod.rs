//! The kernel machinery, no physics: how a model's formula is run over many beads at once.
//!
//! - [`isa`]: the instruction sets the block kernels are compiled for (baseline SSE2, AVX2,
//!   AVX-512F), chosen at run time; every version gives the same bits.
//!
//! The formulas the kernels evaluate are the models' own, written once over
//! [`crate::real::Real`] (each model's `eval`, with its range test, `check`): the fluid
//! forces' in [`crate::coupling::particle_forces`], the sticking contact law
//! ([`crate::collision::stick_eval`]) in [`crate::particles::contacts`]. The blocks of those
//! kernels (their structure-of-arrays inputs, the gather, padding and scatter) and the
//! voidage's and the dipoles' still live beside their callers.

pub mod isa;

pub use isa::Isa;
