//! The fluid grid seen from a particle: the lattices of the staggered fields, the fluid
//! velocity and voidage at a point, the particle's reaction force given back to the
//! momentum control volumes, and the voidage field from the particles.
//!
//! Positions are in the column's frame: the inlet at y = 0, the walls at x = 0, x = LI Δx,
//! z = 0, z = LK Δz (the frame of [`crate::fluid::Grid`]). Each field's lattice includes its
//! ghost nodes, so near a wall the interpolation runs between the ghost (which carries the
//! no-slip mirror) and the first interior node.

use crate::Vec3;
use crate::coupling::particle_forces::LANES;
use crate::coupling::trilinear::{Lattice, Stencil};
use crate::elementary::{self, TWO52};
use crate::error::{ModelError, Result};
use crate::fluid::{Field, Grid};
use crate::kernels::Isa;
use crate::voidage::{SolidVolume, UniformGrid};

/// The lattice of `u_d` (faces normal to axis d) with its ghosts.
pub fn velocity_lattice(grid: &Grid, d: usize) -> Lattice {
    let p = grid.velocity_node_position(d, [0, 0, 0]);
    Lattice::row_major(
        Vec3::new(p[0], p[1], p[2]),
        Vec3::new(grid.spacing[0], grid.spacing[1], grid.spacing[2]),
        grid.face_dims(d),
    )
}

/// The lattice of the cell-centred fields (P, ε) with its ghosts.
pub fn centre_lattice(grid: &Grid) -> Lattice {
    let p = grid.cell_position([0, 0, 0]);
    Lattice::row_major(
        Vec3::new(p[0], p[1], p[2]),
        Vec3::new(grid.spacing[0], grid.spacing[1], grid.spacing[2]),
        grid.cell_dims(),
    )
}

/// The four stencils of a point: one per velocity component and one for centred fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidStencils {
    /// Stencils on the `u_x`, `u_y`, `u_z` lattices.
    pub velocity: [Stencil; 3],
    /// Stencil on the cell-centre lattice.
    pub centre: Stencil,
}

/// The lattices of one grid, built once and reused for every particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidLattices {
    /// `u_x`, `u_y`, `u_z`.
    pub velocity: [Lattice; 3],
    /// Cell centres.
    pub centre: Lattice,
}

impl FluidLattices {
    /// The lattices of `grid`.
    pub fn new(grid: &Grid) -> Self {
        FluidLattices {
            velocity: [
                velocity_lattice(grid, 0),
                velocity_lattice(grid, 1),
                velocity_lattice(grid, 2),
            ],
            centre: centre_lattice(grid),
        }
    }

    /// The stencils of point `p` (m).
    pub fn stencils(&self, p: Vec3) -> FluidStencils {
        FluidStencils {
            velocity: [
                self.velocity[0].stencil(p),
                self.velocity[1].stencil(p),
                self.velocity[2].stencil(p),
            ],
            centre: self.centre.stencil(p),
        }
    }
}

impl FluidStencils {
    /// The (interstitial) fluid velocity at the point, m/s.
    pub fn velocity(&self, u: &[Field; 3]) -> Vec3 {
        Vec3::new(
            self.velocity[0].interpolate(&u[0].data),
            self.velocity[1].interpolate(&u[1].data),
            self.velocity[2].interpolate(&u[2].data),
        )
    }

    /// A cell-centred field (ε, P) at the point.
    pub fn centred(&self, field: &Field) -> f64 {
        self.centre.interpolate(&field.data)
    }

    /// Adds the force `f` (N) that a particle exerts on the fluid to the momentum control
    /// volumes around it, with the interpolation weights (the adjoint of [`Self::velocity`]),
    /// so that `Σ_CV force = f` component by component.
    pub fn give_force(&self, f: Vec3, force: &mut [Field; 3]) {
        for (d, field) in force.iter_mut().enumerate() {
            self.velocity[d].distribute(f[d], &mut field.data);
        }
    }
}

impl FluidStencils {
    /// [`Self::give_force`] of `f` and of `(k, k, k)` into the packed [`Reactions`], in one
    /// pass over each velocity stencil (the implicit drag's source and coefficient, Eq. 4.2-19
    /// with R-11): `w f_d` into slot 0 and `w k` into slot 1 of every node of the `u_d`
    /// stencil, the products of the two calls added in the same order slot by slot, with one
    /// index (and one bounds check) per node instead of one per field.
    pub fn give_force_and_coefficient_packed(&self, f: Vec3, k: f64, into: &mut Reactions) {
        for (d, values) in into.values.iter_mut().enumerate() {
            give_force_and_coefficient(self.velocity[d].nodes(), f[d], k, values);
        }
    }

    /// [`Self::give_force`] into slot 0 of the packed [`Reactions`] (slot 1 untouched).
    pub fn give_force_packed(&self, f: Vec3, into: &mut Reactions) {
        for (d, values) in into.values.iter_mut().enumerate() {
            give_force(self.velocity[d].nodes(), f[d], values);
        }
    }
}

