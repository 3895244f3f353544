//! The blocked particle-particle contact kernel (`ContactList::apply_isa`, Eqs. 2.2-22 ..
//! 2.2-33 with K-6, K-7) against the plain pair-by-pair loop over `soft_sphere_force`
//! written here.
//!
//! Expected and measured: for every instruction set the kernel is compiled for that the
//! processor has (`Isa::supported`: SSE2, AVX2, AVX-512F) and for the crate's own
//! pair-by-pair path (`None`), **bit for bit** the loop below (tolerance zero, sign of zero
//! included): forces, torques (added to non-zero starting values, some −0.0), every pair's
//! new history (including those dropped on separation) and the contact and sliding counts.
//! The contacts are random clusters from fixed seeds mixing sticking and sliding pairs,
//! fresh, small, large, tiny (|δ_t|² underflows) and purely normal histories (rotation
//! undefined), zero-overlap edges (|d| = 2r exactly: not touching) and overlaps of one ulp,
//! laws with k_t = 0, γ = 0 and no damping, and rows longer than a block (done pair by pair).
//! Coincident centres give the same error, with the same partial sums, from every path.

use magbed::Vec3;
use magbed::collision::{ContactLaw, effective_mass, soft_sphere_force};
use magbed::kernels::Isa;
use magbed::particles::contacts::CONTACT_BLOCK;
use magbed::particles::state::SplitMix64;
use magbed::particles::{
    ContactBeads, ContactList, ContactStep, ForceSums, NeighbourList, pairs_all_pairs,
};
use magbed::properties::Particle;

const R: f64 = 1.315e-3;
const DT: f64 = 2e-4;

/// What [`reference`] advances and adds onto: every listed pair's history, the forces and
/// the torques.
struct Outputs<'a> {
    h: &'a mut [Vec3],
    force: &'a mut [Vec3],
    torque: &'a mut [Vec3],
}

/// The reference on `c`'s beads, law and list: the list's rows in order, each pair with
/// `soft_sphere_force`, the row's sum added at its end. Returns the counts, or `Err` at the
/// first coincident pair.
fn reference(c: &Case, out: Outputs) -> Result<(usize, usize), ()> {
    let (law, list, x, v, w) = (&c.law, &c.list, &c.x, &c.v, &c.w);
    let Outputs { h, force, torque } = out;
    let (mut touching, mut sliding, mut p) = (0, 0, 0);
    for i in 0..x.len() {
        let (mut fi, mut ti) = (Vec3::zeros(), Vec3::zeros());
        for &j in list.partners(i) {
            let j = j as usize;
            let d = x[j] - x[i];
            let dist2 = d.norm_squared();
            if dist2 >= 4.0 * R * R {
                h[p] = Vec3::zeros();
                p += 1;
                continue;
            }
            if dist2 == 0.0 {
                return Err(());
            }
            let dist = dist2.sqrt();
            let n = d * (1.0 / dist);
            let (f_cn, f_ct, slid) = soft_sphere_force(
                law,
                n,
                2.0 * R - dist,
                v[i] - v[j],
                R * (w[i] + w[j]),
                &mut h[p],
                DT,
            );
            touching += 1;
            sliding += slid as usize;
            let f = f_cn + f_ct;
            let t = R * n.cross(&f_ct);
            fi += f;
            ti += t;
            force[j] -= f;
            torque[j] += t;
            p += 1;
        }
        force[i] += fi;
        torque[i] += ti;
    }
    Ok((touching, sliding))
}

struct Case {
    law: ContactLaw,
    x: Vec<Vec3>,
    v: Vec<Vec3>,
    w: Vec<Vec3>,
    list: NeighbourList,
    h: Vec<Vec3>,
    f0: Vec<Vec3>,
}

fn uniform(rng: &mut SplitMix64, a: f64) -> f64 {
    a * (2.0 * rng.next_f64() - 1.0)
}

fn rvec(rng: &mut SplitMix64, a: f64) -> Vec3 {
    Vec3::new(uniform(rng, a), uniform(rng, a), uniform(rng, a))
}

