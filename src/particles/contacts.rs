//! Soft-sphere contacts over the bed (Ch. 2.2.7, Eqs. 2.2-22 .. 2.2-33 with K-6 and K-7):
//! particle-particle contacts from a neighbour list, each with its tangential history keyed
//! by the two particles' permanent ids, and the six walls of the column, each with its own
//! history per particle.
//!
//! The force law is [`soft_sphere_force`], the kernel [`crate::collision::try_pair_contact`]
//! and [`crate::collision::try_wall_contact`] also use, called here without their per-call
//! input validation (the engine validates the law and checks every particle's state once per
//! step instead); `tests/contact_history.rs` checks that the engine and the closed-form
//! contacts agree on random contacts.
//!
//! # History bookkeeping
//! - A pair's history δ_t (Eq. 2.2-33) is stored next to the pair in the list, oriented as
//!   seen from the pair's first member (the lower array index, as in
//!   [`crate::collision::try_pair_contact`]'s particle i).
//! - When the list is rebuilt (and the particles possibly re-sorted) the histories are carried
//!   over by the ids: `ContactList::export` keys each non-zero history by `(min id, max id)`,
//!   oriented from the lower id, and `ContactList::import` finds it again for the new list
//!   (negating it when the new first member is the higher id, since V and hence δ_t change sign
//!   when i and j swap, Eq. 2.2-27, 2.2-30).
//! - A history is dropped (set to zero) in the first step the pair no longer overlaps, as
//!   [`crate::collision::try_pair_contact`] does, and is not exported once zero.

use super::neighbours::{CellGrid, NeighbourList, pairs_cell_list};
use super::{ParticleError, Result};
use crate::Vec3;
use crate::collision::{ContactLaw, soft_sphere_force, stick_eval};
use crate::error::ModelError;
use crate::kernels::Isa;
use crate::real::{add3, cross3, scale3};

/// Particle-particle and particle-wall contact counts of one step.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ContactCounts {
    /// Overlapping particle-particle pairs.
    pub particle_particle: usize,
    /// Overlapping particle-wall contacts.
    pub particle_wall: usize,
    /// Of these, contacts that slid (Eq. 2.2-31 used).
    pub sliding: usize,
}

/// The particle-particle contact list: a neighbour list with cutoff `2 r_p + skin` and one
/// tangential history per pair (see the module doc).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactList {
    pub(crate) list: NeighbourList,
    pub(crate) delta_t: Vec<Vec3>,
}

/// A history carried across a rebuild: canonical key `(min id) << 32 | (max id)` and δ_t as
/// seen from the lower id, m.
pub type HistoryRecord = (u64, Vec3);

/// The canonical key of the pair of ids `(a, b)` and whether δ_t as seen from `a` must be
/// negated to be seen from the lower id.
pub(crate) fn history_key(a: u32, b: u32) -> (u64, bool) {
    if a < b {
        (((a as u64) << 32) | b as u64, false)
    } else {
        (((b as u64) << 32) | a as u64, true)
    }
}

impl ContactList {
    /// Checks the list and its histories for `n` particles (one read from a checkpoint).
    pub(crate) fn check(&self, n: usize) -> std::result::Result<(), String> {
        self.list.check(n)?;
        if self.delta_t.len() != self.list.j.len() {
            return Err(format!(
                "{} histories for {} pairs",
                self.delta_t.len(),
                self.list.j.len()
            ));
        }
        Ok(())
    }

    /// The neighbour list the contacts are evaluated over.
    pub fn list(&self) -> &NeighbourList {
        &self.list
    }

    /// The non-zero histories keyed by ids (sorted by key), to survive a rebuild or re-sort.
    pub(crate) fn export(&self, ids: &[u32]) -> Vec<HistoryRecord> {
        let mut out = Vec::new();
        for i in 0..self.list.start.len().saturating_sub(1) {
            let (a, b) = (self.list.start[i] as usize, self.list.start[i + 1] as usize);
            for k in a..b {
                let d = self.delta_t[k];
                if d != Vec3::zeros() {
                    let j = self.list.j[k] as usize;
                    let (key, flip) = history_key(ids[i], ids[j]);
                    out.push((key, if flip { -d } else { d }));
                }
            }
        }
        out.sort_unstable_by_key(|r| r.0);
        out
    }