/// `w f_d` into slot 0 and `w k` into slot 1 of each node `(i, w)` of one velocity stencil,
/// in corner order.
#[inline(always)]
fn give_force_and_coefficient(
    nodes: impl Iterator<Item = (usize, f64)>,
    f_d: f64,
    k: f64,
    values: &mut [[f64; 2]],
) {
    for (i, w) in nodes {
        let node = &mut values[i];
        node[0] += w * f_d;
        node[1] += w * k;
    }
}

/// `w f_d` into slot 0 of each node `(i, w)` of one velocity stencil, in corner order.
#[inline(always)]
fn give_force(nodes: impl Iterator<Item = (usize, f64)>, f_d: f64, values: &mut [[f64; 2]]) {
    for (i, w) in nodes {
        values[i][0] += w * f_d;
    }
}

impl Stencil {
    /// The nodes `(index, weight)` in corner order.
    #[inline(always)]
    fn nodes(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.index.iter().copied().zip(self.weight.iter().copied())
    }
}

/// The particles' reaction accumulated over the sub-steps of a fluid step on the three
/// velocity lattices, side by side per node: `[force, K]`, the reaction's component along
/// the lattice's axis (N) and, with the implicit drag, the drag coefficients given to the node
/// (kg/s). A particle's scatter then touches one place per node instead of one in each of two
/// fields ([`FluidStencils::give_force_and_coefficient_packed`]); [`Reactions::force`] and
/// [`Reactions::coefficient`] read the two slots back in the fields' node order.
#[derive(Debug, Clone, PartialEq)]
pub struct Reactions {
    values: [Vec<[f64; 2]>; 3],
}

impl Reactions {
    /// Zeros on the `u_x`, `u_y`, `u_z` lattices of `grid` (ghosts included).
    pub fn new(grid: &Grid) -> Self {
        Reactions {
            values: [0, 1, 2].map(|d| vec![[0.0; 2]; grid.face_dims(d).iter().product()]),
        }
    }

    /// Sets every node back to zero.
    pub fn clear(&mut self) {
        for values in &mut self.values {
            values.iter_mut().for_each(|v| *v = [0.0; 2]);
        }
    }

    /// The accumulated force on the `u_d` lattice, node by node (slot 0).
    pub fn force(&self, d: usize) -> impl Iterator<Item = f64> + '_ {
        self.values[d].iter().map(|v| v[0])
    }

    /// The accumulated drag coefficient on the `u_d` lattice, node by node (slot 1).
    pub fn coefficient(&self, d: usize) -> impl Iterator<Item = f64> + '_ {
        self.values[d].iter().map(|v| v[1])
    }
}

/// One axis of a lattice as [`Lattice::stencil`] sees it: node 0's coordinate, the spacing
/// and the last base node `nodes − 2` (negative for an axis of fewer than two nodes, along
/// which the field is constant).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Axis {
    origin: f64,
    spacing: f64,
    last_base: i64,
}

impl Axis {
    fn of(l: &Lattice, a: usize) -> Self {
        Axis {
            origin: l.origin[a],
            spacing: l.spacing[a],
            last_base: l.nodes[a] as i64 - 2,
        }
    }

    /// Along this axis, for coordinate `x`: the base node `b` and the weights `[1 − f, f]` of
    /// the lower and upper node, the operations of [`Lattice::stencil`] (module doc of
    /// [`crate::coupling::trilinear`]); [`Axis::basis_f`] with the base node as an index.
    /// Whether the axis steps at all is the lattice's, not the point's: [`SharedStencils`]
    /// keeps it as the corner offsets `steps`.
    fn basis(&self, x: f64) -> (usize, [f64; 2]) {
        let (b, w) = self.basis_f(x, self.last_base.max(0) as f64);
        (b as usize, w)
    }

    /// Along this axis, for coordinate `x` and the last base node `last_base`
    /// (`self.last_base` as a double, hoisted by the callers): the base node `b = ⌊s⌋`,
    /// `s = (x − origin)/spacing`, clamped to `[0, last_base]`, as a double, and the weights
    /// `[1 − f, f]`, `f = s − b` clamped to [0, 1] ([`Lattice::stencil`]'s numbers). `⌊s⌋` by
    /// [`elementary::clamped_floor`] (the 2⁵² rounding, so that a loop of it vectorises;
    /// beyond 2⁵² and for +∞ the last base node, as `Lattice::stencil`'s saturating
    /// conversion gives; NaN takes node 0).
    #[inline(always)]
    fn basis_f(&self, x: f64, last_base: f64) -> (f64, [f64; 2]) {
        if self.last_base < 0 {
            return (0.0, [1.0, 0.0]);
        }
        let s = (x - self.origin) / self.spacing;
        let b = elementary::clamped_floor(s, last_base);
        let f = (s - b).clamp(0.0, 1.0);
        (b, [1.0 - f, f])
    }
}

