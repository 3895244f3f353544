//! Magnetics over the bed (Ch. 2.2.9): the applied field (uniform, or with a constant
//! gradient and its force Eq. 2.2-6), the non-interacting dipoles of Eq. 2.2-50 (the default)
//! and the interacting dipoles of Eq. 2.2-43 with Eq. 2.2-49 solved iteratively over the
//! neighbour list, and the pair forces of Eq. 2.2-44 between all partners within the cutoff
//! (Particle-X: 6 r_p).
//!
//! The pair force is [`crate::magnetics::pair_force()`]'s closed form (K-8 signs); with all
//! moments equal and aligned (uniform field, non-interacting) it simplifies to
//! [`aligned_dipole_forces`]'s kernel. `tests/particle_magnetics.rs` checks both kernels
//! against [`crate::magnetics::pair_force()`] and the listed interacting solve against
//! [`crate::magnetics::interacting_moments_direct`].

use nalgebra::Matrix3;

use super::neighbours::NeighbourList;
use crate::constants::MU0;
use crate::error::{ModelError, Result, finite, finite_vec, positive};
use crate::kernels::Isa;
use crate::{Vec3, magnetics};

const MODEL: &str = "bed magnetics";
/// μ0/(4π), T·m/A.
const K: f64 = MU0 / (4.0 * std::f64::consts::PI);

/// The applied field `B0(x) = b0 + G (x − origin)` (T), `G[(a, b)] = ∂B0_a/∂x_b` (T/m) the
/// convention of [`crate::body_forces::external_magnetic_force`]. A zero `gradient` is the
/// uniform field of the thesis's runs (B0 along +y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AppliedField {
    /// Field at `origin`, T.
    pub b0: Vec3,
    /// Constant gradient `∂B0_a/∂x_b`, T/m.
    pub gradient: Matrix3<f64>,
    /// Reference point of `b0`, m.
    pub origin: Vec3,
}

impl AppliedField {
    /// A uniform field `b0` (T).
    pub fn uniform(b0: Vec3) -> Self {
        AppliedField {
            b0,
            gradient: Matrix3::zeros(),
            origin: Vec3::zeros(),
        }
    }

    /// The field at `x` (m), T.
    pub fn at(&self, x: &Vec3) -> Vec3 {
        self.b0 + self.gradient * (x - self.origin)
    }

    /// Whether the gradient is zero.
    pub fn is_uniform(&self) -> bool {
        self.gradient == Matrix3::zeros()
    }
}

/// How the moments are found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DipoleModel {
    /// Eq. 2.2-50: each moment from the applied field at its centre alone,
    /// `m_i = χ_e V_p B0(x_i)/μ0` (all equal and aligned in a uniform field).
    NonInteracting,
    /// Eq. 2.2-43 with Eq. 2.2-49 over the partners within the cutoff, by Jacobi iteration
    /// (see [`interacting_moments_listed`]) to the relative tolerance `tol` within `max_iter`
    /// sweeps.
    Interacting {
        /// Relative tolerance on the last sweep's update, `> 0`.
        tol: f64,
        /// Sweep cap, `≥ 1`.
        max_iter: usize,
    },
}

/// The magnetic part of the engine: applied field, dipole model and partner cutoff (m; the
/// Particle-X value is 6 r_p = 3 d_p).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BedMagnetics {
    /// The applied field.
    pub field: AppliedField,
    /// The dipole model.
    pub model: DipoleModel,
    /// Centre distance below which a pair interacts, m.
    pub cutoff: f64,
}

impl BedMagnetics {
    /// The thesis's default: uniform field `b0` (T), non-interacting dipoles, cutoff 6 r_p
    /// = 3 `d_p` (m).
    pub fn thesis(b0: Vec3, d_p: f64) -> Self {
        BedMagnetics {
            field: AppliedField::uniform(b0),
            model: DipoleModel::NonInteracting,
            cutoff: 3.0 * d_p,
        }
    }

    /// Checks every parameter: finite field and gradient, `cutoff > 0`, and for the
    /// interacting model `tol > 0`, `max_iter ≥ 1`.
    pub fn validate(&self) -> Result<()> {
        finite_vec(MODEL, "B0", self.field.b0)?;
        finite_vec(MODEL, "origin", self.field.origin)?;
        for g in self.field.gradient.iter() {
            finite(MODEL, "grad B0", *g)?;
        }
        positive(MODEL, "cutoff", self.cutoff)?;
        if let DipoleModel::Interacting { tol, max_iter } = self.model {
            positive(MODEL, "tol", tol)?;
            if max_iter == 0 {
                return Err(ModelError::OutOfRange {
                    model: MODEL,
                    quantity: "max_iter",
                    value: 0.0,
                    allowed: ">= 1",
                });
            }
        }
        Ok(())
    }
}