    /// Rebuilds the list for positions `x` (m) with cutoff `cutoff` (m) and restores the
    /// histories `records` (from [`ContactList::export`]) by the ids `ids` of the new order.
    /// Records of pairs not in the new list are dropped.
    pub(crate) fn rebuild(
        &mut self,
        x: &[Vec3],
        ids: &[u32],
        cutoff: f64,
        grid: &mut CellGrid,
        records: &[HistoryRecord],
    ) {
        pairs_cell_list(x, cutoff, grid, &mut self.list);
        self.import(ids, records);
    }

    /// Restores `records` into the current list (all other histories zero).
    pub(crate) fn import(&mut self, ids: &[u32], records: &[HistoryRecord]) {
        self.delta_t.clear();
        self.delta_t.resize(self.list.j.len(), Vec3::zeros());
        if records.is_empty() {
            return;
        }
        for i in 0..self.list.start.len().saturating_sub(1) {
            let (a, b) = (self.list.start[i] as usize, self.list.start[i + 1] as usize);
            for k in a..b {
                let j = self.list.j[k] as usize;
                let (key, flip) = history_key(ids[i], ids[j]);
                if let Ok(p) = records.binary_search_by_key(&key, |r| r.0) {
                    let d = records[p].1;
                    self.delta_t[k] = if flip { -d } else { d };
                }
            }
        }
    }

    /// The history of the pair of ids `(a, b)` as seen from `a` (m), if the pair is in the
    /// list. O(N) search over the ids.
    pub fn history(&self, ids: &[u32], a: u32, b: u32) -> Option<Vec3> {
        let ia = ids.iter().position(|&k| k == a)?;
        let ib = ids.iter().position(|&k| k == b)?;
        let (i, j, sign) = if ia < ib {
            (ia, ib, 1.0)
        } else {
            (ib, ia, -1.0)
        };
        let (s, e) = (
            *self.list.start.get(i)? as usize,
            *self.list.start.get(i + 1)? as usize,
        );
        let k = self.list.j[s..e].binary_search(&(j as u32)).ok()?;
        Some(sign * self.delta_t[s + k])
    }

    /// A contact list over `list` with the histories `delta_t` (m, one per listed pair, as
    /// seen from the pair's first member), e.g. to evaluate [`ContactList::apply_isa`] on
    /// chosen contacts. A length mismatch is [`ModelError::Undefined`].
    pub fn new(list: NeighbourList, delta_t: Vec<Vec3>) -> std::result::Result<Self, ModelError> {
        let out = ContactList { list, delta_t };
        out.check(out.list.particle_count())
            .map_err(|reason| ModelError::Undefined {
                model: "contact list",
                reason,
            })?;
        Ok(out)
    }

    /// The listed pairs `(i, j)` (array indices, `i < j`) whose centres at `x` (m) overlap,
    /// `|x_j − x_i|² < (2r)²` for spheres of radius `r` (m) — the test of
    /// [`ContactList::apply_isa`], evaluated the same way — with their histories δ_t as seen
    /// from `i` (m), in list order (`i`, then `j`, ascending). `x` must be the list's
    /// particles (otherwise the result is empty).
    pub fn overlapping(&self, x: &[Vec3], r: f64) -> Vec<(usize, usize, Vec3)> {
        let mut out = Vec::new();
        if x.len() != self.list.particle_count() {
            return out;
        }
        let d2max = 4.0 * r * r;
        for (i, xi) in x.iter().enumerate() {
            let (s, e) = (self.list.start[i] as usize, self.list.start[i + 1] as usize);
            for p in s..e {
                let j = self.list.j[p] as usize;
                if (x[j] - xi).norm_squared() < d2max {
                    out.push((i, j, self.delta_t[p]));
                }
            }
        }
        out
    }

    /// The tangential histories δ_t (m), one per listed pair in list order.
    pub fn histories(&self) -> &[Vec3] {
        &self.delta_t
    }

    /// Adds the particle-particle contact forces and torques (Eqs. 2.2-22 .. 2.2-33) of
    /// `beads` to `sums` (N, N·m) with the law, radius r (m) and step Δt (s) of `step`,
    /// advancing every pair's history by Δt and dropping it when the pair does not overlap. Returns the number
    /// of overlapping pairs and of sliding ones. Two coincident centres (normal undefined)
    /// give [`ModelError::Undefined`] naming the two ids. Uses the widest compiled version,
    /// [`Isa::best`] (see [`ContactList::apply_isa`]).
    pub(crate) fn apply(
        &mut self,
        step: &ContactStep,
        beads: &ContactBeads,
        sums: ForceSums,
    ) -> Result<(usize, usize)> {
        self.apply_isa(Some(Isa::best()), step, beads, sums)
    }

