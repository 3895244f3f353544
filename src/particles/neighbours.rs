//! Neighbour search: an O(N) cell list giving every pair of centres closer than a cutoff, in a
//! deterministic order, and a Verlet skin that lets one list serve several steps.
//!
//! Particle-X searches collision partners within 2 r_p and IMF (magnetic) partners within
//! 6 r_p (EQUATIONS.md, Ch. 2.2.9); the engine keeps one list for each.
//!
//! # The list
//! A [`NeighbourList`] is a half list in compressed rows: for each array index i, the indices
//! `j > i` with `|x_j − x_i| < cutoff`, **sorted ascending**. This order depends only on the
//! positions and their array order — not on the cells — so the cell-list result is identical,
//! entry by entry, to the all-pairs result ([`pairs_all_pairs`]), which the tests check.
//!
//! # Cells
//! [`CellGrid`] bins the centres into boxes at least `h` wide over their bounding box
//! (counting sort, O(N)); all partners of i within `h` then lie in the 27 cells around i's.
//! The grid never has more than `2N + 64` cells: when the particles are spread far apart
//! (an isolated group drifting) the cells grow instead, which keeps memory O(N).
//!
//! # Verlet skin
//! A list built with cutoff `r_c + s` contains every pair closer than `r_c` as long as no
//! particle has moved more than `s/2` since the build ([`Verlet::needs_rebuild`]); kernels
//! then test the true cutoff `r_c` themselves.
//!
//! # Adaptive skin
//! A wider skin makes the lists longer (more pairs to test every step) and lets them serve
//! more steps; in a dense settled bed a list lasts tens of steps with `s = 0.1 d_p`, in the
//! thesis's expanded, fluidised bed (ε ≈ 0.65) only about four. With an [`AdaptiveSkin`] the
//! engine sizes each new list's skin from how long the last one lasted:
//! `s ← clamp(s · n_target / n_last, s_min, s_max)`, `n_last` the steps the last list served
//! before a bead moved `s/2`. The rule reads only positions and step counts, so the run stays
//! deterministic; the skin in force and the steps served are part of the engine's snapshot.

use crate::Vec3;

/// Centres binned into a regular grid of cells over their bounding box.
#[derive(Debug, Clone, Default)]
pub struct CellGrid {
    lo: Vec3,
    inv_w: Vec3,
    dims: [usize; 3],
    /// The width asked for at the last build (0 before the first), m.
    h: f64,
    /// Whether the particles are in cell order (`items` is the identity).
    sorted: bool,
    /// `start[c]..start[c+1]` indexes `items` for cell c.
    start: Vec<u32>,
    /// Particle indices ordered by cell (stable within a cell).
    items: Vec<u32>,
    cell_of: Vec<u32>,
}

impl CellGrid {
    /// Bins `x` (finite positions, m) into cells at least `h` wide (m, `h > 0`). Non-finite
    /// or non-positive `h` is replaced by the bounding-box size (one cell).
    pub fn build(x: &[Vec3], h: f64) -> Self {
        let mut g = CellGrid::default();
        g.rebuild(x, h);
        g
    }

