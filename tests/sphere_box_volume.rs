//! The exact volume of a sphere inside an axis-aligned box, and the solid volume per cell
//! that the voidage is made of (Ch. 4.1).
//!
//! Exact results checked:
//! - a box containing the sphere: `4πr³/3`; planes through the centre: 1/2, 1/4, 1/8 of it;
//! - one plane at distance d from the centre: the cap `π h² (3r − h)/3`, `h = r − d`;
//! - the orthant volume `W(a, b, c)` for a, b, c ≥ 0 against an independent numerical
//!   integration of the slice area over x (Gauss–Legendre on the smooth interval, with the
//!   slice area written out here from first principles);
//! - additivity (a box split by a plane sums to the whole), the symmetry of W under
//!   permutations of its arguments, and the partition of a sphere by random grids summing to
//!   the sphere's volume (proptest).
//!
//! Tolerances: closed forms in double precision, relative 1e-13 of the sphere's volume (the
//! inclusion–exclusion adds eight terms of size ≤ V, each good to a few ulps after ~20
//! transcendental operations). The numerical integration uses 64-point composite
//! Gauss–Legendre on 16 panels of a smooth integrand: its error is far below 1e-12.

use std::f64::consts::PI;

use magbed::Vec3;
use magbed::voidage::{SolidVolume, UniformGrid, sphere_box_volume, sphere_orthant_volume};
use proptest::prelude::*;

const TOL: f64 = 1e-13;

fn ball(r: f64) -> f64 {
    4.0 / 3.0 * PI * r * r * r
}

fn v3(x: f64, y: f64, z: f64) -> Vec3 {
    Vec3::new(x, y, z)
}

#[test]
fn whole_half_quarter_octant() {
    let (c, r) = (v3(0.3, -0.2, 0.1), 0.7);
    let big = 5.0;
    let whole = sphere_box_volume(c, r, c - v3(big, big, big), c + v3(big, big, big)).unwrap();
    assert!((whole - ball(r)).abs() <= TOL * ball(r), "{whole}");
    let half = sphere_box_volume(c, r, c - v3(0.0, big, big), c + v3(big, big, big)).unwrap();
    assert!((half - ball(r) / 2.0).abs() <= TOL * ball(r));
    let quarter = sphere_box_volume(c, r, c - v3(0.0, 0.0, big), c + v3(big, big, big)).unwrap();
    assert!((quarter - ball(r) / 4.0).abs() <= TOL * ball(r));
    let octant = sphere_box_volume(c, r, c, c + v3(big, big, big)).unwrap();
    assert!((octant - ball(r) / 8.0).abs() <= TOL * ball(r));
}

#[test]
fn one_plane_cuts_a_cap() {
    let r = 1.3;
    for d in [-1.2, -0.5, 0.0, 0.4, 0.9, 1.29] {
        let h = r - d;
        let cap = PI * h * h * (3.0 * r - h) / 3.0;
        let v = sphere_box_volume(Vec3::zeros(), r, v3(d, -9.0, -9.0), v3(9.0, 9.0, 9.0)).unwrap();
        assert!(
            (v - cap).abs() <= TOL * ball(r),
            "d = {d}: {v} vs cap {cap}"
        );
        // The same cap in each axis direction.
        let vy = sphere_box_volume(Vec3::zeros(), r, v3(-9.0, d, -9.0), v3(9.0, 9.0, 9.0)).unwrap();
        let vz =
            sphere_box_volume(Vec3::zeros(), r, v3(-9.0, -9.0, -9.0), v3(9.0, 9.0, -d)).unwrap();
        assert!((vy - cap).abs() <= TOL * ball(r) && (vz - cap).abs() <= TOL * ball(r));
    }
}