    /// The contacts of the engine's `ContactList::apply` (the same arguments) evaluated pair
    /// by pair with [`soft_sphere_force`] (`isa = None`, the reference) or in blocks compiled
    /// for `isa` (an unsupported one falls back to [`Isa::Baseline`]); every version gives the same
    /// bits (forces, torques, histories, counts). The arrays must all have the list's
    /// particle count ([`ModelError::Undefined`] otherwise, nothing changed).
    ///
    /// # Evaluation in blocks
    /// The rows of the list are taken in order; each row's overlapping pairs (after the
    /// distance test, `|x_j − x_i|² < (2r)²`; the others have their history dropped) are
    /// gathered into a block of up to [`CONTACT_BLOCK`] contacts spanning consecutive rows:
    /// separation, relative velocity, spin sum and stored history, by component. The
    /// sticking law (Eqs. 2.2-25, 2.2-28 .. 2.2-30, 2.2-33, 2.2-29 and 2.2-22, 2.2-23: the
    /// very [`crate::collision::stick_eval`] that [`soft_sphere_force`] evaluates) is
    /// evaluated over the whole block in one branch-free loop — the two conditions of the
    /// history's rotation are selects — which the compiler vectorises (two contacts per
    /// instruction with SSE2, four with AVX2, eight with AVX-512F; [`crate::kernels::isa`]); the
    /// contacts whose trial force exceeds the Coulomb limit (sliding, Eq. 2.2-31) are then
    /// recomputed one by one with [`soft_sphere_force`]. Finally the forces and torques are
    /// scattered and the histories written in list order — each row's own sum kept in a
    /// local and added at the row's end, as the pair-by-pair loop does — so every sum is
    /// formed in the same order and every operation is the one [`soft_sphere_force`] does:
    /// the result is that loop's, bit for bit. A row with more listed partners than a
    /// block, or with coincident centres (the error), is done pair by pair.
    pub fn apply_isa(
        &mut self,
        isa: Option<Isa>,
        step: &ContactStep,
        beads: &ContactBeads,
        sums: ForceSums,
    ) -> Result<(usize, usize)> {
        let (law, r, dt) = (step.law, step.r, step.dt);
        let ContactBeads { ids, x, v, omega } = *beads;
        let ForceSums { force, torque } = sums;
        let n = self.list.particle_count();
        if [
            ids.len(),
            x.len(),
            v.len(),
            omega.len(),
            force.len(),
            torque.len(),
        ]
        .iter()
        .any(|&m| m != n)
            || self.delta_t.len() != self.list.j.len()
        {
            return Err(ParticleError::Model(ModelError::Undefined {
                model: "contact list",
                reason: format!("array lengths differ from the list's {n} particles"),
            }));
        }
        let k = StickKernel::new(law, r, dt);
        let a = *beads;
        let Some(isa) = isa else {
            let mut counts = (0, 0);
            let mut sums = ForceSums { force, torque };
            for i in 0..n {
                self.row_pairwise(law, &k, &a, i, &mut sums, &mut counts)?;
            }
            return Ok(counts);
        };
        match isa.or_baseline() {
            #[cfg(target_arch = "x86_64")]
            // SAFETY: `or_baseline` returned AVX2 only if the processor supports it.
            Isa::Avx2 => unsafe { self.blocked_avx2(law, &k, &a, force, torque) },
            #[cfg(target_arch = "x86_64")]
            // SAFETY: as above, for AVX-512F.
            Isa::Avx512 => unsafe { self.blocked_avx512(law, &k, &a, force, torque) },
            _ => self.blocked(law, &k, &a, force, torque),
        }
    }