    /// [`CellGrid::build`] reusing this grid's memory.
    pub fn rebuild(&mut self, x: &[Vec3], h: f64) {
        let n = x.len();
        self.h = h;
        let mut lo = Vec3::repeat(f64::INFINITY);
        let mut hi = Vec3::repeat(f64::NEG_INFINITY);
        for p in x {
            lo = lo.inf(p);
            hi = hi.sup(p);
        }
        if n == 0 {
            lo = Vec3::zeros();
            hi = Vec3::zeros();
        }
        let ext = hi - lo;
        let mut h = if h.is_finite() && h > 0.0 {
            h
        } else {
            ext.max().max(1.0)
        };
        let cap = (2 * n + 64) as f64;
        let mut dims = [1usize; 3];
        for _ in 0..64 {
            let mut total = 1.0f64;
            for a in 0..3 {
                let k = (ext[a] / h).floor();
                let k = if k.is_finite() { k.max(1.0) } else { 1.0 };
                dims[a] = k.min(1.0e6) as usize;
                total *= dims[a] as f64;
            }
            if total <= cap {
                break;
            }
            h *= (total / cap).cbrt() * 1.01;
        }
        let mut inv_w = Vec3::zeros();
        for a in 0..3 {
            inv_w[a] = if ext[a] > 0.0 {
                dims[a] as f64 / ext[a]
            } else {
                0.0
            };
        }
        self.lo = lo;
        self.inv_w = inv_w;
        self.dims = dims;
        let ncell = dims[0] * dims[1] * dims[2];
        self.start.clear();
        self.start.resize(ncell + 1, 0);
        self.cell_of.clear();
        let mut sorted = true;
        let mut last = 0;
        for p in x {
            let c = self.flat(self.coords(p));
            sorted &= c >= last;
            last = c;
            self.cell_of.push(c as u32);
            self.start[c + 1] += 1;
        }
        self.sorted = sorted;
        for c in 0..ncell {
            self.start[c + 1] += self.start[c];
        }
        self.items.clear();
        self.items.resize(n, 0);
        let mut fill: Vec<u32> = self.start[..ncell].to_vec();
        for (i, &c) in self.cell_of.iter().enumerate() {
            let slot = &mut fill[c as usize];
            self.items[*slot as usize] = i as u32;
            *slot += 1;
        }
    }

    fn coords(&self, p: &Vec3) -> [usize; 3] {
        let mut c = [0usize; 3];
        for (a, ca) in c.iter_mut().enumerate() {
            let k = ((p[a] - self.lo[a]) * self.inv_w[a]).floor();
            *ca = if k > 0.0 {
                (k as usize).min(self.dims[a] - 1)
            } else {
                0
            };
        }
        c
    }

    fn flat(&self, c: [usize; 3]) -> usize {
        (c[2] * self.dims[1] + c[1]) * self.dims[0] + c[0]
    }

    /// Number of cells in each direction.
    pub fn dims(&self) -> [usize; 3] {
        self.dims
    }

    /// The particle indices ordered by cell (x fastest, then y, then z; stable within a
    /// cell): the permutation that sorts particles for memory locality.
    pub fn order(&self) -> &[u32] {
        &self.items
    }

    /// Whether the particles were already in cell order at the last build (then
    /// [`CellGrid::order`] is the identity and [`pairs_cell_list`] takes its sorted path).
    pub fn is_sorted(&self) -> bool {
        self.sorted
    }

    /// The rows of cells around the cell of particle `i` that come after it in cell order,
    /// `s[a]` cells out along each axis, as ranges of particle indices — valid only when the
    /// particles are in cell order. Each range is one row of cells along x (consecutive cells,
    /// so consecutive particles); the ranges ascend and do not overlap, the first starts at
    /// `i + 1`.
    fn for_each_forward_row(&self, i: usize, s: [usize; 3], mut f: impl FnMut(usize, usize)) {
        let c = self.cell_of[i] as usize;
        let [dx, dy, dz] = self.dims;
        let (cx, cy, cz) = (c % dx, (c / dx) % dy, c / (dx * dy));
        let (x0, x1) = (cx.saturating_sub(s[0]), (cx + s[0]).min(dx - 1));
        let end = |y: usize, z: usize| self.start[self.flat([x1, y, z]) + 1] as usize;
        let begin = |y: usize, z: usize| self.start[self.flat([x0, y, z])] as usize;
        // The own row from i + 1: the rest of i's cell and the cells after it.
        f(i + 1, end(cy, cz));
        for y in cy + 1..=(cy + s[1]).min(dy - 1) {
            f(begin(y, cz), end(y, cz));
        }
        for z in cz + 1..=(cz + s[2]).min(dz - 1) {
            for y in cy.saturating_sub(s[1])..=(cy + s[1]).min(dy - 1) {
                f(begin(y, z), end(y, z));
            }
        }
    }

