//! Boundary conditions of Ch. 4.2 as the catalogue lists them (`EQUATIONS.md` §1) and the
//! K-3 choice of formulation.
//!
//! * Inlet (y = 0, face `j = 0`): `u_y = factor(t) × profile(i, k)` (the distributor profile,
//!   superficial velocity, m/s), `u_x = u_z = 0` (mirrored ghosts), ε = 1 (ghost row).
//! * Outlet (top): `P = P0` in the outlet row `j = LJ` (`P' = 0`, Table 4.4), `∂u_y/∂y = 0`
//!   (`u_y` on the top face = on the face below), `u_x = u_z = 0` (mirrored ghosts).
//! * Walls (x = 0, W; z = 0, B; and opposite): no slip — the normal velocity on the wall
//!   face is 0, tangential ghosts mirror (`u_ghost = −u_interior`, so the wall value is 0).
//!   The wall-normal pressure gradient is never needed: no interior equation reads a ghost
//!   pressure, and the P' ghost coefficients are 0.
//! * Voidage: `∂ε/∂n = 0` (ghost = neighbour) on walls and outlet, as the thesis does in
//!   place of ε = 1; ε = 1 at the inlet.

use super::grid::{Field, Grid, for_each_in_box, with};
use super::interpolate::Side;
use super::momentum::Coefficients;
use crate::error::{ModelError, Result, finite};
use serde::Serialize;

/// The time dependence of the inlet velocity.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum InletFactor {
    /// A constant factor.
    Constant(f64),
    /// The timeline of App. B.5: `3(t/T)² − 2(t/T)³` for `t < T`, 1 after (T = 0.1 s gives
    /// the printed `300t² − 2000t³`).
    CubicRamp {
        /// Ramp duration T, s.
        t_ramp: f64,
    },
    /// A schedule of laws in time (App. B.5's timeline, [`super::schedule`]), 1 outside
    /// its pieces.
    Schedule(super::schedule::InletSchedule),
}

impl InletFactor {
    /// The factor at time `t` (s).
    pub fn at(&self, t: f64) -> f64 {
        match *self {
            InletFactor::Constant(c) => c,
            InletFactor::Schedule(ref schedule) => schedule.value(t),
            InletFactor::CubicRamp { t_ramp } => {
                if t <= 0.0 {
                    0.0
                } else if t >= t_ramp {
                    1.0
                } else {
                    let s = t / t_ramp;
                    s * s * (3.0 - 2.0 * s)
                }
            }
        }
    }
}

/// The inlet: a factor in time times a distributor profile over the inlet faces.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inlet {
    /// Time dependence.
    pub factor: InletFactor,
    /// Superficial velocity `u_y` at factor 1 on inlet face `(i, k)`, stored at
    /// `(i−1)·LK + (k−1)` for interior cells `i ∈ 1..=LI`, `k ∈ 1..=LK` (m/s).
    pub profile: Vec<f64>,
}

impl Inlet {
    /// A uniform distributor: `u_y = u0` on every inlet face, constant in time.
    pub fn uniform(grid: &Grid, u0: f64) -> Inlet {
        Inlet {
            factor: InletFactor::Constant(1.0),
            profile: vec![u0; grid.cells[0] * grid.cells[2]],
        }
    }

    /// An inlet from a profile function of the face centre `(x, z)` (m).
    pub fn from_profile(
        grid: &Grid,
        factor: InletFactor,
        mut profile: impl FnMut(f64, f64) -> f64,
    ) -> Result<Inlet> {
        let mut v = Vec::with_capacity(grid.cells[0] * grid.cells[2]);
        for i in 1..=grid.cells[0] {
            for k in 1..=grid.cells[2] {
                let u = profile(grid.cell_centre(0, i), grid.cell_centre(2, k));
                v.push(finite("fluid inlet", "u_y profile", u)?);
            }
        }
        Ok(Inlet { factor, profile: v })
    }

    /// Checks the profile matches the grid and is finite.
    pub fn validate(&self, grid: &Grid) -> Result<()> {
        if self.profile.len() != grid.cells[0] * grid.cells[2] {
            return Err(ModelError::Undefined {
                model: "fluid inlet",
                reason: format!(
                    "profile has {} values, the grid has LI·LK = {} inlet faces",
                    self.profile.len(),
                    grid.cells[0] * grid.cells[2]
                ),
            });
        }
        for &u in &self.profile {
            finite("fluid inlet", "u_y profile", u)?;
        }
        Ok(())
    }

