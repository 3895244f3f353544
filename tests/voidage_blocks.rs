//! The voidage's block path (`SolidVolume::add_spheres_isa`, Ch. 4.1's solid volume per cell
//! from the exact sphere–box volumes) against the sphere-by-sphere path
//! (`SolidVolume::add_sphere`).
//!
//! Expected and measured: for every instruction set the block path is compiled for that the
//! processor has (`Isa::supported`: SSE2, AVX2, AVX-512F), **bit for bit** the solid volume of
//! every cell that `add_sphere` gives for the same spheres in the same order (tolerance zero:
//! the block path evaluates the same operations on the same numbers, side by side, and adds
//! to the cells in the same order). The spheres are drawn from fixed seeds over grids whose
//! cells are wider than a sphere (at most one plane per axis: the thesis's case, the block's
//! own path) and narrower (several planes: handed to `add_sphere`), including spheres sticking
//! out of the grid, centres exactly on a plane, spheres whose surface touches a plane exactly,
//! blocks longer and shorter than `SPHERE_LANES`. A non-finite centre gives `add_sphere`'s
//! error with the spheres before it added, as `add_sphere` one by one leaves them; a radius
//! ≤ 0 is an error before anything is added.

use magbed::Vec3;
use magbed::kernels::Isa;
use magbed::voidage::{SPHERE_LANES, SolidVolume, UniformGrid};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

const R: f64 = 1.315e-3;

fn reference(grid: UniformGrid, centers: &[Vec3], r: f64) -> (Vec<u64>, Option<String>) {
    let mut solid = SolidVolume::new(grid).unwrap();
    let mut error = None;
    for c in centers {
        if let Err(e) = solid.add_sphere(*c, r) {
            error = Some(e.to_string());
            break;
        }
    }
    (solid.volumes().iter().map(|v| v.to_bits()).collect(), error)
}

fn check(grid: UniformGrid, centers: &[Vec3], r: f64) {
    let (expected, error) = reference(grid, centers, r);
    for isa in Isa::supported() {
        let mut solid = SolidVolume::new(grid).unwrap();
        let got = solid.add_spheres_isa(isa, centers, r);
        assert_eq!(got.err().map(|e| e.to_string()), error, "{isa:?}: error");
        let bits: Vec<u64> = solid.volumes().iter().map(|v| v.to_bits()).collect();
        let first_diff = bits.iter().zip(&expected).position(|(a, b)| a != b);
        assert_eq!(first_diff, None, "{isa:?}: first differing cell");
    }
}

/// A grid of `cells` cells of `spacing` (m) at `origin` (m).
fn grid(origin: [f64; 3], spacing: [f64; 3], cells: [usize; 3]) -> UniformGrid {
    UniformGrid {
        origin: Vec3::from(origin),
        spacing: Vec3::from(spacing),
        cells,
    }
}

/// A centre from fractions of the grid's extent widened by 1.5 r on each side (so that
/// spheres stick out of it), snapped by `snap`: 1 puts coordinate 0 exactly on the plane
/// below, 2 puts the plane below exactly at c − r (the surface touches it), 0 leaves it.
fn center(g: &UniformGrid, f: [f64; 3], snap: [u8; 3], r: f64) -> Vec3 {
    let mut c = Vec3::zeros();
    for a in 0..3 {
        let lo = g.origin[a] - 1.5 * r;
        let len = g.spacing[a] * g.cells[a] as f64 + 3.0 * r;
        let x = lo + f[a] * len;
        let plane = g.origin[a] + ((x - g.origin[a]) / g.spacing[a]).floor() * g.spacing[a];
        c[a] = match snap[a] {
            1 => plane,
            2 => plane + r,
            _ => x,
        };
    }
    c
}

#[test]
fn the_thesis_bed_in_blocks_equals_sphere_by_sphere() {
    // The sample's column (0.10 × 0.45 × 0.05 m on 20 × 90 × 10 cells) with 3 000 beads on a
    // jittered lattice: mostly one plane per axis, some none.
    let g = grid([0.0; 3], [0.005; 3], [20, 90, 10]);
    let mut centers = Vec::new();
    let mut k = 0u64;
    for ix in 0..15 {
        for iy in 0..20 {
            for iz in 0..10 {
                k = k
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                let jitter = (k >> 11) as f64 / (1u64 << 53) as f64;
                centers.push(Vec3::new(
                    0.002 + ix as f64 * 0.0064 + 0.001 * jitter,
                    0.002 + iy as f64 * 0.0061,
                    0.0015 + iz as f64 * 0.0047 + 0.0005 * jitter,
                ));
            }
        }
    }
    check(g, &centers, R);
}

#[test]
fn a_non_finite_centre_gives_add_spheres_error_after_the_spheres_before_it() {
    let g = grid([0.0; 3], [0.005; 3], [4, 4, 4]);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for at in [0, 5, SPHERE_LANES - 1, SPHERE_LANES, SPHERE_LANES + 3] {
            let mut centers: Vec<Vec3> = (0..2 * SPHERE_LANES)
                .map(|k| Vec3::new(0.003 + 0.0004 * k as f64, 0.01, 0.0049))
                .collect();
            centers[at].y = bad;
            check(g, &centers, R);
            // And the error is there (not a silently skipped sphere).
            let mut solid = SolidVolume::new(g).unwrap();
            assert!(solid.add_spheres(&centers, R).is_err());
        }
    }
}

#[test]
fn a_radius_not_above_zero_is_an_error_before_any_sphere() {
    let g = grid([0.0; 3], [0.005; 3], [4, 4, 4]);
    for r in [0.0, -R, f64::NAN] {
        let mut solid = SolidVolume::new(g).unwrap();
        let e = solid
            .add_spheres(&[Vec3::new(0.01, 0.01, 0.01)], r)
            .unwrap_err();
        assert!(e.to_string().contains("radius"), "{e}");
        assert!(solid.volumes().iter().all(|v| *v == 0.0));
    }
}

proptest! {
    #![proptest_config(Config {
        cases: 96,
        rng_seed: RngSeed::Fixed(0x5eed_0b10c),
        ..Config::default()
    })]

    /// Random grids (cells from 0.6 to 4 sphere diameters wide, so some spheres cross two or
    /// more planes along an axis), random spheres, some snapped onto planes.
    #[test]
    fn blocks_equal_sphere_by_sphere(
        origin in prop::array::uniform3(-0.01f64..0.01),
        widths in prop::array::uniform3(1.2f64..8.0),
        cells in prop::array::uniform3(1usize..6),
        spheres in prop::collection::vec(
            (prop::array::uniform3(0.0f64..1.0), prop::array::uniform3(0u8..6)),
            0..90,
        ),
    ) {
        let g = grid(origin, widths.map(|w| w * R), cells);
        let centers: Vec<Vec3> = spheres
            .iter()
            .map(|(f, snap)| center(&g, *f, *snap, R))
            .collect();
        check(g, &centers, R);
    }
}