    /// The particles in the 27 cells around (and including) the cell of particle `i`.
    fn for_each_near(&self, i: usize, mut f: impl FnMut(u32)) {
        let c = self.cell_of[i] as usize;
        let cx = c % self.dims[0];
        let cy = (c / self.dims[0]) % self.dims[1];
        let cz = c / (self.dims[0] * self.dims[1]);
        let range = |k: usize, d: usize| k.saturating_sub(1)..=(k + 1).min(d - 1);
        for z in range(cz, self.dims[2]) {
            for y in range(cy, self.dims[1]) {
                for x in range(cx, self.dims[0]) {
                    let f0 = self.flat([x, y, z]);
                    for &j in &self.items[self.start[f0] as usize..self.start[f0 + 1] as usize] {
                        f(j);
                    }
                }
            }
        }
    }
}

/// A half neighbour list in compressed rows: for each index i the indices `j > i` with
/// `|x_j − x_i| < cutoff`, ascending (see the module doc). Built only by
/// [`pairs_cell_list`] and [`pairs_all_pairs`], so every partner index is below
/// [`NeighbourList::particle_count`]; kernels check that count against their arrays.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NeighbourList {
    /// `start[i]..start[i+1]` indexes `j` for particle i; length N + 1.
    pub(crate) start: Vec<u32>,
    /// Partner indices, each `< N`.
    pub(crate) j: Vec<u32>,
}

impl NeighbourList {
    /// Number of pairs.
    pub fn len(&self) -> usize {
        self.j.len()
    }
    /// Checks the compressed rows for `n` particles (a list read from a checkpoint): either
    /// empty, or `n + 1` non-decreasing row starts from 0 to the number of partners, every
    /// partner below `n`. Returns what is wrong.
    pub(crate) fn check(&self, n: usize) -> Result<(), String> {
        if self.start.is_empty() {
            return if self.j.is_empty() {
                Ok(())
            } else {
                Err("partners without rows".into())
            };
        }
        if self.start.len() != n + 1 {
            return Err(format!("{} rows for {n} particles", self.start.len() - 1));
        }
        if self.start[0] != 0
            || self.start.windows(2).any(|w| w[0] > w[1])
            || self.start[n] as usize != self.j.len()
        {
            return Err("row starts out of order".into());
        }
        if let Some(j) = self.j.iter().find(|&&j| j as usize >= n) {
            return Err(format!("partner {j} of {n} particles"));
        }
        Ok(())
    }
    /// Number of particles N the list was built for (0 for an empty default list).
    pub fn particle_count(&self) -> usize {
        self.start.len().saturating_sub(1)
    }
    /// Whether the list has no pairs.
    pub fn is_empty(&self) -> bool {
        self.j.is_empty()
    }
    /// Partners `j > i` of particle `i` (empty for an index out of range).
    pub fn partners(&self, i: usize) -> &[u32] {
        match (self.start.get(i), self.start.get(i + 1)) {
            (Some(&a), Some(&b)) => &self.j[a as usize..b as usize],
            _ => &[],
        }
    }
    /// All pairs `(i, j)`, `i < j`, in list order.
    pub fn pairs(&self) -> Vec<(u32, u32)> {
        let mut out = Vec::with_capacity(self.j.len());
        for i in 0..self.start.len().saturating_sub(1) {
            for &j in self.partners(i) {
                out.push((i as u32, j));
            }
        }
        out
    }
}

