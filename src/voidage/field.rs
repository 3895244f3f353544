//! Solid volume per cell of a uniform grid, from spheres (the voidage of Ch. 4.1).
//!
//! A sphere that lies inside one cell gives that cell its whole volume `4π r³/3`. A sphere cut
//! by grid planes is split by the orthant volumes `W` of [`super::sphere_orthant_volume`]
//! evaluated once at every corner of the cut lattice: the volume of cell (i, j, k) is the
//! inclusion–exclusion of the W at its eight corners, so the pieces of one sphere telescope
//! and sum to its volume to round-off. Where a sphere sticks out of the grid (a soft
//! contact overlapping a wall), the part outside is given to the boundary cell it sticks out
//! of, so the solid volume is conserved: the outermost planes are treated as at infinity.

use std::f64::consts::PI;

use super::sphere_box::OrthantMemo;
use crate::Vec3;
use crate::error::{ModelError, Result, finite_vec, positive};

/// The most grid planes one sphere may cross along one axis (a sphere may span at most
/// `MAX_CUTS + 1` cells per axis; the thesis's beads span at most 2).
pub const MAX_CUTS: usize = 6;

/// A uniform grid of `cells[0] × cells[1] × cells[2]` boxes of size `spacing` starting at
/// `origin`. Cell (i, j, k) is `[origin + (i, j, k)·spacing, origin + (i+1, j+1, k+1)·spacing]`
/// and has the linear index `i + n_i (j + n_j k)` (i fastest).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UniformGrid {
    /// Lower corner of cell (0, 0, 0), m.
    pub origin: Vec3,
    /// Cell size (Δx, Δy, Δz), m.
    pub spacing: Vec3,
    /// Number of cells along x, y, z.
    pub cells: [usize; 3],
}

impl UniformGrid {
    /// Number of cells.
    pub fn len(&self) -> usize {
        self.cells[0] * self.cells[1] * self.cells[2]
    }

    /// Whether the grid has no cells.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Linear index of cell (i, j, k).
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i + self.cells[0] * (j + self.cells[1] * k)
    }

    /// Volume of one cell, m³.
    pub fn cell_volume(&self) -> f64 {
        self.spacing.x * self.spacing.y * self.spacing.z
    }

    /// The cell index along `axis` that contains coordinate `x`, clamped to the grid.
    fn cell_of(&self, axis: usize, x: f64) -> usize {
        // For s ≥ 0 truncation is the floor (no library call on the baseline target).
        let s = (x - self.origin[axis]) / self.spacing[axis];
        if s >= 0.0 {
            (s as usize).min(self.cells[axis] - 1)
        } else {
            0
        }
    }
}

/// The solid (particle) volume of every cell of a grid, m³, in the grid's linear order.
#[derive(Debug, Clone, PartialEq)]
pub struct SolidVolume {
    grid: UniformGrid,
    volume: Vec<f64>,
    /// Orthant volumes at the corner lattice of the sphere being added (work memory, so
    /// that a sphere costs no allocation and no clearing).
    corners: Vec<f64>,
    /// The positive orthants of the sphere being added ([`OrthantMemo`]: its corners share
    /// them through the reflections of negative bounds).
    memo: OrthantMemo,
}

impl SolidVolume {
    /// An empty grid (no particles). Errors: a grid with no cells or a non-positive or
    /// non-finite spacing.
    pub fn new(grid: UniformGrid) -> Result<Self> {
        const MODEL: &str = "voidage grid";
        finite_vec(MODEL, "origin", grid.origin)?;
        for k in 0..3 {
            positive(MODEL, "spacing", grid.spacing[k])?;
            if grid.cells[k] == 0 {
                return Err(ModelError::OutOfRange {
                    model: MODEL,
                    quantity: "cells",
                    value: 0.0,
                    allowed: "at least one cell along each axis",
                });
            }
        }
        Ok(SolidVolume {
            grid,
            volume: vec![0.0; grid.len()],
            corners: vec![0.0; (MAX_CUTS + 2).pow(3)],
            memo: OrthantMemo::default(),
        })
    }

    /// The grid.
    pub fn grid(&self) -> &UniformGrid {
        &self.grid
    }

    /// Solid volume per cell, m³.
    pub fn volumes(&self) -> &[f64] {
        &self.volume
    }

