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
//!   over by the ids: [`ContactList::export`] keys each non-zero history by `(min id, max id)`,
//!   oriented from the lower id, and [`ContactList::import`] finds it again for the new list
//!   (negating it when the new first member is the higher id, since V and hence δ_t change sign
//!   when i and j swap, Eq. 2.2-27, 2.2-30).
//! - A history is dropped (set to zero) in the first step the pair no longer overlaps, as
//!   [`crate::collision::try_pair_contact`] does, and is not exported once zero.

use super::neighbours::{CellGrid, NeighbourList, pairs_cell_list};
use super::{ParticleError, Result};
use crate::Vec3;
use crate::collision::{ContactLaw, soft_sphere_force};
use crate::error::ModelError;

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

fn key(a: u32, b: u32) -> (u64, bool) {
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
                    let (key, flip) = key(ids[i], ids[j]);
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
                let (key, flip) = key(ids[i], ids[j]);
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

    /// Adds the particle-particle contact forces and torques (Eqs. 2.2-22 .. 2.2-33) to
    /// `force`, `torque` (N, N·m) for equal spheres of radius `r` (m), advancing every pair's
    /// history by `dt` (s) and dropping it when the pair does not overlap. Returns the number
    /// of overlapping pairs and of sliding ones. Two coincident centres (normal undefined)
    /// give [`ModelError::Undefined`] naming the two ids.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn apply(
        &mut self,
        law: &ContactLaw,
        r: f64,
        dt: f64,
        ids: &[u32],
        x: &[Vec3],
        v: &[Vec3],
        omega: &[Vec3],
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) -> Result<(usize, usize)> {
        let d2max = 4.0 * r * r;
        let mut touching = 0;
        let mut sliding = 0;
        let n = x.len();
        for i in 0..n {
            let (a, b) = (self.list.start[i] as usize, self.list.start[i + 1] as usize);
            let (xi, vi, wi) = (x[i], v[i], omega[i]);
            let mut fi = Vec3::zeros();
            let mut ti = Vec3::zeros();
            for k in a..b {
                let j = self.list.j[k] as usize;
                let d = x[j] - xi;
                let dist2 = d.norm_squared();
                if dist2 >= d2max {
                    // Dropped on separation (read first: most listed pairs never touch).
                    if self.delta_t[k] != Vec3::zeros() {
                        self.delta_t[k] = Vec3::zeros();
                    }
                    continue;
                }
                let dist = dist2.sqrt();
                if dist2 == 0.0 {
                    return Err(ParticleError::Model(ModelError::Undefined {
                        model: "Eq. 2.2-28 contact normal",
                        reason: format!(
                            "particles {} and {} have coincident centres",
                            ids[i], ids[j]
                        ),
                    }));
                }
                let nrm = d * (1.0 / dist);
                let (f_cn, f_ct, slid) = soft_sphere_force(
                    law,
                    nrm,
                    2.0 * r - dist,
                    vi - v[j],
                    r * (wi + omega[j]),
                    &mut self.delta_t[k],
                    dt,
                );
                touching += 1;
                sliding += slid as usize;
                let f = f_cn + f_ct;
                let t = r * nrm.cross(&f_ct);
                fi += f;
                ti += t;
                force[j] -= f;
                torque[j] += t;
            }
            force[i] += fi;
            torque[i] += ti;
        }
        Ok((touching, sliding))
    }
}

/// Adds the contact forces of the six walls of the box `lo ≤ x ≤ hi` (m) on spheres of radius
/// `r` (m) to `force`, `torque` (the wall limit of Ch. 2.2.7: particle j of infinite radius
/// and mass at rest, so `V = v_i`, `s = r ω_i`, `n̂` from the particle towards the wall), with
/// one history per particle and wall in `hist` (order x-low, x-high, y-low, y-high, z-low,
/// z-high), dropped when the sphere leaves the wall; bit w of `touch[i]` marks a possibly
/// non-zero `hist[i][w]`. Returns `(contacts, sliding)`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn apply_walls(
    law: &ContactLaw,
    r: f64,
    dt: f64,
    lo: Vec3,
    hi: Vec3,
    x: &[Vec3],
    v: &[Vec3],
    omega: &[Vec3],
    hist: &mut [[Vec3; 6]],
    touch: &mut [u8],
    force: &mut [Vec3],
    torque: &mut [Vec3],
) -> (usize, usize) {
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
