//! The radial distribution map of App. E: around each particle, the neighbours counted in
//! sectors of uniform Δr and Δθ of a spherical system whose polar axis is the field
//! direction (all φ), averaged over particles and frames.
//!
//! Two readings of the map are offered: the raw mean count per particle and sector
//! ([`RadialMap::mean_counts`]), which is what App. E describes, and the count normalised by
//! the sector's volume `V = (2π/3)(r₂³ − r₁³)(cos θ₁ − cos θ₂)` and the number density
//! ([`RadialMap::density`]), which is 1 everywhere for randomly placed particles. App. E says
//! a random bed gives a *uniform* map; that holds for the normalised map only, since sectors
//! of equal Δr and Δθ differ in volume (∝ r² sin θ) — docs/DEVIATIONS.md R-8.
//!
//! Chains along the field put neighbours at θ = 0 and π at multiples of the diameter, the
//! "signature at multiples of the particle radius" of Fig. E.2.

use std::f64::consts::PI;

use crate::Vec3;
use crate::error::{ModelError, Result, finite_vec, positive};

/// An accumulating radial distribution map (App. E).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RadialMap {
    /// Search distance r_max, m.
    pub r_max: f64,
    /// Number of radial sectors (Δr = r_max / n_r).
    pub n_r: usize,
    /// Number of polar sectors over 0 ≤ θ ≤ π (Δθ = π / n_theta).
    pub n_theta: usize,
    /// Neighbour counts, index `ir * n_theta + itheta`.
    pub counts: Vec<u64>,
    /// Particle-centres accumulated (particles × frames).
    pub centres: u64,
    /// Sum over frames of the number density of the counted region, 1/m³ (for [`Self::density`]).
    density_sum: f64,
    frames: u64,
}

impl RadialMap {
    /// An empty map with `n_r × n_theta` sectors out to `r_max` (m, > 0).
    pub fn new(r_max: f64, n_r: usize, n_theta: usize) -> Result<Self> {
        const MODEL: &str = "App. E radial distribution map";
        positive(MODEL, "r_max", r_max)?;
        if n_r == 0 || n_theta == 0 {
            return Err(ModelError::OutOfRange {
                model: MODEL,
                quantity: "sectors",
                value: 0.0,
                allowed: "at least one radial and one polar sector",
            });
        }
        Ok(RadialMap {
            r_max,
            n_r,
            n_theta,
            counts: vec![0; n_r * n_theta],
            centres: 0,
            density_sum: 0.0,
            frames: 0,
        })
    }

