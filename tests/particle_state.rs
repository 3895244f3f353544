//! The particle state and its initial positions (`magbed::particles::state`; Ch. 4.3.2:
//! the particles start at rest, `v = ω = 0`).
//!
//! Expected:
//! - the hexagonal close pack has every centre at least `a = d_p (1 + gap)` from every other
//!   (to round-off of the coordinates, 10⁻¹² a), lies inside the column with a wall clearance
//!   of a/2, and each bead away from the walls and the top layer touches exactly 12 others at
//!   distance a — the coordination number of a close packing; a box too small is a typed
//!   `Placement` error;
//! - the random fill is reproducible from its seed, differs for another seed, has no overlaps
//!   (every distance ≥ d_p) and keeps whole spheres inside the region; an impossible fill is a
//!   `Placement` error;
//! - positions files: comments, blank lines, commas or spaces are accepted; a bad line names
//!   the file and its 1-based line; a missing file is line 0;
//! - bed files (`INPUTPARTLOC.TXT`, WRITEPARTLOC): `x y z` or `x y z vx vy vz` on every line
//!   alike; a line with another count than the first is refused with its line; what
//!   `format_bed` writes reads back bit for bit (shortest round-trip numbers), header
//!   included as comments;
//! - a new state is at rest; momentum and kinetic energy follow `Σ m v`, `Σ ½ m v² + ½ I ω²`
//!   (by hand for two beads); a re-ordering that is not a permutation is refused.

use magbed::Vec3;
use magbed::particles::state::{
    close_pack, format_bed, parse_bed, parse_positions, random_without_overlap, read_positions,
};
use magbed::particles::{Domain, ParticleError, ParticleState, SplitMix64};
use magbed::properties::Particle;

const D: f64 = 2.63e-3;

#[test]
fn close_pack_is_a_close_packing_inside_the_column() {
    // A narrow column (≈ 140 beads per layer) so that 1000 beads make 7 layers.
    let domain = Domain::new(Vec3::zeros(), Vec3::new(0.03, 0.05, 0.03)).unwrap();
    let gap = 1e-3;
    let a = D * (1.0 + gap);
    let x = close_pack(&domain, 1000, D, gap).unwrap();
    assert_eq!(x.len(), 1000);
    let mut interior_count = 0;
    let top = x.iter().fold(0.0f64, |m, p| m.max(p.y));
    for (i, p) in x.iter().enumerate() {
        for k in 0..3 {
            assert!(
                p[k] >= domain.lo[k] + 0.5 * a - 1e-15 && p[k] <= domain.hi[k] - 0.5 * a + 1e-15
            );
        }
        let mut touching = 0;
        for (j, q) in x.iter().enumerate() {
            if i == j {
                continue;
            }
            let d = (p - q).norm();
            assert!(d >= a * (1.0 - 1e-12), "{i} and {j} at {d:e} < {a:e}");
            if d < a * (1.0 + 1e-9) {
                touching += 1;
            }
        }
        let interior = (0..3)
            .all(|k| p[k] > domain.lo[k] + 2.0 * a && p[k] < domain.hi[k] - 2.0 * a)
            && p.y < top - 2.0 * a;
        if interior {
            interior_count += 1;
            assert_eq!(touching, 12, "bead {i} at {p:?}");
        } else {
            assert!(touching <= 12);
        }
    }
    assert!(interior_count > 50, "{interior_count} interior beads");
    let tiny = Domain::new(Vec3::zeros(), Vec3::repeat(3.0 * D)).unwrap();
    assert!(matches!(
        close_pack(&tiny, 100, D, 0.0),
        Err(ParticleError::Placement { .. })
    ));
    assert!(close_pack(&domain, 0, D, 0.0).unwrap().is_empty());
}

