//! # The fluid solver: volume-averaged equations on a staggered grid with SIMPLE
//!
//! Implements the continuous phase of the catalogue (`EQUATIONS.md` §1): continuity
//! Eq. 2.1-1/2.1-2 `∂ε/∂t + ∇·(εu) = 0`, momentum Eq. 2.1-3 (components Eq. 2.1-4,
//! Eq. 2.1-5, Eq. 2.1-6) `ρf ∂(εu)/∂t + ρf ∇·(εuu) + ε∇P + ∇·(ετ) − ερf g − f = 0` with the
//! Newtonian stress Eq. 2.1-7 `τ = −μf (∇u + ∇uᵀ)` (components Eq. 2.1-8, 2.1-9, 2.1-10
//! diagonal, Eq. 2.1-11, 2.1-12, 2.1-13 off-diagonal; K-1: Eq. 2.1-13 is read
//! `τ_yz = −μf (∂u_y/∂z + ∂u_z/∂y)` like Eq. 2.1-11/12 — the assembly uses one stress
//! formula for every pair, so the printed `∂u_z/∂u_y` cannot enter), discretised as Tables 4.1–4.4 (`Table 4.1`, `Table 4.2`, `Table 4.3`,
//! `Table 4.4`), velocity correction Eq. 4.2-14 (and 4.2-15/16), discretised continuity
//! Eq. 4.2-19 with K-2 (ΔV kept), and the K-3 choice of formulation.
//!
//! Layout (see `src/fluid/README.md` for the staggering diagram and every interpolation):
//! * [`grid`] — cells, ghost layer, [`grid::Field`] storage and index helpers;
//! * [`interpolate`] — values at staggered locations, named by where the result lives;
//! * [`momentum`] — Tables 4.1–4.3 coefficient by coefficient ([`momentum::Coefficients`]);
//! * [`pressure`] — Table 4.4, the mass residual (Eq. 4.2-19, K-2) and Eq. 4.2-14..16;
//! * [`sor`] — successive over-relaxation with cap and tolerances;
//! * [`boundary`] — inlet, outlet, walls, voidage, [`momentum::Formulation`] (K-3) beside the momentum equations;
//! * [`schedule`] — the inlet factor in time (App. B.5), built by the case reader;
//! * [`simple`] — one SIMPLE pass per fluid step (outer passes optional).
//!
//! [`FluidSolver`] validates its inputs (ranges, NaNs, array shapes) on every step; the
//! lower-level assembly and solve functions assume arrays built for one grid, as the
//! solver guarantees, and index them directly.

// Axis indices `d`, `a` index several parallel per-axis arrays at once; range loops over
// the axes read as the formulas do.
#![allow(clippy::needless_range_loop)]

pub mod boundary;
pub mod fixture;
pub mod grid;
pub mod interpolate;
pub mod momentum;
pub mod pressure;
pub mod schedule;
pub mod simple;
pub mod sor;

pub use boundary::{Inlet, InletFactor};
pub use grid::{Field, Grid};
pub use momentum::Coefficients;
pub use momentum::Formulation;
pub use simple::{FluidConfig, FluidSolver, FluidState, PassSystems, StepReport};
pub use sor::SorSettings;

use crate::error::ModelError;
use thiserror::Error;

/// Which discrete equation a solver message is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Equation {
    /// x-momentum, Eq. 4.2-4 / Table 4.1.
    MomentumX,
    /// y-momentum, Eq. 4.2-5 / Table 4.2.
    MomentumY,
    /// z-momentum, Eq. 4.2-6 / Table 4.3.
    MomentumZ,
    /// Pressure correction, Eq. 4.2-20 / Table 4.4.
    PressureCorrection,
}

impl Equation {
    /// The momentum equation of velocity component `d` (0 = x, 1 = y, 2 = z).
    pub fn momentum(d: usize) -> Equation {
        match d {
            0 => Equation::MomentumX,
            1 => Equation::MomentumY,
            _ => Equation::MomentumZ,
        }
    }

    /// A human-readable name with the table it comes from.
    pub fn name(self) -> &'static str {
        match self {
            Equation::MomentumX => "x-momentum (Table 4.1)",
            Equation::MomentumY => "y-momentum (Table 4.2)",
            Equation::MomentumZ => "z-momentum (Table 4.3)",
            Equation::PressureCorrection => "pressure correction (Table 4.4)",
        }
    }
}

impl std::fmt::Display for Equation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A failure of the fluid solver, with the evidence needed to find it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum FluidError {
    /// A linear solve did not reach its tolerances within its iteration cap.
    #[error(
        "{equation}: not converged after {iter} SOR iterations (residual {residual:e} > tolerance {tol:e})"
    )]
    NotConverged {
        /// The equation being solved.
        equation: Equation,
        /// SOR sweeps performed.
        iter: usize,
        /// Absolute residual after the last sweep.
        residual: f64,
        /// The absolute tolerance that applied (the larger of `tol_abs` and `tol_norm·r0`).
        tol: f64,
    },
    /// A NaN or infinity appeared in a field; `index` is the node in that field's array
    /// (ghost layer included, see [`grid::Grid`]).
    #[error("fluid: {field} is not finite at node {index:?}")]
    NonFinite {
        /// The field (`"u_x"`, `"P"`, `"a_P of x-momentum"`, …).
        field: &'static str,
        /// Array index `[i, j, k]` of the offending node.
        index: [usize; 3],
    },
    /// The centre coefficient of a discrete equation is not positive (the system is not
    /// diagonally dominant; usually a too-large time step with strong outflow).
    #[error("{equation}: a_P = {a_p:e} ≤ 0 at node {index:?}")]
    NonPositiveCentre {
        /// The equation.
        equation: Equation,
        /// Array index of the node.
        index: [usize; 3],
        /// The offending a_P.
        a_p: f64,
    },
    /// An input is outside its allowed range.
    #[error(transparent)]
    Input(#[from] ModelError),
}

impl From<FluidError> for ModelError {
    fn from(e: FluidError) -> ModelError {
        match e {
            FluidError::NotConverged {
                equation,
                iter,
                residual,
                tol,
            } => ModelError::NotConverged {
                what: equation.name(),
                iter,
                residual,
                tol,
            },
            FluidError::NonFinite { field, .. } => ModelError::NonFinite {
                model: "fluid solver",
                quantity: field,
                value: f64::NAN,
            },
            FluidError::NonPositiveCentre {
                equation,
                index,
                a_p,
            } => ModelError::Undefined {
                model: equation.name(),
                reason: format!("a_P = {a_p:e} ≤ 0 at node {index:?}"),
            },
            FluidError::Input(m) => m,
        }
    }
}

/// Result type of the fluid solver.
pub type FluidResult<T> = std::result::Result<T, FluidError>;