/// The eight corners of a stencil from the per-axis bases of x, y, z, with `xy` the products
/// `w_x w_y` in corner order (c = 0..4: δ_x = c & 1, δ_y = c >> 1), the lattice's strides and
/// its corner offsets `steps` (the stride, or 0 along an axis of one node): the indices and
/// weights `(w_x w_y) w_z` of [`Lattice::stencil`].
fn corners(
    b: [(usize, [f64; 2]); 3],
    xy: [f64; 4],
    strides: [usize; 3],
    steps: [usize; 3],
) -> Stencil {
    let base = b[0].0 * strides[0] + b[1].0 * strides[1] + b[2].0 * strides[2];
    let [sx, sy, sz] = steps;
    let wz = b[2].1;
    Stencil {
        index: [
            base,
            base + sx,
            base + sy,
            base + sx + sy,
            base + sz,
            base + sx + sz,
            base + sy + sz,
            base + sx + sy + sz,
        ],
        weight: [
            xy[0] * wz[0],
            xy[1] * wz[0],
            xy[2] * wz[0],
            xy[3] * wz[0],
            xy[0] * wz[1],
            xy[1] * wz[1],
            xy[2] * wz[1],
            xy[3] * wz[1],
        ],
    }
}

/// `w_x w_y` at the four corners of the x–y square, in corner order.
fn products_xy(wx: [f64; 2], wy: [f64; 2]) -> [f64; 4] {
    [wx[0] * wy[0], wx[1] * wy[0], wx[0] * wy[1], wx[1] * wy[1]]
}

/// The four stencils of [`FluidLattices::stencils`] from six 1-D bases instead of twelve:
/// along axis a the staggered grid has two 1-D lattices, the faces (the `u_a` lattice) and
/// the centres (P, ε and the other two velocity components), so the base nodes, fractions
/// and the products `w_x w_y` are computed once per point and shared. The results equal the
/// four [`Lattice::stencil`]s bit for bit (`tests/coupling_fields.rs`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SharedStencils {
    face: [Axis; 3],
    centre: [Axis; 3],
    /// Strides of `u_x`, `u_y`, `u_z` and of the centre lattice.
    strides: [[usize; 3]; 4],
    /// The same lattices' offsets from a stencil's lower to its upper corner along each axis:
    /// the stride, or 0 along an axis of one node (as in [`Lattice::stencil`]).
    steps: [[usize; 3]; 4],
}

impl SharedStencils {
    /// The shared bases of `l`, or `None` if its lattices do not share them (a velocity
    /// lattice whose node coordinates off its own axis are not the centre lattice's, as they
    /// are for [`FluidLattices::new`]).
    pub fn new(l: &FluidLattices) -> Option<Self> {
        let centre = [0, 1, 2].map(|a| Axis::of(&l.centre, a));
        let face = [0, 1, 2].map(|a| Axis::of(&l.velocity[a], a));
        let same = |x: &Axis, y: &Axis| {
            x.origin.to_bits() == y.origin.to_bits()
                && x.spacing.to_bits() == y.spacing.to_bits()
                && x.last_base == y.last_base
        };
        for d in 0..3 {
            for a in (0..3).filter(|&a| a != d) {
                if !same(&Axis::of(&l.velocity[d], a), &centre[a]) {
                    return None;
                }
            }
        }
        let lattices = [l.velocity[0], l.velocity[1], l.velocity[2], l.centre];
        let steps =
            lattices.map(|l| [0, 1, 2].map(|a| if l.nodes[a] < 2 { 0 } else { l.strides[a] }));
        Some(SharedStencils {
            face,
            centre,
            strides: lattices.map(|l| l.strides),
            steps,
        })
    }

    /// The stencils of point `p` (m), equal to [`FluidLattices::stencils`].
    pub fn stencils(&self, p: Vec3) -> FluidStencils {
        let f = [
            self.face[0].basis(p.x),
            self.face[1].basis(p.y),
            self.face[2].basis(p.z),
        ];
        let c = [
            self.centre[0].basis(p.x),
            self.centre[1].basis(p.y),
            self.centre[2].basis(p.z),
        ];
        let cc = products_xy(c[0].1, c[1].1);
        let (st, sp) = (&self.strides, &self.steps);
        FluidStencils {
            velocity: [
                corners(
                    [f[0], c[1], c[2]],
                    products_xy(f[0].1, c[1].1),
                    st[0],
                    sp[0],
                ),
                corners(
                    [c[0], f[1], c[2]],
                    products_xy(c[0].1, f[1].1),
                    st[1],
                    sp[1],
                ),
                corners([c[0], c[1], f[2]], cc, st[2], sp[2]),
            ],
            centre: corners(c, cc, st[3], sp[3]),
        }
    }
}

