//! Solid volume per cell of a uniform grid, from spheres (the voidage of Ch. 4.1).
//!
//! A sphere that lies inside one cell gives that cell its whole volume `4π r³/3`. A sphere cut
//! by at most one plane per axis (cells wider than the sphere, the thesis's case) is split by
//! the volumes beyond one, two and three of its planes, each pair of planes evaluated once
//! (`SolidVolume::add_sphere`'s `add_once_cut`). A sphere crossing several planes along an
//! axis is split by the orthant volumes `W` of [`super::sphere_orthant_volume`] evaluated once
//! at every corner of the cut lattice: the volume of cell (i, j, k) is the
//! inclusion–exclusion of the W at its eight corners. Either way the pieces of one sphere
//! telescope and sum to its volume to round-off. Where a sphere sticks out of the grid (a soft
//! contact overlapping a wall), the part outside is given to the boundary cell it sticks out
//! of, so the solid volume is conserved: the outermost planes are treated as at infinity.

use std::f64::consts::PI;

use super::sphere_box::{OrthantMemo, PlanePair, cap, corner_orthant};
use crate::error::{ModelError, Result, finite_vec, positive};
use crate::kernels::Isa;
use crate::{Vec3, elementary};

/// The two other axes of the pair of planes indexed by its third axis (`[(y, z), (x, z),
/// (x, y)]`, the order of [`corner_orthant`]'s pairs).
const PAIR_AXES: [[usize; 2]; 3] = [[1, 2], [0, 2], [0, 1]];

/// `(−1)^{|S|}` for the subsets S of three axes (bits).
const PARITY_SIGN: [f64; 8] = [1.0, -1.0, -1.0, 1.0, -1.0, 1.0, 1.0, -1.0];

/// Spheres per block of [`SolidVolume::add_spheres`].
pub const SPHERE_LANES: usize = 32;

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
        self.cell_f(axis, x) as usize
    }

    /// [`UniformGrid::cell_of`] as a double, by [`elementary::clamped_floor`] (so that a loop
    /// of it vectorises; NaN takes cell 0).
    #[inline(always)]
    fn cell_f(&self, axis: usize, x: f64) -> f64 {
        let s = (x - self.origin[axis]) / self.spacing[axis];
        elementary::clamped_floor(s, (self.cells[axis] - 1) as f64)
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
    /// The lanes of a block of [`SolidVolume::add_spheres`] (work memory).
    lanes: Box<SphereLanes>,
}

/// A block of spheres for [`SolidVolume::add_spheres`], by lane: the centres by component
/// (m); per axis the first cell, the number of planes crossed and whether the far side of
/// the plane is the upper one (0/1 doubles, so that the lane loop stores no bytes), and the
/// plane's distance `h` from the centre (m; `r` along an uncut axis); the caps `Q({k})`; and
/// the pairs of cut planes as a compact list of jobs (`job_h`, evaluated side by side into
/// `job_pair` and `job_quarter`, `Q({j, k})`), `job_of[l][p]` the job of lane l's pair p.
#[derive(Debug, Clone, PartialEq)]
struct SphereLanes {
    center: [[f64; SPHERE_LANES]; 3],
    first: [[f64; SPHERE_LANES]; 3],
    planes: [[f64; SPHERE_LANES]; 3],
    upper_far: [[f64; SPHERE_LANES]; 3],
    h: [[f64; SPHERE_LANES]; 3],
    cap: [[f64; SPHERE_LANES]; 3],
    job_h: [[f64; PAIR_JOBS]; 2],
    job_pair: [[f64; PAIR_JOBS]; 4],
    job_quarter: [f64; PAIR_JOBS],
    job_of: [[usize; 3]; SPHERE_LANES],
}

/// Room for every pair of planes of a block (three per sphere).
const PAIR_JOBS: usize = 3 * SPHERE_LANES;

impl SphereLanes {
    fn new() -> Self {
        SphereLanes {
            center: [[0.0; SPHERE_LANES]; 3],
            first: [[0.0; SPHERE_LANES]; 3],
            planes: [[0.0; SPHERE_LANES]; 3],
            upper_far: [[0.0; SPHERE_LANES]; 3],
            h: [[0.0; SPHERE_LANES]; 3],
            cap: [[0.0; SPHERE_LANES]; 3],
            job_h: [[0.0; PAIR_JOBS]; 2],
            job_pair: [[0.0; PAIR_JOBS]; 4],
            job_quarter: [0.0; PAIR_JOBS],
            job_of: [[0; 3]; SPHERE_LANES],
        }
    }

