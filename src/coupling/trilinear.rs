//! Trilinear interpolation on a regular lattice of nodes, and its adjoint, the distribution
//! of a point quantity to the eight surrounding nodes.
//!
//! A staggered field lives on a lattice shifted from the cell corners: `u_x` on x-faces
//! (x = i Δx, y = (j + ½) Δy, z = (k + ½) Δz), P and ε at centres, and so on. A [`Lattice`]
//! says where its node (0, 0, 0) is, the spacing, how many nodes there are along each axis
//! and the stride of each axis in the value array (`i + n_i (j + n_j k)` for
//! [`Lattice::new`], the fluid fields' row-major `(i n_j + j) n_k + k` for
//! [`Lattice::row_major`]).
//!
//! For a point p, with `s = (p − origin)/spacing` split into a base node `b = ⌊s⌋` (clamped so
//! that b and b + 1 are nodes) and fractions `f = s − b` (clamped to [0, 1], i.e. the value of
//! the nearest boundary node beyond the lattice), the weights are
//! `w(δ) = Π_a (δ_a ? f_a : 1 − f_a)` for the eight corners δ ∈ {0, 1}³. They are
//! non-negative and sum to 1; a field linear in x, y, z is reproduced exactly inside the
//! lattice. Distribution adds `w(δ) · q` to each corner, so
//! `Σ_nodes distribute(q) · u = q · interpolate(u)` (the adjoint identity).

use crate::Vec3;
use crate::error::{ModelError, Result, finite_vec, positive};

/// A regular lattice of nodes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    /// Position of node (0, 0, 0), m.
    pub origin: Vec3,
    /// Node spacing (Δx, Δy, Δz), m (> 0).
    pub spacing: Vec3,
    /// Nodes along x, y, z (≥ 2 each).
    pub nodes: [usize; 3],
    /// Offset in the value array of one step along x, y, z.
    pub strides: [usize; 3],
}

impl Lattice {
    /// A lattice whose values are stored i fastest: index `i + n_i (j + n_j k)`.
    pub fn new(origin: Vec3, spacing: Vec3, nodes: [usize; 3]) -> Self {
        Lattice {
            origin,
            spacing,
            nodes,
            strides: [1, nodes[0], nodes[0] * nodes[1]],
        }
    }

    /// A lattice whose values are stored k fastest (row-major `[i][j][k]`, the layout of
    /// [`crate::fluid::Field`]): index `(i n_j + j) n_k + k`.
    pub fn row_major(origin: Vec3, spacing: Vec3, nodes: [usize; 3]) -> Self {
        Lattice {
            origin,
            spacing,
            nodes,
            strides: [nodes[1] * nodes[2], nodes[2], 1],
        }
    }

    /// Checks the lattice: finite origin, positive spacing, at least two nodes per axis (a
    /// lattice with one node along an axis still interpolates, as a constant along it).
    pub fn validate(&self) -> Result<()> {
        const MODEL: &str = "trilinear lattice";
        finite_vec(MODEL, "origin", self.origin)?;
        for a in 0..3 {
            positive(MODEL, "spacing", self.spacing[a])?;
            if self.nodes[a] < 2 {
                return Err(ModelError::OutOfRange {
                    model: MODEL,
                    quantity: "nodes",
                    value: self.nodes[a] as f64,
                    allowed: "at least 2 nodes along each axis",
                });
            }
        }
        Ok(())
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes[0] * self.nodes[1] * self.nodes[2]
    }

    /// Whether the lattice has no nodes.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Linear index of node (i, j, k).
    pub fn index(&self, i: usize, j: usize, k: usize) -> usize {
        i * self.strides[0] + j * self.strides[1] + k * self.strides[2]
    }

    /// The stencil of point `p` (m). Points outside the lattice take the values of its
    /// boundary (the fractions are clamped), so no weight is ever negative.
    pub fn stencil(&self, p: Vec3) -> Stencil {
        let mut base = 0usize;
        let mut step = [0usize; 3];
        // Per axis the weights of the lower and the upper node.
        let mut w = [[1.0f64, 0.0]; 3];
        for a in 0..3 {
            if self.nodes[a] < 2 {
                // A single node along this axis: the field is constant along it.
                continue;
            }
            let s = (p[a] - self.origin[a]) / self.spacing[a];
            // ⌊s⌋ clamped to [0, nodes − 2]; for s ≥ 0 truncation is the floor (and costs no
            // library call on the baseline x86-64 target).
            let b = if s >= 0.0 {
                (s as usize).min(self.nodes[a] - 2)
            } else {
                0
            };
            base += b * self.strides[a];
            step[a] = self.strides[a];
            let f = (s - b as f64).clamp(0.0, 1.0);
            w[a] = [1.0 - f, f];
        }
        let mut index = [0usize; 8];
        let mut weight = [0.0f64; 8];
        for c in 0..8 {
            let d = [c & 1, (c >> 1) & 1, (c >> 2) & 1];
            index[c] = base + d[0] * step[0] + d[1] * step[1] + d[2] * step[2];
            weight[c] = w[0][d[0]] * w[1][d[1]] * w[2][d[2]];
        }
        Stencil { index, weight }
    }
}

/// The eight nodes around a point and their weights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stencil {
    /// Linear node indices (corner δ = (c & 1, c >> 1 & 1, c >> 2 & 1) at position c).
    pub index: [usize; 8],
    /// Weights, non-negative, summing to 1.
    pub weight: [f64; 8],
}

impl Stencil {
    /// The interpolated value `Σ w_c values[index_c]`.
    pub fn interpolate(&self, values: &[f64]) -> f64 {
        self.index
            .iter()
            .zip(self.weight.iter())
            .map(|(&i, &w)| w * values[i])
            .sum()
    }

    /// [`Stencil::interpolate`] of four fields stored side by side (`values[i][k]` is field
    /// k at node i): the same products summed in the same order, field by field.
    pub fn interpolate4(&self, values: &[[f64; 4]]) -> [f64; 4] {
        let mut nodes = [[0.0f64; 4]; 8];
        for (n, &i) in nodes.iter_mut().zip(self.index.iter()) {
            *n = values[i];
        }
        let field = |k: usize| -> f64 {
            nodes
                .iter()
                .zip(self.weight.iter())
                .map(|(v, &w)| w * v[k])
                .sum()
        };
        [field(0), field(1), field(2), field(3)]
    }

    /// Adds `w_c · amount` to `values[index_c]` for each corner (the adjoint of
    /// [`Stencil::interpolate`]).
    pub fn distribute(&self, amount: f64, values: &mut [f64]) {
        for (&i, &w) in self.index.iter().zip(self.weight.iter()) {
            values[i] += w * amount;
        }
    }
}
