//! `magbed radial`: the radial map (App. E) of a run's checkpoints and its chain signature.
//!
//! What is checked, and why the tolerances:
//! - The chain signature (the contact shell 1.75–2.5 r_p: normalised density within 30° of
//!   the axis over that within 60°–120° of it) of straight chains along the axis is well
//!   above 1, and of the same chains turned across the axis below 1. The beds are built so
//!   that the outcome is fixed by geometry, not by chance: every bead of a chain along the
//!   axis has its two neighbours at exactly 2 r_p and θ = 0, π, while the lateral spacing of
//!   the chains (≥ 2.2 r_p) keeps every other neighbour of the shell beyond θ = 62°, in the
//!   band across. Turned across, the two chain neighbours join the band across and the cone
//!   along holds only neighbours of other chains. The bounds (> 3 and < 0.8) are margins
//!   around the measured 6.4 and 0.63 (fixed seed) that still sit well clear of 1.
//! - An isotropic random packing (hard spheres placed by random sequential addition, fixed
//!   seed) gives a signature of 1 within 4 standard errors of the per-frame signatures
//!   (eight independent frames), and that standard error is small (< 0.05), so the check
//!   has teeth. For a bed with no preferred direction the expectation is exactly 1; 4 σ is
//!   exceeded by chance with probability < 10⁻⁴ (the generator is seeded, so the test is
//!   deterministic anyway).
//! - The command on the checkpoints of a short real run (the embedded default case reduced
//!   to 600 beads and 0.02 s, a checkpoint every 0.01 s) writes its three files, with the
//!   run's CSV columns and as many frames as checkpoints; on the final checkpoint of a run
//!   whose own map holds only its last frame, at the run's 8 r_p, it writes the run's
//!   `radial_map.csv` byte for byte (the same axis, box and sectors: no tolerance).
//! - Bad input (no checkpoint, an unreadable or non-checkpoint file, a checkpoint of
//!   another case, an extent too large for the column, a bad extent, an output folder that
//!   cannot be made) is refused with an error naming the file, and no panic.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use magbed::Vec3;
use magbed::analysis::RadialMap;
use magbed::particles::Domain;
use magbed::particles::state::random_without_overlap;
use magbed::run::checkpoint::{self, Checkpoint};
use magbed::run::radial::signature;
use magbed::run::{Quiet, RunOptions, run_with};

/// xorshift64*: a small deterministic generator.
struct XorShift(u64);
impl XorShift {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
    }
}

const R_P: f64 = 1e-3;
/// The cubic box's side, in particle radii.
const SIDE: f64 = 40.0;

/// A map as `magbed radial --extent 4` makes it: 4 r_p in sectors of r_p/4, 18 of 10°.
fn map() -> RadialMap {
    RadialMap::new(4.0 * R_P, 16, 18).unwrap()
}

fn add(map: &mut RadialMap, positions: &[Vec3]) {
    map.add_frame(
        positions,
        Vec3::y(),
        Vec3::zeros(),
        Vec3::repeat(SIDE * R_P),
    )
    .unwrap();
}

/// Straight chains of touching beads along y in the cube: the chains' (x, z) placed at
/// random at least `2.2 r_p` apart (random sequential addition in the plane), each chain
/// shifted along y by a random fraction of a diameter.
fn chains_along_y(seed: u64) -> Vec<Vec3> {
    let mut rng = XorShift(seed);
    let side = SIDE * R_P;
    let mut lateral: Vec<(f64, f64)> = Vec::new();
    for _ in 0..20_000 {
        let (x, z) = (rng.next() * side, rng.next() * side);
        if lateral
            .iter()
            .all(|&(a, b)| (a - x).powi(2) + (b - z).powi(2) >= (2.2 * R_P).powi(2))
        {
            lateral.push((x, z));
        }
    }
    let mut positions = Vec::new();
    for &(x, z) in &lateral {
        let mut y = rng.next() * 2.0 * R_P;
        while y < side {
            positions.push(Vec3::new(x, y, z));
            y += 2.0 * R_P;
        }
    }
    positions
}

/// Hard spheres of radius r_p placed at random in the cube (random sequential addition, no
/// overlap, the library's `random_without_overlap`, centres anywhere in the cube) up to a
/// solid fraction of about 0.3: a packing with no preferred direction.
fn random_packing(seed: u64) -> Vec<Vec3> {
    let side = SIDE * R_P;
    let target = (0.3 * side.powi(3) / (4.0 / 3.0 * std::f64::consts::PI * R_P.powi(3))) as usize;
    let region = Domain::new(Vec3::repeat(-R_P), Vec3::repeat(side + R_P)).unwrap();
    random_without_overlap(&region, target, 2.0 * R_P, seed).unwrap()
}