/// The stencils of [`SharedStencils::stencils`] for a block of up to [`LANES`] points, one
/// array per lattice and corner (`weight[lattice][corner][lane]`; lattices `u_x`, `u_y`,
/// `u_z`, centre), so that the loops over the block's points run in vector instructions:
/// [`SharedStencils::fill_block`] computes them, [`StencilBlock::velocity`] and
/// [`StencilBlock::centred4`] interpolate, and the `give_*` methods distribute. Each lane
/// holds exactly the indices and weights of [`SharedStencils::stencils`] of its point, and
/// every sum is taken over the corners in the same order, so the results equal those of the
/// point-by-point [`FluidStencils`] bit for bit (`tests/coupling_fast_paths.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct StencilBlock {
    /// Points in the block.
    n: usize,
    /// Index of corner 0 on each lattice, per lane.
    base: [[usize; LANES]; 4],
    /// The eight weights on each lattice, per lane.
    weight: [[[f64; LANES]; 8]; 4],
    /// Each lattice's offset from corner 0 to corner c (the same for every point).
    offset: [[usize; 8]; 4],
}

impl StencilBlock {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the block holds no point.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// The stencil of lane `l` on lattice `lattice` (0, 1, 2: `u_x`, `u_y`, `u_z`; 3: centre)
    /// as a [`Stencil`]: the one [`SharedStencils::stencils`] gives for the point.
    pub fn stencil(&self, lattice: usize, l: usize) -> Stencil {
        Stencil {
            index: self.offset[lattice].map(|o| self.base[lattice][l] + o),
            weight: [0, 1, 2, 3, 4, 5, 6, 7].map(|c| self.weight[lattice][c][l]),
        }
    }

    /// The nodes `(index, weight)` of lane `l` on lattice `lattice`, in corner order.
    #[inline(always)]
    fn nodes(&self, lattice: usize, l: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let (b, off, w) = (
            self.base[lattice][l],
            &self.offset[lattice],
            &self.weight[lattice],
        );
        (0..8).map(move |c| (b + off[c], w[c][l]))
    }

    /// The fluid velocity at each point of the block (m/s), as [`FluidStencils::velocity`]:
    /// `out[d][l]` for component d of lane l. `u` are the fields on the lattices the block
    /// was filled for.
    pub fn velocity(&self, u: &[Field; 3], out: &mut [[f64; LANES]; 3]) {
        for d in 0..3 {
            self.interpolate(d, &u[d].data, &mut out[d]);
        }
    }

    /// `Σ_c w_c values[index_c]` on lattice `lattice` for each lane, summed over the corners
    /// in order as [`Stencil::interpolate`] does.
    #[inline(always)]
    fn interpolate(&self, lattice: usize, values: &[f64], out: &mut [f64; LANES]) {
        // Indices are nodes of the lattice by construction; `min` with the last one tells
        // the compiler so (no bounds check inside the loop) and changes none of them.
        let Some(last) = values.len().checked_sub(1) else {
            return;
        };
        let (base, weight, offset) = (
            &self.base[lattice],
            &self.weight[lattice],
            &self.offset[lattice],
        );
        for l in 0..self.n.min(LANES) {
            let b = base[l];
            let mut acc = weight[0][l] * values[(b + offset[0]).min(last)];
            for c in 1..8 {
                acc += weight[c][l] * values[(b + offset[c]).min(last)];
            }
            out[l] = acc;
        }
    }

    /// The four packed centre fields ([`CentredFields::values`]) at each point, as
    /// [`Stencil::interpolate4`] of the centre stencil: `out[k][l]` for field k of lane l.
    pub fn centred4(&self, values: &[[f64; 4]], out: &mut [[f64; LANES]; 4]) {
        let Some(last) = values.len().checked_sub(1) else {
            return;
        };
        let (base, weight, offset) = (&self.base[3], &self.weight[3], &self.offset[3]);
        for l in 0..self.n.min(LANES) {
            let b = base[l];
            let v0 = values[(b + offset[0]).min(last)];
            // Written out (an array `map` here was not always inlined).
            let w0 = weight[0][l];
            let mut acc = [w0 * v0[0], w0 * v0[1], w0 * v0[2], w0 * v0[3]];
            for c in 1..8 {
                let v = values[(b + offset[c]).min(last)];
                for k in 0..4 {
                    acc[k] += weight[c][l] * v[k];
                }
            }
            for k in 0..4 {
                out[k][l] = acc[k];
            }
        }
    }

    /// [`FluidStencils::give_force_and_coefficient_packed`] for lane `l`.
    #[inline]
    pub fn give_force_and_coefficient_packed(
        &self,
        l: usize,
        f: Vec3,
        k: f64,
        into: &mut Reactions,
    ) {
        for (d, values) in into.values.iter_mut().enumerate() {
            give_force_and_coefficient(self.nodes(d, l), f[d], k, values);
        }
    }

    /// [`FluidStencils::give_force_packed`] for lane `l`.
    #[inline]
    pub fn give_force_packed(&self, l: usize, f: Vec3, into: &mut Reactions) {
        for (d, values) in into.values.iter_mut().enumerate() {
            give_force(self.nodes(d, l), f[d], values);
        }
    }
}