/// Pair forces of equal, aligned dipoles `m0` (A·m²) — the non-interacting model in a uniform
/// field, Eq. 2.2-50 with Eq. 2.2-44 — added to `force` (N) for every listed pair closer than
/// `cutoff` (m):
///
/// ```text
/// F_i = 3μ0/(4π r⁵) [2 (m0·r) m0 + (|m0|² − 5 (m0·r)²/r²) r],   r = x_i − x_j,   F_j = −F_i
/// ```
///
/// which is [`crate::magnetics::pair_force()`]`(m0, m0, r)` with `m_i·r̂ = m_j·r̂ = m0·r/r`
/// written to need one square root and one division per pair. Aligned pairs (r ∥ m0) attract
/// with `6μ0|m0|²/(4πr⁴)`, side-by-side pairs repel with `3μ0|m0|²/(4πr⁴)` (Eq. 2.2-51).
/// Returns the number of pairs within the cutoff. Positions `x` (m) and the list as built
/// by [`super::neighbours::pairs_cell_list`] for as many particles; coincident centres are
/// skipped (the dipole force is singular there; contacts keep centres apart). A list or
/// `force` whose length does not match `x` is [`ModelError::Undefined`] (nothing is added).
///
/// # Evaluation
/// Each particle's partners are taken in blocks of up to [`BLOCK`]: the separations are
/// gathered into three coordinate arrays, the forces computed over the block in one
/// branch-free loop (a pair outside the cutoff, in the list's skin, gets a force of exactly
/// zero by a select, not a branch, so the compiler can vectorise the loop: two pairs per
/// instruction with the baseline SSE2, four with AVX2, eight with AVX-512F — the widest the
/// processor has is chosen at run time, [`crate::kernels::isa`], with the same bits), and then scattered: `F_i` summed in a local, `−F_i` subtracted from `force[j]`, in list
/// order. When `m0` lies along one axis (the thesis's field along y) the terms of the other
/// two components of `m0` vanish and are not computed. Either way every non-zero force
/// component is rounded exactly as in the formula above, in the same order, so the result is
/// the same as a pair-by-pair loop (up to the sign of an exactly zero component).
///
/// ```
/// use magbed::Vec3;
/// use magbed::particles::{magnetic::aligned_dipole_forces, pairs_all_pairs};
/// let x = [Vec3::zeros(), Vec3::new(0.0, 1.0, 0.0)];
/// let mut f = [Vec3::zeros(); 2];
/// aligned_dipole_forces(&x, &pairs_all_pairs(&x, 2.0), Vec3::new(0.0, 1.0, 0.0), 2.0, &mut f).unwrap();
/// // aligned, m = 1 A·m², r = 1 m: attraction 6 μ0/(4π) = 6·10⁻⁷ N
/// assert!((f[0].y - 6.0e-7).abs() < 1e-20 && (f[1].y + 6.0e-7).abs() < 1e-20);
/// ```
pub fn aligned_dipole_forces(
    x: &[Vec3],
    list: &NeighbourList,
    m0: Vec3,
    cutoff: f64,
    force: &mut [Vec3],
) -> Result<usize> {
    aligned_dipole_forces_isa(Isa::best(), x, list, m0, cutoff, force)
}

/// [`aligned_dipole_forces`] compiled for the instruction set `isa` (see [`crate::kernels::isa`]; an
/// unsupported one falls back to [`Isa::Baseline`]). Every version gives the same bits;
/// [`aligned_dipole_forces`] takes [`Isa::best`].
pub fn aligned_dipole_forces_isa(
    isa: Isa,
    x: &[Vec3],
    list: &NeighbourList,
    m0: Vec3,
    cutoff: f64,
    force: &mut [Vec3],
) -> Result<usize> {
    check_lengths(x.len(), list, &[force.len()])?;
    let k = AlignedKernel {
        c2: cutoff * cutoff,
        m2: m0.norm_squared(),
        pre: 3.0 * K,
        m0,
    };
    Ok(match isa.or_baseline() {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `or_baseline` returned AVX2 only if the processor supports it.
        Isa::Avx2 => unsafe { aligned_rows_avx2(&k, x, list, force) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above, for AVX-512F.
        Isa::Avx512 => unsafe { aligned_rows_avx512(&k, x, list, force) },
        _ => aligned_rows(&k, x, list, force),
    })
}

/// [`aligned_rows`] with AVX2 enabled (four pairs per vector instruction).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn aligned_rows_avx2(
    k: &AlignedKernel,
    x: &[Vec3],
    list: &NeighbourList,
    force: &mut [Vec3],
) -> usize {
    aligned_rows(k, x, list, force)
}