#[test]
fn chains_along_the_axis_sign_above_one_and_across_it_below_one() {
    let along = chains_along_y(0x9e37_79b9_7f4a_7c15);
    // The same chains turned by 90° about z: along x, across the y axis.
    let across: Vec<Vec3> = along.iter().map(|p| Vec3::new(p.y, p.x, p.z)).collect();
    let (mut a, mut b) = (map(), map());
    add(&mut a, &along);
    add(&mut b, &across);
    assert!(
        a.centres > 1000 && b.centres > 1000,
        "{} {}",
        a.centres,
        b.centres
    );
    let (sa, sb) = (
        a.chain_signature(R_P).unwrap(),
        b.chain_signature(R_P).unwrap(),
    );
    println!(
        "chains along the axis: signature {sa:.3} (densities {:?}); across: {sb:.3} (densities {:?})",
        a.chain_densities(R_P),
        b.chain_densities(R_P)
    );
    assert!(sa > 3.0, "chains along the axis: {sa}");
    assert!(sb < 0.8, "chains across the axis: {sb}");
}

#[test]
fn an_isotropic_random_packing_signs_one_within_its_standard_error() {
    let mut total = map();
    let mut frames = Vec::new();
    for k in 0..8u64 {
        let mut m = map();
        add(
            &mut m,
            &random_packing(0x2545_f491_4f6c_dd1d ^ ((k + 1) * 0x9e37_79b9)),
        );
        total.merge(&m).unwrap();
        frames.push(m);
    }
    let s = signature(&total, &frames, R_P);
    let (ratio, se) = (s.ratio.unwrap(), s.standard_error.unwrap());
    println!(
        "isotropic packing: signature {ratio:.4} ± {se:.4} over {} frames, {} centres (per frame {:?})",
        frames.len(),
        total.centres,
        s.per_frame
    );
    assert!(se < 0.05, "standard error {se}");
    assert!((ratio - 1.0).abs() < 4.0 * se, "{ratio} ± {se}");
}

#[test]
fn merged_frames_are_the_map_of_the_frames_added_in_turn() {
    // `magbed radial` adds each checkpoint to its own map (for the per-frame signature) and
    // merges them: that must be the map of adding them all to one, exactly (integer counts,
    // the number densities summed in the same order).
    let frames = [random_packing(7), chains_along_y(11), random_packing(13)];
    let mut direct = map();
    let mut merged = map();
    for f in &frames {
        add(&mut direct, f);
        let mut m = map();
        add(&mut m, f);
        merged.merge(&m).unwrap();
    }
    assert_eq!(direct, merged);
    assert!(
        merged
            .merge(&RadialMap::new(4.0 * R_P, 8, 18).unwrap())
            .is_err()
    );
}

fn magbed(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(args)
        .output()
        .unwrap()
}

fn small_run(out: &Path) -> Vec<PathBuf> {
    let mut case = magbed::case::Case::default_case();
    case.particles.count = 600;
    case.control.end_time = 0.02;
    case.output.frame_rate = 0.0;
    let options = RunOptions {
        checkpoint_every: Some(0.01),
        keep_checkpoints: 3,
        stop: None,
    };
    run_with(&case, Path::new("."), out, &options, None, &mut Quiet).unwrap();
    checkpoint::list(&out.join("checkpoints"))
}

#[test]
fn the_command_writes_map_picture_and_summary_from_a_runs_checkpoints() {
    let run = common::out_dir("radial-cmd-run");
    let files = small_run(&run);
    assert!(files.len() >= 2, "{files:?}");
    let out = run.join("radial");
    let mut args = vec!["radial".to_string()];
    args.extend(files.iter().map(|f| f.display().to_string()));
    args.extend([
        "--out".into(),
        out.display().to_string(),
        "--extent".into(),
        "3".into(),
    ]);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let o = magbed(&args);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    println!("{stdout}");
    assert_eq!(stdout.lines().count(), 1, "one line: {stdout}");
    assert!(stdout.contains("chain signature"), "{stdout}");
    let rows = common::numeric_csv(
        &out.join("radial_map.csv"),
        "r_lo_rp,r_hi_rp,theta_lo_deg,theta_hi_deg,mean_count,density",
    );
    assert_eq!(rows.len(), 12 * 18, "r_p/4 × 10° sectors out to 3 r_p");
    assert_eq!(rows.last().unwrap()[1], 3.0);
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("radial_summary.json")).unwrap()).unwrap();
    assert_eq!(summary["frames"], files.len());
    assert!(summary["centres"].as_u64().unwrap() > 0);
    assert_eq!(summary["r_max_rp"], 3.0);
    assert_eq!(
        summary["axis"],
        serde_json::json!([0.0, 1.0, 0.0]),
        "b0 is along y"
    );
    // The run starts from a hexagonal close pack stacked along y, whose neighbours in the
    // next layer lie 35° from the axis: none within 30° yet, so the signature is 0 here,
    // but a number.
    assert!(summary["signature"]["ratio"].as_f64().unwrap() >= 0.0);
    assert!(summary["signature"]["standard_error"].as_f64().is_some());
    let png = image::open(out.join("radial_map.png")).unwrap();
    assert!(png.width() > 500 && png.height() > 500);
    let _ = std::fs::remove_dir_all(run);
}

