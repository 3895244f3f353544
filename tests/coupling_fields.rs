//! The fluid grid seen from the particles: velocity at a particle from the staggered fields,
//! the reaction force given back to the momentum control volumes, and the voidage field.
//!
//! Exact properties (round-off tolerances):
//! - a velocity field linear in x, y, z set on every staggered node is interpolated exactly at
//!   any point inside the interior lattice;
//! - the force given to the fluid sums, component by component, to the particle's reaction
//!   (momentum conservation between phases), and `Σ_CV F·u = f·u(x_p)` (the power the fluid
//!   receives equals the particle's, the adjoint identity);
//! - the solid volume assigned to cells is `N V_p` to round-off, a bead inside one cell gives
//!   that cell `1 − V_p/ΔV` exactly, and with CELLRATIO 2 a uniform voidage stays uniform.

use magbed::Vec3;
use magbed::coupling::VoidageMap;
use magbed::coupling::fluid_fields::FluidLattices;
use magbed::fluid::{Field, Grid};

fn grid() -> Grid {
    Grid::new([4, 6, 2], [0.005, 0.005, 0.005]).unwrap()
}

/// Centres `first + spacing · (i, j, k)` (m) for `i, j, k` below `n`.
fn cubic_lattice(n: [usize; 3], first: f64, spacing: f64) -> Vec<Vec3> {
    let at = |m: usize| first + spacing * m as f64;
    let mut centres = Vec::new();
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                centres.push(Vec3::new(at(i), at(j), at(k)));
            }
        }
    }
    centres
}

fn linear(p: [f64; 3], d: usize) -> f64 {
    [0.01, 0.02, -0.03][d] + 0.5 * p[0] - 0.25 * p[1] + 0.75 * p[2] * (d as f64 + 1.0)
}

fn staggered_linear(g: &Grid) -> [Field; 3] {
    [0, 1, 2].map(|d| {
        Field::from_fn(g.face_dims(d), |n| {
            linear(g.velocity_node_position(d, n), d)
        })
    })
}

#[test]
fn linear_velocity_is_interpolated_exactly() {
    let g = grid();
    let u = staggered_linear(&g);
    let lat = FluidLattices::new(&g);
    for p in [
        Vec3::new(0.0031, 0.0042, 0.0051),
        Vec3::new(0.0151, 0.0249, 0.0075),
        Vec3::new(0.0101, 0.0133, 0.0026),
    ] {
        let v = lat.stencils(p).velocity(&u);
        for d in 0..3 {
            let exact = linear([p.x, p.y, p.z], d);
            assert!(
                (v[d] - exact).abs() < 1e-15,
                "u_{d} at {p:?}: {} vs {exact}",
                v[d]
            );
        }
    }
}

#[test]
fn the_reaction_force_is_conserved_and_adjoint() {
    let g = grid();
    let u = staggered_linear(&g);
    let lat = FluidLattices::new(&g);
    let mut force = [0, 1, 2].map(|d| Field::new(g.face_dims(d), 0.0));
    let p = Vec3::new(0.0123, 0.0177, 0.0061);
    let f = Vec3::new(1e-5, -2e-5, 3e-6);
    let st = lat.stencils(p);
    st.give_force(f, &mut force);
    let sums: Vec<f64> = force.iter().map(|fl| fl.data.iter().sum()).collect();
    for d in 0..3 {
        assert!((sums[d] - f[d]).abs() <= 1e-15 * f.norm(), "component {d}");
    }
    let power: f64 = (0..3)
        .map(|d| {
            force[d]
                .data
                .iter()
                .zip(&u[d].data)
                .map(|(a, b)| a * b)
                .sum::<f64>()
        })
        .sum();
    assert!((power - f.dot(&st.velocity(&u))).abs() < 1e-18);
}