    /// `u_y` on inlet face `(i, k)` (interior indices, 1-based) at time `t`; 0 outside the
    /// profile.
    pub fn velocity(&self, grid: &Grid, i: usize, k: usize, t: f64) -> f64 {
        if i == 0 || k == 0 || k > grid.cells[2] {
            return 0.0;
        }
        let u = self
            .profile
            .get((i - 1) * grid.cells[2] + (k - 1))
            .copied()
            .unwrap_or(0.0);
        self.factor.at(t) * u
    }
}

/// Sets every boundary node of the velocity arrays: wall faces 0, inlet faces from `inlet`
/// at time `t`, outlet faces zero-gradient, tangential ghosts mirrored.
pub fn apply_velocity_bc(grid: &Grid, u: &mut [Field; 3], inlet: &Inlet, t: f64) {
    let l = grid.cells;
    for d in 0..3 {
        let ud = &mut u[d];
        let dims = ud.dims;
        // Faces normal to d at the boundary.
        for_each_in_box([0, 0, 0], [dims[0] - 1, dims[1] - 1, dims[2] - 1], |n| {
            if n[d] == 0 || n[d] == l[d] {
                let v = if d == 1 && n[1] == 0 {
                    let inside = (1..=l[0]).contains(&n[0]) && (1..=l[2]).contains(&n[2]);
                    if inside {
                        inlet.velocity(grid, n[0], n[2], t)
                    } else {
                        0.0
                    }
                } else if d == 1 {
                    ud.at(with(n, 1, l[1] - 1))
                } else {
                    0.0
                };
                ud.set(n, v);
            }
        });
        // Tangential ghosts: mirror (no slip at walls, inlet and outlet).
        for a in 0..3 {
            if a == d {
                continue;
            }
            for_each_in_box([0, 0, 0], [dims[0] - 1, dims[1] - 1, dims[2] - 1], |n| {
                if n[a] == 0 {
                    let v = -ud.at(with(n, a, 1));
                    ud.set(n, v);
                } else if n[a] == l[a] + 1 {
                    let v = -ud.at(with(n, a, l[a]));
                    ud.set(n, v);
                }
            });
        }
    }
}

/// Sets the ghost cells of ε: zero gradient everywhere (walls, outlet), then ε = 1 on the
/// inlet ghost row (the inlet face value).
pub fn apply_voidage_bc(grid: &Grid, eps: &mut Field) {
    let l = grid.cells;
    let dims = eps.dims;
    // Axis by axis, so that the edge and corner ghosts copy ghosts already set; within one
    // axis the two ghost planes read only interior planes of that axis.
    for a in 0..3 {
        let mut hi = [dims[0] - 1, dims[1] - 1, dims[2] - 1];
        for (ghost, interior) in [(0, 1), (l[a] + 1, l[a])] {
            let mut lo = [0, 0, 0];
            lo[a] = ghost;
            hi[a] = ghost;
            for_each_in_box(lo, hi, |n| {
                let v = eps.at(with(n, a, interior));
                eps.set(n, v);
            });
        }
    }
    for_each_in_box([0, 0, 0], [dims[0] - 1, 0, dims[2] - 1], |n| {
        eps.set(n, 1.0)
    });
}

/// Folds the ghost neighbours of the `u_d` equations into a_P, so the SOR solves the
/// boundary conditions implicitly:
/// * a mirrored tangential ghost (`u_G = −u_P`, no slip): `a_P += a_G`, `a_G = 0`;
/// * the outlet face of `u_y` (`u_G = u_P`, zero gradient): `a_P −= a_G`, `a_G = 0`.
///
/// Neighbours on fixed boundary faces (walls, inlet) keep their coefficient; their fixed
/// value sits in the field.
pub fn fold_ghosts(grid: &Grid, d: usize, c: &mut Coefficients) {
    let l = grid.cells;
    let (lo, hi) = (c.lo, c.hi);
    for_each_in_box(lo, hi, |n| {
        let idx = c.a_p.idx(n);
        for a in 0..3 {
            for side in [Side::Minus, Side::Plus] {
                let ghost = if a == d {
                    None
                } else {
                    match side {
                        Side::Minus => (n[a] == 1).then_some(-1.0),
                        Side::Plus => (n[a] == l[a]).then_some(-1.0),
                    }
                };
                let zero_grad = d == 1 && a == 1 && side == Side::Plus && n[1] == l[1] - 1;
                let sign = if zero_grad { Some(1.0) } else { ghost };
                if let Some(s) = sign {
                    let nb = c.nb_mut(a, side);
                    let a_g = nb.data[idx];
                    nb.data[idx] = 0.0;
                    c.a_p.data[idx] -= s * a_g;
                }
            }
        }
    });
}