/// `n` beads in a cube of side `side` d_p with a few exact-touching and one-ulp pairs,
/// listed to `cutoff` (m), with random kinematics and a mix of histories.
fn case(seed: u64, n: usize, side: f64, cutoff: f64, law: ContactLaw) -> Case {
    let mut rng = SplitMix64::new(seed);
    let mut x: Vec<Vec3> = (0..n)
        .map(|_| rvec(&mut rng, side * R) + Vec3::new(0.05, 0.05, 0.05))
        .collect();
    // Zero-overlap edges: |d|² = (2r)² exactly (not touching) along each axis, and one ulp
    // closer (touching, δ_n of the order of an ulp of 2r).
    for (k, a) in [0usize, 1, 2].into_iter().enumerate() {
        if 2 * k + 1 < n {
            let mut y = x[2 * k];
            y[a] += 2.0 * R;
            if (y[a] - x[2 * k][a]) * (y[a] - x[2 * k][a]) == 4.0 * R * R {
                x[2 * k + 1] = y;
            }
        }
        if 2 * k + 8 < n {
            let mut y = x[2 * k + 7];
            y[a] = f64::from_bits((y[a] + 2.0 * R).to_bits() - 1);
            x[2 * k + 8] = y;
        }
    }
    let v: Vec<Vec3> = (0..n)
        .map(|k| {
            if k % 7 == 0 {
                Vec3::zeros()
            } else {
                rvec(&mut rng, 0.05)
            }
        })
        .collect();
    let w: Vec<Vec3> = (0..n)
        .map(|k| {
            if k % 5 == 0 {
                Vec3::zeros()
            } else {
                rvec(&mut rng, 40.0)
            }
        })
        .collect();
    let list = pairs_all_pairs(&x, cutoff);
    let pairs = list.pairs();
    let h = pairs
        .iter()
        .map(|&(i, j)| {
            let d = x[j as usize] - x[i as usize];
            match rng.next_u64() % 6 {
                0 => Vec3::zeros(),
                1 => rvec(&mut rng, 1e-6),
                // Large: the trial force exceeds γ|F_n| (sliding).
                2 => rvec(&mut rng, 1e-3),
                // Along the normal: the projection onto the tangent plane is ~0.
                3 => d * (1e-6 / d.norm().max(1e-300)),
                // Tiny: |δ_t|² underflows to zero or a subnormal.
                4 => rvec(&mut rng, 1e-160),
                _ => rvec(&mut rng, 1e-5),
            }
        })
        .collect();
    let f0 = (0..n)
        .map(|k| match k % 4 {
            0 => Vec3::new(-0.0, 0.0, -0.0),
            1 => Vec3::zeros(),
            _ => rvec(&mut rng, 1e-4),
        })
        .collect();
    Case {
        law,
        x,
        v,
        w,
        list,
        h,
        f0,
    }
}

fn laws() -> Vec<ContactLaw> {
    let m = Particle::thesis().mass();
    let me = effective_mass(m, m);
    vec![
        ContactLaw::from_restitution(80.0, 8.0, 0.9, 0.3, me).unwrap(),
        ContactLaw::from_restitution(80.0, 0.0, 0.5, 0.3, me).unwrap(),
        ContactLaw::from_restitution(80.0, 8.0, 0.9, 0.0, me).unwrap(),
        ContactLaw {
            k_n: 80.0,
            k_t: 8.0,
            eta_n: 0.0,
            eta_t: 0.0,
            gamma: 0.3,
        },
    ]
}

fn bits(a: &[Vec3]) -> Vec<[u64; 3]> {
    a.iter()
        .map(|v| [v.x.to_bits(), v.y.to_bits(), v.z.to_bits()])
        .collect()
}

/// `cl.apply_isa` for `isa` on `c`'s beads (ids `ids`) with `c`'s law, radius [`R`] and
/// step [`DT`], adding onto `f` and `t`.
fn apply(
    cl: &mut ContactList,
    isa: Option<Isa>,
    c: &Case,
    ids: &[u32],
    f: &mut [Vec3],
    t: &mut [Vec3],
) -> magbed::particles::Result<(usize, usize)> {
    cl.apply_isa(
        isa,
        &ContactStep {
            law: &c.law,
            r: R,
            dt: DT,
        },
        &ContactBeads {
            ids,
            x: &c.x,
            v: &c.v,
            omega: &c.w,
        },
        ForceSums {
            force: f,
            torque: t,
        },
    )
}