/// [`aligned_rows`] with AVX-512F enabled (eight pairs per vector instruction).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f")]
fn aligned_rows_avx512(
    k: &AlignedKernel,
    x: &[Vec3],
    list: &NeighbourList,
    force: &mut [Vec3],
) -> usize {
    aligned_rows(k, x, list, force)
}

/// The loop of [`aligned_dipole_forces`] over the rows of `list` (lengths already checked),
/// inlined into each compiled version.
#[inline(always)]
fn aligned_rows(k: &AlignedKernel, x: &[Vec3], list: &NeighbourList, force: &mut [Vec3]) -> usize {
    let m0 = k.m0;
    let zero = |a: f64| a == 0.0;
    let axis = match (zero(m0.x), zero(m0.y), zero(m0.z)) {
        (false, true, true) => Some(0),
        (true, false, true) => Some(1),
        (true, true, false) => Some(2),
        _ => None,
    };
    let mut b = Block::new();
    let mut count = 0;
    for i in 0..x.len() {
        let xi = x[i];
        let mut fi = Vec3::zeros();
        let (a, e) = (list.start[i] as usize, list.start[i + 1] as usize);
        for chunk in list.j[a..e].chunks(BLOCK) {
            b.gather(xi, x, chunk);
            count += match axis {
                Some(0) => k.block_on_axis::<0>(&mut b, chunk.len()),
                Some(1) => k.block_on_axis::<1>(&mut b, chunk.len()),
                Some(_) => k.block_on_axis::<2>(&mut b, chunk.len()),
                None => k.block(&mut b, chunk.len()),
            };
            b.scatter(chunk, &mut fi, force);
        }
        force[i] += fi;
    }
    count
}

/// Partners per block of [`aligned_dipole_forces`] (the thesis's dense pack has about 70
/// listed partners `j > i` per bead at 6 r_p plus the skin, so most beads take one block).
pub const BLOCK: usize = 128;

/// Pairs per group of the block kernels: the loops over a block run over whole groups (the
/// gather pads with `r = 0`, which counts as outside the cutoff and gets force zero), so the
/// compiled loop has no scalar remainder whatever the vector width (8 = AVX-512F's `f64`s).
const LANES: usize = 8;

/// `m` rounded up to a whole number of [`LANES`], at most [`BLOCK`].
fn padded(m: usize) -> usize {
    m.min(BLOCK).div_ceil(LANES) * LANES
}

/// Work arrays of one block: separations `r = x_i − x_j` (m) and forces (N) by component.
struct Block {
    r: [[f64; BLOCK]; 3],
    f: [[f64; BLOCK]; 3],
}

impl Block {
    fn new() -> Self {
        Block {
            r: [[0.0; BLOCK]; 3],
            f: [[0.0; BLOCK]; 3],
        }
    }

    /// `r[·][k] = x_i − x[j_k]` for the partners `chunk` (at most [`BLOCK`]), and `r = 0`
    /// after them up to a whole number of [`LANES`].
    #[inline(always)]
    fn gather(&mut self, xi: Vec3, x: &[Vec3], chunk: &[u32]) {
        let [rx, ry, rz] = &mut self.r;
        for (((&j, rx), ry), rz) in chunk.iter().zip(&mut *rx).zip(&mut *ry).zip(&mut *rz) {
            let r = xi - x[j as usize];
            *rx = r.x;
            *ry = r.y;
            *rz = r.z;
        }
        // Up to the next whole group of LANES: r = 0, a lane the kernels count as outside.
        let (m, end) = (chunk.len(), padded(chunk.len()));
        for r in [rx, ry, rz] {
            r[m..end].fill(0.0);
        }
    }