#[test]
fn random_fill_is_reproducible_and_free_of_overlaps() {
    let region = Domain::new(Vec3::zeros(), Vec3::new(0.03, 0.03, 0.02)).unwrap();
    let a = random_without_overlap(&region, 300, D, 42).unwrap();
    let b = random_without_overlap(&region, 300, D, 42).unwrap();
    let c = random_without_overlap(&region, 300, D, 43).unwrap();
    assert_eq!(a, b);
    assert_ne!(a, c);
    for (i, p) in a.iter().enumerate() {
        for k in 0..3 {
            assert!(p[k] >= region.lo[k] + 0.5 * D && p[k] <= region.hi[k] - 0.5 * D);
        }
        for q in &a[i + 1..] {
            assert!((p - q).norm() >= D);
        }
    }
    // 5000 beads in this region would be a volume fraction of 2.6: impossible.
    assert!(matches!(
        random_without_overlap(&region, 5000, D, 1),
        Err(ParticleError::Placement { .. })
    ));
}

#[test]
fn splitmix_is_deterministic_and_in_the_unit_interval() {
    let mut r = SplitMix64::new(7);
    let mut s = SplitMix64::new(7);
    for _ in 0..1000 {
        let u = r.next_f64();
        assert!((0.0..1.0).contains(&u));
        assert_eq!(u, s.next_f64());
    }
}

