//! Magnetics over the bed (`magbed::particles::magnetic`): Eq. 2.2-44 / 2.2-50 pair forces over
//! the neighbour list, the interacting dipoles of Eq. 2.2-43 with Eq. 2.2-49 by Jacobi
//! iteration over the list, and the external force of a linear-gradient field, Eq. 2.2-6.
//!
//! Expected and measured:
//! - the aligned-moment kernel (uniform field, non-interacting) and the general kernel give,
//!   on random packs, the sum of `magnetics::pair_force` over exactly the partners closer
//!   than the cutoff. Tolerance per particle 16 ε Σ_j 8·3μ0|m_i||m_j|/(4π r_ij⁴): each pair
//!   force is the same closed form rearranged, four terms whose sizes are bounded by
//!   8·3μ0|m_i||m_j|/(4π r⁴) and which may cancel, each with a few roundings, and each
//!   addition of the sum rounds once;
//! - the blocked aligned kernel (partners in blocks of `BLOCK`, branch-free, with a path for
//!   `m0` along one axis) on a dense pack where some beads have more than `BLOCK` partners,
//!   for `m0` along x, y, z and oblique: the same tolerance against `pair_force`, the exact
//!   pair count, and bit-for-bit the pair-by-pair loop of the formula written here (same
//!   roundings in the same order: tolerance zero), for every instruction set the kernel is
//!   compiled for that the processor has (`Isa::supported`: SSE2, AVX2, AVX-512F);
//! - the listed Jacobi solve with a cutoff beyond the group equals
//!   `magnetics::interacting_moments_direct` (dense LU) to `ρ/(1 − ρ)·tol` plus round-off
//!   (bound 10⁻¹¹ |m0| for tol 10⁻¹³); through the engine, a two-bead chain's moments equal
//!   the direct solve and exceed m0 (the partner's field adds along the chain);
//! - a solve that cannot reach its tolerance is a typed `NotConverged`, also from the engine;
//!   arrays of different lengths are a typed `Undefined`, never a panic;
//! - in `B0(x) = b0 + G (x − x_ref)` with a curl- and divergence-free G, a lone bead feels
//!   `F = G m` with `m = χ_e V_p B0(x)/μ0` (Eq. 2.2-6, 2.2-49; computed by hand here), and a
//!   pair feels that plus `pair_force(m_i, m_j, r)` with their unequal moments.

use magbed::Vec3;
use magbed::constants::MU0;
use magbed::error::ModelError;
use magbed::kernels::Isa;
use magbed::magnetics::{interacting_moments_direct, pair_force};
use magbed::particles::magnetic::{
    AppliedField, BLOCK, InteractingDipoles, aligned_dipole_forces, aligned_dipole_forces_isa,
    dipole_pair_forces, interacting_moments_listed,
};
use magbed::particles::state::random_without_overlap;
use magbed::particles::{
    BedMagnetics, CellGrid, DipoleModel, Domain, Engine, EngineConfig, NeighbourList,
    ParticleError, ParticleState, pairs_all_pairs, pairs_cell_list,
};
use magbed::properties::Particle;
use nalgebra::Matrix3;
use proptest::prelude::*;
use std::f64::consts::PI;

const D: f64 = 2.63e-3;

fn alpha() -> f64 {
    let chi = Particle::thesis().chi_p;
    chi / (1.0 + chi / 3.0) * PI * D.powi(3) / 6.0
}

fn pack(n: usize, seed: u64) -> Vec<Vec3> {
    let region = Domain::new(Vec3::zeros(), Vec3::repeat(0.016)).unwrap();
    random_without_overlap(&region, n, D, seed).unwrap()
}

