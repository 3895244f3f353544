//! The fast paths of the coupled step against the plain reference paths they
//! replace, bit for bit:
//! - [`SharedStencils::stencils`] (six 1-D bases shared by the four staggered lattices) equals
//!   [`Lattice::stencil`] of each lattice of [`FluidLattices::new`], inside and outside the
//!   lattices, on random grids, and far outside them (where `⌊s⌋`, taken by 2⁵² rounding,
//!   clamps as the reference's saturating `usize` conversion does), and on lattices with axes
//!   of a single node (whose corner offset [`SharedStencils`] fixes to 0 once, where the reference decides it
//!   per point);
//! - [`Stencil::interpolate4`] on the packed centre fields equals [`Stencil::interpolate`]
//!   of each field, and [`CentredFields`] packs ε and `∇×u` in that order;
//! - [`FluidStencils::give_force_and_coefficient_packed`] into [`Reactions`] (force and K side
//!   by side per node) equals two [`FluidStencils::give_force`] into separate fields, and
//!   [`FluidStencils::give_force_packed`] one, over several particles in turn (each slot
//!   receives the same products in the same order, so the sums agree exactly);
//! - [`StencilBlock`] (the stencils, interpolations and reactions of a block of particles at
//!   once, in vector instructions, for every supported instruction set) equals
//!   [`SharedStencils::stencils`] and the [`FluidStencils`] methods point by point, inside,
//!   outside and far outside the column, at infinity and NaN;
//! - [`OrthantMemo::volume`], reused over the corner orthants of one sphere as
//!   `SolidVolume::add_sphere` does for a sphere crossing several planes along an axis,
//!   equals [`sphere_orthant_volume`].

use magbed::Vec3;
use magbed::coupling::particle_forces::LANES;
use magbed::coupling::{CentredFields, FluidLattices, Reactions, SharedStencils, Stencil};
use magbed::fluid::{Field, Grid};
use magbed::kernels::Isa;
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
    #![proptest_config(ProptestConfig { rng_seed: proptest::test_runner::RngSeed::Fixed(68), ..ProptestConfig::default() })]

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

/// A block of points, each inside, outside or far outside the column (and non-finite), and
/// its point-by-point stencils and interpolations.
fn block_points(g: &Grid, fracs: &[[f64; 3]], far: &[(usize, f64)]) -> Vec<Vec3> {
    let mut x: Vec<Vec3> = fracs.iter().map(|&f| point(g, f)).collect();
    for &(l, v) in far {
        let n = x.len();
        x[l % n][l % 3] = v;
    }
    x
}