    /// The pair of planes of job `k` ([`PlanePair`]).
    fn pair(&self, k: usize) -> PlanePair {
        PlanePair {
            top: self.job_pair[0][k],
            asin_on_j: self.job_pair[1][k],
            asin_on_k: self.job_pair[2][k],
            theta: self.job_pair[3][k],
        }
    }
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
            lanes: Box::new(SphereLanes::new()),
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
        let whole = 4.0 / 3.0 * PI * radius * radius * radius;
        if n_cuts == [0, 0, 0] {
            let idx = g.index(first[0], first[1], first[2]);
            self.volume[idx] += whole;
            return Ok(());
        }
        if n_cuts.iter().all(|&c| c <= 1) {
            self.add_once_cut(
                radius,
                whole,
                first,
                n_cuts,
                [cuts[0][0], cuts[1][0], cuts[2][0]],
            );
            return Ok(());
        }
        self.memo.clear();
        let memo = &mut self.memo;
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

    /// [`SolidVolume::add_sphere`] for every sphere of `centers` (m), all of one `radius`
    /// (m, positive), in order: the same cells get the same volumes, bit for bit, added in the
    /// same order (`tests/voidage_blocks.rs` checks it on every instruction set).
    ///
    /// Blocks of [`SPHERE_LANES`] spheres are evaluated side by side in vector instructions
    /// (the widest the processor has, [`crate::kernels::isa`]): each sphere's cells, planes
    /// and caps; then the pairs of planes that are both cut, gathered into one list, with
    /// their transcendental parts and quarter spaces (as the private `add_once_cut` has them). The
    /// corner of a sphere cut along all three axes and the cells are then written sphere by
    /// sphere. A sphere crossing more than one plane along an axis, or with a non-finite
    /// centre, goes through [`SolidVolume::add_sphere`] in its turn (which gives the error).
    /// Errors: as [`SolidVolume::add_sphere`]; the spheres before the failing one have been
    /// added.
    pub fn add_spheres(&mut self, centers: &[Vec3], radius: f64) -> Result<()> {
        self.add_spheres_isa(Isa::best(), centers, radius)
    }

