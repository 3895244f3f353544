//! The staggered grid (Ch. 4.2.1, Figures 4.2–4.3): LI × LJ × LK cells with one ghost layer.
//!
//! Index conventions (all arrays are 0-based and include the ghost layer):
//! * a **cell** index `c ∈ 0..=L+1` along an axis; `1..=L` are interior cells, `0` and
//!   `L+1` ghosts. Cell `c` spans `[(c−1)Δ, cΔ]`, its centre is at `(c − ½)Δ`.
//! * a **face** index `f ∈ 0..=L` along an axis; face `f` sits at `fΔ`, between cell `f`
//!   (below) and cell `f+1` (above). `f = 0` and `f = L` are the boundary faces.
//! * P and ε live at cell centres: arrays of `(LI+2) × (LJ+2) × (LK+2)`.
//! * `u_d` lives on the faces normal to axis `d`: face index along `d`, cell index along the
//!   other two axes — e.g. `u_x` has `(LI+1) × (LJ+2) × (LK+2)` nodes.

use crate::error::{ModelError, Result, positive};
use serde::{Deserialize, Serialize};

/// The grid geometry: number of interior cells and uniform spacing along x, y, z.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Grid {
    /// Interior cells `[LI, LJ, LK]` along x (width), y (vertical), z (thickness).
    pub cells: [usize; 3],
    /// Cell sizes `[Δx, Δy, Δz]`, m.
    pub spacing: [f64; 3],
}

impl Grid {
    /// A grid of `cells` interior cells with spacing `spacing` (m).
    ///
    /// Valid range: every spacing finite and > 0; LI, LK ≥ 1 and LJ ≥ 2 (the top row is the
    /// outlet row with fixed pressure, so at least one row must carry a pressure-correction
    /// equation). Otherwise [`ModelError::OutOfRange`].
    pub fn new(cells: [usize; 3], spacing: [f64; 3]) -> Result<Grid> {
        for (a, name) in ["Δx", "Δy", "Δz"].iter().enumerate() {
            positive("fluid grid", name, spacing[a])?;
        }
        let min = [1, 2, 1];
        for (a, name) in ["LI", "LJ", "LK"].iter().enumerate() {
            if cells[a] < min[a] {
                return Err(ModelError::OutOfRange {
                    model: "fluid grid",
                    quantity: name,
                    value: cells[a] as f64,
                    allowed: "LI ≥ 1, LJ ≥ 2, LK ≥ 1",
                });
            }
        }
        Ok(Grid { cells, spacing })
    }

    /// A grid covering a box of size `extent` (m) with `cells` cells.
    pub fn with_extent(cells: [usize; 3], extent: [f64; 3]) -> Result<Grid> {
        let mut spacing = [0.0; 3];
        for a in 0..3 {
            spacing[a] = extent[a] / cells[a].max(1) as f64;
        }
        Grid::new(cells, spacing)
    }

    /// The thesis's grid (App. B.4): 20 × 90 × 10 cells over the 0.10 × 0.45 × 0.05 m column.
    pub fn thesis() -> Grid {
        Grid {
            cells: [20, 90, 10],
            spacing: [0.005, 0.005, 0.005],
        }
    }

    /// Dimensions of a cell-centred array (P, ε): `L + 2` along each axis.
    pub fn cell_dims(&self) -> [usize; 3] {
        [self.cells[0] + 2, self.cells[1] + 2, self.cells[2] + 2]
    }

    /// Dimensions of the array of `u_d` (faces normal to axis `d`): `L_d + 1` along `d`,
    /// `L + 2` along the others.
    pub fn face_dims(&self, d: usize) -> [usize; 3] {
        let mut n = self.cell_dims();
        n[d] -= 1;
        n
    }

    /// Cell (and staggered control-volume) volume ΔV = ΔxΔyΔz, m³.
    pub fn volume(&self) -> f64 {
        self.spacing[0] * self.spacing[1] * self.spacing[2]
    }

    /// Area of a face normal to axis `a` (ΔyΔz for x, ΔxΔz for y, ΔxΔy for z), m².
    pub fn face_area(&self, a: usize) -> f64 {
        self.volume() / self.spacing[a]
    }

    /// Coordinate of the centre of cell `c` along axis `a`: `(c − ½)Δ`, m.
    pub fn cell_centre(&self, a: usize, c: usize) -> f64 {
        (c as f64 - 0.5) * self.spacing[a]
    }

    /// Coordinate of face `f` along axis `a`: `fΔ`, m.
    pub fn face_position(&self, a: usize, f: usize) -> f64 {
        f as f64 * self.spacing[a]
    }