/// Every path on `c`, compared bit for bit with [`reference`]; returns the reference counts.
fn check(c: &Case, what: &str) -> Result<(usize, usize), ()> {
    let n = c.x.len();
    let ids: Vec<u32> = (0..n as u32).collect();
    let mut h_ref = c.h.clone();
    let (mut f_ref, mut t_ref) = (c.f0.clone(), c.f0.clone());
    let counts = reference(
        c,
        Outputs {
            h: &mut h_ref,
            force: &mut f_ref,
            torque: &mut t_ref,
        },
    );
    let paths = std::iter::once(None).chain(Isa::supported().into_iter().map(Some));
    for isa in paths {
        let mut cl = ContactList::new(c.list.clone(), c.h.clone()).unwrap();
        let (mut f, mut t) = (c.f0.clone(), c.f0.clone());
        let got = apply(&mut cl, isa, c, &ids, &mut f, &mut t);
        match (&counts, &got) {
            (Ok(a), Ok(b)) => assert_eq!(a, b, "{what}, {isa:?}: counts"),
            (Err(()), Err(_)) => {}
            _ => panic!("{what}, {isa:?}: {counts:?} vs {got:?}"),
        }
        assert_eq!(bits(&f), bits(&f_ref), "{what}, {isa:?}: forces");
        assert_eq!(bits(&t), bits(&t_ref), "{what}, {isa:?}: torques");
        assert_eq!(
            bits(cl.histories()),
            bits(&h_ref),
            "{what}, {isa:?}: histories"
        );
    }
    counts
}

#[test]
fn every_isa_equals_the_pair_loop_bit_for_bit() {
    let (mut touching, mut sliding, mut sticking) = (0, 0, 0);
    for (l, law) in laws().into_iter().enumerate() {
        for seed in 0..12u64 {
            // Dense clusters: most listed pairs overlap, rows of ≈ 5–30 partners.
            let n = 20 + 7 * seed as usize;
            let side = 1.0 + 0.25 * seed as f64;
            let c = case(1000 * l as u64 + seed, n, side, 2.4 * R, law);
            let (t, s) = check(&c, &format!("law {l}, seed {seed}")).unwrap();
            touching += t;
            sliding += s;
            sticking += t - s;
        }
        // Rows longer than a block: pair by pair inside the blocked path.
        let c = case(77 + l as u64, CONTACT_BLOCK + 20, 1.5, 1.0, law);
        assert!(c.list.partners(0).len() > CONTACT_BLOCK);
        check(&c, &format!("law {l}, long rows")).unwrap();
    }
    // The cases exercise both branches of Eq. 2.2-29/2.2-31 many times.
    assert!(
        sliding > 200 && sticking > 200,
        "{sliding} sliding, {sticking} sticking"
    );
    assert!(touching > 1000, "{touching} contacts");
}

#[test]
fn coincident_centres_are_the_same_error_everywhere() {
    for (pos, n) in [(3usize, 40usize), (30, 40), (0, CONTACT_BLOCK + 20)] {
        let law = laws()[0];
        let cutoff = if n > CONTACT_BLOCK { 1.0 } else { 2.4 * R };
        let mut c = case(5 + pos as u64, n, 1.2, cutoff, law);
        c.x[pos + 1] = c.x[pos];
        c.list = pairs_all_pairs(&c.x, cutoff);
        c.h = vec![Vec3::new(1e-6, 0.0, 0.0); c.list.len()];
        assert!(check(&c, &format!("coincident {pos}")).is_err());
    }
}

#[test]
fn mismatched_lengths_are_errors_not_panics() {
    let c = case(1, 20, 1.0, 2.4 * R, laws()[0]);
    let ids: Vec<u32> = (0..20).collect();
    let mut cl = ContactList::new(c.list.clone(), c.h.clone()).unwrap();
    let (mut f, mut t) = (vec![Vec3::zeros(); 19], vec![Vec3::zeros(); 20]);
    for isa in [None, Some(Isa::best())] {
        assert!(apply(&mut cl, isa, &c, &ids, &mut f, &mut t).is_err());
    }
    assert!(ContactList::new(c.list.clone(), vec![Vec3::zeros(); c.list.len() + 1]).is_err());
}
