//! The radial distribution map of App. E, and the bed height of the run's time series.
//!
//! Exact expectations:
//! - a chain along the field (spacing d) puts every neighbour at θ = 0 or π and at r = k d;
//! - a row side by side puts them at θ = π/2;
//! - randomly placed particles give a normalised map of 1 in every sector. With N points
//!   uniform in the box, a sector expects μ = centres · n · V_sector neighbours; the test
//!   requires every sector within 5 σ = 5 √μ of μ (Poisson; with 40 sectors a 5 σ excursion
//!   has probability ~2·10⁻⁵), and the total count within 2 % (4 σ) of its expectation. The
//!   sectors' counts are not independent (each pair counts twice), which the bounds absorb.
//! - bed height: a lattice of particles with known heights gives the 95 % quantile exactly.

use std::f64::consts::PI;

use magbed::Vec3;
use magbed::analysis::{RadialMap, bed_height};

#[test]
fn a_chain_along_the_field_signs_the_poles_at_multiples_of_the_diameter() {
    let d = 2.63e-3;
    let positions: Vec<Vec3> = (0..41)
        .map(|k| Vec3::new(0.05, k as f64 * d, 0.025))
        .collect();
    // r_max = 3.3 d in 6 radial sectors of 0.55 d: neighbours at d, 2d, 3d (r/Δr = 1.82,
    // 3.64, 5.45, away from the sector edges) fall in sectors 1, 3, 5. The box is the chain's
    // own extent, so only centres with three neighbours on either side are counted.
    let mut map = RadialMap::new(3.3 * d, 6, 6).unwrap();
    map.add_frame(
        &positions,
        Vec3::y(),
        Vec3::new(0.0, 0.0, 0.0),
        Vec3::new(0.1, 40.0 * d, 0.05),
    )
    .unwrap();
    assert!(map.centres > 20);
    let m = map.mean_counts();
    for ir in 0..6 {
        for it in 0..6 {
            let v = m[ir * 6 + it];
            let pole = it == 0 || it == 5;
            let shell = ir == 1 || ir == 3 || ir == 5;
            if pole && shell {
                assert_eq!(
                    v, 1.0,
                    "one neighbour above and one below at each multiple of d"
                );
            } else {
                assert_eq!(v, 0.0, "sector ({ir}, {it})");
            }
        }
    }
}

#[test]
fn a_row_side_by_side_fills_the_equator() {
    let d = 2.63e-3;
    let positions: Vec<Vec3> = (0..30)
        .map(|k| Vec3::new(0.01 + k as f64 * d, 0.2, 0.025))
        .collect();
    let mut map = RadialMap::new(2.2 * d, 4, 3).unwrap();
    map.add_frame(
        &positions,
        Vec3::y(),
        Vec3::zeros(),
        Vec3::new(0.1, 0.45, 0.05),
    )
    .unwrap();
    let m = map.mean_counts();
    // With three polar sectors the equator θ = π/2 is the middle one: every count is there.
    let total: f64 = m.iter().sum();
    let equator: f64 = (0..4).map(|ir| m[ir * 3 + 1]).sum();
    assert!(total > 0.0 && (equator - total).abs() < 1e-12, "{m:?}");
}

/// xorshift64*: a small deterministic generator for the test's random bed.
struct XorShift(u64);
impl XorShift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

