//! Successive over-relaxation (SOR) for the seven-point systems of Tables 4.1–4.4.
//!
//! One sweep visits the unknowns in storage order (lexicographic Gauss–Seidel) and updates
//! `u_P ← u_P + ω (Σ a_nb u_nb + b − a_P u_P)/a_P` with the newest neighbour values.
//! The residual of a sweep is `r = Σ |Σ a_nb u_nb + b − a_P u_P|`, accumulated from the
//! per-node residuals the sweep computes anyway (each taken just before that node's update);
//! `r₀` is that of the first sweep. The solve stops after the first sweep with
//! `r ≤ tol_abs` (the absolute tolerance, `TOLRESUX` … `TOLRESMASS` of App. B.4) or
//! `r ≤ tol_norm·r₀` (the normalised tolerance, `TOLNORMRESUX` … `TOLNORMRESMASS`; reading:
//! "normalised" is taken as relative to the first sweep's residual). After `max_iter`
//! sweeps (`MAXITERX` … `MAXITERPC`) without meeting either, it returns
//! [`FluidError::NotConverged`] unless `accept_cap` is set.

use super::grid::{Field, for_each_in_box};
use super::momentum::Coefficients;
use super::{Equation, FluidError, FluidResult};
use crate::error::{ModelError, Result, positive};
use serde::Serialize;

/// SOR controls of one equation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SorSettings {
    /// Relaxation factor ω (`RELAXX/Y/Z`, `RELAXPC`), 0 < ω < 2.
    pub omega: f64,
    /// Iteration cap (`MAXITERX/Y/Z`, `MAXITERPC`), ≥ 1.
    pub max_iter: usize,
    /// Absolute residual tolerance (units of b), ≥ 0.
    pub tol_abs: f64,
    /// Normalised residual tolerance, relative to the first sweep's residual, ≥ 0.
    pub tol_norm: f64,
    /// If true, reaching the cap is not an error (the report says `converged: false`).
    pub accept_cap: bool,
}

impl SorSettings {
    /// App. B.4 momentum settings: ω 0.9, 20 sweeps, 10⁻⁷ absolute, 0.01 normalised.
    pub const fn thesis_momentum() -> Self {
        SorSettings {
            omega: 0.9,
            max_iter: 20,
            tol_abs: 1e-7,
            tol_norm: 0.01,
            accept_cap: false,
        }
    }

    /// App. B.4 pressure-correction settings: ω 1.8, 1000 sweeps, 10⁻⁷ absolute, 0.05
    /// normalised.
    pub const fn thesis_pressure() -> Self {
        SorSettings {
            omega: 1.8,
            max_iter: 1000,
            tol_abs: 1e-7,
            tol_norm: 0.05,
            accept_cap: false,
        }
    }

    /// Tight settings for verification runs: `tol_norm` relative reduction, many sweeps.
    pub const fn tight(omega: f64, tol_norm: f64, max_iter: usize) -> Self {
        SorSettings {
            omega,
            max_iter,
            tol_abs: 0.0,
            tol_norm,
            accept_cap: false,
        }
    }

    /// Checks 0 < ω < 2, max_iter ≥ 1 and non-negative finite tolerances.
    pub fn validate(&self) -> Result<()> {
        positive("SOR", "ω", self.omega)?;
        if self.omega >= 2.0 {
            return Err(ModelError::OutOfRange {
                model: "SOR",
                quantity: "ω",
                value: self.omega,
                allowed: "0 < ω < 2",
            });
        }
        if self.max_iter == 0 {
            return Err(ModelError::OutOfRange {
                model: "SOR",
                quantity: "max_iter",
                value: 0.0,
                allowed: "≥ 1",
            });
        }
        for (q, v) in [("tol_abs", self.tol_abs), ("tol_norm", self.tol_norm)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(ModelError::OutOfRange {
                    model: "SOR",
                    quantity: q,
                    value: v,
                    allowed: "finite, ≥ 0",
                });
            }
        }
        Ok(())
    }
}