    /// Adds one frame: every particle whose centre lies at least `r_max` inside the box
    /// `[lo, hi]` is a centre (so its whole search sphere is inside the box and the map has no
    /// wall bias); every particle counts as a neighbour. `axis` is the field direction.
    ///
    /// * `positions` — particle centres, m
    /// * `axis` — polar axis (any non-zero vector; normalised here)
    /// * `lo`, `hi` — the box the particles fill, m (the number density is `N / volume`)
    ///
    /// A neighbour at distance r and polar angle θ counts in sector `⌊r/Δr⌋`, `⌊θ/Δθ⌋`, the
    /// polar one found from cos θ against the sector edges' cosines (no arccosine).
    ///
    /// O(N k), k the neighbours within r_max: the particles are binned in cells of side
    /// ≥ r_max/2 (wider where that would give more than 2N + 64 cells, so that memory and time
    /// follow the particles, not the box's volume in r_max³), each cell is paired with itself
    /// and the 62 cells after it within two cells
    /// (half of the 5 × 5 × 5 around it), and each pair is evaluated once for both of its
    /// ends. The counts are integers, so any order of the pairs gives the same map
    /// (`tests/radial_distribution.rs` checks it against a direct count of every ordered
    /// pair).
    pub fn add_frame(&mut self, positions: &[Vec3], axis: Vec3, lo: Vec3, hi: Vec3) -> Result<()> {
        const MODEL: &str = "App. E radial distribution map";
        finite_vec(MODEL, "axis", axis)?;
        let norm = axis.norm();
        positive(MODEL, "|axis|", norm)?;
        let e = axis / norm;
        let extent = hi - lo;
        for k in 0..3 {
            positive(MODEL, "box size", extent[k])?;
        }
        for p in positions {
            finite_vec(MODEL, "position", *p)?;
        }
        // Cells of side ≥ r_max/2 over the box (particles outside it in the edge cells): the
        // neighbours of a centre lie in its own cell and the cells up to two away. Wider
        // cells are as exact (more candidates, each checked by its distance), so the side
        // grows where r_max/2 would give more than 2N + 64 cells: beads much smaller than the
        // box would otherwise cost memory and time by the box's volume, not by the beads.
        let (r_max, r2_max) = (self.r_max, self.r_max * self.r_max);
        let cap = (2 * positions.len() + 64) as f64;
        let side = (0.5 * r_max).max((extent[0] * extent[1] * extent[2] / cap).cbrt());
        let dims: [usize; 3] =
            std::array::from_fn(|k| ((extent[k] / side).floor() as usize).clamp(1, 1 << 10));
        let cell_of = |p: &Vec3| -> [usize; 3] {
            std::array::from_fn(|k| {
                let s = (p[k] - lo[k]) / extent[k] * dims[k] as f64;
                if s >= 0.0 {
                    (s as usize).min(dims[k] - 1)
                } else {
                    0
                }
            })
        };
        let flat = |c: [usize; 3]| (c[2] * dims[1] + c[1]) * dims[0] + c[0];
        let n_cells = dims[0] * dims[1] * dims[2];
        // Counting sort of the particle indices by cell (ascending within a cell).
        let mut start = vec![0usize; n_cells + 1];
        for p in positions {
            start[flat(cell_of(p)) + 1] += 1;
        }
        for c in 0..n_cells {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut items = vec![0usize; positions.len()];
        for (k, p) in positions.iter().enumerate() {
            let c = flat(cell_of(p));
            items[fill[c]] = k;
            fill[c] += 1;
        }
        let dr = r_max / self.n_r as f64;
        let dtheta = PI / self.n_theta as f64;
        // Polar sector of cos θ: θ ≥ k Δθ ⇔ cos θ ≤ cos(k Δθ), so the sector is the number of
        // inner edges k = 1 … n_θ − 1 whose cosine is ≥ cos θ (no arccosine per pair; counted
        // over all edges, without a branch: a bisection's branches mispredict).
        let edges: Vec<f64> = (1..self.n_theta)
            .map(|k| (k as f64 * dtheta).cos())
            .collect();
        let inside = |p: &Vec3| (0..3).all(|k| p[k] - lo[k] >= r_max && hi[k] - p[k] >= r_max);
        // The positions copied in cell order, so that each cell's particles are contiguous and
        // the pair loops below read memory in sequence instead of through `items` (the
        // counts are integers, so the order of the pairs does not change the map).
        let sorted: Vec<Vec3> = items.iter().map(|&k| positions[k]).collect();
        let is_centre: Vec<bool> = sorted.iter().map(inside).collect();
        self.centres += is_centre.iter().filter(|&&c| c).count() as u64;
        // Each pair once (`Frame::pair` counts both ends): within a cell the later particle of
        // the two, between cells the cell later in (z, y, x) order (the 62 offsets of
        // [−2, 2]³ after (0, 0, 0)).
        let mut frame = Frame {
            positions: &sorted,
            is_centre: &is_centre,
            edges: &edges,
            axis: e,
            dr,
            r2_max,
            n_r: self.n_r,
            n_theta: self.n_theta,
            counts: &mut self.counts,
        };
        let forward: Vec<[isize; 3]> = (-2..=2)
            .flat_map(|z| (-2..=2).flat_map(move |y| (-2..=2).map(move |x| [x, y, z])))
            .filter(|&[x, y, z]| (z, y, x) > (0, 0, 0))
            .collect();
        for cz in 0..dims[2] {
            for cy in 0..dims[1] {
                for cx in 0..dims[0] {
                    let c = [cx, cy, cz];
                    let own = start[flat(c)]..start[flat(c) + 1];
                    for i in own.clone() {
                        for j in i + 1..own.end {
                            frame.pair(i, j);
                        }
                    }
                    for off in &forward {
                        let at =
                            |k: usize| c[k].checked_add_signed(off[k]).filter(|&v| v < dims[k]);
                        let (Some(x), Some(y), Some(z)) = (at(0), at(1), at(2)) else {
                            continue;
                        };
                        let nb = [x, y, z];
                        let other = start[flat(nb)]..start[flat(nb) + 1];
                        for i in own.clone() {
                            for j in other.clone() {
                                frame.pair(i, j);
                            }
                        }
                    }
                }
            }
        }
        self.density_sum += positions.len() as f64 / (extent.x * extent.y * extent.z);
        self.frames += 1;
        Ok(())
    }

    /// Volume of sector (ir, itheta), m³: `(2π/3)(r₂³ − r₁³)(cos θ₁ − cos θ₂)`.
    pub fn sector_volume(&self, ir: usize, itheta: usize) -> f64 {
        let dr = self.r_max / self.n_r as f64;
        let dt = PI / self.n_theta as f64;
        let (r1, r2) = (ir as f64 * dr, (ir + 1) as f64 * dr);
        let (t1, t2) = (itheta as f64 * dt, (itheta + 1) as f64 * dt);
        2.0 * PI / 3.0 * (r2.powi(3) - r1.powi(3)) * (t1.cos() - t2.cos())
    }

    /// Mean neighbour count per centre in each sector (App. E's map), `ir * n_theta + itheta`.
    pub fn mean_counts(&self) -> Vec<f64> {
        let c = self.centres.max(1) as f64;
        self.counts.iter().map(|&n| n as f64 / c).collect()
    }

    /// The map normalised by sector volume and mean number density: 1 for randomly placed
    /// particles, > 1 where neighbours are more likely than at random.
    pub fn density(&self) -> Vec<f64> {
        let n = self.density_sum / self.frames.max(1) as f64;
        let c = self.centres.max(1) as f64;
        (0..self.n_r)
            .flat_map(|ir| (0..self.n_theta).map(move |it| (ir, it)))
            .map(|(ir, it)| {
                self.counts[ir * self.n_theta + it] as f64 / (c * n * self.sector_volume(ir, it))
            })
            .collect()
    }
}

impl RadialMap {
    /// Frames accumulated.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Adds the frames of `other`, a map of the same sectors (the same `r_max`, `n_r`,
    /// `n_theta`), as if they had been added to this one: the counts and centres summed, the
    /// frames' number densities carried over.
    pub fn merge(&mut self, other: &RadialMap) -> Result<()> {
        if other.r_max != self.r_max || other.n_r != self.n_r || other.n_theta != self.n_theta {
            return Err(ModelError::OutOfRange {
                model: "App. E radial distribution map",
                quantity: "sectors",
                value: other.r_max,
                allowed: "a map of the same r_max and sectors",
            });
        }
        for (a, b) in self.counts.iter_mut().zip(&other.counts) {
            *a += b;
        }
        self.centres += other.centres;
        self.density_sum += other.density_sum;
        self.frames += other.frames;
        Ok(())
    }