#[test]
fn random_particles_give_a_uniform_normalised_map() {
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let (lo, hi) = (Vec3::zeros(), Vec3::new(1.0, 1.0, 1.0));
    let positions: Vec<Vec3> = (0..4_000)
        .map(|_| Vec3::new(rng.next(), rng.next(), rng.next()))
        .collect();
    // r_max 0.15 in 5 × 8 sectors: ~1 370 centres, the smallest sector expects μ ≈ 24.
    let (r_max, n_r, n_t) = (0.15, 5, 8);
    let mut map = RadialMap::new(r_max, n_r, n_t).unwrap();
    map.add_frame(&positions, Vec3::new(0.0, 1.0, 0.0), lo, hi)
        .unwrap();
    let density = map.density();
    let n = positions.len() as f64;
    for ir in 0..n_r {
        for it in 0..n_t {
            let mu = map.centres as f64 * n * map.sector_volume(ir, it);
            let got = map.counts[ir * n_t + it] as f64;
            assert!(
                (got - mu).abs() <= 5.0 * mu.sqrt(),
                "sector ({ir},{it}): {got} vs μ {mu:.1}"
            );
        }
    }
    // Over the whole search sphere: the total count against its expectation (≈ 78 000
    // neighbours: relative σ ≈ √(2/78 000) ≈ 0.5 % counting each pair twice; 2 % is 4 σ).
    let total: f64 = map.counts.iter().map(|&c| c as f64).sum();
    let expected = map.centres as f64 * n * 4.0 / 3.0 * PI * r_max.powi(3);
    assert!(
        (total / expected - 1.0).abs() < 0.02,
        "total {total} vs {expected}"
    );
    assert!(
        density.iter().all(|d| (0.5..1.5).contains(d)),
        "{density:?}"
    );
    // The sector volumes tile the search sphere.
    let v: f64 = (0..n_r)
        .flat_map(|ir| (0..n_t).map(move |it| (ir, it)))
        .map(|(ir, it)| map.sector_volume(ir, it))
        .sum();
    assert!((v - 4.0 / 3.0 * PI * r_max.powi(3)).abs() < 1e-15);
}

/// The cell-list map against every ordered pair counted directly, on a bed with chain-like
/// runs along the field and random particles (fixed seed), including particles near and
/// beyond the box's walls (neighbours but not centres). Exact (integer counts): a sector is
/// `ir = ⌊r/Δr⌋` and `iθ = ⌊θ/Δθ⌋`, computed here once with `acos` as App. E reads it and once
/// from the edges' cosines as the map does (`θ ≥ kΔθ ⇔ cos θ ≤ cos kΔθ`); on this bed, where
/// no pair falls within a rounding of an edge, both agree with the map exactly.
#[test]
fn the_map_equals_a_direct_count_of_every_pair() {
    let mut rng = XorShift(0x2545_f491_4f6c_dd1d);
    let (lo, hi) = (Vec3::zeros(), Vec3::new(1.0, 0.8, 0.6));
    let mut positions: Vec<Vec3> = (0..1_500)
        .map(|_| {
            Vec3::new(
                rng.next() * 1.1 - 0.05,
                rng.next() * 0.9 - 0.05,
                rng.next() * 0.6,
            )
        })
        .collect();
    for _ in 0..60 {
        let base = Vec3::new(rng.next(), rng.next() * 0.6, rng.next() * 0.6);
        for k in 0..5 {
            positions.push(base + Vec3::new(0.0, 0.04 * k as f64, 0.0));
        }
    }
    let (r_max, n_r, n_t) = (0.12, 6, 9);
    let axis = Vec3::new(0.0, 1.0, 0.0);
    let mut map = RadialMap::new(r_max, n_r, n_t).unwrap();
    map.add_frame(&positions, axis, lo, hi).unwrap();
    let direct = direct_count(&positions, axis, lo, hi, r_max, n_r, n_t);
    assert_eq!(map.centres, direct.centres);
    assert_eq!(map.counts, direct.by_edges);
    assert_eq!(map.counts, direct.by_acos);
    assert!(map.counts.iter().sum::<u64>() > 10_000);
}

/// Every ordered pair of `positions` counted directly into the sectors of a map out to
/// `r_max` (see the test above): the centres, and the counts with the polar sector taken by
/// `acos` and by the edges' cosines.
struct DirectCount {
    centres: u64,
    by_acos: Vec<u64>,
    by_edges: Vec<u64>,
}