/// Every pair closer than `cutoff` (m) by the cell list, O(N) for a bounded density:
/// fills `out` (its memory is reused) and bins with `grid`.
///
/// Pair criterion: `|x_j − x_i|² < cutoff²` (strict, so touching spheres of the contact list,
/// `|x_j − x_i| = 2 r_p`, are not partners: their overlap of Eq. 2.2-26 is zero). Positions must
/// be finite (the engine checks them every step). A non-finite or non-positive cutoff gives no
/// pairs.
///
/// Two paths give the same list:
/// - **sorted**: when the particles are in the cell order of the grid (as the engine leaves
///   them after re-sorting), the cells after i's cell in that order hold exactly the indices
///   above i's cell, so only those are searched (half the stencil), row of cells by row of
///   cells: each row is one range of consecutive indices, and the ranges ascend, so the
///   partners come out sorted. The grid `grid` was last built with is reused when it is no
///   wider than `cutoff` (the engine builds the contact list, then the longer magnetic list,
///   on the cells it sorted by), with `⌊cutoff/w_a⌋ + 1` cells along each axis a (w_a the cell
///   width; one cell more than the distance needs when `cutoff/w_a` is a whole number, against
///   round-off in the binning);
/// - **unsorted**: cells at least `cutoff` wide, the 27 around i's searched, each row sorted.
///
/// ```
/// use magbed::Vec3;
/// use magbed::particles::{CellGrid, NeighbourList, pairs_all_pairs, pairs_cell_list};
/// let x: Vec<Vec3> = (0..10).map(|k| Vec3::new(k as f64, 0.0, 0.0)).collect();
/// let mut list = NeighbourList::default();
/// pairs_cell_list(&x, 1.5, &mut CellGrid::default(), &mut list);
/// assert_eq!(list.len(), 9); // nearest neighbours on a line
/// assert_eq!(list, pairs_all_pairs(&x, 1.5));
/// ```
pub fn pairs_cell_list(x: &[Vec3], cutoff: f64, grid: &mut CellGrid, out: &mut NeighbourList) {
    let n = x.len();
    out.start.clear();
    out.j.clear();
    out.start.push(0);
    if !(cutoff.is_finite() && cutoff > 0.0) {
        out.start.resize(n + 1, 0);
        return;
    }
    let c2 = cutoff * cutoff;
    // A finer grid from the last build first (the particles may be sorted by it).
    let reuse = grid.h > 0.0 && grid.h < cutoff && grid.cell_of.len() == n;
    grid.rebuild(x, if reuse { grid.h } else { cutoff });
    if reuse && !grid.sorted {
        grid.rebuild(x, cutoff);
    }
    if grid.sorted {
        let mut s = [1usize; 3];
        for (a, sa) in s.iter_mut().enumerate() {
            let k = (cutoff * grid.inv_w[a]).floor();
            // A flat axis (inv_w 0) has one cell; cap the stencil at the grid.
            *sa = if k.is_finite() && k >= 0.0 {
                (k as usize).saturating_add(1).min(grid.dims[a])
            } else {
                grid.dims[a]
            };
        }
        for (i, &xi) in x.iter().enumerate() {
            grid.for_each_forward_row(i, s, |a, b| {
                // Every candidate gets a slot; the count advances only for a partner (no
                // branch on the distance).
                let base = out.j.len();
                out.j.resize(base + (b - a), 0);
                let slots = &mut out.j[base..];
                let mut len = 0;
                for (k, xj) in x[a..b].iter().enumerate() {
                    slots[len] = (a + k) as u32;
                    len += ((xj - xi).norm_squared() < c2) as usize;
                }
                out.j.truncate(base + len);
            });
            out.start.push(out.j.len() as u32);
        }
        return;
    }
    for (i, xi) in x.iter().enumerate() {
        let first = out.j.len();
        grid.for_each_near(i, |j| {
            if j as usize > i && (x[j as usize] - xi).norm_squared() < c2 {
                out.j.push(j);
            }
        });
        out.j[first..].sort_unstable();
        out.start.push(out.j.len() as u32);
    }
}

/// Every pair closer than `cutoff` by checking all N(N−1)/2 pairs — the O(N²) reference the
/// cell list is tested against. Same criterion and order as [`pairs_cell_list`].
pub fn pairs_all_pairs(x: &[Vec3], cutoff: f64) -> NeighbourList {
    let mut out = NeighbourList {
        start: vec![0],
        j: Vec::new(),
    };
    let ok = cutoff.is_finite() && cutoff > 0.0;
    let c2 = cutoff * cutoff;
    for (i, xi) in x.iter().enumerate() {
        if ok {
            for (j, xj) in x.iter().enumerate().skip(i + 1) {
                if (xj - xi).norm_squared() < c2 {
                    out.j.push(j as u32);
                }
            }
        }
        out.start.push(out.j.len() as u32);
    }
    out
}