    /// Resets every cell to zero solid volume, keeping the allocation.
    pub fn clear(&mut self) {
        self.volume.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Voidage of cell `index`: `1 − V_solid / V_cell` (may be below 0 where overlapping soft
    /// spheres crowd a cell; the caller decides how to bound it).
    pub fn voidage(&self, index: usize) -> f64 {
        1.0 - self.volume[index] / self.grid.cell_volume()
    }

    /// Adds one sphere's volume to the cells it occupies.
    ///
    /// * `center` — m (finite; may lie outside the grid: see the module doc)
    /// * `radius` — m (> 0); the sphere may cross at most [`MAX_CUTS`] planes per axis
    pub fn add_sphere(&mut self, center: Vec3, radius: f64) -> Result<()> {
        const MODEL: &str = "voidage: sphere in grid";
        finite_vec(MODEL, "center", center)?;
        positive(MODEL, "radius", radius)?;
        let g = self.grid;
        // Along each axis: the first cell touched and the planes strictly inside the sphere.
        let mut first = [0usize; 3];
        let mut cuts = [[0.0f64; MAX_CUTS]; 3];
        let mut n_cuts = [0usize; 3];
        for axis in 0..3 {
            let lo = g.cell_of(axis, center[axis] - radius);
            let hi = g.cell_of(axis, center[axis] + radius);
            if hi - lo > MAX_CUTS {
                return Err(ModelError::OutOfRange {
                    model: MODEL,
                    quantity: "cells spanned by one sphere along an axis",
                    value: (hi - lo + 1) as f64,
                    allowed: "at most MAX_CUTS + 1 = 7 (the grid is too fine for the particles)",
                });
            }
            first[axis] = lo;
            for (n, cell) in (lo + 1..=hi).enumerate() {
                cuts[axis][n] = g.origin[axis] + cell as f64 * g.spacing[axis] - center[axis];
            }
            n_cuts[axis] = hi - lo;
        }
        let whole = 4.0 / 3.0 * PI * radius.powi(3);
        if n_cuts == [0, 0, 0] {
            let idx = g.index(first[0], first[1], first[2]);
            self.volume[idx] += whole;
            return Ok(());
        }
        self.memo.clear();
        let memo = &mut self.memo;
        if n_cuts.iter().all(|&c| c <= 1) {
            // At most one plane per axis (always so when a cell is wider than a sphere):
            // corners and cells are subsets of the cut axes, `t` a bit mask over x, y, z.
            let mask = (0..3).fold(0usize, |m, a| m | (n_cuts[a] << a));
            let mut w = [0.0f64; 8];
            for (t, wt) in w.iter_mut().enumerate() {
                if t & !mask != 0 {
                    continue;
                }
                let c = |a: usize| if t >> a & 1 == 1 { cuts[a][0] } else { -radius };
                *wt = if t == 0 {
                    whole
                } else {
                    memo.volume(c(0), c(1), c(2), radius)
                };
            }
            // Cell `u` (upper side along the axes in u): the inclusion–exclusion of the
            // general path below, in its order, without its terms at "+∞" (exact zeros).
            const TERMS: [(usize, f64); 8] = [
                (0, 1.0),
                (1, -1.0),
                (2, -1.0),
                (4, -1.0),
                (3, 1.0),
                (5, 1.0),
                (6, 1.0),
                (7, -1.0),
            ];
            for u in 0..8usize {
                if u & !mask != 0 {
                    continue;
                }
                let mut v = 0.0;
                for (add, sign) in TERMS {
                    if add & (u | !mask) == 0 {
                        v = if sign > 0.0 {
                            v + w[u | add]
                        } else {
                            v - w[u | add]
                        };
                    }
                }
                let idx = g.index(
                    first[0] + (u & 1),
                    first[1] + (u >> 1 & 1),
                    first[2] + (u >> 2 & 1),
                );
                self.volume[idx] += v;
            }
            return Ok(());
        }
        // Orthant volumes on the corner lattice; corner index 0 is "−∞" (no cut: −r) and
        // n_cuts + 1 is "+∞" (nothing beyond: 0). Every entry used is written first.
        let n = [n_cuts[0] + 2, n_cuts[1] + 2, n_cuts[2] + 2];
        let at = |ix: usize, iy: usize, iz: usize| (ix * n[1] + iy) * n[2] + iz;
        let mut coord = [[0.0f64; MAX_CUTS + 1]; 3];
        for axis in 0..3 {
            coord[axis][0] = -radius;
            coord[axis][1..=n_cuts[axis]].copy_from_slice(&cuts[axis][..n_cuts[axis]]);
        }
        let w = &mut self.corners;
        for ix in 0..n[0] {
            for iy in 0..n[1] {
                for iz in 0..n[2] {
                    w[at(ix, iy, iz)] = if ix + iy + iz == 0 {
                        whole
                    } else if ix == n[0] - 1 || iy == n[1] - 1 || iz == n[2] - 1 {
                        0.0
                    } else {
                        memo.volume(coord[0][ix], coord[1][iy], coord[2][iz], radius)
                    };
                }
            }
        }
        for cx in 0..n[0] - 1 {
            for cy in 0..n[1] - 1 {
                for cz in 0..n[2] - 1 {
                    let v = w[at(cx, cy, cz)]
                        - w[at(cx + 1, cy, cz)]
                        - w[at(cx, cy + 1, cz)]
                        - w[at(cx, cy, cz + 1)]
                        + w[at(cx + 1, cy + 1, cz)]
                        + w[at(cx + 1, cy, cz + 1)]
                        + w[at(cx, cy + 1, cz + 1)]
                        - w[at(cx + 1, cy + 1, cz + 1)];
                    let idx = g.index(first[0] + cx, first[1] + cy, first[2] + cz);
                    self.volume[idx] += v;
                }
            }
        }
        Ok(())
    }
}
