//! `magbed conformance write` and `check` (src/oracle/conformance.rs, docs/ORACLE.md):
//! the suite is the same bytes written twice; the reference passes as its own candidate; a
//! candidate off by more than a tolerance fails on that output; the independent NumPy
//! candidate of `examples/conformance_python/` passes, and its deliberately wrong variant
//! (the drag's ε^−β left out) fails on the drag and nothing else.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use magbed::oracle::npy;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-conformance-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn magbed(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(args)
        .output()
        .expect("magbed runs")
}

fn tree(root: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.insert(
                    p.strip_prefix(root).unwrap().to_path_buf(),
                    std::fs::read(&p).unwrap(),
                );
            }
        }
    }
    out
}

fn write_suite(tag: &str) -> PathBuf {
    let d = dir(tag);
    let out = magbed(&["conformance", "write", d.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    d
}

fn check(suite: &Path, candidate: &Path) -> (bool, String, serde_json::Value) {
    let out = magbed(&[
        "conformance",
        "check",
        suite.to_str().unwrap(),
        "--candidate",
        candidate.to_str().unwrap(),
    ]);
    let report: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(candidate.join("conformance_report.json")).unwrap(),
    )
    .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).to_string(),
        report,
    )
}

/// The references of `suite` copied as a candidate's outputs.
fn reference_as_candidate(suite: &Path, to: &Path) {
    for (rel, bytes) in tree(suite) {
        let parts: Vec<_> = rel.components().collect();
        if parts.len() == 4 && parts[2].as_os_str() == "reference" {
            let dest = to.join(parts[0].as_os_str()).join(parts[1].as_os_str());
            std::fs::create_dir_all(&dest).unwrap();
            std::fs::write(dest.join(parts[3].as_os_str()), bytes).unwrap();
        }
    }
}

fn failed_outputs(report: &serde_json::Value) -> Vec<String> {
    report["comparisons"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["verdict"] != "pass")
        .map(|c| {
            format!(
                "{}/{}/{}",
                c["case"].as_str().unwrap(),
                c["stage"].as_str().unwrap(),
                c["output"].as_str().unwrap()
            )
        })
        .collect()
}

#[test]
fn the_suite_written_twice_is_the_same_bytes_and_its_reference_passes() {
    let (a, b) = (write_suite("a"), write_suite("b"));
    let (ta, tb) = (tree(&a), tree(&b));
    assert_eq!(ta.keys().collect::<Vec<_>>(), tb.keys().collect::<Vec<_>>());
    for (k, v) in &ta {
        assert!(v == &tb[k], "{} differs between two writes", k.display());
    }
    // The edge cases are there: a crowded cell near ε 0.3, beads through the walls.
    let eps = npy::read_any(&a.join("dense/voidage/reference"), "eps").unwrap();
    let g = [
        eps.shape[0] as usize,
        eps.shape[1] as usize,
        eps.shape[2] as usize,
    ];
    let interior_min = (1..g[0] - 1)
        .flat_map(|i| (1..g[1] - 1).flat_map(move |j| (1..g[2] - 1).map(move |k| (i, j, k))))
        .map(|(i, j, k)| eps.data[(i * g[1] + j) * g[2] + k])
        .fold(1.0f64, f64::min);
    assert!(
        (0.28..0.35).contains(&interior_min),
        "dense: smallest ε {interior_min}"
    );

    let cand = dir("self");
    reference_as_candidate(&a, &cand);
    let (ok, text, report) = check(&a, &cand);
    assert!(ok, "{text}");
    assert_eq!(
        report["comparisons"].as_array().unwrap().len(),
        21,
        "{text}"
    );

    // One drag component moved by 1e-9 of the array's largest: beyond 1e-12, a failure
    // naming that output only.
    let f = cand.join("force_branches/fluid_forces");
    let mut drag = npy::read_any(&f, "drag").unwrap();
    let scale = drag.data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    drag.data[4] += 1e-9 * scale;
    npy::write(&f, "drag", &drag).unwrap();
    let (ok, text, report) = check(&a, &cand);
    assert!(!ok, "{text}");
    assert_eq!(
        failed_outputs(&report),
        ["force_branches/fluid_forces/drag"],
        "{text}"
    );
    assert_eq!(
        report["comparisons"][18]["worst_index"],
        serde_json::json!([1, 1]),
        "{text}"
    );

    // A stage not given is listed, not failed; nothing given at all fails.
    let empty = dir("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let (ok, text, _) = check(&a, &empty);
    assert!(!ok && text.contains("gave no stage"), "{text}");
    for d in [a, b, cand, empty] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// A Python with NumPy: the system's if it has NumPy, else a virtual environment under the
/// target folder with NumPy installed from PyPI (once; the examples' README says so).
fn python_with_numpy() -> PathBuf {
    let system = PathBuf::from("python3");
    let has_numpy = |py: &Path| {
        Command::new(py)
            .args(["-c", "import numpy"])
            .status()
            .is_ok_and(|s| s.success())
    };
    if has_numpy(&system) {
        return system;
    }
    let venv = Path::new(env!("CARGO_TARGET_TMPDIR")).join("conformance-venv");
    let py = venv.join("bin/python3");
    if !has_numpy(&py) {
        let made = Command::new("python3")
            .args(["-m", "venv", venv.to_str().unwrap()])
            .status()
            .expect("python3 runs");
        assert!(made.success(), "python3 -m venv {} failed", venv.display());
        let pip = Command::new(&py)
            .args(["-m", "pip", "install", "--quiet", "numpy"])
            .status()
            .expect("pip runs");
        assert!(
            pip.success(),
            "pip install numpy into {} failed",
            venv.display()
        );
    }
    py
}

fn python_candidate(py: &Path, suite: &Path, out: &Path, extra: &[&str]) {
    let status = Command::new(py)
        .arg(Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/conformance_python/candidate.py"))
        .arg(suite)
        .arg(out)
        .args(extra)
        .status()
        .expect("the candidate runs");
    assert!(status.success(), "candidate.py {extra:?} failed");
}

#[test]
fn the_numpy_candidate_passes_and_its_wrong_variant_fails_on_the_drag() {
    let py = python_with_numpy();
    let suite = write_suite("python");
    let good = dir("python-good");
    python_candidate(&py, &suite, &good, &[]);
    let (ok, text, report) = check(&suite, &good);
    assert!(ok, "{text}");
    // It gives the voidage and the fluid forces; the interpolation and the reaction are not
    // given.
    assert_eq!(report["comparisons"].as_array().unwrap().len(), 9, "{text}");
    assert_eq!(
        report["not_given"],
        serde_json::json!([
            "straddling/interpolation",
            "random_coarse/interpolation",
            "random_coarse/reaction"
        ])
    );

    let wrong = dir("python-wrong");
    python_candidate(&py, &suite, &wrong, &["--wrong", "drop-voidage-factor"]);
    let (ok, text, report) = check(&suite, &wrong);
    assert!(!ok, "{text}");
    assert_eq!(
        failed_outputs(&report),
        [
            "random_coarse/fluid_forces/drag",
            "force_branches/fluid_forces/drag"
        ],
        "{text}"
    );
    for d in [suite, good, wrong] {
        let _ = std::fs::remove_dir_all(d);
    }
}