    /// [`ContactList::blocked`] with AVX2 enabled (four contacts per vector instruction).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn blocked_avx2(
        &mut self,
        law: &ContactLaw,
        k: &StickKernel,
        a: &ContactBeads,
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) -> Result<(usize, usize)> {
        self.blocked(law, k, a, force, torque)
    }

    /// [`ContactList::blocked`] with AVX-512F enabled (eight contacts per vector
    /// instruction).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn blocked_avx512(
        &mut self,
        law: &ContactLaw,
        k: &StickKernel,
        a: &ContactBeads,
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) -> Result<(usize, usize)> {
        self.blocked(law, k, a, force, torque)
    }

    /// The rows of the list in blocks (see [`ContactList::apply_isa`]; lengths checked by the
    /// caller), inlined into each compiled version.
    #[inline(always)]
    fn blocked(
        &mut self,
        law: &ContactLaw,
        k: &StickKernel,
        a: &ContactBeads,
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) -> Result<(usize, usize)> {
        let mut b = ContactBlock::new();
        let mut counts = (0, 0);
        let mut sums = ForceSums { force, torque };
        // Rows `first..i` are in the block (possibly without contacts), not yet scattered.
        let mut first = 0;
        let n = a.x.len();
        for i in 0..n {
            let (s, e) = (self.list.start[i] as usize, self.list.start[i + 1] as usize);
            if b.m + (e - s) > CONTACT_BLOCK {
                self.flush(law, k, &mut b, first..i, &mut sums, &mut counts);
                first = i;
            }
            if e - s > CONTACT_BLOCK || !self.gather_row(k, a, i, &mut b) {
                // Pair by pair: a row too long for a block, or coincident centres (the error,
                // raised at the same pair as the pair-by-pair loop).
                self.flush(law, k, &mut b, first..i, &mut sums, &mut counts);
                self.row_pairwise(law, k, a, i, &mut sums, &mut counts)?;
                first = i + 1;
            }
        }
        self.flush(law, k, &mut b, first..n, &mut sums, &mut counts);
        Ok(counts)
    }

    /// Gathers the overlapping pairs of row `i` into `b` and drops the histories of the
    /// others; returns `false` (with `b` as before) if two centres coincide.
    #[inline(always)]
    fn gather_row(
        &mut self,
        k: &StickKernel,
        a: &ContactBeads,
        i: usize,
        b: &mut ContactBlock,
    ) -> bool {
        let (s, e) = (self.list.start[i] as usize, self.list.start[i + 1] as usize);
        let (xi, vi, wi) = (a.x[i], a.v[i], a.omega[i]);
        let m0 = b.m;
        let mut m = m0;
        for p in s..e {
            let j = self.list.j[p] as usize;
            let d = a.x[j] - xi;
            let dist2 = d.norm_squared();
            if dist2 >= k.d2max {
                // Dropped on separation (read first: most listed pairs never touch).
                if self.delta_t[p] != Vec3::zeros() {
                    self.delta_t[p] = Vec3::zeros();
                }
                continue;
            }
            if dist2 == 0.0 {
                b.m = m0;
                return false;
            }
            let (vr, ws, h) = (vi - a.v[j], wi + a.omega[j], self.delta_t[p]);
            b.row[m] = i as u32;
            b.j[m] = j as u32;
            b.pair[m] = p as u32;
            b.dist2[m] = dist2;
            for c in 0..3 {
                b.d[c][m] = d[c];
                b.v[c][m] = vr[c];
                b.w[c][m] = ws[c];
                b.h[c][m] = h[c];
            }
            m += 1;
        }
        b.m = m;
        true
    }

    /// Evaluates the block (sticking law for all, [`soft_sphere_force`] again for the
    /// sliding ones), scatters it in list order over the rows `rows` into `sums` and empties
    /// it.
    #[inline(always)]
    fn flush(
        &mut self,
        law: &ContactLaw,
        k: &StickKernel,
        b: &mut ContactBlock,
        rows: std::ops::Range<usize>,
        sums: &mut ForceSums,
        counts: &mut (usize, usize),
    ) {
        let (first, end) = (rows.start, rows.end);
        let (force, torque) = (&mut *sums.force, &mut *sums.torque);
        let m = b.m;
        let sliding = k.stick(b);
        if sliding > 0 {
            for q in 0..m {
                if b.slide[q] != 0.0 {
                    b.slide_again(law, k, q);
                }
            }
        }
        counts.0 += m;
        counts.1 += sliding;
        let mut row = first;
        let (mut fi, mut ti) = (Vec3::zeros(), Vec3::zeros());
        for q in 0..m {
            let i = b.row[q] as usize;
            while row < i {
                force[row] += fi;
                torque[row] += ti;
                (fi, ti) = (Vec3::zeros(), Vec3::zeros());
                row += 1;
            }
            let j = b.j[q] as usize;
            let f = Vec3::new(b.f[0][q], b.f[1][q], b.f[2][q]);
            let t = Vec3::new(b.t[0][q], b.t[1][q], b.t[2][q]);
            fi += f;
            ti += t;
            force[j] -= f;
            torque[j] += t;
            self.delta_t[b.pair[q] as usize] =
                Vec3::new(b.h_new[0][q], b.h_new[1][q], b.h_new[2][q]);
        }
        while row < end {
            force[row] += fi;
            torque[row] += ti;
            (fi, ti) = (Vec3::zeros(), Vec3::zeros());
            row += 1;
        }
        b.m = 0;
    }

    /// Row `i` pair by pair with [`soft_sphere_force`] (the reference loop), added onto
    /// `sums`.
    fn row_pairwise(
        &mut self,
        law: &ContactLaw,
        k: &StickKernel,
        a: &ContactBeads,
        i: usize,
        sums: &mut ForceSums,
        counts: &mut (usize, usize),
    ) -> Result<()> {
        let (force, torque) = (&mut *sums.force, &mut *sums.torque);
        let r = k.r;
        let (s, e) = (self.list.start[i] as usize, self.list.start[i + 1] as usize);
        let (xi, vi, wi) = (a.x[i], a.v[i], a.omega[i]);
        let mut fi = Vec3::zeros();
        let mut ti = Vec3::zeros();
        for p in s..e {
            let j = self.list.j[p] as usize;
            let d = a.x[j] - xi;
            let dist2 = d.norm_squared();
            if dist2 >= k.d2max {
                if self.delta_t[p] != Vec3::zeros() {
                    self.delta_t[p] = Vec3::zeros();
                }
                continue;
            }
            let dist = dist2.sqrt();
            if dist2 == 0.0 {
                return Err(ParticleError::Model(ModelError::Undefined {
                    model: "Eq. 2.2-28 contact normal",
                    reason: format!(
                        "particles {} and {} have coincident centres",
                        a.ids[i], a.ids[j]
                    ),
                }));
            }
            let nrm = d * (1.0 / dist);
            let (f_cn, f_ct, slid) = soft_sphere_force(
                law,
                nrm,
                2.0 * r - dist,
                vi - a.v[j],
                r * (wi + a.omega[j]),
                &mut self.delta_t[p],
                k.dt,
            );
            counts.0 += 1;
            counts.1 += slid as usize;
            let f = f_cn + f_ct;
            let t = r * nrm.cross(&f_ct);
            fi += f;
            ti += t;
            force[j] -= f;
            torque[j] += t;
        }
        force[i] += fi;
        torque[i] += ti;
        Ok(())
    }
}