    /// The normalised density ([`Self::density`]) of a region of the map: the sectors whose
    /// mid-radius lies in `r` (m) and whose mid-angle lies in one of `theta` (radians from
    /// the axis), as one region — its neighbours over the neighbours a random bed would put
    /// in its volume, i.e. the sectors' densities averaged with their volumes as weights.
    /// `None` if no sector lies in it or the map has no centres.
    pub fn region_density(
        &self,
        r: std::ops::Range<f64>,
        theta: &[std::ops::Range<f64>],
    ) -> Option<f64> {
        if self.centres == 0 || self.frames == 0 {
            return None;
        }
        let dr = self.r_max / self.n_r as f64;
        let dt = PI / self.n_theta as f64;
        let (mut count, mut volume) = (0u64, 0.0);
        for ir in 0..self.n_r {
            if !r.contains(&((ir as f64 + 0.5) * dr)) {
                continue;
            }
            for it in 0..self.n_theta {
                let mid = (it as f64 + 0.5) * dt;
                if theta.iter().any(|t| t.contains(&mid)) {
                    count += self.counts[ir * self.n_theta + it];
                    volume += self.sector_volume(ir, it);
                }
            }
        }
        if volume == 0.0 {
            return None;
        }
        let n = self.density_sum / self.frames as f64;
        Some(count as f64 / (self.centres as f64 * n * volume))
    }