/// Area of the disk of radius ρ in the quadrant y > b, z > c (b, c ≥ 0), written out from
/// `∫_b^{√(ρ²−c²)} (√(ρ²−y²) − c) dy` with `∫√(ρ²−y²) dy = ½(y√(ρ²−y²) + ρ² asin(y/ρ))`.
fn slice_area(b: f64, c: f64, rho: f64) -> f64 {
    if b * b + c * c >= rho * rho {
        return 0.0;
    }
    let prim =
        |y: f64| 0.5 * (y * (rho * rho - y * y).max(0.0).sqrt() + rho * rho * (y / rho).asin());
    let y1 = (rho * rho - c * c).sqrt();
    prim(y1) - prim(b) - c * (y1 - b)
}

/// 64-point Gauss–Legendre nodes and weights on [−1, 1] by Newton on P_64.
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            let mut dp = 0.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let dx = p1 / dp;
                x -= dx;
                if dx.abs() < 1e-16 {
                    break;
                }
            }
            (x, 2.0 / ((1.0 - x * x) * dp * dp))
        })
        .collect()
}

fn orthant_by_quadrature(a: f64, b: f64, c: f64, r: f64) -> f64 {
    let top2 = r * r - b * b - c * c;
    if top2 <= a * a {
        return 0.0;
    }
    let x_max = top2.sqrt();
    let rule = gauss_legendre(64);
    let panels = 16;
    let h = (x_max - a) / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let (x0, x1) = (a + p as f64 * h, a + (p + 1) as f64 * h);
        for &(t, w) in &rule {
            let x = 0.5 * (x0 + x1) + 0.5 * (x1 - x0) * t;
            sum += 0.5 * (x1 - x0) * w * slice_area(b, c, (r * r - x * x).max(0.0).sqrt());
        }
    }
    sum
}

#[test]
fn orthant_volume_matches_numerical_integration() {
    let r = 1.0;
    // Corners with b, c > 0 keep the slice area smooth on [a, x_max].
    let corners = [
        (0.1, 0.2, 0.3),
        (0.5, 0.1, 0.05),
        (0.0, 0.6, 0.3),
        (0.2, 0.01, 0.7),
        (0.55, 0.55, 0.55),
        (0.8, 0.3, 0.2),
    ];
    for (a, b, c) in corners {
        let exact = sphere_orthant_volume(a, b, c, r);
        let quad = orthant_by_quadrature(a, b, c, r);
        assert!(
            (exact - quad).abs() <= 1e-12,
            "W({a}, {b}, {c}) = {exact} vs quadrature {quad}"
        );
        assert!(exact > 0.0);
    }
    // The corner (0.6, 0.6, 0.6) lies outside the unit sphere: nothing.
    assert_eq!(sphere_orthant_volume(0.6, 0.6, 0.6, 1.0), 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(51), ..ProptestConfig::default() })]

    #[test]
    fn orthant_volume_is_symmetric_in_its_arguments(a in -1.2..1.2f64, b in -1.2..1.2f64, c in -1.2..1.2f64) {
        let w = sphere_orthant_volume(a, b, c, 1.0);
        for (x, y, z) in [(b, a, c), (c, b, a), (a, c, b), (b, c, a), (c, a, b)] {
            prop_assert!((sphere_orthant_volume(x, y, z, 1.0) - w).abs() <= TOL * ball(1.0));
        }
        prop_assert!(w >= 0.0 && w <= ball(1.0) * (1.0 + TOL));
    }

    #[test]
    fn a_split_box_sums_to_the_whole(
        lo in prop::array::uniform3(-1.5..0.5f64),
        size in prop::array::uniform3(0.01..2.0f64),
        frac in 0.0..1.0f64,
        axis in 0usize..3,
    ) {
        let lo = v3(lo[0], lo[1], lo[2]);
        let hi = lo + v3(size[0], size[1], size[2]);
        let mut mid_hi = hi;
        mid_hi[axis] = lo[axis] + frac * (hi[axis] - lo[axis]);
        let mut mid_lo = lo;
        mid_lo[axis] = mid_hi[axis];
        let c = v3(0.1, -0.05, 0.02);
        let whole = sphere_box_volume(c, 1.0, lo, hi).unwrap();
        let parts = sphere_box_volume(c, 1.0, lo, mid_hi).unwrap() + sphere_box_volume(c, 1.0, mid_lo, hi).unwrap();
        prop_assert!((whole - parts).abs() <= TOL * ball(1.0), "{} vs {}", whole, parts);
    }

    #[test]
    fn a_sphere_partitioned_by_a_grid_keeps_its_volume(
        center in prop::array::uniform3(0.0..1.0f64),
        spacing in prop::array::uniform3(0.4..1.5f64),
        radius in 0.1..1.2f64,
    ) {
        let spacing = v3(spacing[0], spacing[1], spacing[2]);
        // A grid of 6 cells per axis around the origin, so the sphere is cut by up to three
        // planes per axis, and sometimes sticks out of the grid.
        let grid = UniformGrid { origin: -2.0 * spacing, spacing, cells: [6, 6, 6] };
        let mut solid = SolidVolume::new(grid).unwrap();
        let c = v3(center[0], center[1], center[2]);
        solid.add_sphere(c, radius).unwrap();
        let total: f64 = solid.volumes().iter().sum();
        prop_assert!((total - ball(radius)).abs() <= TOL * ball(radius), "{} vs {}", total, ball(radius));
        // Each cell's share equals the sphere-box volume of that cell where the cell is
        // interior (boundary cells also hold what sticks out of the grid).
        for k in 1..5 {
            for j in 1..5 {
                for i in 1..5 {
                    let lo = grid.origin + v3(i as f64 * spacing.x, j as f64 * spacing.y, k as f64 * spacing.z);
                    let direct = sphere_box_volume(c, radius, lo, lo + spacing).unwrap();
                    let v = solid.volumes()[grid.index(i, j, k)];
                    prop_assert!((v - direct).abs() <= TOL * ball(radius));
                    prop_assert!(v >= -TOL * ball(radius));
                }
            }
        }
    }
}