    /// `f_i += f_k`, `force[j_k] −= f_k`, in list order.
    #[inline(always)]
    fn scatter(&self, chunk: &[u32], fi: &mut Vec3, force: &mut [Vec3]) {
        let [fx, fy, fz] = &self.f;
        for (((&j, fx), fy), fz) in chunk.iter().zip(fx).zip(fy).zip(fz) {
            let f = Vec3::new(*fx, *fy, *fz);
            *fi += f;
            force[j as usize] -= f;
        }
    }
}

/// The constants of [`aligned_dipole_forces`]: squared cutoff (m²), `|m0|²` (A²·m⁴),
/// `3μ0/(4π)` (T·m/A) and `m0` (A·m²).
struct AlignedKernel {
    c2: f64,
    m2: f64,
    pre: f64,
    m0: Vec3,
}

impl AlignedKernel {
    /// Forces of the first `m` pairs of the block for any `m0`; returns how many are within
    /// the cutoff. The arithmetic is the formula of [`aligned_dipole_forces`] term by term
    /// (`m0·r` and `|r|²` summed x, y, z as nalgebra does).
    #[inline(always)]
    fn block(&self, b: &mut Block, m: usize) -> usize {
        let (c2, m2, pre) = (self.c2, self.m2, self.pre);
        let (mx, my, mz) = (self.m0.x, self.m0.y, self.m0.z);
        let [rx, ry, rz] = &b.r;
        let [fx, fy, fz] = &mut b.f;
        let mut count = 0;
        // Whole groups (see `LANES`): one vector loop, no remainder.
        for g in 0..padded(m) / LANES {
            for k in g * LANES..(g + 1) * LANES {
                let (x, y, z) = (rx[k], ry[k], rz[k]);
                let r2 = x * x + y * y + z * z;
                let inside = r2 < c2 && r2 > 0.0;
                count += inside as usize;
                // Outside the cutoff (or coincident): any finite r2 keeps the lane finite; the
                // force is then replaced by zero.
                let inv_r2 = 1.0 / if inside { r2 } else { 1.0 };
                let inv_r5 = inv_r2 * inv_r2 * inv_r2.sqrt();
                let s = mx * x + my * y + mz * z;
                let w = pre * inv_r5;
                let s2 = 2.0 * s;
                let q = m2 - 5.0 * s * s * inv_r2;
                let (gx, gy, gz) = (
                    w * (s2 * mx + q * x),
                    w * (s2 * my + q * y),
                    w * (s2 * mz + q * z),
                );
                fx[k] = if inside { gx } else { 0.0 };
                fy[k] = if inside { gy } else { 0.0 };
                fz[k] = if inside { gz } else { 0.0 };
            }
        }
        count
    }

    /// As [`AlignedKernel::block`] for `m0` along axis `AX` alone: `m0·r = m0[AX] r[AX]` and
    /// `2 (m0·r) m0` has only the component `AX`; the terms dropped are exact zeros, so every
    /// non-zero result is rounded as in the general case.
    #[inline(always)]
    fn block_on_axis<const AX: usize>(&self, b: &mut Block, m: usize) -> usize {
        let (c2, m2, pre, ma) = (self.c2, self.m2, self.pre, self.m0[AX]);
        let [rx, ry, rz] = &b.r;
        let [fx, fy, fz] = &mut b.f;
        let mut count = 0;
        // Whole groups (see `LANES`): one vector loop, no remainder.
        for g in 0..padded(m) / LANES {
            for k in g * LANES..(g + 1) * LANES {
                let r = [rx[k], ry[k], rz[k]];
                let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                let inside = r2 < c2 && r2 > 0.0;
                count += inside as usize;
                let inv_r2 = 1.0 / if inside { r2 } else { 1.0 };
                let inv_r5 = inv_r2 * inv_r2 * inv_r2.sqrt();
                let s = ma * r[AX];
                let w = pre * inv_r5;
                let c = m2 - 5.0 * s * s * inv_r2;
                let mut g = [w * (c * r[0]), w * (c * r[1]), w * (c * r[2])];
                g[AX] = w * (2.0 * s * ma + c * r[AX]);
                fx[k] = if inside { g[0] } else { 0.0 };
                fy[k] = if inside { g[1] } else { 0.0 };
                fz[k] = if inside { g[2] } else { 0.0 };
            }
        }
        count
    }
}

