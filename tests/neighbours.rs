//! The O(N) cell-list neighbour search of `magbed::particles::neighbours` (collision partners
//! within 2 r_p, IMF partners within 6 r_p, Ch. 2.2.9 / EQUATIONS.md).
//!
//! Expected:
//! - on random configurations (clustered, uniform and widely spread, which exercises the cap
//!   on the number of cells) the cell list gives **exactly** the all-pairs result, entry by
//!   entry: the same pairs in the same order (both are the sorted half list; any difference
//!   is a missed or spurious pair, so the comparison is exact);
//! - on a simple cubic lattice of n³ points with spacing a, the number of pairs closer than
//!   1.2 a is 3 n²(n − 1) (nearest neighbours along the three axes) and closer than 1.5 a is
//!   3 n²(n − 1) + 6 n (n − 1)² (adding the face diagonals √2 a; the body diagonal √3 a is
//!   outside) — counted by hand;
//! - Verlet skin: a list built with cutoff r_c + s still contains every pair closer than r_c
//!   after every particle moved less than s/2, and `needs_rebuild` reports a move beyond s/2;
//! - the grid never has more than 2N + 64 cells, and its cell order is a permutation;
//! - particles re-sorted into cell order (as the engine does) take the half-stencil path of
//!   `pairs_cell_list` — on the cells of the list's own cutoff, and on a finer grid left by
//!   an earlier build (several cells out along each axis) — and it gives exactly the
//!   all-pairs result too.

use magbed::Vec3;
use magbed::particles::neighbours::Verlet;
use magbed::particles::{CellGrid, NeighbourList, pairs_all_pairs, pairs_cell_list};
use proptest::prelude::*;

fn cell_list(x: &[Vec3], cutoff: f64) -> NeighbourList {
    let mut grid = CellGrid::default();
    let mut out = NeighbourList::default();
    pairs_cell_list(x, cutoff, &mut grid, &mut out);
    out
}

fn lattice(n: usize, a: f64) -> Vec<Vec3> {
    let mut x = Vec::new();
    for k in 0..n {
        for j in 0..n {
            for i in 0..n {
                x.push(Vec3::new(i as f64 * a, j as f64 * a, k as f64 * a));
            }
        }
    }
    x
}

#[test]
fn lattice_pair_counts_match_hand_count() {
    let n = 6;
    let a = 2.63e-3;
    let x = lattice(n, a);
    let nearest = 3 * n * n * (n - 1);
    let with_diagonals = nearest + 6 * n * (n - 1) * (n - 1);
    // Counts are integers: exact.
    assert_eq!(cell_list(&x, 1.2 * a).len(), nearest);
    assert_eq!(cell_list(&x, 1.5 * a).len(), with_diagonals);
    assert_eq!(cell_list(&x, 1.5 * a), pairs_all_pairs(&x, 1.5 * a));
}

#[test]
fn degenerate_inputs_give_empty_lists() {
    assert!(cell_list(&[], 1.0).is_empty());
    let one = [Vec3::zeros()];
    assert!(cell_list(&one, 1.0).is_empty());
    let x = lattice(3, 1.0);
    assert!(cell_list(&x, f64::NAN).is_empty());
    assert!(cell_list(&x, 0.0).is_empty());
    assert_eq!(cell_list(&x, 0.0).particle_count(), x.len());
}

#[test]
fn spread_particles_keep_the_cell_count_bounded() {
    // Two clusters 1 km apart with a 3 mm cutoff: 3·10⁵ cells per axis without the cap.
    let mut x = lattice(4, 2.0e-3);
    x.extend(
        lattice(4, 2.0e-3)
            .iter()
            .map(|p| p + Vec3::new(1.0e3, 0.0, 0.0)),
    );
    let g = CellGrid::build(&x, 3.0e-3);
    let cells: usize = g.dims().iter().product();
    assert!(cells <= 2 * x.len() + 64, "{cells} cells");
    let mut order: Vec<u32> = g.order().to_vec();
    order.sort_unstable();
    assert_eq!(order, (0..x.len() as u32).collect::<Vec<_>>());
    assert_eq!(cell_list(&x, 3.0e-3), pairs_all_pairs(&x, 3.0e-3));
}