/// The beads a contact phase reads, one row a bead in array order: ids, positions x (m),
/// velocities v (m/s), spins ω (rad/s).
#[derive(Debug, Clone, Copy)]
pub struct ContactBeads<'a> {
    /// The beads' ids (the keys of the contact histories).
    pub ids: &'a [u32],
    /// Centres, m.
    pub x: &'a [Vec3],
    /// Velocities, m/s.
    pub v: &'a [Vec3],
    /// Spins, rad/s.
    pub omega: &'a [Vec3],
}

/// The contact law of one phase of a step: the law (Eqs. 2.2-22 .. 2.2-33), the beads'
/// radius r (m, > 0) and the step Δt (s, > 0) the histories advance by.
#[derive(Debug, Clone, Copy)]
pub struct ContactStep<'a> {
    /// k_n, k_t, η_n, η_t, γ.
    pub law: &'a ContactLaw,
    /// The equal spheres' radius, m.
    pub r: f64,
    /// The time step, s.
    pub dt: f64,
}

/// The per-bead sums a contact phase adds onto: forces (N) and torques (N·m).
#[derive(Debug)]
pub struct ForceSums<'a> {
    /// Forces, N.
    pub force: &'a mut [Vec3],
    /// Torques, N·m.
    pub torque: &'a mut [Vec3],
}

/// Contacts per block of [`ContactList::apply_isa`] (a settled bed has ≈ 3.5 overlapping
/// pairs per row of the half list, so a block spans ≈ 18 rows).
pub const CONTACT_BLOCK: usize = 64;

/// Contacts per group of the block loop: it runs over whole groups (the padding lanes
/// hold a harmless contact whose results are not used), so the compiled loop has no scalar
/// remainder whatever the vector width (8 = AVX-512F's `f64`s).
const LANES: usize = 8;