/// Pair forces of arbitrary dipoles `moments` (A·m²), Eq. 2.2-44, added to `force` (N) for
/// every listed pair closer than `cutoff` (m):
///
/// ```text
/// F_i = 3μ0/(4π r⁵) [(m_i·r) m_j + (m_j·r) m_i + (m_i·m_j) r − 5 (m_i·r)(m_j·r) r/r²],   F_j = −F_i
/// ```
///
/// with `r = x_i − x_j` — [`crate::magnetics::pair_force()`]`(m_i, m_j, r)` without its checks.
/// Returns the number of interacting pairs; coincident centres are skipped. Lengths of the
/// list, `moments` and `force` must match `x` ([`ModelError::Undefined`] otherwise).
pub fn dipole_pair_forces(
    x: &[Vec3],
    moments: &[Vec3],
    list: &NeighbourList,
    cutoff: f64,
    force: &mut [Vec3],
) -> Result<usize> {
    check_lengths(x.len(), list, &[moments.len(), force.len()])?;
    let c2 = cutoff * cutoff;
    let pre = 3.0 * K;
    let mut count = 0;
    for i in 0..x.len() {
        let (xi, mi) = (x[i], moments[i]);
        let mut fi = Vec3::zeros();
        for &j in list.partners(i) {
            let j = j as usize;
            let r = xi - x[j];
            let r2 = r.norm_squared();
            if !(r2 < c2 && r2 > 0.0) {
                continue;
            }
            count += 1;
            let mj = moments[j];
            let inv_r2 = 1.0 / r2;
            let inv_r5 = inv_r2 * inv_r2 * inv_r2.sqrt();
            let a = mi.dot(&r);
            let b = mj.dot(&r);
            let f = (pre * inv_r5) * (a * mj + b * mi + (mi.dot(&mj) - 5.0 * a * b * inv_r2) * r);
            fi += f;
            force[j] -= f;
        }
        force[i] += fi;
    }
    Ok(count)
}

/// The interacting-dipole problem of [`interacting_moments_listed`] besides the positions and
/// the partner list: the applied field and polarisability of Eq. 2.2-43, the cutoff of
/// Eq. 2.2-49 and the Jacobi iteration's stopping rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InteractingDipoles {
    /// Applied field `B0(x)` (T; its gradient T/m).
    pub field: AppliedField,
    /// Polarisability `α = χ_e V_p`, m³ ([`crate::magnetics::polarizability`]).
    pub alpha: f64,
    /// Centre distance `r_c` below which a pair interacts, m.
    pub cutoff: f64,
    /// Relative tolerance on a sweep's update, 1 (`> 0`).
    pub tol: f64,
    /// Sweep cap (`≥ 1`).
    pub max_iter: usize,
}