/// What an SOR solve did.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SorReport {
    /// The equation solved.
    pub equation: Equation,
    /// Sweeps performed.
    pub iter: usize,
    /// Residual of the first sweep r₀.
    pub initial_residual: f64,
    /// Residual of the last sweep.
    pub residual: f64,
    /// Whether a tolerance was met.
    pub converged: bool,
}

/// Solves `c` for `x` in place by SOR (`x` holds the initial guess and, outside the
/// unknown box, the fixed boundary values).
///
/// Errors: [`FluidError::NotConverged`] at the cap (unless `accept_cap`),
/// [`FluidError::NonFinite`] with the node if the iterate blows up.
pub fn sor(c: &Coefficients, x: &mut Field, s: &SorSettings) -> FluidResult<SorReport> {
    s.validate()?;
    let strides = [x.stride(0), x.stride(1), x.stride(2)];
    // The coefficients packed node by node once per solve, in sweep order (one contiguous
    // record per node; no allocation inside the sweeps), with ω/a_P precomputed: the
    // Gauss–Seidel chain from node to node then carries no division. The unknowns come in
    // rows along k (stride 1), each row starting at a linear index of `rows`.
    // (At least 1: an empty box has no rows, and `chunks_exact` needs a length.)
    let row_len = (c.hi[2] + 1).saturating_sub(c.lo[2]).max(1);
    let mut rows: Vec<usize> = Vec::new();
    let mut nodes: Vec<[f64; 9]> = Vec::new();
    for_each_in_box(c.lo, c.hi, |n| {
        let l = x.idx(n);
        if n[2] == c.lo[2] {
            rows.push(l);
        }
        nodes.push([
            c.a_w.data[l],
            c.a_e.data[l],
            c.a_s.data[l],
            c.a_n.data[l],
            c.a_b.data[l],
            c.a_f.data[l],
            c.b.data[l],
            c.a_p.data[l],
            s.omega / c.a_p.data[l],
        ]);
    });
    let mut r0 = 0.0;
    let mut r = 0.0;
    for it in 1..=s.max_iter {
        r = 0.0;
        let xd = &mut x.data;
        for (&l0, row) in rows.iter().zip(nodes.chunks_exact(row_len)) {
            // The back neighbour `l − 1` is the node updated just before this one (or the
            // row's boundary node): it is carried in `back` rather than read back from
            // memory, and its term is added last, so that the chain from node to node is one
            // product and one sum before the update instead of the whole sum.
            let mut back = xd[l0 - strides[2]];
            for (q, k) in row.iter().enumerate() {
                let l = l0 + q;
                let others = k[0] * xd[l - strides[0]]
                    + k[1] * xd[l + strides[0]]
                    + k[2] * xd[l - strides[1]]
                    + k[3] * xd[l + strides[1]]
                    + k[5] * xd[l + strides[2]]
                    + k[6]
                    - k[7] * xd[l];
                let res = others + k[4] * back;
                r += res.abs();
                back = xd[l] + k[8] * res;
                xd[l] = back;
            }
        }
        if !r.is_finite() {
            let index = x.first_non_finite().unwrap_or(c.lo);
            return Err(FluidError::NonFinite {
                field: field_name(c.equation),
                index,
            });
        }
        if it == 1 {
            r0 = r;
        }
        if r <= s.tol_abs || r <= s.tol_norm * r0 {
            return Ok(SorReport {
                equation: c.equation,
                iter: it,
                initial_residual: r0,
                residual: r,
                converged: true,
            });
        }
    }
    if s.accept_cap {
        Ok(SorReport {
            equation: c.equation,
            iter: s.max_iter,
            initial_residual: r0,
            residual: r,
            converged: false,
        })
    } else {
        Err(FluidError::NotConverged {
            equation: c.equation,
            iter: s.max_iter,
            residual: r,
            tol: s.tol_abs.max(s.tol_norm * r0),
        })
    }
}

/// The name of the unknown of an equation.
pub fn field_name(e: Equation) -> &'static str {
    match e {
        Equation::MomentumX => "u_x",
        Equation::MomentumY => "u_y",
        Equation::MomentumZ => "u_z",
        Equation::PressureCorrection => "P'",
    }
}