    /// [`SolidVolume::add_spheres`] compiled for `isa` (an unsupported one falls back to the
    /// baseline; every version gives the same bits).
    pub fn add_spheres_isa(&mut self, isa: Isa, centers: &[Vec3], radius: f64) -> Result<()> {
        positive("voidage: sphere in grid", "radius", radius)?;
        let isa = isa.or_baseline();
        let whole = 4.0 / 3.0 * PI * radius * radius * radius;
        for block in centers.chunks(SPHERE_LANES) {
            match isa {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `or_baseline` returned AVX2 only if the processor supports it.
                Isa::Avx2 => unsafe { self.sphere_lanes_avx2(block, radius) },
                #[cfg(target_arch = "x86_64")]
                // SAFETY: as above, for AVX-512F.
                Isa::Avx512 => unsafe { self.sphere_lanes_avx512(block, radius) },
                _ => self.sphere_lanes(block, radius),
            }
            for (l, c) in block.iter().enumerate() {
                let lanes = &*self.lanes;
                let planes = [lanes.planes[0][l], lanes.planes[1][l], lanes.planes[2][l]];
                // More than one plane, or NaN from a non-finite centre.
                if planes.iter().any(|&p| p > 1.0 || p.is_nan()) {
                    self.add_sphere(*c, radius)?;
                    continue;
                }
                let bits =
                    |v: [f64; 3]| (0..3).fold(0usize, |m, a| m | (usize::from(v[a] == 1.0) << a));
                let mask = bits(planes);
                let upper_far = bits([
                    lanes.upper_far[0][l],
                    lanes.upper_far[1][l],
                    lanes.upper_far[2][l],
                ]) & mask;
                let first = [
                    lanes.first[0][l] as usize,
                    lanes.first[1][l] as usize,
                    lanes.first[2][l] as usize,
                ];
                // Q(T) as SolidVolume::add_once_cut has them; those of uncut axes are not read.
                let mut q = [0.0f64; 8];
                q[0] = whole;
                for k in 0..3 {
                    q[1 << k] = lanes.cap[k][l];
                }
                for (p, [j, k]) in PAIR_AXES.iter().enumerate() {
                    let both = (1 << j) | (1 << k);
                    if mask & both == both {
                        q[both] = lanes.job_quarter[lanes.job_of[l][p]];
                    }
                }
                if mask == 7 {
                    let h = [lanes.h[0][l], lanes.h[1][l], lanes.h[2][l]];
                    let pairs = lanes.job_of[l].map(|k| lanes.pair(k));
                    q[7] = corner_orthant(h, radius, &pairs);
                }
                self.scatter_once_cut(first, mask, upper_far, &q);
            }
        }
        Ok(())
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn sphere_lanes_avx2(&mut self, block: &[Vec3], radius: f64) {
        self.sphere_lanes(block, radius)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn sphere_lanes_avx512(&mut self, block: &[Vec3], radius: f64) {
        self.sphere_lanes(block, radius)
    }

    /// The lanes of [`SolidVolume::add_spheres`] for `block` (at most [`SPHERE_LANES`]
    /// spheres; the lanes after them repeat its first sphere and are not read): per axis the
    /// operations of [`SolidVolume::add_sphere`] (its cells by the same
    /// [`UniformGrid::cell_f`]) and the caps; then
    /// the pairs of planes both cut, gathered into a list and evaluated side by side
    /// ([`PlanePair::new`] and the quarter space of [`SolidVolume::add_once_cut`]), so that no
    /// lane evaluates a pair it does not need (in the thesis's bed a pair of a sphere's planes
    /// is cut together about a quarter of the time).
    #[inline(always)]
    fn sphere_lanes(&mut self, block: &[Vec3], radius: f64) {
        let g = self.grid;
        let r = radius;
        let lanes = &mut *self.lanes;
        for l in 0..SPHERE_LANES {
            let c = block.get(l).unwrap_or(&block[0]);
            lanes.center[0][l] = c.x;
            lanes.center[1][l] = c.y;
            lanes.center[2][l] = c.z;
        }
        for axis in 0..3 {
            let (o, d) = (g.origin[axis], g.spacing[axis]);
            for l in 0..SPHERE_LANES {
                let c = lanes.center[axis][l];
                let (lo, hi) = (g.cell_f(axis, c - r), g.cell_f(axis, c + r));
                let plane = o + (lo + 1.0) * d - c;
                // A non-finite centre takes cell 0; NaN planes send it to `add_sphere`.
                let planes = if c.is_finite() { hi - lo } else { f64::NAN };
                let h = if planes == 1.0 { plane.abs() } else { r };
                lanes.first[axis][l] = lo;
                lanes.planes[axis][l] = planes;
                lanes.upper_far[axis][l] = if plane >= 0.0 { 1.0 } else { 0.0 };
                lanes.h[axis][l] = h;
                lanes.cap[axis][l] = cap(h, r);
            }
        }
        // The pairs of cut planes, in lane order.
        let mut jobs = 0;
        for l in 0..block.len() {
            for (p, [j, k]) in PAIR_AXES.iter().enumerate() {
                if lanes.planes[*j][l] == 1.0 && lanes.planes[*k][l] == 1.0 {
                    lanes.job_h[0][jobs] = lanes.h[*j][l];
                    lanes.job_h[1][jobs] = lanes.h[*k][l];
                    lanes.job_of[l][p] = jobs;
                    jobs += 1;
                }
            }
        }
        // Whole groups of 8 (AVX-512F's width), the padding a pair that cuts nothing.
        let end = jobs.div_ceil(8) * 8;
        lanes.job_h[0][jobs..end].fill(r);
        lanes.job_h[1][jobs..end].fill(r);
        for k in 0..end.min(PAIR_JOBS) {
            let (hj, hk) = (lanes.job_h[0][k], lanes.job_h[1][k]);
            let p = PlanePair::new(hj, hk, r);
            lanes.job_pair[0][k] = p.top;
            lanes.job_pair[1][k] = p.asin_on_j;
            lanes.job_pair[2][k] = p.asin_on_k;
            lanes.job_pair[3][k] = p.theta;
            lanes.job_quarter[k] = p.quarter_space(hj, hk, r);
        }
    }

    /// [`SolidVolume::add_sphere`] for a sphere cut by at most one plane per axis (always so
    /// when a cell is wider than a sphere): cut axes in `n_cuts` (0 or 1), the planes' signed
    /// distances from the centre in `cut` (plane − centre, m; unused along an uncut axis), the
    /// sphere's volume in `whole`.
    ///
    /// Cells are the subsets `u` of the cut axes (bit k: the upper side along k). Along a cut
    /// axis a cell is on the *far* side of its plane (away from the centre, at distance
    /// `h_k = |cut_k|`) or the *near* side. With `Q(T)` the ball's volume beyond the planes of
    /// the axes in T (no bound along the others), "near" is "all minus far":
    ///
    /// `V(cell) = Σ_{S ⊆ near} (−1)^{|S|} Q(far ∪ S)`,
    ///
    /// `Q(∅)` the whole ball, `Q({k})` the cap beyond `h_k`, `Q({j, k}) = 2 W(h_j, h_k, 0)` and
    /// `Q({0, 1, 2}) = W(h)` (the ball's symmetry: `Q(T) = 2^{3−|T|} W` with the bounds outside T
    /// set to 0), the pairs of planes' angles evaluated once for all of them
    /// (`super::sphere_box` module doc). The cells of one sphere sum to `Q(∅)` to round-off
    /// (the alternating sums telescope).
    fn add_once_cut(
        &mut self,
        radius: f64,
        whole: f64,
        first: [usize; 3],
        n_cuts: [usize; 3],
        cut: [f64; 3],
    ) {
        let r = radius;
        let mask = (0..3).fold(0usize, |m, a| m | (n_cuts[a] << a));
        let h = [cut[0].abs(), cut[1].abs(), cut[2].abs()];
        let mut q = [0.0f64; 8];
        q[0] = whole;
        for k in 0..3 {
            if mask >> k & 1 == 1 {
                q[1 << k] = cap(h[k], r);
            }
        }
        // The pairs of cut axes, indexed by their third axis.
        let pair = |l: usize| {
            let [j, k] = PAIR_AXES[l];
            let both = (1 << j) | (1 << k);
            (mask & both == both).then(|| (both, PlanePair::new(h[j], h[k], r), h[j], h[k]))
        };
        let pairs = [pair(0), pair(1), pair(2)];
        for (both, p, hj, hk) in pairs.iter().flatten() {
            q[*both] = p.quarter_space(*hj, *hk, r);
        }
        if let [Some(p0), Some(p1), Some(p2)] = pairs {
            q[7] = corner_orthant(h, r, &[p0.1, p1.1, p2.1]);
        }
        // The axes whose upper side is the far side (the plane at or above the centre).
        let upper_far = (0..3).fold(0usize, |m, a| m | (usize::from(cut[a] >= 0.0) << a)) & mask;
        self.scatter_once_cut(first, mask, upper_far, &q);
    }

    /// The cells of a sphere cut by at most one plane per axis from its `Q(T)` (`q[T]`, T a
    /// subset of the axes as bits; only the subsets of `mask`, the cut axes, are read): cell
    /// `u` (bit k: the upper side along k) of the cells from `first` gets
    /// `Σ_{S ⊆ near} (−1)^{|S|} Q(far ∪ S)` ([`SolidVolume::add_once_cut`]), `upper_far` the
    /// cut axes whose upper side is the far side. The terms are summed largest subset first
    /// (submask enumeration), the sign as a factor ±1 (exact, so `v + (−1)·t` is `v − t`).
    #[inline(always)]
    fn scatter_once_cut(&mut self, first: [usize; 3], mask: usize, upper_far: usize, q: &[f64; 8]) {
        let g = self.grid;
        for u in 0..8usize {
            if u & !mask != 0 {
                continue;
            }
            let far = !(u ^ upper_far) & mask;
            let near = mask & !far;
            let mut v = 0.0;
            let mut s = near;
            loop {
                v += PARITY_SIGN[s] * q[far | s];
                if s == 0 {
                    break;
                }
                s = (s - 1) & near;
            }
            let idx = g.index(
                first[0] + (u & 1),
                first[1] + (u >> 1 & 1),
                first[2] + (u >> 2 & 1),
            );
            self.volume[idx] += v;
        }
    }
}
