//! The adaptive Verlet skin (`magbed::particles::neighbours::AdaptiveSkin`, used by the
//! engine's lists, Ch. 2.2.9's search for collision partners within 2 r_p and IMF partners
//! within 6 r_p).
//!
//! Expected (the textbook property of a Verlet list): a list built with cutoff `r_c + s`
//! holds every pair closer than `r_c` until some particle has moved `s/2`. Changing `s` from
//! one list to the next must therefore never lose a pair. Measured:
//! - **the rule** `s ← clamp(s · n_target / n_last, s_min, s_max)` on stated numbers;
//! - **no pair lost**: in a hot granular gas with the field on (beads crossing their skin in
//!   a few steps, so the skin grows to its maximum) and then the same beads stopped (so it
//!   shrinks until the lists serve about their target of steps), the engine's contact count
//!   and magnetic pair count of every step equal an all-pairs count at the positions the
//!   step started from (exact integers);
//! - **restart**: an engine restored from a snapshot taken with an adapted skin continues bit
//!   for bit as the uninterrupted one; an engine whose skins cannot include the snapshot's
//!   refuses it;
//! - **bad settings**: a largest skin below the smallest, or not finite, and a target of 0
//!   steps are typed errors naming the setting.

use magbed::Vec3;
use magbed::particles::neighbours::AdaptiveSkin;
use magbed::particles::state::random_without_overlap;
use magbed::particles::{BedMagnetics, Domain, Engine, EngineConfig, ParticleState};
use magbed::properties::Particle;

#[test]
fn the_rule_scales_the_skin_by_target_over_served_steps_and_clamps() {
    let a = AdaptiveSkin {
        max: 0.5,
        target_steps: 16,
    };
    // Exact in binary: 0.1 · 16 / 4 rounds as 0.4 does.
    assert_eq!(a.next(0.1, 4, 0.1), 0.1 * 16.0 / 4.0);
    assert_eq!(
        a.next(0.2, 16, 0.1),
        0.2,
        "a list that served its target keeps its skin"
    );
    assert_eq!(a.next(0.1, 1, 0.1), 0.5, "clamped to max");
    assert_eq!(a.next(0.1, 100, 0.1), 0.1, "clamped to the smallest skin");
    assert_eq!(
        a.next(0.1, 0, 0.1),
        a.next(0.1, 1, 0.1),
        "0 steps is taken as 1"
    );
    assert_eq!(
        a.next(0.0, 3, 0.05),
        0.05,
        "a zero skin gives the smallest skin"
    );
    // The thesis's default: 0.1 d_p .. 0.5 d_p, 16 steps.
    let d_p = 3.0e-3;
    let cfg = EngineConfig::thesis(&Particle::thesis(), Domain::column()).unwrap();
    assert_eq!(
        cfg.skin_adapt,
        Some(AdaptiveSkin::thesis(Particle::thesis().d_p))
    );
    assert_eq!(AdaptiveSkin::thesis(d_p).max, 0.5 * d_p);
    assert_eq!(AdaptiveSkin::thesis(d_p).target_steps, 16);
}

/// 300 beads in a 3 cm box, no gravity, field on, random velocities of ±`v` per component.
fn gas(v: f64, seed: u64) -> Engine {
    let b = Particle::thesis();
    let domain = Domain::new(Vec3::zeros(), Vec3::new(0.03, 0.03, 0.03)).unwrap();
    let x = random_without_overlap(&domain, 300, b.d_p, seed).unwrap();
    let mut cfg = EngineConfig::thesis(&b, domain).unwrap();
    cfg.gravity = Vec3::zeros();
    cfg.magnetics = Some(BedMagnetics::thesis(Vec3::new(0.0, 0.0153, 0.0), b.d_p));
    let mut e = Engine::new(ParticleState::at_rest(b, x).unwrap(), cfg).unwrap();
    let mut rng = magbed::particles::state::SplitMix64::new(seed ^ 0x5eed);
    for u in e.state_mut().velocities_mut() {
        *u = Vec3::new(
            v * (2.0 * rng.next_f64() - 1.0),
            v * (2.0 * rng.next_f64() - 1.0),
            v * (2.0 * rng.next_f64() - 1.0),
        );
    }
    e
}

/// Pairs closer than `2 r_p` and than the magnetic cutoff, all pairs tested (on plain
/// arrays: the test profile is unoptimised, and nalgebra's operators dominated its time).
fn brute_counts(x: &[Vec3], r: f64, rc: f64) -> (usize, usize) {
    let p: Vec<[f64; 3]> = x.iter().map(|v| [v.x, v.y, v.z]).collect();
    let (c2, m2) = (4.0 * r * r, rc * rc);
    let (mut contact, mut magnetic) = (0, 0);
    for (i, a) in p.iter().enumerate() {
        for b in &p[i + 1..] {
            let (dx, dy, dz) = (b[0] - a[0], b[1] - a[1], b[2] - a[2]);
            let d2 = dx * dx + dy * dy + dz * dz;
            contact += usize::from(d2 < c2);
            magnetic += usize::from(d2 < m2);
        }
    }
    (contact, magnetic)
}