impl SharedStencils {
    /// An empty block of stencils on these lattices.
    pub fn new_block(&self) -> StencilBlock {
        let offset = self.steps.map(|[sx, sy, sz]| {
            [0, 1, 2, 3, 4, 5, 6, 7].map(|c| (c & 1) * sx + (c >> 1 & 1) * sy + (c >> 2) * sz)
        });
        StencilBlock {
            n: 0,
            base: [[0; LANES]; 4],
            weight: [[[0.0; LANES]; 8]; 4],
            offset,
        }
    }

    /// The stencils of the points `x` (m; at most [`LANES`], the rest ignored) into `out`
    /// (a block from [`Self::new_block`] of these lattices), compiled for the widest
    /// instruction set the processor has ([`crate::kernels::isa`]; the same numbers in
    /// every version).
    pub fn fill_block(&self, x: &[Vec3], out: &mut StencilBlock) {
        self.fill_block_isa(Isa::best(), x, out)
    }

    /// [`Self::fill_block`] compiled for `isa` (an unsupported one falls back to the
    /// baseline).
    pub fn fill_block_isa(&self, isa: Isa, x: &[Vec3], out: &mut StencilBlock) {
        match isa.or_baseline() {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `or_baseline` returned AVX2 only if the processor supports it.
            Isa::Avx2 => unsafe { self.fill_avx2(x, out) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above, for AVX-512F.
            Isa::Avx512 => unsafe { self.fill_avx512(x, out) },
            _ => self.fill(x, out),
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn fill_avx2(&self, x: &[Vec3], out: &mut StencilBlock) {
        self.fill(x, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn fill_avx512(&self, x: &[Vec3], out: &mut StencilBlock) {
        self.fill(x, out)
    }

    /// The loop of [`Self::fill_block`]: per point the six 1-D bases, the products
    /// `w_x w_y` and the corner weights `(w_x w_y) w_z` of [`Self::stencils`], and the index
    /// of corner 0 as `Σ_a b_a stride_a` (exact in doubles below 2⁵², read back through the
    /// 2⁵² bits).
    #[inline(always)]
    fn fill(&self, x: &[Vec3], out: &mut StencilBlock) {
        let n = x.len().min(LANES);
        out.n = n;
        let last = |a: &Axis| a.last_base.max(0) as f64;
        let (lf, lc) = (self.face.map(|a| last(&a)), self.centre.map(|a| last(&a)));
        let strides = self.strides.map(|s| s.map(|v| v as f64));
        for (l, p) in x.iter().enumerate().take(n) {
            // Written out axis by axis (no array `map`: its closure was not inlined into the
            // instruction-set versions, which kept the loop scalar).
            let f = [
                self.face[0].basis_f(p.x, lf[0]),
                self.face[1].basis_f(p.y, lf[1]),
                self.face[2].basis_f(p.z, lf[2]),
            ];
            let c = [
                self.centre[0].basis_f(p.x, lc[0]),
                self.centre[1].basis_f(p.y, lc[1]),
                self.centre[2].basis_f(p.z, lc[2]),
            ];
            let cc = products_xy(c[0].1, c[1].1);
            put(
                out,
                0,
                l,
                &strides[0],
                [f[0], c[1], c[2]],
                products_xy(f[0].1, c[1].1),
            );
            put(
                out,
                1,
                l,
                &strides[1],
                [c[0], f[1], c[2]],
                products_xy(c[0].1, f[1].1),
            );
            put(out, 2, l, &strides[2], [c[0], c[1], f[2]], cc);
            put(out, 3, l, &strides[3], c, cc);
        }
    }
}

/// Lane `l` of lattice `lat` of a [`StencilBlock`]: the index of corner 0,
/// `Σ_a b_a stride_a` (exact in doubles below 2⁵², read back through the 2⁵² bits), and
/// the weights `(w_x w_y) w_z` of [`corners`].
#[inline(always)]
fn put(
    out: &mut StencilBlock,
    lat: usize,
    l: usize,
    st: &[f64; 3],
    b: [(f64, [f64; 2]); 3],
    xy: [f64; 4],
) {
    let base = b[0].0 * st[0] + b[1].0 * st[1] + b[2].0 * st[2];
    out.base[lat][l] = ((base + TWO52).to_bits() - TWO52.to_bits()) as usize;
    let wz = b[2].1;
    let w = &mut out.weight[lat];
    w[0][l] = xy[0] * wz[0];
    w[1][l] = xy[1] * wz[0];
    w[2][l] = xy[2] * wz[0];
    w[3][l] = xy[3] * wz[0];
    w[4][l] = xy[0] * wz[1];
    w[5][l] = xy[1] * wz[1];
    w[6][l] = xy[2] * wz[1];
    w[7][l] = xy[3] * wz[1];
}

/// The cell-centred fields a particle reads, side by side per node: `[ε, (∇×u)_x, (∇×u)_y,
/// (∇×u)_z]`, so that one stencil reads all four from one place
/// ([`Stencil::interpolate4`]) instead of four arrays. The vorticity is set once per fluid
/// step, ε at every particle sub-step (it follows the particles).
#[derive(Debug, Clone, PartialEq)]
pub struct CentredFields {
    values: Vec<[f64; 4]>,
}

impl CentredFields {
    /// Zeros on the cell-centre lattice of `grid` (ghosts included).
    pub fn new(grid: &Grid) -> Self {
        let n: usize = grid.cell_dims().iter().product();
        CentredFields {
            values: vec![[0.0; 4]; n],
        }
    }

    /// Sets ε in the inlet ghost row (j = 0) to the first row's (zero gradient,
    /// [`ParticleBoundary::ZeroGradient`]) in slot 0, in place of the fluid's ε = 1.
    pub fn set_inlet_voidage_zero_gradient(&mut self, grid: &Grid) {
        let d = grid.cell_dims();
        let idx = |i: usize, j: usize, k: usize| (i * d[1] + j) * d[2] + k;
        for i in 0..d[0] {
            for k in 0..d[2] {
                self.values[idx(i, 0, k)][0] = self.values[idx(i, 1, k)][0];
            }
        }
    }

    /// Copies ε (a cell-centred field of this grid) into slot 0.
    pub fn set_voidage(&mut self, eps: &Field) {
        for (v, e) in self.values.iter_mut().zip(&eps.data) {
            v[0] = *e;
        }
    }

    /// Copies the three components of `∇×u` ([`vorticity`]) into slots 1..=3.
    pub fn set_vorticity(&mut self, curl: &[Field; 3]) {
        for (k, v) in self.values.iter_mut().enumerate() {
            v[1] = curl[0].data[k];
            v[2] = curl[1].data[k];
            v[3] = curl[2].data[k];
        }
    }

    /// The packed values, in the fields' order.
    pub fn values(&self) -> &[[f64; 4]] {
        &self.values
    }
}

/// The voidage of the fluid cells from the particles, with `ratio` fluid cells per voidage
/// cell along each axis (`CELLRATIO`): the solid volume is accumulated exactly on the coarse
/// voidage grid ([`crate::voidage`]), turned into a coarse voidage, and interpolated linearly
/// from the coarse cell centres to the fluid cell centres. With `ratio = 1` the two grids
/// coincide and no interpolation happens.
#[derive(Debug, Clone, PartialEq)]
pub struct VoidageMap {
    grid: Grid,
    ratio: usize,
    solid: SolidVolume,
    coarse: Lattice,
    coarse_eps: Vec<f64>,
}

impl VoidageMap {
    /// A map for `grid` with `ratio` (≥ 1, dividing every cell count).
    pub fn new(grid: &Grid, ratio: usize) -> Result<Self> {
        if ratio == 0 || grid.cells.iter().any(|n| n % ratio != 0) {
            return Err(ModelError::OutOfRange {
                model: "voidage grid (CELLRATIO)",
                quantity: "cell ratio",
                value: ratio as f64,
                allowed: "≥ 1 and dividing LI, LJ and LK",
            });
        }
        let cells = [
            grid.cells[0] / ratio,
            grid.cells[1] / ratio,
            grid.cells[2] / ratio,
        ];
        let spacing = Vec3::new(grid.spacing[0], grid.spacing[1], grid.spacing[2]) * ratio as f64;
        let solid = SolidVolume::new(UniformGrid {
            origin: Vec3::zeros(),
            spacing,
            cells,
        })?;
        let coarse = Lattice::new(spacing * 0.5, spacing, cells);
        Ok(VoidageMap {
            grid: *grid,
            ratio,
            solid,
            coarse,
            coarse_eps: vec![1.0; cells[0] * cells[1] * cells[2]],
        })
    }

    /// Computes the voidage of every interior fluid cell of `eps` (ghosts untouched; apply
    /// the boundary conditions after) from spheres of `radius` at `centers`. Returns the total
    /// solid volume assigned (m³), which equals `N · 4πr³/3` to round-off.
    ///
    /// A cell whose voidage comes out ≤ 0 (soft spheres crowded beyond the cell's volume) is
    /// an error naming the cell, not a silent negative voidage.
    pub fn compute(&mut self, centers: &[Vec3], radius: f64, eps: &mut Field) -> Result<f64> {
        self.solid.clear();
        self.solid.add_spheres(centers, radius)?;
        self.fill_voidage(eps)
    }

    /// [`Self::compute`] sphere by sphere ([`SolidVolume::add_sphere`] for each centre in
    /// order, the direct path of [`crate::coupling::CouplingPath`]): the same volumes added in
    /// the same order, so the same voidage bit for bit.
    pub fn compute_direct(
        &mut self,
        centers: &[Vec3],
        radius: f64,
        eps: &mut Field,
    ) -> Result<f64> {
        self.solid.clear();
        for c in centers {
            self.solid.add_sphere(*c, radius)?;
        }
        self.fill_voidage(eps)
    }

    /// The interior voidage of `eps` from the solid volumes accumulated; returns their sum, m³.
    fn fill_voidage(&mut self, eps: &mut Field) -> Result<f64> {
        let total: f64 = self.solid.volumes().iter().sum();
        let l = self.grid.cells;
        if self.ratio == 1 {
            // The two grids coincide: ε straight from the solid volume, row by row of the
            // fluid field (k fastest there, i fastest in the voidage grid).
            let cell = self.solid.grid().cell_volume();
            let volumes = self.solid.volumes();
            let (ni, nj) = (l[0], l[1]);
            for i in 1..=l[0] {
                for j in 1..=l[1] {
                    let start = eps.idx([i, j, 1]);
                    let row = &mut eps.data[start..start + l[2]];
                    for (k, e) in row.iter_mut().enumerate() {
                        let value = 1.0 - volumes[(i - 1) + ni * ((j - 1) + nj * k)] / cell;
                        if value <= 0.0 || !value.is_finite() {
                            return Err(crowded(value, [i, j, k + 1]));
                        }
                        *e = value;
                    }
                }
            }
            return Ok(total);
        }
        for (idx, e) in self.coarse_eps.iter_mut().enumerate() {
            *e = self.solid.voidage(idx);
        }
        for i in 1..=l[0] {
            for j in 1..=l[1] {
                for k in 1..=l[2] {
                    let p = self.grid.cell_position([i, j, k]);
                    let mut value = self
                        .coarse
                        .stencil(Vec3::new(p[0], p[1], p[2]))
                        .interpolate(&self.coarse_eps);
                    // A convex combination of coarse voidages in (0, 1] lies in (0, 1]; the
                    // weights' own rounding can put a combination of ones a few ulp above 1
                    // (1 + 2.2e-16 above an empty region), which is 1.
                    if value > 1.0 && value <= 1.0 + ROUNDING_ABOVE_ONE {
                        value = 1.0;
                    }
                    if value <= 0.0 || value > 1.0 || !value.is_finite() {
                        return Err(crowded(value, [i, j, k]));
                    }
                    eps.set([i, j, k], value);
                }
            }
        }
        Ok(total)
    }
}

/// How far above 1 the interpolation of coarse voidages may land by the rounding of its eight
/// weights (each a product of three factors in [0, 1], summed): 8 ulp of 1.
const ROUNDING_ABOVE_ONE: f64 = 8.0 * f64::EPSILON;

/// The error for a fluid cell whose voidage is not in (0, 1]: node `n` (1-based interior).
fn crowded(value: f64, n: [usize; 3]) -> ModelError {
    let [i, j, k] = n;
    ModelError::Undefined {
        model: "voidage of a fluid cell",
        reason: format!(
            "ε = {value} at fluid cell ({i}, {j}, {k}) (1-based), allowed 0 < ε ≤ 1: the particles overlap beyond the cell's volume"
        ),
    }
}

/// The vorticity `∇×u` (1/s) at every cell centre of `grid`, for the lift forces
/// (Eqs. 2.2-13..2.2-16): the centre velocities (the mean of each component's two faces) are
/// differenced centrally between interior neighbours and one-sidedly at the first and last
/// interior cell; ghost cells copy their interior neighbour. Exact for a velocity field linear
/// in x, y, z. `out` holds the three components on cell-centred fields.
pub fn vorticity(grid: &Grid, u: &[Field; 3], out: &mut [Field; 3]) {
    let l = grid.cells;
    let centre = |c: [usize; 3]| -> [f64; 3] {
        crate::fluid::interpolate::velocity_at_cell([&u[0], &u[1], &u[2]], c)
    };
    // ∂u_comp/∂x_axis at interior cell c.
    let derivative = |c: [usize; 3], comp: usize, axis: usize| -> f64 {
        let (lo, hi) = (c[axis] > 1, c[axis] < l[axis]);
        let mut minus = c;
        let mut plus = c;
        if lo {
            minus[axis] -= 1;
        }
        if hi {
            plus[axis] += 1;
        }
        let span = (plus[axis] - minus[axis]) as f64 * grid.spacing[axis];
        if span == 0.0 {
            return 0.0;
        }
        (centre(plus)[comp] - centre(minus)[comp]) / span
    };
    for i in 1..=l[0] {
        for j in 1..=l[1] {
            for k in 1..=l[2] {
                let c = [i, j, k];
                out[0].set(c, derivative(c, 2, 1) - derivative(c, 1, 2));
                out[1].set(c, derivative(c, 0, 2) - derivative(c, 2, 0));
                out[2].set(c, derivative(c, 1, 0) - derivative(c, 0, 1));
            }
        }
    }
    let dims = grid.cell_dims();
    for field in out.iter_mut() {
        for i in 0..dims[0] {
            for j in 0..dims[1] {
                for k in 0..dims[2] {
                    let inner = [i.clamp(1, l[0]), j.clamp(1, l[1]), k.clamp(1, l[2])];
                    if inner != [i, j, k] {
                        let v = field.at(inner);
                        field.set([i, j, k], v);
                    }
                }
            }
        }
    }
}

/// How the fluid fields are read beyond the column's faces when they are interpolated to the
/// beads (the thesis does not say, R-14).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParticleBoundary {
    /// The fluid solver's own ghosts: a tangential velocity mirrored at a wall (no slip,
    /// `u_G = −u_P`, so a bead beside a wall meets about u/2), the superficial inlet velocity
    /// on the inlet face, ε = 1 in the inlet ghost; the reactions given to ghost nodes are
    /// not in the fluid's equations. Beside a wall the beads carry too little of their
    /// weight (a fluidized bed in a 0.03 m column: 0.94 of it, R-14).
    Mirror,
    /// Zero gradient: a ghost reads as its interior neighbour for the tangential velocities
    /// and for ε (the thesis's Ch. 4.2.3: "in practice the boundary condition ε = 1 is
    /// usually replaced by ∂ε/∂n = 0 … justified by the finite size of the computational
    /// cell being larger than the particle size"), and the inlet face gives the interstitial
    /// `u_y/ε` of the first cell row, as the first interior face does; a bead between the
    /// last node and the wall meets the last node's fluid, as a cell-value reading (no
    /// interpolation) would give it. The reactions given to ghost nodes and to the inlet face
    /// are added to the interior node they read (the adjoint), so the fluid receives all of
    /// them. The fluid solver's own boundary conditions are unchanged. The default: with it
    /// a fluidized bed rests on nothing (0.99–1.00 of its weight carried, R-14).
    #[default]
    ZeroGradient,
}

/// The velocity fields as [`ParticleBoundary::ZeroGradient`] reads them at the beads: `u` with
/// its tangential ghosts set to their interior neighbours and the inlet face of `u_y`
/// divided by the first cell row's voidage `eps` (written into `view`, which has `u`'s
/// shapes).
pub fn particle_view_velocity(grid: &Grid, u: &[Field; 3], eps: &Field, view: &mut [Field; 3]) {
    let l = grid.cells;
    for d in 0..3 {
        view[d].data.clone_from(&u[d].data);
        let dims = u[d].dims;
        for a in (0..3).filter(|&a| a != d) {
            for_each_ghost(dims, a, l[a], |n, m| {
                let v = view[d].at(m);
                view[d].set(n, v);
            });
        }
    }
    for i in 0..l[0] + 2 {
        for k in 0..l[2] + 2 {
            let e = eps.at([i.clamp(1, l[0]), 1, k.clamp(1, l[2])]);
            let v = view[1].at([i, 0, k]) / e;
            view[1].set([i, 0, k], v);
        }
    }
}

/// Calls `f(ghost, interior)` for every node of an array of `dims` on the two ghost planes
/// across axis `a` (index 0 and `cells + 1`), with the interior node next to it (1 and
/// `cells`).
fn for_each_ghost(
    dims: [usize; 3],
    a: usize,
    cells: usize,
    mut f: impl FnMut([usize; 3], [usize; 3]),
) {
    crate::fluid::grid::for_each_in_box([0, 0, 0], [dims[0] - 1, dims[1] - 1, dims[2] - 1], |n| {
        let mut m = n;
        if n[a] == 0 {
            m[a] = 1;
        } else if n[a] == cells + 1 {
            m[a] = cells;
        } else {
            return;
        }
        f(n, m);
    });
}

/// The adjoint of [`particle_view_velocity`] for the reactions on the staggered nodes: what
/// was given to a tangential ghost node goes to the interior node it reads, and what was
/// given to the inlet face of `u_y` to the first interior face (`force` in N, or drag
/// coefficients in kg/s; the ghosts and the inlet face are left at 0).
pub fn fold_particle_ghosts(grid: &Grid, force: &mut [Field; 3]) {
    let l = grid.cells;
    for (d, field) in force.iter_mut().enumerate() {
        let dims = field.dims;
        // Axis by axis, edges and corners passing on what they hold to the next axis's fold.
        for a in (0..3).filter(|&a| a != d) {
            for_each_ghost(dims, a, l[a], |n, m| {
                let g = field.at(n);
                if g != 0.0 {
                    let v = field.at(m) + g;
                    field.set(m, v);
                    field.set(n, 0.0);
                }
            });
        }
        if d == 1 {
            for i in 1..=l[0] {
                for k in 1..=l[2] {
                    let g = field.at([i, 0, k]);
                    if g != 0.0 {
                        let v = field.at([i, 1, k]) + g;
                        field.set([i, 1, k], v);
                        field.set([i, 0, k], 0.0);
                    }
                }
            }
        }
    }
}