/// Work arrays of one block of contacts, by component: inputs `d = x_j − x_i` (m), `|d|²`
/// (m²), `V = v_i − v_j` (m/s), `ω_i + ω_j` (rad/s), the stored history δ_t (m), and outputs
/// the new history (m), `F_c = F_cn + F_ct` (N), `T = r n̂ × F_ct` (N·m), the sliding flag (1 or
/// 0); per
/// contact its row i, partner j and pair index in the list.
struct ContactBlock {
    m: usize,
    d: [[f64; CONTACT_BLOCK]; 3],
    dist2: [f64; CONTACT_BLOCK],
    v: [[f64; CONTACT_BLOCK]; 3],
    w: [[f64; CONTACT_BLOCK]; 3],
    h: [[f64; CONTACT_BLOCK]; 3],
    h_new: [[f64; CONTACT_BLOCK]; 3],
    f: [[f64; CONTACT_BLOCK]; 3],
    t: [[f64; CONTACT_BLOCK]; 3],
    slide: [f64; CONTACT_BLOCK],
    row: [u32; CONTACT_BLOCK],
    j: [u32; CONTACT_BLOCK],
    pair: [u32; CONTACT_BLOCK],
}

impl ContactBlock {
    fn new() -> Self {
        let z = [[0.0; CONTACT_BLOCK]; 3];
        ContactBlock {
            m: 0,
            d: z,
            // Padding lanes: |d|² = 1 keeps them finite (d, V, ω, δ_t zero).
            dist2: [1.0; CONTACT_BLOCK],
            v: z,
            w: z,
            h: z,
            h_new: z,
            f: z,
            t: z,
            slide: [0.0; CONTACT_BLOCK],
            row: [0; CONTACT_BLOCK],
            j: [0; CONTACT_BLOCK],
            pair: [0; CONTACT_BLOCK],
        }
    }

    /// Contact `q` again with [`soft_sphere_force`] from its gathered inputs and stored
    /// history (the sliding case, Eqs. 2.2-31, 2.2-32 with K-7), as the pair-by-pair loop.
    #[inline(never)]
    fn slide_again(&mut self, law: &ContactLaw, k: &StickKernel, q: usize) {
        let col = |a: &[[f64; CONTACT_BLOCK]; 3]| Vec3::new(a[0][q], a[1][q], a[2][q]);
        let (d, vr, ws) = (col(&self.d), col(&self.v), col(&self.w));
        let mut h = col(&self.h);
        let dist = self.dist2[q].sqrt();
        let nrm = d * (1.0 / dist);
        let (f_cn, f_ct, _) =
            soft_sphere_force(law, nrm, 2.0 * k.r - dist, vr, k.r * ws, &mut h, k.dt);
        let f = f_cn + f_ct;
        let t = k.r * nrm.cross(&f_ct);
        for c in 0..3 {
            self.f[c][q] = f[c];
            self.t[c][q] = t[c];
            self.h_new[c][q] = h[c];
        }
    }
}

/// The constants of the block loop: `(2r)²` (m²), `r`, `2r` (m), the law and `Δt` (s).
struct StickKernel {
    d2max: f64,
    r: f64,
    two_r: f64,
    law: ContactLaw,
    dt: f64,
}

impl StickKernel {
    fn new(law: &ContactLaw, r: f64, dt: f64) -> Self {
        StickKernel {
            d2max: 4.0 * r * r,
            r,
            two_r: 2.0 * r,
            law: *law,
            dt,
        }
    }