/// Reference: Σ over all pairs closer than the cutoff of `pair_force`, and the sum of the
/// terms' scales.
fn reference(x: &[Vec3], m: &[Vec3], cutoff: f64) -> (Vec<Vec3>, Vec<f64>) {
    let mut f = vec![Vec3::zeros(); x.len()];
    let mut s = vec![0.0; x.len()];
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            let r = x[i] - x[j];
            // The kernels' criterion, |r|² < r_c² (a `norm() < r_c` test can differ by one
            // rounding for a pair on the cutoff sphere).
            if r.norm_squared() < cutoff * cutoff {
                let p = pair_force(m[i], m[j], r).unwrap();
                f[i] += p;
                f[j] -= p;
                // Scale of the four terms of Eq. 2.2-44 (coefficients 1, 1, 1, 5 times
                // 3μ0|m_i||m_j|/(4π r⁴)): rounding is relative to them, not to their sum.
                let t = 24.0 * MU0 / (4.0 * PI) * m[i].norm() * m[j].norm() / r.norm().powi(4);
                s[i] += t;
                s[j] += t;
            }
        }
    }
    (f, s)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(61), ..ProptestConfig::default() })]

    #[test]
    fn kernels_equal_pair_force_within_the_cutoff(
        n in 2usize..60, seed in 0u64..1000, cut in 1.2f64..4.0, skin in 0.0f64..0.5,
        dir in (-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0),
        ms in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), 60),
    ) {
        let x = pack(n, seed);
        let cutoff = cut * D;
        let mut list = NeighbourList::default();
        pairs_cell_list(&x, cutoff + skin * D, &mut CellGrid::default(), &mut list);
        let m0 = 3e-5 * Vec3::new(dir.0, dir.1, dir.2);
        let mut f = vec![Vec3::zeros(); n];
        aligned_dipole_forces(&x, &list, m0, cutoff, &mut f).unwrap();
        let (fr, sr) = reference(&x, &vec![m0; n], cutoff);
        for i in 0..n {
            prop_assert!((f[i] - fr[i]).norm() <= 16.0 * f64::EPSILON * sr[i]);
        }
        let m: Vec<Vec3> = ms[..n].iter().map(|v| 3e-5 * Vec3::new(v.0, v.1, v.2)).collect();
        let mut f = vec![Vec3::zeros(); n];
        dipole_pair_forces(&x, &m, &list, cutoff, &mut f).unwrap();
        let (fr, sr) = reference(&x, &m, cutoff);
        for i in 0..n {
            prop_assert!((f[i] - fr[i]).norm() <= 16.0 * f64::EPSILON * sr[i]);
        }
    }
}

/// Eq. 2.2-44 with `m_i = m_j = m0`, pair by pair in list order, as the kernel's doc writes
/// it: each row's forces on i summed in a local and added to `f[i]` after the row; prefactor
/// `3 · (μ0/(4π))`.
fn aligned_pair_by_pair(x: &[Vec3], list: &NeighbourList, m0: Vec3, cutoff: f64) -> Vec<Vec3> {
    let pre = 3.0 * (MU0 / (4.0 * PI));
    let mut f = vec![Vec3::zeros(); x.len()];
    for i in 0..x.len() {
        let mut fi = Vec3::zeros();
        for &j in list.partners(i) {
            let j = j as usize;
            let r = x[i] - x[j];
            let r2 = r.norm_squared();
            if r2 < cutoff * cutoff && r2 > 0.0 {
                let inv_r2 = 1.0 / r2;
                let inv_r5 = inv_r2 * inv_r2 * inv_r2.sqrt();
                let s = m0.dot(&r);
                let p = (pre * inv_r5)
                    * (2.0 * s * m0 + (m0.norm_squared() - 5.0 * s * s * inv_r2) * r);
                fi += p;
                f[j] -= p;
            }
        }
        f[i] += fi;
    }
    f
}

