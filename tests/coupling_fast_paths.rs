//! The fast paths of the coupled step (issue 6) against the plain reference paths they
//! replace, bit for bit:
//! - [`SharedStencils::stencils`] (six 1-D bases shared by the four staggered lattices) equals
//!   [`Lattice::stencil`] of each lattice of [`FluidLattices::new`], inside and outside the
//!   lattices, on random grids;
//! - [`Stencil::interpolate4`] on the packed centre fields equals [`Stencil::interpolate`]
//!   of each field, and [`CentredFields`] packs ε and `∇×u` in that order;
//! - [`FluidStencils::give_force_and_coefficient`] equals two [`FluidStencils::give_force`];
//! - [`OrthantMemo::volume`], reused over the corner orthants of one sphere as
//!   `SolidVolume::add_sphere` does for a sphere crossing several planes along an axis,
//!   equals [`sphere_orthant_volume`].

use magbed::Vec3;
use magbed::coupling::{CentredFields, FluidLattices, SharedStencils, Stencil};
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
    fn fused_give_force_equals_two_calls(
        g in grid_strategy(),
        f in prop::array::uniform3(-0.2f64..1.2),
        force in prop::array::uniform3(-1e-3f64..1e-3),
        k in 0.0f64..1e-2,
    ) {
        let lat = FluidLattices::new(&g);
        let st = lat.stencils(point(&g, f));
        let start = |seed: f64| [0, 1, 2].map(|d| field(g.face_dims(d), seed + d as f64));
        let (mut a, mut b) = (start(0.3), start(0.7));
        let (mut c, mut e) = (a.clone(), b.clone());
        let force = Vec3::new(force[0], force[1], force[2]);
        st.give_force(force, &mut a);
        st.give_force(Vec3::repeat(k), &mut b);
        st.give_force_and_coefficient(force, k, &mut c, &mut e);
        for d in 0..3 {
            let to_bits = |x: &Field| x.data.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            prop_assert_eq!(to_bits(&a[d]), to_bits(&c[d]));
            prop_assert_eq!(to_bits(&b[d]), to_bits(&e[d]));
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