fn direct_count(
    positions: &[Vec3],
    axis: Vec3,
    lo: Vec3,
    hi: Vec3,
    r_max: f64,
    n_r: usize,
    n_t: usize,
) -> DirectCount {
    let (dr, dt) = (r_max / n_r as f64, PI / n_t as f64);
    let inside = |p: &Vec3| (0..3).all(|k| p[k] - lo[k] >= r_max && hi[k] - p[k] >= r_max);
    let mut out = DirectCount {
        centres: 0,
        by_acos: vec![0; n_r * n_t],
        by_edges: vec![0; n_r * n_t],
    };
    for pi in positions.iter().filter(|p| inside(p)) {
        out.centres += 1;
        for pj in positions {
            let d = pj - pi;
            let r2 = d.norm_squared();
            if r2 == 0.0 || r2 >= r_max * r_max {
                continue;
            }
            let r = r2.sqrt();
            let cos_t = (d.dot(&axis) / r).clamp(-1.0, 1.0);
            let ir = ((r / dr) as usize).min(n_r - 1);
            let it = ((cos_t.acos() / dt) as usize).min(n_t - 1);
            out.by_acos[ir * n_t + it] += 1;
            let it = (1..n_t).filter(|&k| cos_t <= (k as f64 * dt).cos()).count();
            out.by_edges[ir * n_t + it] += 1;
        }
    }
    out
}

/// Beads far smaller than their box: r_max = 10⁻⁴ m in a box of 1 × 0.8 × 0.6 m, 200 beads in
/// 40 clusters (runs of 5 along the field, 3·10⁻⁵ m apart). Cells of r_max/2 would number
/// ≈ 4·10¹² (the former code clamped each axis to 1024 cells: 10⁹ cells, 8.6 GB of cell
/// starts per frame, and 6·10¹⁰ cell pairs); the map's cells now follow the particle count
/// (at most 2N + 64), and the counts still equal the direct count exactly.
#[test]
fn beads_much_smaller_than_the_box_cost_by_the_beads() {
    let mut rng = XorShift(0x5851_f42d_4c95_7f2d);
    let (lo, hi) = (Vec3::zeros(), Vec3::new(1.0, 0.8, 0.6));
    let mut positions = Vec::new();
    for _ in 0..40 {
        let base = Vec3::new(
            0.01 + 0.98 * rng.next(),
            0.01 + 0.78 * rng.next(),
            0.01 + 0.58 * rng.next(),
        );
        for k in 0..5 {
            positions.push(base + Vec3::new(0.0, 3e-5 * k as f64, 0.0));
        }
    }
    let (r_max, n_r, n_t) = (1e-4, 4, 6);
    let axis = Vec3::new(0.0, 1.0, 0.0);
    let mut map = RadialMap::new(r_max, n_r, n_t).unwrap();
    map.add_frame(&positions, axis, lo, hi).unwrap();
    let direct = direct_count(&positions, axis, lo, hi, r_max, n_r, n_t);
    assert_eq!(map.centres, 200);
    assert_eq!(map.counts, direct.by_edges);
    assert_eq!(map.counts, direct.by_acos);
    // Each run of 5 has 4 + 3 + 2 (distances below r_max) pairs, counted from both ends.
    assert_eq!(map.counts.iter().sum::<u64>(), 40 * 2 * (4 + 3 + 2));
}

#[test]
fn bed_height_is_the_95_percent_quantile_per_column() {
    // Four columns (2 × 2), each with particles at heights 0.01, 0.02, …, 0.20 m (20 each):
    // the 95 % quantile is the 19th height, 0.19 m, in every column.
    let mut positions = Vec::new();
    for (x, z) in [(0.02, 0.01), (0.07, 0.01), (0.02, 0.04), (0.07, 0.04)] {
        for k in 1..=20 {
            positions.push(Vec3::new(x, 0.01 * k as f64, z));
        }
    }
    let h = bed_height(&positions, 0.1, 0.05, [2, 2], 0.95).unwrap();
    assert!((h - 0.19).abs() < 1e-15, "{h}");
    // An empty column does not count; a lower column lowers the mean.
    positions.retain(|p| !(p.x > 0.05 && p.z > 0.025));
    let h3 = bed_height(&positions, 0.1, 0.05, [2, 2], 0.95).unwrap();
    assert!((h3 - 0.19).abs() < 1e-15);
    assert!(bed_height(&[], 0.1, 0.05, [2, 2], 0.95).is_err());
    assert!(bed_height(&positions, 0.1, 0.05, [2, 2], 1.5).is_err());
}