/// [`StencilBlock`] (the coupled step's: the stencils, interpolations and reactions of a
/// block of particles at once, in vector instructions) against [`SharedStencils::stencils`]
/// and [`FluidStencils`] point by point, for every supported instruction set: the same
/// indices and weights in every lane and lattice, the same velocity and packed centre
/// fields, and the same reactions, bit for bit. Points run from inside the column to a
/// little outside it, and some lanes are far outside it or infinite (where the block's
/// `⌊s⌋` by 2⁵² rounding must clamp as the conversion does) or NaN.
fn check_block(g: &Grid, x: &[Vec3], seed: f64, forces: &[(Vec3, f64)]) {
    let lat = FluidLattices::new(g);
    let shared = SharedStencils::new(&lat).expect("the grid's lattices share their bases");
    let u = [0, 1, 2].map(|d| field(g.face_dims(d), seed + d as f64));
    let mut packed = CentredFields::new(g);
    packed.set_vorticity(&[1.0, 2.0, 3.0].map(|k| field(g.cell_dims(), -seed * k)));
    packed.set_voidage(&field(g.cell_dims(), 0.5 * seed));
    for isa in Isa::supported() {
        let mut block = shared.new_block();
        shared.fill_block_isa(isa, x, &mut block);
        assert_eq!(block.len(), x.len().min(LANES));
        let mut vel = [[0.0; LANES]; 3];
        block.velocity(&u, &mut vel);
        let mut four = [[0.0; LANES]; 4];
        block.centred4(packed.values(), &mut four);
        let (mut by_point, mut by_block) = (Reactions::new(g), Reactions::new(g));
        for (l, &p) in x.iter().enumerate().take(LANES) {
            let st = shared.stencils(p);
            for d in 0..3 {
                assert_eq!(
                    bits(&block.stencil(d, l)),
                    bits(&st.velocity[d]),
                    "{isa:?} {p:?}"
                );
            }
            assert_eq!(
                bits(&block.stencil(3, l)),
                bits(&st.centre),
                "{isa:?} {p:?}"
            );
            let v = st.velocity(&u);
            for d in 0..3 {
                assert_eq!(vel[d][l].to_bits(), v[d].to_bits(), "{isa:?} {p:?} u_{d}");
            }
            let c = st.centre.interpolate4(packed.values());
            for k in 0..4 {
                assert_eq!(
                    four[k][l].to_bits(),
                    c[k].to_bits(),
                    "{isa:?} {p:?} field {k}"
                );
            }
            if p.iter().all(|a| a.is_finite()) {
                let (f, k) = forces[l % forces.len()];
                if l % 2 == 0 {
                    st.give_force_and_coefficient_packed(f, k, &mut by_point);
                    block.give_force_and_coefficient_packed(l, f, k, &mut by_block);
                } else {
                    st.give_force_packed(f, &mut by_point);
                    block.give_force_packed(l, f, &mut by_block);
                }
            }
        }
        for d in 0..3 {
            assert_eq!(
                slot_bits(by_block.force(d)),
                slot_bits(by_point.force(d)),
                "{isa:?}"
            );
            assert_eq!(
                slot_bits(by_block.coefficient(d)),
                slot_bits(by_point.coefficient(d)),
                "{isa:?}"
            );
        }
    }
}

#[test]
fn a_block_of_stencils_equals_the_stencils_point_by_point_far_outside_and_non_finite() {
    let g = Grid::new([4, 7, 3], [2e-3, 3e-3, 5e-3]).expect("a valid grid");
    let fracs: Vec<[f64; 3]> = (0..LANES)
        .map(|l| {
            let t = l as f64 / LANES as f64;
            [t * 1.4 - 0.2, 1.2 - t * 1.4, 0.5 + 0.6 * (t * 7.0).sin()]
        })
        .collect();
    let far = [
        (0, -f64::INFINITY),
        (1, -1e300),
        (2, -1e19),
        (3, 9.3e18),
        (4, 4.6e15),
        (5, 1e19),
        (6, 1e300),
        (7, f64::INFINITY),
        (8, f64::NAN),
        (9, 2.0f64.powi(52)),
        (10, 2.0f64.powi(53) + 2.0),
    ];
    let forces = [
        (Vec3::new(1e-4, -2e-4, 3e-5), 2e-3),
        (Vec3::new(-1e-5, 0.0, 1e-4), 0.0),
    ];
    check_block(&g, &block_points(&g, &fracs, &far), 1.3, &forces);
    // A short block, and the same points of the pack's lattice nodes exactly.
    check_block(&g, &block_points(&g, &fracs[..5], &[]), 0.7, &forces);
    let nodes: Vec<Vec3> = (0..LANES)
        .map(|l| {
            Vec3::new(
                (l % 5) as f64 * 2e-3,
                (l % 8) as f64 * 1.5e-3,
                (l % 4) as f64 * 2.5e-3,
            )
        })
        .collect();
    check_block(&g, &nodes, 2.1, &forces);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, rng_seed: proptest::test_runner::RngSeed::Fixed(69), ..ProptestConfig::default() })]

    #[test]
    fn a_block_of_stencils_equals_the_stencils_point_by_point(
        g in grid_strategy(),
        fracs in prop::collection::vec(prop::array::uniform3(-0.2f64..1.2), 1..=LANES),
        seed in 0.1f64..3.0,
        forces in prop::collection::vec(
            (prop::array::uniform3(-1e-3f64..1e-3), 0.0f64..1e-2),
            1..4,
        ),
    ) {
        let forces: Vec<(Vec3, f64)> =
            forces.into_iter().map(|(f, k)| (Vec3::new(f[0], f[1], f[2]), k)).collect();
        check_block(&g, &block_points(&g, &fracs, &[]), seed, &forces);
    }
}