#[test]
fn a_sphere_inside_one_cell_fills_that_cell_only() {
    let grid = UniformGrid {
        origin: Vec3::zeros(),
        spacing: v3(5e-3, 5e-3, 5e-3),
        cells: [4, 4, 4],
    };
    let mut solid = SolidVolume::new(grid).unwrap();
    solid
        .add_sphere(v3(7.5e-3, 7.5e-3, 7.5e-3), 1.315e-3)
        .unwrap();
    let idx = grid.index(1, 1, 1);
    assert_eq!(solid.volumes()[idx], ball(1.315e-3));
    assert_eq!(solid.volumes().iter().filter(|v| **v != 0.0).count(), 1);
    // 1 − V_p/V_cell = 1 − 9.525e-9/1.25e-7 = 0.9238.
    assert!((solid.voidage(idx) - (1.0 - ball(1.315e-3) / 1.25e-7)).abs() < 1e-15);
}

#[test]
fn bad_inputs_are_errors() {
    assert!(sphere_box_volume(Vec3::zeros(), 0.0, -Vec3::x(), Vec3::x()).is_err());
    assert!(sphere_box_volume(Vec3::zeros(), 1.0, Vec3::x(), -Vec3::x()).is_err());
    assert!(sphere_box_volume(v3(f64::NAN, 0.0, 0.0), 1.0, -Vec3::x(), Vec3::x()).is_err());
    let grid = UniformGrid {
        origin: Vec3::zeros(),
        spacing: v3(1e-3, 1e-3, 1e-3),
        cells: [20, 20, 20],
    };
    let mut solid = SolidVolume::new(grid).unwrap();
    // A sphere spanning more than seven cells per axis: the grid is too fine.
    assert!(solid.add_sphere(v3(0.01, 0.01, 0.01), 5e-3).is_err());
    assert!(
        SolidVolume::new(UniformGrid {
            cells: [0, 1, 1],
            ..grid
        })
        .is_err()
    );
}