#[test]
fn blocked_aligned_kernel_on_a_dense_pack() {
    // ≈ 0.3 volume fraction in a 12 d_p cube; a 5 d_p cutoff (plus a skin of 0.3 d_p in
    // the list) gives the low-index beads more than BLOCK partners j > i.
    let region = Domain::new(Vec3::zeros(), Vec3::repeat(12.0 * D)).unwrap();
    let x = random_without_overlap(&region, 900, D, 11).unwrap();
    let cutoff = 5.0 * D;
    let mut list = NeighbourList::default();
    pairs_cell_list(&x, cutoff + 0.3 * D, &mut CellGrid::default(), &mut list);
    let longest = (0..x.len()).map(|i| list.partners(i).len()).max().unwrap();
    assert!(
        longest > BLOCK,
        "longest row {longest}: blocks not exercised"
    );
    let inside = list
        .pairs()
        .iter()
        .filter(|&&(i, j)| (x[i as usize] - x[j as usize]).norm_squared() < cutoff * cutoff)
        .count();
    assert!(
        inside < list.len(),
        "the skin holds pairs outside the cutoff"
    );
    let m = 3e-5;
    for m0 in [
        Vec3::new(m, 0.0, 0.0),
        Vec3::new(0.0, m, 0.0),
        Vec3::new(0.0, 0.0, -m),
        Vec3::new(0.3 * m, -0.5 * m, 0.8 * m),
    ] {
        let (fr, sr) = reference(&x, &vec![m0; x.len()], cutoff);
        let exact = aligned_pair_by_pair(&x, &list, m0, cutoff);
        let mut f = vec![Vec3::zeros(); x.len()];
        let count = aligned_dipole_forces(&x, &list, m0, cutoff, &mut f).unwrap();
        assert_eq!(count, inside, "m0 = {m0:?}");
        for i in 0..x.len() {
            // Tolerance as in the proptest above (rearranged closed form, summed).
            assert!((f[i] - fr[i]).norm() <= 16.0 * f64::EPSILON * sr[i]);
            // Same roundings, same order: equal (== also equates ±0).
            assert_eq!(f[i], exact[i], "bead {i}, m0 = {m0:?}");
        }
        // Every compiled version (baseline SSE2, AVX2, AVX-512F where the processor has
        // them): the same bits as the pair-by-pair loop, sign of zero included.
        for isa in Isa::supported() {
            let mut g = vec![Vec3::zeros(); x.len()];
            let count = aligned_dipole_forces_isa(isa, &x, &list, m0, cutoff, &mut g).unwrap();
            assert_eq!(count, inside, "{isa:?}, m0 = {m0:?}");
            for i in 0..x.len() {
                for a in 0..3 {
                    assert_eq!(
                        g[i][a].to_bits(),
                        exact[i][a].to_bits(),
                        "{isa:?}, bead {i}, m0 = {m0:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn mismatched_lengths_are_errors_not_panics() {
    let x = pack(10, 1);
    let list = pairs_all_pairs(&x, 0.01);
    let mut short = vec![Vec3::zeros(); 9];
    let m0 = Vec3::new(0.0, 3e-5, 0.0);
    assert!(matches!(
        aligned_dipole_forces(&x, &list, m0, 0.01, &mut short),
        Err(ModelError::Undefined { .. })
    ));
    let other = pairs_all_pairs(&x[..5], 0.01);
    let mut f = vec![Vec3::zeros(); 10];
    assert!(aligned_dipole_forces(&x, &other, m0, 0.01, &mut f).is_err());
    assert!(dipole_pair_forces(&x, &[m0; 3], &list, 0.01, &mut f).is_err());
    assert!(
        f.iter().all(|v| *v == Vec3::zeros()),
        "nothing added on error"
    );
    let field = AppliedField::uniform(Vec3::new(0.0, 0.01, 0.0));
    let mut m = vec![Vec3::zeros(); 4];
    assert!(
        interacting_moments_listed(
            &x,
            &list,
            &InteractingDipoles {
                field,
                alpha: alpha(),
                cutoff: 0.01,
                tol: 1e-9,
                max_iter: 10,
            },
            &mut m,
            &mut Vec::new()
        )
        .is_err()
    );
}

#[test]
fn listed_jacobi_equals_dense_direct_solve() {
    let b = Particle::thesis();
    let x = pack(40, 5);
    let b0 = Vec3::new(0.0, 0.0153, 0.0);
    let list = pairs_all_pairs(&x, 1.0);
    let field = AppliedField::uniform(b0);
    let m0 = alpha() / MU0 * b0;
    let mut m = vec![m0; x.len()];
    let mut scratch = Vec::new();
    let dipoles = InteractingDipoles {
        field,
        alpha: alpha(),
        cutoff: 1.0,
        tol: 1e-13,
        max_iter: 200,
    };
    let (sweeps, residual) =
        interacting_moments_listed(&x, &list, &dipoles, &mut m, &mut scratch).unwrap();
    assert!(sweeps > 1 && residual <= 1e-13);
    let direct = interacting_moments_direct(&x, b0, b.chi_p, b.d_p).unwrap();
    for (a, d) in m.iter().zip(&direct) {
        assert!((a - d).norm() <= 1e-11 * m0.norm());
    }
    // The iteration did something: some moment differs from m0 by more than 1 %.
    assert!(m.iter().any(|v| (v - m0).norm() > 0.01 * m0.norm()));
}

#[test]
fn not_converged_is_typed() {
    let x = pack(20, 9);
    let list = pairs_all_pairs(&x, 1.0);
    let field = AppliedField::uniform(Vec3::new(0.0, 0.0153, 0.0));
    let mut m = vec![Vec3::zeros(); x.len()];
    let dipoles = InteractingDipoles {
        field,
        alpha: alpha(),
        cutoff: 1.0,
        tol: 1e-15,
        max_iter: 1,
    };
    let r = interacting_moments_listed(&x, &list, &dipoles, &mut m, &mut Vec::new());
    assert!(
        matches!(r, Err(ModelError::NotConverged { iter: 1, .. })),
        "{r:?}"
    );

    let b = Particle::thesis();
    let mut cfg = EngineConfig::thesis(
        &b,
        Domain::new(Vec3::repeat(-0.1), Vec3::repeat(0.1)).unwrap(),
    )
    .unwrap();
    cfg.walls = false;
    cfg.magnetics = Some(BedMagnetics {
        model: DipoleModel::Interacting {
            tol: 1e-15,
            max_iter: 1,
        },
        ..BedMagnetics::thesis(Vec3::new(0.0, 0.0153, 0.0), b.d_p)
    });
    let mut e = Engine::new(ParticleState::at_rest(b, x).unwrap(), cfg).unwrap();
    assert!(matches!(
        e.step(),
        Err(ParticleError::Model(ModelError::NotConverged { .. }))
    ));
}

#[test]
fn engine_chain_moments_equal_the_direct_solve() {
    let b = Particle::thesis();
    let x = vec![Vec3::zeros(), Vec3::new(0.0, 1.01 * D, 0.0)];
    let b0 = Vec3::new(0.0, 0.0153, 0.0);
    let mut cfg = EngineConfig::thesis(
        &b,
        Domain::new(Vec3::repeat(-0.1), Vec3::repeat(0.1)).unwrap(),
    )
    .unwrap();
    cfg.walls = false;
    cfg.gravity = Vec3::zeros();
    cfg.magnetics = Some(BedMagnetics {
        model: DipoleModel::Interacting {
            tol: 1e-14,
            max_iter: 100,
        },
        ..BedMagnetics::thesis(b0, b.d_p)
    });
    let mut e = Engine::new(ParticleState::at_rest(b, x.clone()).unwrap(), cfg).unwrap();
    let rep = e.step().unwrap();
    assert!(rep.magnetic_sweeps > 1);
    let direct = interacting_moments_direct(&x, b0, b.chi_p, b.d_p).unwrap();
    let m0 = alpha() / MU0 * b0.norm();
    for (k, d) in direct.iter().enumerate() {
        let m = e.state().moments()[e.state().index_of(k as u32).unwrap()];
        // ρ = 2α/(4π r³) ≈ 0.02: error ≤ ρ/(1 − ρ)·10⁻¹⁴ |m0| plus round-off.
        assert!((m - d).norm() <= 1e-13 * m0);
        assert!(m.y > 1.01 * m0, "the chain strengthens the moment");
    }
}

#[test]
fn gradient_field_gives_the_external_force_2_2_6() {
    let b = Particle::thesis();
    // Curl-free and divergence-free: symmetric, traceless, T/m.
    let g = Matrix3::new(0.02, 0.01, 0.0, 0.01, -0.05, 0.004, 0.0, 0.004, 0.03);
    let field = AppliedField {
        b0: Vec3::new(0.001, 0.0153, -0.002),
        gradient: g,
        origin: Vec3::new(0.05, 0.2, 0.025),
    };
    let mut cfg = EngineConfig::thesis(&b, Domain::column()).unwrap();
    cfg.gravity = Vec3::zeros();
    cfg.magnetics = Some(BedMagnetics {
        field,
        ..BedMagnetics::thesis(Vec3::zeros(), b.d_p)
    });
    let x = Vec3::new(0.04, 0.25, 0.02);
    let mut e = Engine::new(ParticleState::at_rest(b, vec![x]).unwrap(), cfg).unwrap();
    e.step().unwrap();
    let bx = field.b0 + g * (x - field.origin);
    let m = alpha() / MU0 * bx;
    let expected = g * m;
    // Same products in a different grouping: a few ulps of |G||m|.
    assert!((e.state().forces()[0] - expected).norm() <= 1e-14 * g.norm() * m.norm());
    assert!((e.state().moments()[0] - m).norm() <= 1e-14 * m.norm());

    // A pair: external force plus the pair force of the unequal moments.
    let y = x + Vec3::new(0.3 * D, 1.1 * D, 0.0);
    let mut e = Engine::new(ParticleState::at_rest(b, vec![x, y]).unwrap(), cfg).unwrap();
    e.step().unwrap();
    let my = alpha() / MU0 * (field.b0 + g * (y - field.origin));
    let pair = pair_force(m, my, x - y).unwrap();
    let s = e.state();
    let (fx, fy) = (
        s.forces()[s.index_of(0).unwrap()],
        s.forces()[s.index_of(1).unwrap()],
    );
    let scale = pair.norm() + g.norm() * m.norm();
    assert!((fx - (pair + g * m)).norm() <= 1e-13 * scale);
    assert!((fy - (-pair + g * my)).norm() <= 1e-13 * scale);
}