#[test]
fn voidage_from_particles() {
    let g = grid();
    let r: f64 = 1.315e-3;
    let vp = 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let mut eps = Field::new(g.cell_dims(), 1.0);
    let mut map = VoidageMap::new(&g, 1).unwrap();
    // One bead well inside cell (2, 3, 1), one cut by planes.
    let centres = [
        Vec3::new(0.0075, 0.0125, 0.0025),
        Vec3::new(0.0100, 0.0200, 0.0050),
    ];
    let total = map.compute(&centres, r, &mut eps).unwrap();
    assert!((total - 2.0 * vp).abs() <= 1e-15 * vp);
    assert_eq!(eps.at([2, 3, 1]), 1.0 - vp / g.volume());
    let solid: f64 = (1..=4)
        .flat_map(|i| (1..=6).flat_map(move |j| (1..=2).map(move |k| [i, j, k])))
        .map(|c| (1.0 - eps.at(c)) * g.volume())
        .sum();
    assert!((solid - 2.0 * vp).abs() <= 1e-15 * vp * 10.0);
    // Crowding a cell beyond its volume is an error, not a negative voidage.
    let crowd = vec![Vec3::new(0.0075, 0.0125, 0.0025); 20];
    assert!(map.compute(&crowd, r, &mut eps).is_err());
    assert!(VoidageMap::new(&g, 3).is_err());
}

#[test]
fn cell_ratio_two_keeps_a_uniform_voidage_uniform() {
    let g = Grid::new([4, 4, 4], [0.005, 0.005, 0.005]).unwrap();
    let mut map = VoidageMap::new(&g, 2).unwrap();
    // One bead at the centre of each coarse (10 mm) cell: every coarse cell has the same ε,
    // so the interpolated fine voidage is that value everywhere.
    let centres = cubic_lattice([2, 2, 2], 0.005, 0.01);
    let r: f64 = 1.315e-3;
    let mut eps = Field::new(g.cell_dims(), 1.0);
    map.compute(&centres, r, &mut eps).unwrap();
    let expected = 1.0 - 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) / 1e-6;
    for i in 1..=4 {
        for j in 1..=4 {
            for k in 1..=4 {
                assert!((eps.at([i, j, k]) - expected).abs() < 1e-14, "{i} {j} {k}");
            }
        }
    }
}

#[test]
fn vorticity_of_a_linear_field_is_exact() {
    // u_d = c_d + 0.5 x − 0.25 y + 0.75 (d+1) z: ∇×u = (−0.25 − 1.5, 0.75 − 0.5, 0.5 + 0.25).
    let g = grid();
    let u = staggered_linear(&g);
    let mut curl = [0, 1, 2].map(|_| Field::new(g.cell_dims(), f64::NAN));
    magbed::coupling::fluid_fields::vorticity(&g, &u, &mut curl);
    let exact = [-1.75, 0.25, 0.75];
    for (a, field) in curl.iter().enumerate() {
        for v in &field.data {
            assert!((v - exact[a]).abs() < 1e-12, "component {a}: {v}");
        }
    }
}

#[test]
fn cell_ratio_two_leaves_an_empty_region_at_exactly_one() {
    // The thesis's sample grid (20 × 90 × 10 cells of 5 mm, Table B.4) on 10 mm voidage cells,
    // a layer of beads in the bottom 2 cm and nothing above. Every fine voidage is a convex
    // combination of coarse voidages in (0, 1], so it lies in (0, 1]; above the beads every
    // coarse value is exactly 1, so the fine value is 1 up to the rounding of the eight
    // weights (8 ulp below; never above: the fluid solver refuses ε > 1 by any amount, and an
    // interpolation of ones gave 1 + 2.2e-16 where its weights did not sum to 1).
    let g = Grid::new([20, 90, 10], [0.005, 0.005, 0.005]).unwrap();
    let mut map = VoidageMap::new(&g, 2).unwrap();
    let r: f64 = 1.315e-3;
    let centres = cubic_lattice([30, 5, 15], 0.002, 0.0032);
    let mut eps = Field::new(g.cell_dims(), f64::NAN);
    map.compute(&centres, r, &mut eps).unwrap();
    for i in 1..=20 {
        for j in 1..=90 {
            for k in 1..=10 {
                let e = eps.at([i, j, k]);
                assert!(e > 0.0 && e <= 1.0, "ε = {e:e} at ({i}, {j}, {k})");
                if j > 8 {
                    assert!(
                        1.0 - e <= 8.0 * f64::EPSILON,
                        "empty cell ({i}, {j}, {k}): {e}"
                    );
                }
            }
        }
    }
}