#[test]
fn no_pair_is_lost_while_the_skin_grows_and_shrinks() {
    let mut e = gas(0.3, 41);
    let b = *e.state().species();
    let (s_min, s_max) = (e.config().skin, e.config().skin_adapt.unwrap().max);
    let rc = e.config().magnetics.unwrap().cutoff;
    let check = |e: &mut Engine, steps: usize| -> (f64, f64, usize) {
        let (mut lo, mut hi, mut rebuilds) = (f64::INFINITY, 0.0_f64, 0);
        for step in 0..steps {
            let x = e.state().positions().to_vec();
            let rep = e.step().unwrap();
            let (contact, magnetic) = brute_counts(&x, b.radius(), rc);
            assert_eq!(
                rep.counts.particle_particle, contact,
                "contacts, step {step}"
            );
            assert_eq!(rep.magnetic_pairs, magnetic, "magnetic pairs, step {step}");
            (lo, hi) = (lo.min(e.skin()), hi.max(e.skin()));
            rebuilds += usize::from(rep.rebuilt);
        }
        (lo, hi, rebuilds)
    };
    // Hot: a bead at 0.3·√3 m/s crosses half of the 0.1 d_p skin in about two steps, so the
    // skin must reach its maximum and lists still be rebuilt.
    let (_, hot_max, hot_rebuilds) = check(&mut e, 400);
    assert_eq!(
        hot_max, s_max,
        "the skin grows to its maximum in the hot gas"
    );
    assert!(hot_rebuilds > 5, "{hot_rebuilds} rebuilds");
    // Stopped: the lists now outlive their target and the skin comes down until the beads
    // that the field sets moving (chains forming) cross half of it in about the target's
    // steps. The rule sizes each list from the last one's rate while the beads accelerate,
    // so the mean life is asserted within ±25 % of the target (measured: 16.1 steps).
    e.state_mut().velocities_mut().fill(Vec3::zeros());
    let steps = 1500;
    let (cold_min, _, cold_rebuilds) = check(&mut e, steps);
    assert!(
        cold_min < 0.5 * s_max && cold_min >= s_min,
        "skin {cold_min} m"
    );
    let life = steps as f64 / cold_rebuilds as f64;
    let target = f64::from(e.config().skin_adapt.unwrap().target_steps);
    assert!((life / target - 1.0).abs() < 0.25, "mean life {life} steps");
}

#[test]
fn a_snapshot_with_an_adapted_skin_restarts_bit_for_bit() {
    let mut e = gas(0.3, 43);
    e.run(150).unwrap();
    let snap = e.snapshot();
    let adapted = e.skin();
    assert!(
        adapted > e.config().skin,
        "the skin has adapted ({adapted} m)"
    );
    let mut restored = gas(0.0, 43);
    restored.restore(&snap).unwrap();
    assert_eq!(restored.skin(), adapted);
    e.run(150).unwrap();
    restored.run(150).unwrap();
    assert_eq!(e.state().positions(), restored.state().positions());
    assert_eq!(e.state().velocities(), restored.state().velocities());
    assert_eq!(e.skin(), restored.skin());
    // A fixed-skin engine cannot continue the adapted lists.
    let b = Particle::thesis();
    let domain = e.config().domain;
    let mut cfg = *e.config();
    cfg.skin_adapt = None;
    let x = random_without_overlap(&domain, 300, b.d_p, 43).unwrap();
    let mut fixed = Engine::new(ParticleState::at_rest(b, x).unwrap(), cfg).unwrap();
    let err = fixed.restore(&snap).unwrap_err().to_string();
    assert!(err.contains("Verlet skin"), "{err}");
}

#[test]
fn an_adaptive_skin_out_of_range_is_refused() {
    let b = Particle::thesis();
    let x = vec![Vec3::new(0.05, 0.2, 0.025)];
    // An engine with an adaptive skin of largest skin `max` (m) and `target_steps`.
    let engine = |max: f64, target_steps: u32| {
        let mut cfg = EngineConfig::thesis(&b, Domain::column()).unwrap();
        cfg.skin_adapt = Some(AdaptiveSkin { max, target_steps });
        Engine::new(ParticleState::at_rest(b, x.clone()).unwrap(), cfg)
            .map(|_| ())
            .map_err(|e| e.to_string())
    };
    let below = engine(0.05 * b.d_p, 16).unwrap_err();
    assert!(below.contains("skin_adapt.max"), "{below}");
    assert!(engine(f64::NAN, 16).is_err());
    let zero = engine(0.5 * b.d_p, 0).unwrap_err();
    assert!(zero.contains("target_steps"), "{zero}");
    // max = skin is a fixed skin and allowed.
    engine(0.1 * b.d_p, 16).unwrap();
}