#[test]
fn positions_files_are_parsed_with_located_errors() {
    let text = "# x y z\n0.01, 0.02, 0.03\n\n  0.04 0.05\t0.06\n";
    let x = parse_positions(text, "bed.csv").unwrap();
    assert_eq!(
        x,
        vec![Vec3::new(0.01, 0.02, 0.03), Vec3::new(0.04, 0.05, 0.06)]
    );
    let bad = |text: &str| match parse_positions(text, "bed.csv") {
        Err(ParticleError::PositionFile { file, line, .. }) => (file, line),
        other => panic!("expected a PositionFile error, got {other:?}"),
    };
    assert_eq!(bad("0 0 0\n1 2\n"), ("bed.csv".to_string(), 2));
    assert_eq!(bad("# c\n0 0 0\n0 0 zero\n"), ("bed.csv".to_string(), 3));
    assert_eq!(bad("inf 0 0\n"), ("bed.csv".to_string(), 1));
    let err = parse_positions("1 2 3 4\n", "bed.csv").unwrap_err();
    assert!(err.to_string().starts_with("bed.csv:1:"));

    let dir = std::env::temp_dir().join(format!("magbed-positions-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bed.txt");
    std::fs::write(&path, text).unwrap();
    assert_eq!(read_positions(&path).unwrap(), x);
    std::fs::remove_file(&path).unwrap();
    match read_positions(&path) {
        Err(ParticleError::PositionFile { line: 0, file, .. }) => {
            assert!(file.ends_with("bed.txt"))
        }
        other => panic!("expected a PositionFile error, got {other:?}"),
    }
    let _ = std::fs::remove_dir(&dir);
}

#[test]
fn state_starts_at_rest_and_sums_by_hand() {
    let b = Particle::thesis();
    let mut s = ParticleState::at_rest(b, vec![Vec3::zeros(), Vec3::new(0.0, 0.01, 0.0)]).unwrap();
    assert!(
        s.velocities()
            .iter()
            .chain(s.spins())
            .all(|v| *v == Vec3::zeros())
    );
    assert_eq!(s.ids(), &[0, 1]);
    s.velocities_mut()[0] = Vec3::new(0.1, 0.0, 0.0);
    s.velocities_mut()[1] = Vec3::new(0.0, -0.2, 0.0);
    s.spins_mut()[1] = Vec3::new(0.0, 0.0, 3.0);
    let m = b.rho_p * std::f64::consts::PI * b.d_p.powi(3) / 6.0;
    let i = 0.4 * m * (0.5 * b.d_p).powi(2);
    let p = s.momentum();
    // Products and one sum: a few ulps.
    assert!((p - Vec3::new(0.1 * m, -0.2 * m, 0.0)).norm() <= 1e-15 * m);
    let ke = 0.5 * m * (0.01 + 0.04) + 0.5 * i * 9.0;
    assert!((s.kinetic_energy() - ke).abs() <= 1e-15 * ke);
    assert!(s.permute(&[0, 0]).is_err());
    assert!(s.permute(&[1]).is_err());
    s.permute(&[1, 0]).unwrap();
    assert_eq!(s.ids(), &[1, 0]);
    assert_eq!(s.velocities()[0], Vec3::new(0.0, -0.2, 0.0));
    assert!(ParticleState::at_rest(b, vec![Vec3::new(f64::NAN, 0.0, 0.0)]).is_err());
}

#[test]
fn column_walls_point_inwards() {
    let w = Domain::column().walls();
    let normals: Vec<Vec3> = w.iter().map(|w| w.normal).collect();
    assert_eq!(
        normals,
        vec![
            Vec3::x(),
            -Vec3::x(),
            Vec3::y(),
            -Vec3::y(),
            Vec3::z(),
            -Vec3::z()
        ]
    );
    assert_eq!(w[1].point, Vec3::new(0.10, 0.45, 0.05));
    assert!(Domain::new(Vec3::zeros(), Vec3::new(1.0, 0.0, 1.0)).is_err());
}

#[test]
fn extreme_requests_are_errors_not_panics() {
    // A kilometre cube: the hash grid stays O(n) cells.
    let huge = Domain::new(Vec3::zeros(), Vec3::repeat(1.0e3)).unwrap();
    assert_eq!(random_without_overlap(&huge, 10, D, 1).unwrap().len(), 10);
    // More spheres than any box holds: a Placement error once the column is full.
    match close_pack(&Domain::column(), usize::MAX, D, 0.0) {
        Err(ParticleError::Placement { reason }) => {
            // HCP holds one sphere per a³/√2: ≈ 1.7·10⁵ in the column (fewer at the walls).
            let held: f64 = reason.split_whitespace().nth(4).unwrap().parse().unwrap();
            assert!(held > 1.0e5 && held < 1.8e5, "{reason}");
        }
        other => panic!("expected Placement, got {other:?}"),
    }
}

#[test]
fn bed_files_carry_velocities_and_read_back_bit_for_bit() {
    let bed = parse_bed(
        "# a bed\n0.01 0.02 0.03 1 -2 0.5\n0.04,0.05,0.06,0,0,0\n",
        "b.txt",
    )
    .unwrap();
    assert_eq!(
        bed.positions,
        vec![Vec3::new(0.01, 0.02, 0.03), Vec3::new(0.04, 0.05, 0.06)]
    );
    assert_eq!(
        bed.velocities,
        Some(vec![Vec3::new(1.0, -2.0, 0.5), Vec3::zeros()])
    );
    assert_eq!(parse_bed("0 0 0\n", "b.txt").unwrap().velocities, None);
    // Mixed columns: the second bead line has 3 fields where the first had 6.
    match parse_bed("# h\n0 0 0 1 1 1\n0 0 0\n", "b.txt") {
        Err(ParticleError::PositionFile { line, reason, .. }) => {
            assert_eq!(line, 3);
            assert!(reason.contains("first bead line has 6"), "{reason}");
        }
        other => panic!("expected a PositionFile error, got {other:?}"),
    }
    // Values with no short decimal form survive the round trip.
    let mut rng = SplitMix64::new(7);
    let x: Vec<Vec3> = (0..50)
        .map(|_| Vec3::new(rng.next_f64(), rng.next_f64() * 1e-3, -rng.next_f64() / 3.0))
        .collect();
    let v: Vec<Vec3> = (0..50)
        .map(|_| {
            Vec3::new(
                rng.next_f64() * 1e-9,
                0.1 + rng.next_f64(),
                -1e300 * rng.next_f64(),
            )
        })
        .collect();
    let text = format_bed(&x, &v, "two lines\nof header");
    assert!(text.starts_with("# two lines\n# of header\n# x y z (m) vx vy vz (m/s)"));
    let back = parse_bed(&text, "b.txt").unwrap();
    assert_eq!(back.positions, x);
    assert_eq!(back.velocities, Some(v));
}