/// Interacting dipole moments over the neighbour list, Eq. 2.2-43 with Eq. 2.2-49:
///
/// ```text
/// m_i = (α/μ0) [B0(x_i) + Σ_{j: |x_i − x_j| < r_c} B_dip(m_j, x_i − x_j)],   α = χ_e V_p
/// B_dip(m, r) = μ0/(4π) [3 (m·r) r/r⁵ − m/r³]                                 (Eq. 2.2-34)
/// ```
///
/// solved by **Jacobi iteration** over the list: each sweep computes every local field from the
/// previous sweep's moments (one pass over the pairs, O(N)), then all moments at once.
/// `moments` holds the starting guess (the engine passes the previous step's moments — a warm
/// start — or `m0`) and receives the result; `scratch` is work memory.
///
/// Convergence criterion: `max_i |m_i^{k+1} − m_i^k| ≤ tol · max_i |m0_i|`, `m0_i = α B0(x_i)/μ0`.
/// The iteration is a contraction when `ρ = max_i Σ_j 2α/(4π r_ij³) < 1` (≈ 0.02 per touching
/// neighbour for the thesis's beads); the error left is then at most `ρ/(1 − ρ)` times the
/// last update. If the criterion is not met within `max_iter` sweeps, or the update becomes
/// non-finite, the result is [`ModelError::NotConverged`] with the sweeps done and the last
/// residual (`moments` then holds the last iterate). A zero applied field returns zero moments
/// after 0 sweeps.
///
/// Arguments: `x` (m), `list` with pairs at least up to `dipoles.cutoff` (m), `dipoles` the
/// field, α, cutoff and stopping rule ([`InteractingDipoles`]). Returns `(sweeps, residual)`.
pub fn interacting_moments_listed(
    x: &[Vec3],
    list: &NeighbourList,
    dipoles: &InteractingDipoles,
    moments: &mut [Vec3],
    scratch: &mut Vec<Vec3>,
) -> Result<(usize, f64)> {
    const WHAT: &str = "Eq. 2.2-43/49 interacting dipoles (neighbour list, Jacobi)";
    let InteractingDipoles {
        ref field,
        alpha,
        cutoff,
        tol,
        max_iter,
    } = *dipoles;
    check_lengths(x.len(), list, &[moments.len()])?;
    let n = x.len();
    let a_mu = alpha / MU0;
    let mut m0_max: f64 = 0.0;
    for p in x {
        m0_max = m0_max.max((a_mu * field.at(p)).norm());
    }
    if n == 0 || m0_max == 0.0 {
        moments.iter_mut().for_each(|m| *m = Vec3::zeros());
        return Ok((0, 0.0));
    }
    let c2 = cutoff * cutoff;
    let mut residual = f64::INFINITY;
    for sweep in 1..=max_iter {
        scratch.clear();
        scratch.extend(x.iter().map(|p| field.at(p)));
        for i in 0..n {
            let (xi, mi) = (x[i], moments[i]);
            let mut hi = Vec3::zeros();
            for &j in list.partners(i) {
                let j = j as usize;
                let r = xi - x[j];
                let r2 = r.norm_squared();
                if !(r2 < c2 && r2 > 0.0) {
                    continue;
                }
                let inv_r2 = 1.0 / r2;
                let inv_r3 = inv_r2 * inv_r2.sqrt();
                let mj = moments[j];
                // The dipole field is even in r: the field of i at j uses the same r.
                hi += K * inv_r3 * (3.0 * mj.dot(&r) * inv_r2 * r - mj);
                scratch[j] += K * inv_r3 * (3.0 * mi.dot(&r) * inv_r2 * r - mi);
            }
            scratch[i] += hi;
        }
        let mut change: f64 = 0.0;
        for (m, b) in moments.iter_mut().zip(scratch.iter()) {
            let new = a_mu * b;
            let d = (new - *m).norm();
            change = if d.is_finite() {
                change.max(d)
            } else {
                f64::INFINITY
            };
            *m = new;
        }
        residual = change / m0_max;
        if !residual.is_finite() {
            return Err(ModelError::NotConverged {
                what: WHAT,
                iter: sweep,
                residual,
                tol,
            });
        }
        if residual <= tol {
            return Ok((sweep, residual));
        }
    }
    Err(ModelError::NotConverged {
        what: WHAT,
        iter: max_iter,
        residual,
        tol,
    })
}

/// Non-interacting moments in the applied field, Eq. 2.2-50 (`m_i = α B0(x_i)/μ0`) written to
/// `moments`; `alpha` = χ_e V_p (m³).
pub fn non_interacting_moments(x: &[Vec3], field: &AppliedField, alpha: f64, moments: &mut [Vec3]) {
    let a_mu = alpha / MU0;
    for (m, p) in moments.iter_mut().zip(x) {
        *m = a_mu * field.at(p);
    }
}

/// The external force of a non-uniform applied field, Eq. 2.2-6, `F_B,i = (m_i·∇) B0 = G m_i`
/// ([`crate::body_forces::external_magnetic_force`]), added to `force` (N) for moments
/// `moments` (A·m²) and gradient `gradient` (T/m).
pub fn external_forces(moments: &[Vec3], gradient: &Matrix3<f64>, force: &mut [Vec3]) {
    for (f, m) in force.iter_mut().zip(moments) {
        *f += crate::body_forces::external_magnetic_force(*m, gradient);
    }
}

/// The arrays of a kernel call must all describe the same N particles.
fn check_lengths(n: usize, list: &NeighbourList, others: &[usize]) -> Result<()> {
    if list.particle_count() != n || others.iter().any(|&k| k != n) {
        return Err(ModelError::Undefined {
            model: MODEL,
            reason: format!(
                "array lengths differ: {n} positions, a list for {} particles, others {others:?}",
                list.particle_count()
            ),
        });
    }
    Ok(())
}

/// χ_e V_p of the species (m³), Eq. 2.2-48/49 via [`crate::magnetics::polarizability`].
pub fn alpha_of(chi_p: f64, d_p: f64) -> Result<f64> {
    magnetics::polarizability(chi_p, d_p)
}