#[test]
fn on_a_runs_last_checkpoint_the_command_writes_the_runs_own_map() {
    // The default case's 3000 beads for 0.01 s, the run's map of its last frame only
    // (`output.radial_start` at the end): `magbed radial` on the final checkpoint, at the
    // run's 8 r_p, takes the same axis, box and sectors, so the same bytes.
    let run = common::out_dir("radial-cmd-same");
    let mut case = magbed::case::Case::default_case();
    case.control.end_time = 0.01;
    case.output.frame_rate = 0.0;
    case.output.radial_start = 0.01;
    let options = RunOptions {
        checkpoint_every: Some(0.01),
        keep_checkpoints: 1,
        stop: None,
    };
    run_with(&case, Path::new("."), &run, &options, None, &mut Quiet).unwrap();
    let last = checkpoint::list(&run.join("checkpoints")).pop().unwrap();
    let out = run.join("radial");
    let o = magbed(&[
        "radial",
        &last.display().to_string(),
        "--out",
        &out.display().to_string(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(
        std::fs::read(out.join("radial_map.csv")).unwrap(),
        std::fs::read(run.join("radial_map.csv")).unwrap()
    );
    let _ = std::fs::remove_dir_all(run);
}

fn refused(args: &[&str], names: &str, says: &str) {
    let o = magbed(args);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{args:?} accepted");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert!(
        stderr.contains(names),
        "{args:?}: does not name {names}: {stderr}"
    );
    assert!(
        stderr.contains(says),
        "{args:?}: does not say {says}: {stderr}"
    );
}

#[test]
fn bad_input_is_refused_with_the_file_named() {
    let run = common::out_dir("radial-cmd-bad");
    let files = small_run(&run);
    let good = files.last().unwrap().display().to_string();
    let out = run.join("radial").display().to_string();
    refused(&["radial", "--out", &out], "no checkpoint", "mbck");
    let missing = run.join("missing.mbck").display().to_string();
    refused(
        &["radial", &good, &missing, "--out", &out],
        &missing,
        "No such file",
    );
    let garbage = run.join("garbage.mbck");
    std::fs::write(&garbage, b"not a checkpoint").unwrap();
    let garbage = garbage.display().to_string();
    refused(
        &["radial", &garbage, "--out", &out],
        &garbage,
        "not a magbed checkpoint",
    );
    // A checkpoint of another case: the same state, stored with another bead density.
    let mut ck = Checkpoint::read(Path::new(&good)).unwrap();
    let mut other = ck.case(Path::new(&good)).unwrap();
    other.particles.density += 1.0;
    ck.case_toml = checkpoint::case_toml(&other);
    ck.case_hash = checkpoint::case_hash(&other);
    let foreign = run.join("other_case.mbck");
    ck.write(&foreign).unwrap();
    let foreign = foreign.display().to_string();
    refused(
        &["radial", &good, &foreign, "--out", &out],
        &foreign,
        "another case",
    );
    // 40 r_p (52.6 mm) from every wall of a 30 mm column: no centre.
    refused(
        &["radial", &good, "--out", &out, "--extent", "40"],
        &good,
        "extent may be too large",
    );
    refused(
        &["radial", &good, "--out", &out, "--extent", "2.6"],
        "--extent 2.6",
        "0.25",
    );
    refused(
        &["radial", &good, "--out", &out, "--extent", "1"],
        "--extent 1",
        "2.5",
    );
    assert!(!Path::new(&out).join("radial_map.csv").exists());
    // An output folder that cannot be made (under a file).
    let blocked = format!("{garbage}/radial");
    refused(
        &["radial", &good, "--out", &blocked, "--extent", "3"],
        &blocked,
        "cannot write",
    );
    let _ = std::fs::remove_dir_all(run);
}
