//! The fast paths of the coupled step (issue 6) against the plain reference paths they
//! replace, bit for bit:
//! - [`SharedStencils::stencils`] (six 1-D bases shared by the four staggered lattices) equals
//!   [`Lattice::stencil`] of each lattice of [`FluidLattices::new`], inside and outside the
//!   lattices, on random grids, and far outside them (where `⌊s⌋`, taken through `i64`,
//!   saturates as the reference's `usize` does), and on lattices with axes of a single node
//!   (whose corner offset [`SharedStencils`] fixes to 0 once, where the reference decides it
//!   per point);
//! - [`Stencil::interpolate4`] on the packed centre fields equals [`Stencil::interpolate`]
//!   of each field, and [`CentredFields`] packs ε and `∇×u` in that order;
//! - [`FluidStencils::give_force_and_coefficient_packed`] into [`Reactions`] (force and K side
//!   by side per node) equals two [`FluidStencils::give_force`] into separate fields, and
//!   [`FluidStencils::give_force_packed`] one, over several particles in turn (each slot
//!   receives the same products in the same order, so the sums agree exactly);
//! - [`OrthantMemo::volume`], reused over the corner orthants of one sphere as
//!   `SolidVolume::add_sphere` does for a sphere crossing several planes along an axis,
//!   equals [`sphere_orthant_volume`].

use magbed::Vec3;
use magbed::coupling::{CentredFields, FluidLattices, Reactions, SharedStencils, Stencil};
use magbed::fluid::{Field, Grid};
use magbed::voidage::{OrthantMemo, sphere_orthant_volume};
use proptest::prelude::*;

fn bits(s: &Stencil) -> ([usize; 8], [u64; 8]) {
    (s.index, s.weight.map(f64::to_bits))
}

fn grid_strategy() -> impl Strategy<Value = Grid> {
    (
        1usize..6,
        2usize..8,
        1usize..5,
        1e-3f64..1e-2,
        1e-3f64..1e-2,
        1e-3f64..1e-2,
    )
        .prop_map(|(i, j, k, dx, dy, dz)| Grid::new([i, j, k], [dx, dy, dz]).expect("a valid grid"))
}

/// A point given as fractions of the column, from a little below to a little beyond it.
fn point(g: &Grid, f: [f64; 3]) -> Vec3 {
    let e = |a: usize| f[a] * g.cells[a] as f64 * g.spacing[a];
    Vec3::new(e(0), e(1), e(2))
}

/// Sample fields on the grid's lattices with distinct values per node.
fn field(dims: [usize; 3], seed: f64) -> Field {
    let mut n = 0.0;
    Field::from_fn(dims, |_| {
        n += 1.0;
        (seed * n).sin() * 1e-2 + seed
    })
}

fn field_bits(x: &Field) -> Vec<u64> {
    x.data.iter().map(|v| v.to_bits()).collect()
}

fn slot_bits(values: impl Iterator<Item = f64>) -> Vec<u64> {
    values.map(f64::to_bits).collect()
}

/// Points far outside the column (and at infinity): the shared bases clamp to the boundary
/// nodes exactly as [`Lattice::stencil`] does.
#[test]
fn shared_stencils_saturate_as_each_lattice_stencil() {
    let g = Grid::new([4, 7, 3], [2e-3, 3e-3, 5e-3]).expect("a valid grid");
    let lat = FluidLattices::new(&g);
    let shared = SharedStencils::new(&lat).expect("the grid's lattices share their bases");
    let far = [
        -f64::INFINITY,
        -1e300,
        -1e19,
        9.3e18,
        1e19,
        1e300,
        f64::INFINITY,
    ];
    for &x in &far {
        for (a, b) in [(0.5e-2, 1e-2), (x, 1e-2), (0.5e-2, x)] {
            let p = Vec3::new(x, a, b);
            for q in [p, Vec3::new(a, x, b), Vec3::new(a, b, x)] {
                let fast = shared.stencils(q);
                for d in 0..3 {
                    assert_eq!(bits(&fast.velocity[d]), bits(&lat.velocity[d].stencil(q)));
                }
                assert_eq!(bits(&fast.centre), bits(&lat.centre.stencil(q)));
            }
        }
    }
}

