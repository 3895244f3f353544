//! Helpers of the oracle-stage tests (`oracle_stage`, `oracle_dem_stages`,
//! `oracle_coupled_stage`): stage folders, arrays of vectors, bit patterns, the `magbed
//! oracle stage` command and an engine's contact history as the stages' arrays.

use std::path::{Path, PathBuf};
use std::process::Command;

use magbed::Vec3;
use magbed::case::Case;
use magbed::integrators::Integrator;
use magbed::oracle::npy::{self, Array};
use magbed::particles::Engine;

/// A fresh, empty folder for the stage test `tag` of this process.
pub fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-stage-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Vectors as an `(N, 3)` array.
pub fn vectors(v: &[Vec3]) -> Array {
    Array::new(
        &[v.len(), 3],
        v.iter().flat_map(|x| [x[0], x[1], x[2]]).collect(),
    )
}

/// The rows of an `(N, 3)` array as vectors.
pub fn rows(a: &Array) -> Vec<Vec3> {
    a.data
        .chunks_exact(3)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect()
}

/// The bit patterns of numbers.
pub fn bits(a: &[f64]) -> Vec<u64> {
    a.iter().map(|v| v.to_bits()).collect()
}

/// The bit patterns of vectors' components, row by row.
pub fn vbits(v: &[Vec3]) -> Vec<u64> {
    v.iter()
        .flat_map(|x| [x[0], x[1], x[2]])
        .map(f64::to_bits)
        .collect()
}

/// `magbed oracle stage NAME --in input --out output`: whether it succeeded, and its stderr.
pub fn stage(name: &str, input: &Path, output: &Path) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(["oracle", "stage", name, "--in"])
        .arg(input)
        .arg("--out")
        .arg(output)
        .output()
        .expect("magbed runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).to_string(),
    )
}

/// [`stage`], which must succeed.
pub fn run_stage(name: &str, input: &Path, output: &Path) {
    let (ok, err) = stage(name, input, output);
    assert!(ok, "oracle stage {name}: {err}");
}

/// `case` as `input/case.toml` (the folder created).
pub fn write_case(input: &Path, case: &Case) {
    std::fs::create_dir_all(input).unwrap();
    std::fs::write(input.join("case.toml"), toml::to_string(case).unwrap()).unwrap();
}

/// The state of the beads of `engine` into `input`, as every bead stage reads it: `case`,
/// `positions`, `velocities`, `spins`, the contact histories ([`histories`]) and, under
/// Adams–Bashforth 2 after a first step, the previous step's accelerations and velocities.
pub fn write_bead_state(input: &Path, case: &Case, engine: &Engine) {
    write_case(input, case);
    let st = engine.state();
    npy::write(input, "positions", &vectors(st.positions())).unwrap();
    npy::write(input, "velocities", &vectors(st.velocities())).unwrap();
    npy::write(input, "spins", &vectors(st.spins())).unwrap();
    let (pairs, springs, walls) = histories(engine);
    npy::write(input, "pairs", &pairs).unwrap();
    npy::write(input, "springs", &springs).unwrap();
    npy::write(input, "wall_springs", &walls).unwrap();
    if let Some((a, alpha, v)) = st.previous_step()
        && engine.config().integrator == Integrator::AdamsBashforth2
    {
        npy::write(input, "previous_acceleration", &vectors(a)).unwrap();
        npy::write(input, "previous_angular_acceleration", &vectors(alpha)).unwrap();
        npy::write(input, "previous_velocity", &vectors(v)).unwrap();
    }
}

/// The engine's non-zero pair histories as `pairs`, `springs` (array indices, i < j, δ_t seen
/// from i) read from its list, and its wall histories as `wall_springs`.
pub fn histories(engine: &Engine) -> (Array, Array, Array) {
    let c = engine.contacts();
    let h = c.histories();
    let (mut ij, mut s) = (Vec::new(), Vec::new());
    let mut p = 0;
    for i in 0..engine.state().len() {
        for &j in c.list().partners(i) {
            if h[p] != Vec3::zeros() {
                ij.extend([i as f64, j as f64]);
                s.push(h[p]);
            }
            p += 1;
        }
    }
    let walls = engine.state().wall_histories();
    let w: Vec<f64> = walls
        .iter()
        .flat_map(|row| row.iter().flat_map(|h| [h[0], h[1], h[2]]))
        .collect();
    (
        Array::new(&[s.len(), 2], ij),
        vectors(&s),
        Array::new(&[walls.len(), 6, 3], w),
    )
}