    /// Position `(x, y, z)` of the node `n` of the `u_d` array (m).
    pub fn velocity_node_position(&self, d: usize, n: [usize; 3]) -> [f64; 3] {
        let mut x = [0.0; 3];
        for a in 0..3 {
            x[a] = if a == d {
                self.face_position(a, n[a])
            } else {
                self.cell_centre(a, n[a])
            };
        }
        x
    }

    /// Position of the centre of cell `c` (m).
    pub fn cell_position(&self, c: [usize; 3]) -> [f64; 3] {
        [
            self.cell_centre(0, c[0]),
            self.cell_centre(1, c[1]),
            self.cell_centre(2, c[2]),
        ]
    }

    /// The box of unknown `u_d` nodes (inclusive bounds): faces `1..=L_d−1` along `d`
    /// (the boundary faces are walls, the inlet or the outlet), interior cells along the
    /// others.
    pub fn velocity_box(&self, d: usize) -> ([usize; 3], [usize; 3]) {
        let mut hi = self.cells;
        hi[d] = self.cells[d].saturating_sub(1);
        ([1, 1, 1], hi)
    }

    /// The box of pressure-correction unknowns: interior cells without the outlet row
    /// (`j = LJ`, where `P' = 0`, Table 4.4).
    pub fn pressure_box(&self) -> ([usize; 3], [usize; 3]) {
        let mut hi = self.cells;
        hi[1] -= 1;
        ([1, 1, 1], hi)
    }
}

/// A scalar field on one of the grid's arrays, stored row-major `[i][j][k]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Field {
    /// Array dimensions (ghost layer included).
    pub dims: [usize; 3],
    /// Values, index `(i·n_j + j)·n_k + k`.
    pub data: Vec<f64>,
}

impl Field {
    /// A field of `dims` filled with `value`.
    pub fn new(dims: [usize; 3], value: f64) -> Field {
        Field {
            dims,
            data: vec![value; dims[0] * dims[1] * dims[2]],
        }
    }

    /// A field of `dims` with `value(n)` at every node.
    pub fn from_fn(dims: [usize; 3], mut value: impl FnMut([usize; 3]) -> f64) -> Field {
        let mut f = Field::new(dims, 0.0);
        for i in 0..dims[0] {
            for j in 0..dims[1] {
                for k in 0..dims[2] {
                    let n = [i, j, k];
                    let l = f.idx(n);
                    f.data[l] = value(n);
                }
            }
        }
        f
    }

    /// Linear index of node `n`.
    #[inline]
    pub fn idx(&self, n: [usize; 3]) -> usize {
        (n[0] * self.dims[1] + n[1]) * self.dims[2] + n[2]
    }

    /// Node of linear index `l`.
    pub fn node(&self, l: usize) -> [usize; 3] {
        let k = l % self.dims[2];
        let j = (l / self.dims[2]) % self.dims[1];
        let i = l / (self.dims[1] * self.dims[2]);
        [i, j, k]
    }

    /// Linear-index stride of a step along axis `a`.
    #[inline]
    pub fn stride(&self, a: usize) -> usize {
        match a {
            0 => self.dims[1] * self.dims[2],
            1 => self.dims[2],
            _ => 1,
        }
    }

    /// Value at node `n` (panics only on an index outside the array, a programming error).
    #[inline]
    pub fn at(&self, n: [usize; 3]) -> f64 {
        self.data[self.idx(n)]
    }

    /// Sets the value at node `n`.
    #[inline]
    pub fn set(&mut self, n: [usize; 3], v: f64) {
        let l = self.idx(n);
        self.data[l] = v;
    }

    /// The first node (in storage order) holding a NaN or infinity, if any.
    pub fn first_non_finite(&self) -> Option<[usize; 3]> {
        self.data
            .iter()
            .position(|v| !v.is_finite())
            .map(|l| self.node(l))
    }
}

/// Node `n` moved by `delta` (±1) along axis `a`. Callers stay inside the array: every
/// unknown of the solver is an interior node whose neighbours exist.
#[inline]
pub fn shift(n: [usize; 3], a: usize, delta: isize) -> [usize; 3] {
    let mut m = n;
    m[a] = (m[a] as isize + delta) as usize;
    m
}

/// Node `n` with its index along axis `a` replaced by `v`.
#[inline]
pub fn with(n: [usize; 3], a: usize, v: usize) -> [usize; 3] {
    let mut m = n;
    m[a] = v;
    m
}

/// Iterates over the inclusive box `lo..=hi` in storage order.
pub fn for_each_in_box(lo: [usize; 3], hi: [usize; 3], mut f: impl FnMut([usize; 3])) {
    for i in lo[0]..=hi[0] {
        for j in lo[1]..=hi[1] {
            for k in lo[2]..=hi[2] {
                f([i, j, k]);
            }
        }
    }
}