fn config() -> impl Strategy<Value = (Vec<Vec3>, f64)> {
    (
        0usize..120,
        prop_oneof![Just(0.01), Just(0.1), Just(1.0e4)],
        0.001f64..0.05,
    )
        .prop_flat_map(|(n, spread, cutoff)| {
            (
                proptest::collection::vec(
                    (0.0..spread, 0.0..spread, 0.0..spread)
                        .prop_map(|(a, b, c)| Vec3::new(a, b, c)),
                    n,
                ),
                Just(cutoff),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(62), ..ProptestConfig::default() })]

    #[test]
    fn cell_list_equals_all_pairs((x, cutoff) in config()) {
        prop_assert_eq!(cell_list(&x, cutoff), pairs_all_pairs(&x, cutoff));
    }

    #[test]
    fn sorted_particles_give_the_all_pairs_result(
        (x, cutoff) in config(),
        fine in 0.2f64..1.0,
    ) {
        // Sort by cells `fine · cutoff` wide, keep that grid, then list at `cutoff` (reusing
        // the finer grid) and at `fine · cutoff` (its own cells).
        let mut grid = CellGrid::build(&x, fine * cutoff);
        let sorted: Vec<Vec3> = grid.order().iter().map(|&k| x[k as usize]).collect();
        grid.rebuild(&sorted, fine * cutoff);
        prop_assert!(grid.is_sorted());
        let fine_dims = grid.dims();
        let mut out = NeighbourList::default();
        pairs_cell_list(&sorted, cutoff, &mut grid, &mut out);
        prop_assert!(grid.is_sorted() && grid.dims() == fine_dims, "the finer grid was reused");
        prop_assert_eq!(&out, &pairs_all_pairs(&sorted, cutoff));
        pairs_cell_list(&sorted, fine * cutoff, &mut grid, &mut out);
        prop_assert_eq!(&out, &pairs_all_pairs(&sorted, fine * cutoff));
        // Unsorted input: the other path, same answer.
        pairs_cell_list(&x, cutoff, &mut grid, &mut out);
        prop_assert_eq!(&out, &pairs_all_pairs(&x, cutoff));
    }

    #[test]
    fn skin_list_holds_all_close_pairs_after_small_moves(
        (x, cutoff) in config(),
        moves in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0, -1.0f64..1.0), 120),
        skin_frac in 0.05f64..0.5,
    ) {
        let skin = skin_frac * cutoff;
        let list = cell_list(&x, cutoff + skin);
        let mut verlet = Verlet::new(skin);
        verlet.built(&x);
        prop_assert!(!verlet.needs_rebuild(&x));
        // Moves of length < s/2: scale each random vector to at most 0.49 s/√3·√3 = 0.49 s.
        let moved: Vec<Vec3> = x
            .iter()
            .zip(&moves)
            .map(|(p, m)| p + Vec3::new(m.0, m.1, m.2) * (0.49 * skin / 3f64.sqrt()))
            .collect();
        prop_assert!(!verlet.needs_rebuild(&moved));
        let listed = list.pairs();
        for (i, j) in pairs_all_pairs(&moved, cutoff).pairs() {
            prop_assert!(listed.binary_search(&(i, j)).is_ok(), "pair ({}, {}) missed", i, j);
        }
        if let Some(p) = moved.first() {
            let mut far = moved.clone();
            far[0] = p + Vec3::new(0.51 * skin, 0.0, 0.0);
            let mut v2 = Verlet::new(skin);
            v2.built(&moved);
            prop_assert!(v2.needs_rebuild(&far));
        }
    }
}