    /// The chain signature of a bed of beads of radius `r_p` (m): in the contact shell
    /// 1.75 r_p ≤ r < 2.5 r_p, the normalised density within 30° of the axis at either end
    /// (θ < 30° or θ > 150°) over the density within 60°–120° of it ([`Self::region_density`]
    /// of each). Beads chained along the axis give well above 1, beads side by side across it
    /// below 1, an isotropic bed 1. `None` if the map has no centres, does not reach the
    /// shell, or finds no neighbour across the axis.
    pub fn chain_signature(&self, r_p: f64) -> Option<f64> {
        let (along, across) = self.chain_densities(r_p)?;
        (across > 0.0).then(|| along / across)
    }

    /// The two densities of [`Self::chain_signature`]: (along the axis, across it).
    pub fn chain_densities(&self, r_p: f64) -> Option<(f64, f64)> {
        if r_p.is_nan() || r_p <= 0.0 || self.r_max < 2.5 * r_p * (1.0 - 1e-12) {
            return None;
        }
        let shell = 1.75 * r_p..2.5 * r_p;
        let deg = |a: f64, b: f64| a.to_radians()..b.to_radians();
        let along = self.region_density(shell.clone(), &[deg(0.0, 30.0), deg(150.0, 180.0)])?;
        let across = self.region_density(shell, &[deg(60.0, 120.0)])?;
        Some((along, across))
    }
}

/// One frame of [`RadialMap::add_frame`]: what counting a pair needs.
struct Frame<'a> {
    positions: &'a [Vec3],
    is_centre: &'a [bool],
    /// The cosines of the inner polar edges, descending.
    edges: &'a [f64],
    /// The unit polar axis.
    axis: Vec3,
    dr: f64,
    r2_max: f64,
    n_r: usize,
    n_theta: usize,
    counts: &'a mut [u64],
}

impl Frame<'_> {
    /// The polar sector of cos θ: the number of inner edges whose cosine is ≥ cos θ (counted
    /// over all edges, without a branch: a bisection's branches mispredict).
    #[inline(always)]
    fn polar(&self, cos_t: f64) -> usize {
        self.edges.iter().filter(|&&c| cos_t <= c).count()
    }

    /// Counts the pair (i, j) at each end that is a centre, if closer than r_max and not
    /// coincident. Seen from i it is d = x_j − x_i, from j exactly −d: the same r and the
    /// opposite cos θ, so the order of i and j does not matter.
    #[inline(always)]
    fn pair(&mut self, i: usize, j: usize) {
        let (ci, cj) = (self.is_centre[i], self.is_centre[j]);
        if !(ci || cj) {
            return;
        }
        let d = self.positions[j] - self.positions[i];
        let r2 = d.norm_squared();
        if r2 == 0.0 || r2 >= self.r2_max {
            return;
        }
        let r = r2.sqrt();
        let cos_t = (d.dot(&self.axis) / r).clamp(-1.0, 1.0);
        let ir = ((r / self.dr) as usize).min(self.n_r - 1);
        if ci {
            self.counts[ir * self.n_theta + self.polar(cos_t)] += 1;
        }
        if cj {
            self.counts[ir * self.n_theta + self.polar(-cos_t)] += 1;
        }
    }
}