    /// The sticking law ([`stick_eval`], the formula of [`soft_sphere_force`] up to its
    /// sliding test) over the first `b.m` contacts of the block, branch-free, with the pair
    /// loop's inputs (`n̂ = d (1/|d|)`, `δ_n = 2r − |d|`, `s = r (ω_i + ω_j)`); then
    /// `F_c = F_cn + F_ct` and `T = r n̂ × F_ct` (Eqs. 2.2-22, 2.2-23) as the pair loop forms
    /// them. Returns how many slide (marked in `b.slide`, their results to be replaced).
    #[inline(always)]
    fn stick(&self, b: &mut ContactBlock) -> usize {
        let StickKernel {
            r, two_r, dt, law, ..
        } = *self;
        // (`min` tells the compiler the loops stay within the arrays: no bounds checks.)
        let end = b.m.min(CONTACT_BLOCK).div_ceil(LANES) * LANES;
        // Padding lanes (after the last contact): a finite harmless contact.
        for q in b.m..end {
            b.dist2[q] = 1.0;
            for c in 0..3 {
                b.d[c][q] = 0.0;
                b.v[c][q] = 0.0;
                b.w[c][q] = 0.0;
                b.h[c][q] = 0.0;
            }
        }
        let [dx, dy, dz] = &b.d;
        let [vx, vy, vz] = &b.v;
        let [wx, wy, wz] = &b.w;
        let [hx, hy, hz] = &b.h;
        let [ux, uy, uz] = &mut b.h_new;
        let [fx, fy, fz] = &mut b.f;
        let [tx, ty, tz] = &mut b.t;
        let dist2 = &b.dist2;
        let slide = &mut b.slide;
        let mut sliding = 0;
        for g in 0..end / LANES {
            for q in g * LANES..(g + 1) * LANES {
                let dist = dist2[q].sqrt();
                let n = scale3([dx[q], dy[q], dz[q]], 1.0 / dist);
                let k = stick_eval(
                    &law,
                    n,
                    two_r - dist,
                    [vx[q], vy[q], vz[q]],
                    scale3([wx[q], wy[q], wz[q]], r),
                    [hx[q], hy[q], hz[q]],
                    dt,
                );
                // 1 or 0 as an f64, not a bool: a byte store would keep the loop scalar.
                slide[q] = if k.slides { 1.0 } else { 0.0 };
                sliding += k.slides as usize;
                [ux[q], uy[q], uz[q]] = k.dt_new;
                [fx[q], fy[q], fz[q]] = add3(k.f_cn(n), k.trial);
                [tx[q], ty[q], tz[q]] = scale3(cross3(n, k.trial), r);
            }
        }
        // Padding lanes never slide (δ_t = V = 0: trial 0).
        sliding
    }
}

/// Adds the contact forces of the six walls of the box `lo ≤ x ≤ hi` (m) on the `beads` of
/// `step`'s radius r (m) to `sums` (the wall limit of Ch. 2.2.7: particle j of infinite radius
/// and mass at rest, so `V = v_i`, `s = r ω_i`, `n̂` from the particle towards the wall), with
/// one history per particle and wall in `hist` (order x-low, x-high, y-low, y-high, z-low,
/// z-high), dropped when the sphere leaves the wall; bit w of `touch[i]` marks a possibly
/// non-zero `hist[i][w]`. Returns `(contacts, sliding)`.
pub(crate) fn apply_walls(
    step: &ContactStep,
    (lo, hi): (Vec3, Vec3),
    beads: &ContactBeads,
    hist: &mut [[Vec3; 6]],
    touch: &mut [u8],
    sums: ForceSums,
) -> (usize, usize) {
    let (law, r, dt) = (step.law, step.r, step.dt);
    let ContactBeads { x, v, omega, .. } = *beads;
    let ForceSums { force, torque } = sums;
    let mut touching = 0;
    let mut sliding = 0;
    for i in 0..x.len() {
        let p = x[i];
        let mut mask = 0u8;
        let mut deltas = [0.0f64; 6];
        for a in 0..3 {
            deltas[2 * a] = r - (p[a] - lo[a]);
            deltas[2 * a + 1] = r - (hi[a] - p[a]);
        }
        for (w, d) in deltas.iter().enumerate() {
            if *d > 0.0 {
                mask |= 1 << w;
            }
        }
        // Drop the histories of walls no longer touched.
        let stale = touch[i] & !mask;
        if stale != 0 {
            for (w, h) in hist[i].iter_mut().enumerate() {
                if stale & (1 << w) != 0 {
                    *h = Vec3::zeros();
                }
            }
        }
        touch[i] = mask;
        if mask == 0 {
            continue;
        }
        for (w, &delta_n) in deltas.iter().enumerate() {
            if mask & (1 << w) == 0 {
                continue;
            }
            let mut nrm = Vec3::zeros();
            nrm[w / 2] = if w % 2 == 0 { -1.0 } else { 1.0 };
            let (f_cn, f_ct, slid) =
                soft_sphere_force(law, nrm, delta_n, v[i], r * omega[i], &mut hist[i][w], dt);
            touching += 1;
            sliding += slid as usize;
            force[i] += f_cn + f_ct;
            torque[i] += r * nrm.cross(&f_ct);
        }
    }
    (touching, sliding)
}