proptest! {
    #[test]
    fn shared_stencils_equal_each_lattice_stencil(
        g in grid_strategy(),
        f in prop::array::uniform3(-0.2f64..1.2),
    ) {
        let lat = FluidLattices::new(&g);
        let shared = SharedStencils::new(&lat).expect("the grid's lattices share their bases");
        let p = point(&g, f);
        let fast = shared.stencils(p);
        let plain = lat.stencils(p);
        for d in 0..3 {
            prop_assert_eq!(bits(&fast.velocity[d]), bits(&lat.velocity[d].stencil(p)));
            prop_assert_eq!(bits(&fast.velocity[d]), bits(&plain.velocity[d]));
        }
        prop_assert_eq!(bits(&fast.centre), bits(&lat.centre.stencil(p)));
    }

    #[test]
    fn shared_stencils_equal_each_lattice_stencil_with_single_node_axes(
        g in grid_strategy(),
        f in prop::array::uniform3(-0.2f64..1.2),
        single in prop::array::uniform3(any::<bool>()),
    ) {
        let mut lat = FluidLattices::new(&g);
        for a in (0..3).filter(|&a| single[a]) {
            lat.centre.nodes[a] = 1;
            for v in &mut lat.velocity {
                v.nodes[a] = 1;
            }
        }
        let shared = SharedStencils::new(&lat).expect("the lattices still share their bases");
        let p = point(&g, f);
        let fast = shared.stencils(p);
        for d in 0..3 {
            prop_assert_eq!(bits(&fast.velocity[d]), bits(&lat.velocity[d].stencil(p)));
        }
        prop_assert_eq!(bits(&fast.centre), bits(&lat.centre.stencil(p)));
    }

    #[test]
    fn packed_centre_fields_interpolate_as_each_field(
        g in grid_strategy(),
        f in prop::array::uniform3(-0.2f64..1.2),
        seed in 0.1f64..3.0,
    ) {
        let lat = FluidLattices::new(&g);
        let eps = field(g.cell_dims(), seed);
        let curl = [1.0, 2.0, 3.0].map(|k| field(g.cell_dims(), -seed * k));
        let mut packed = CentredFields::new(&g);
        packed.set_vorticity(&curl);
        packed.set_voidage(&eps);
        let st = lat.centre.stencil(point(&g, f));
        let four = st.interpolate4(packed.values());
        prop_assert_eq!(four[0].to_bits(), st.interpolate(&eps.data).to_bits());
        for k in 0..3 {
            prop_assert_eq!(four[k + 1].to_bits(), st.interpolate(&curl[k].data).to_bits());
        }
    }

    #[test]
    fn packed_give_force_equals_separate_fields(
        g in grid_strategy(),
        points in prop::collection::vec(
            (
                prop::array::uniform3(-0.2f64..1.2),
                prop::array::uniform3(-1e-3f64..1e-3),
                0.0f64..1e-2,
                any::<bool>(),
            ),
            1..6,
        ),
    ) {
        let lat = FluidLattices::new(&g);
        let zero = || [0, 1, 2].map(|d| Field::new(g.face_dims(d), 0.0));
        let (mut force, mut drag) = (zero(), zero());
        let mut packed = Reactions::new(&g);
        for (p, f, k, implicit) in points {
            let st = lat.stencils(point(&g, p));
            let f = Vec3::new(f[0], f[1], f[2]);
            if implicit {
                st.give_force(f, &mut force);
                st.give_force(Vec3::repeat(k), &mut drag);
                st.give_force_and_coefficient_packed(f, k, &mut packed);
            } else {
                st.give_force(f, &mut force);
                st.give_force_packed(f, &mut packed);
            }
        }
        for d in 0..3 {
            prop_assert_eq!(slot_bits(packed.force(d)), field_bits(&force[d]));
            prop_assert_eq!(slot_bits(packed.coefficient(d)), field_bits(&drag[d]));
        }
        packed.clear();
        for d in 0..3 {
            prop_assert!(packed.force(d).chain(packed.coefficient(d)).all(|v| v.to_bits() == 0));
        }
    }

    /// The corner orthants of one sphere cut by up to three planes per axis (`−r` stands for
    /// "no cut", as in `SolidVolume::add_sphere`), in the order the corner lattice visits them.
    #[test]
    fn memoised_orthants_equal_the_plain_ones(
        r in 1e-4f64..1e-2,
        cuts in prop::array::uniform3(prop::collection::vec(-0.999f64..0.999, 0..4)),
        zero in prop::array::uniform3(any::<bool>()),
    ) {
        // Some bounds through the centre exactly (the symmetric half-ball case).
        let coord: Vec<Vec<f64>> = (0..3)
            .map(|a| {
                let mut c = vec![-r];
                c.extend(cuts[a].iter().map(|t| t * r));
                if zero[a] {
                    c.push(0.0);
                }
                c
            })
            .collect();
        let mut memo = OrthantMemo::default();
        for &x in &coord[0] {
            for &y in &coord[1] {
                for &z in &coord[2] {
                    let plain = sphere_orthant_volume(x, y, z, r);
                    prop_assert_eq!(memo.volume(x, y, z, r).to_bits(), plain.to_bits());
                }
            }
        }
        // Once more from the memo alone: the stored values are the same.
        for &x in &coord[0] {
            for &y in &coord[1] {
                for &z in &coord[2] {
                    let plain = sphere_orthant_volume(x, y, z, r);
                    prop_assert_eq!(memo.volume(x, y, z, r).to_bits(), plain.to_bits());
                }
            }
        }
        memo.clear();
        let plain = sphere_orthant_volume(coord[0][0], 0.5 * r, -0.25 * r, r);
        prop_assert_eq!(memo.volume(coord[0][0], 0.5 * r, -0.25 * r, r).to_bits(), plain.to_bits());
    }
}