/// How the skin of each new list is chosen from the life of the last one (module doc,
/// *Adaptive skin*): `s ← clamp(s · n_target / n_last, s_min, s_max)`.
///
/// `s_min` is the engine's configured skin (the skin of the first build); this holds the
/// other two. The defaults ([`AdaptiveSkin::thesis`]) were measured on the thesis's sample
/// run (48 750 beads, field on): in its expanded bed at t = 5 s a fixed skin of 0.1 d_p
/// rebuilt every 4.2 steps, 0.4–0.5 d_p every 16–19 steps and ran ≈ 15 % faster, and 0.7 or
/// 1.0 d_p ran slower again (the magnetic list, cutoff `6 r_p + s`, grows as its cube).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct AdaptiveSkin {
    /// Largest skin, m (≥ the engine's skin, finite).
    pub max: f64,
    /// Steps a list should serve (≥ 1).
    pub target_steps: u32,
}

impl AdaptiveSkin {
    /// The engine's default for beads of diameter `d_p` (m): at most `0.5 d_p`, 16 steps.
    pub fn thesis(d_p: f64) -> Self {
        AdaptiveSkin {
            max: 0.5 * d_p,
            target_steps: 16,
        }
    }

    /// The skin of the next list, m: `clamp(s · n_target / n_last, s_min, max)` for a list
    /// of skin `s` (m) that served `n_last` steps (taken as ≥ 1) before a bead moved `s/2`,
    /// `s_min` the smallest skin (m, ≤ max); a skin of 0 gives `s_min`.
    pub fn next(&self, s: f64, n_last: u32, s_min: f64) -> f64 {
        let scaled = s * f64::from(self.target_steps) / f64::from(n_last.max(1));
        scaled.clamp(s_min, self.max)
    }
}

/// The bookkeeping of a Verlet skin: the positions at the last build, the skin `s` (m) the
/// lists were built with, and the steps they have served since.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Verlet {
    /// Skin s, m (≥ 0; 0 rebuilds whenever anything moved).
    pub skin: f64,
    x_ref: Vec<Vec3>,
    /// Steps taken with the present lists.
    served: u32,
}

impl Verlet {
    /// A skin of `skin` metres (negative or non-finite values are taken as 0).
    pub fn new(skin: f64) -> Self {
        Verlet {
            skin: if skin.is_finite() { skin.max(0.0) } else { 0.0 },
            x_ref: Vec::new(),
            served: 0,
        }
    }

    /// Steps taken with the present lists (since the last [`Verlet::built`]).
    pub fn served(&self) -> u32 {
        self.served
    }

    /// Counts one step taken with the present lists.
    pub fn serve(&mut self) {
        self.served = self.served.saturating_add(1);
    }

    /// Whether the recorded positions are for `n` particles (or none were recorded).
    pub(crate) fn reference_len_ok(&self, n: usize) -> bool {
        self.x_ref.is_empty() || self.x_ref.len() == n
    }

    /// Records `x` as the positions of a fresh build.
    pub fn built(&mut self, x: &[Vec3]) {
        self.x_ref.clear();
        self.x_ref.extend_from_slice(x);
        self.served = 0;
    }

    /// Whether a list built at the recorded positions may miss a pair now: true when the
    /// particle count differs from the recorded one or some particle moved more than `s/2`
    /// (for `s = 0`: moved at all; a non-finite position also counts as moved).
    pub fn needs_rebuild(&self, x: &[Vec3]) -> bool {
        if self.x_ref.len() != x.len() {
            return true;
        }
        let lim = 0.25 * self.skin * self.skin;
        x.iter().zip(&self.x_ref).any(|(a, b)| {
            let d2 = (a - b).norm_squared();
            d2.is_nan() || d2 > lim
        })
    }
}