// ---- An independent closed form: the slice area S(x) integrated over x ----
//
// For a, b, c ≥ 0 the slice x = const of the ball (a disk of radius ρ = √(R² − x²)) cut by
// y > b, z > c has the area S(x) = ρ²(π/4 − ½ asin(b/ρ) − ½ asin(c/ρ)) − ½ b q_b − ½ c q_c + b c
// (q_h = √(ρ² − h²)), and W = ∫_a^{x_max} S dx term by term:
// ∫ ρ² dx = R² x − x³/3; ∫ q_h dx = ½ (x q_h + k_h² asin(x/k_h)), k_h² = R² − h²;
// ∫ ρ² asin(h/ρ) dx = (R² x − x³/3) asin(h/ρ) − J_h by parts, with
// J_h = (2R³/3) atan(h x/(R q_h)) − h (3R² + h²)/6 · asin(x/k_h) − h x q_h/6.
// It shares no formula with the library's divergence-theorem form.

fn orthant_by_slices(a: f64, b: f64, c: f64, r: f64) -> f64 {
    let r2 = r * r;
    let (a2, b2, c2) = (a * a, b * b, c * c);
    let top2 = r2 - b2 - c2;
    if top2 <= 0.0 || a2 >= top2 {
        return 0.0;
    }
    // The squared legs are formed from the inputs, not from a rounded x_max, because they
    // vanish at x_max where a square root would amplify their rounding: at the top
    // q_b² = c² and q_c² = b² exactly.
    let top = Slice {
        x: top2.sqrt(),
        qb2: c2,
        qc2: b2,
    };
    let bottom = Slice {
        x: a,
        qb2: r2 - b2 - a2,
        qc2: r2 - c2 - a2,
    };
    (slice_antiderivative(&top, b, c, r) - slice_antiderivative(&bottom, b, c, r)).max(0.0)
}

/// A slice x = const of the ball with the squared legs `q_b² = R² − x² − b²` and
/// `q_c² = R² − x² − c²` of the module doc.
struct Slice {
    x: f64,
    qb2: f64,
    qc2: f64,
}

/// `∫ S(x) dx` of the module doc at the slice `s` (0 ≤ x ≤ x_max). The arcsines are
/// written as `atan2` of the two legs (`asin(h/ρ) = atan2(h, q_h)`,
/// `asin(x/k_h) = atan2(x, q_h)`), which stays accurate where the legs vanish.
fn slice_antiderivative(s: &Slice, b: f64, c: f64, r: f64) -> f64 {
    let r2 = r * r;
    let x = s.x;
    let poly = r2 * x - x * x * x / 3.0;
    // ∫ ρ² asin(h/ρ) dx and ∫ q_h dx for a cutting plane at distance h ≥ 0, q_h² given.
    let plane = |h: f64, q2: f64| -> (f64, f64) {
        if h == 0.0 {
            return (0.0, 0.0);
        }
        let q = q2.max(0.0).sqrt();
        let k2 = r2 - h * h;
        let asin_xk = x.atan2(q);
        let asin_h = h.atan2(q);
        let j = (2.0 * r2 * r / 3.0) * (h * x).atan2(r * q)
            - h * (3.0 * r2 + h * h) / 6.0 * asin_xk
            - h * x * q / 6.0;
        (poly * asin_h - j, 0.5 * (x * q + k2 * asin_xk))
    };
    let (ib, qb) = plane(b, s.qb2);
    let (ic, qc) = plane(c, s.qc2);
    0.25 * PI * poly - 0.5 * ib - 0.5 * ic - 0.5 * b * qb - 0.5 * c * qc + b * c * x
}

/// The library's orthant volume (divergence theorem and Gauss–Bonnet) against the slice
/// integral above, on a fixed lattice of corners covering the positive octant of the ball:
/// interior corners, corners on the axes and planes (zero bounds), and corners just inside
/// the sphere where the volume vanishes (fractions up to 0.999 of the way out).
///
/// Tolerance: 4·10⁻¹⁶ of the ball's volume. Both forms are sums of O(R³) terms with O(1)
/// angles, each good to a few ulps, that cancel to W; the largest difference measured over
/// this lattice is 1.2·10⁻¹⁶ of the ball's volume.
#[test]
fn orthant_volume_agrees_with_the_slice_integral() {
    let r = 1.3;
    let steps = 40;
    let mut worst = 0.0f64;
    for i in 0..=steps {
        for j in 0..=steps {
            for k in 0..=steps {
                let f = |n: usize| r * n as f64 / steps as f64;
                let (a, b, c) = (f(i), f(j), f(k));
                let direct = sphere_orthant_volume(a, b, c, r);
                let slices = orthant_by_slices(a, b, c, r);
                worst = worst.max((direct - slices).abs() / ball(r));
            }
        }
    }
    // Near the surface: corners at 0.9 … 0.999 of the radius in random-looking directions.
    for n in 0..2000 {
        let t = n as f64;
        let dir = Vec3::new(
            (0.37 * t).sin().abs(),
            (0.61 * t + 1.0).sin().abs(),
            (0.83 * t + 2.0).sin().abs(),
        )
        .normalize();
        let frac = 0.9 + 0.099 * ((n % 100) as f64 / 99.0);
        let p = dir * frac * r;
        let direct = sphere_orthant_volume(p.x, p.y, p.z, r);
        let slices = orthant_by_slices(p.x, p.y, p.z, r);
        worst = worst.max((direct - slices).abs() / ball(r));
    }
    eprintln!("worst relative difference {worst:e}");
    assert!(worst <= 4e-16, "worst relative difference {worst:e}");
}

/// A sphere in cells wider than it is (at most one plane per axis, the thesis's case):
/// `SolidVolume::add_sphere` splits it by the far/near sums of the cap, quarter-space and
/// corner volumes (one evaluation of each pair of planes), and each of the eight cells must
/// equal the sphere-box volume of that cell, which evaluates every corner orthant on its
/// own through the reflections. Centres on a 25³ lattice over [−1.2, 1.2]³ r around the
/// planes' meeting point: planes through the centre, tangent planes (|c| = r), planes that
/// miss the sphere, and one, two or three planes cutting it.
///
/// Tolerance: 5·10⁻¹⁶ of the sphere's volume. The two evaluations add the same orthant
/// volumes (each O(V), good to a few ulps) in different orders and with different
/// reflections; the largest difference measured is 3.2·10⁻¹⁶ of V.
#[test]
fn once_cut_cells_equal_the_box_volumes() {
    let r = 1.0;
    let grid = UniformGrid {
        origin: v3(-2.5, -2.5, -2.5),
        spacing: v3(2.5, 2.5, 2.5),
        cells: [2, 2, 2],
    };
    let mut solid = SolidVolume::new(grid).unwrap();
    let n = 24;
    let mut worst = 0.0f64;
    for i in 0..=n {
        for j in 0..=n {
            for k in 0..=n {
                let f = |m: usize| -1.2 + 2.4 * m as f64 / n as f64;
                let c = v3(f(i), f(j), f(k));
                solid.clear();
                solid.add_sphere(c, r).unwrap();
                for u in 0..8usize {
                    let cell = [u & 1, u >> 1 & 1, u >> 2 & 1];
                    let lo = grid.origin
                        + v3(
                            cell[0] as f64 * 2.5,
                            cell[1] as f64 * 2.5,
                            cell[2] as f64 * 2.5,
                        );
                    let direct = sphere_box_volume(c, r, lo, lo + grid.spacing).unwrap();
                    let v = solid.volumes()[grid.index(cell[0], cell[1], cell[2])];
                    worst = worst.max((v - direct).abs() / ball(r));
                }
            }
        }
    }
    eprintln!("worst relative difference {worst:e}");
    assert!(worst <= 5e-16, "worst relative difference {worst:e}");
}
