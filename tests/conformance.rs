//! `magbed conformance write` and `check` (src/oracle/conformance.rs, docs/ORACLE.md):
//! the suite is the same bytes written twice; the reference passes as its own candidate; a
//! candidate off by more than a tolerance fails on that output; the independent NumPy
//! candidate of `examples/conformance_python/` passes, and its deliberately wrong variant
//! (the drag's ε^−β left out) fails on the drag and nothing else; the DEM cases hold the
//! edges they are written for; the fluid case's tolerances hold for solves converged another
//! way and catch solves stopped at the thesis's tolerances.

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
        130,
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
    // It gives the voidage and the fluid forces; the interpolation, the reaction, the DEM,
    // fluid and coupled stages are not given.
    assert_eq!(report["comparisons"].as_array().unwrap().len(), 9, "{text}");
    assert_eq!(
        report["not_given"],
        serde_json::json!([
            "straddling/interpolation",
            "random_coarse/interpolation",
            "random_coarse/reaction",
            "contact_edges/contacts",
            "contact_edges/dipoles",
            "contact_edges/dem_step",
            "dipole_chain/contacts",
            "dipole_chain/dipoles",
            "dipole_chain/dem_step",
            "contact_pack/contacts",
            "contact_pack/dipoles",
            "contact_pack/dem_step",
            "fluid_column/coefficients",
            "fluid_column/fluid_step",
            "coupled_column/coupled_step"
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

fn vec3s(a: &npy::Array) -> Vec<[f64; 3]> {
    a.data.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn norm(a: [f64; 3]) -> f64 {
    dist(a, [0.0; 3])
}

/// The reference springs of `stage_dir` by pair `(i, j)`.
fn springs_by_pair(stage_dir: &Path) -> BTreeMap<(usize, usize), [f64; 3]> {
    let r = stage_dir.join("reference");
    let pairs = npy::read_any(&r, "pairs").unwrap();
    let springs = vec3s(&npy::read_any(&r, "springs").unwrap());
    springs
        .iter()
        .enumerate()
        .map(|(m, s)| {
            let (i, j) = (pairs.data[2 * m] as usize, pairs.data[2 * m + 1] as usize);
            ((i, j), *s)
        })
        .collect()
}

#[test]
fn the_dem_cases_hold_their_edges() {
    // Checked against the contact law's closed forms (Eqs. 2.2-25, 2.2-29, 2.2-31 with K-7)
    // and the dipoles' signs (Eq. 2.2-51), independently of the engine; the tolerance 1e-12
    // relative is round-off (the law's own, a few tens of ulp), a wrong branch misses by
    // 3 % or more.
    let suite = write_suite("dem");
    let (r, k_n, k_t, gamma) = (0.001315, 80.0, 8.0, 0.3);
    // Nothing within 0.1 µm of a threshold: |x_j − x_i| against 2r and 6 r_p, a centre's
    // distance to a wall against r, so no set of contacts or dipole pairs depends on
    // round-off.
    for case in ["contact_edges", "dipole_chain", "contact_pack"] {
        let input = suite.join(case).join("contacts/input");
        let x = vec3s(&npy::read_any(&input, "positions").unwrap());
        let p: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(input.join("parameters.json")).unwrap())
                .unwrap();
        let cutoff = p["dem"]["magnetics"]["cutoff"].as_f64().unwrap();
        assert!((cutoff - 6.0 * r).abs() < 1e-15, "{case}: cutoff {cutoff}");
        let hi: Vec<f64> = (0..3)
            .map(|a| p["dem"]["domain_hi"][a].as_f64().unwrap())
            .collect();
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                let d = dist(x[i], x[j]);
                assert!(
                    (d - 2.0 * r).abs() > 1e-7 && (d - cutoff).abs() > 1e-7,
                    "{case}: beads {i}, {j} at {d}"
                );
            }
            for a in 0..3 {
                for w in [x[i][a], hi[a] - x[i][a]] {
                    assert!((w - r).abs() > 1e-7, "{case}: bead {i} at {w} from a wall");
                }
            }
        }
    }

    let edges = suite.join("contact_edges/contacts");
    let x = vec3s(&npy::read_any(&edges.join("input"), "positions").unwrap());
    let out = springs_by_pair(&edges);
    let overlap = |i: usize, j: usize| 2.0 * r - dist(x[i], x[j]);
    // Touching at rest: in contact, no spring.
    assert_eq!(out.get(&(0, 1)), Some(&[0.0; 3]));
    // Mid-slide: the spring truncated to γ k_n δ_n / k_t along the slip (+x).
    let s = out[&(2, 3)];
    let want = gamma * k_n * overlap(2, 3) / k_t;
    assert!(
        (s[0] - want).abs() < 1e-12 * want && s[1] == 0.0 && s[2] == 0.0,
        "sliding spring {s:?}, want {want}"
    );
    // Just below the limit, at rest: the spring kept as given.
    let s = out[&(4, 5)];
    let want = 0.97 * gamma * k_n * overlap(4, 5) / k_t;
    assert!(
        s[0] == 0.0 && s[1] == 0.0 && (s[2] - want).abs() < 1e-9 * want,
        "sticking spring {s:?}, want about {want}"
    );
    // The old spring out of the tangent plane comes out in it (given from bead 7: the
    // output is seen from bead 6).
    let s = out[&(6, 7)];
    let n: Vec<f64> = (0..3)
        .map(|a| (x[7][a] - x[6][a]) / dist(x[6], x[7]))
        .collect();
    let normal = s[0] * n[0] + s[1] * n[1] + s[2] * n[2];
    assert!(norm(s) > 0.0 && normal.abs() < 1e-12 * norm(s), "{s:?}");
    // The separated pair and the far pair: dropped.
    assert!(
        !out.contains_key(&(8, 9)) && !out.contains_key(&(0, 8)),
        "{out:?}"
    );
    assert_eq!(out.len(), 5, "{out:?}");
    // The walls: the bead on x = 0 sticks (spring kept plus its slip), the corner bead slides
    // on the floor (its spring γ k_n δ/k_t along +x), the bead on x = a touches it.
    let walls = npy::read_any(&edges.join("reference"), "wall_springs").unwrap();
    let w = |i: usize, k: usize| -> [f64; 3] {
        let o = 18 * i + 3 * k;
        [walls.data[o], walls.data[o + 1], walls.data[o + 2]]
    };
    assert!(norm(w(10, 0)) > 0.0);
    let floor = gamma * k_n * (r - x[11][1]) / k_t;
    assert!(
        (w(11, 2)[0] - floor).abs() < 1e-12 * floor && w(11, 2)[1] == 0.0,
        "{:?}, want {floor}",
        w(11, 2)
    );
    // (On x = 0 the corner bead only approaches: no slip, no spring; on z = 0 it slips.)
    assert_eq!(w(11, 0), [0.0; 3]);
    assert!(
        norm(w(11, 4)) > 0.0 && norm(w(13, 1)) > 0.0,
        "{:?} {:?}",
        w(11, 4),
        w(13, 1)
    );

    // The pack: contacts both sticking and sliding (a sliding spring's length is γ|F_n|/k_t,
    // within the normal dashpot's 1 % of γ k_n δ_n/k_t).
    let pack = suite.join("contact_pack/contacts");
    let x = vec3s(&npy::read_any(&pack.join("input"), "positions").unwrap());
    let (mut sliding, mut sticking) = (0, 0);
    for ((i, j), s) in springs_by_pair(&pack) {
        let ratio = norm(s) * k_t / (gamma * k_n * (2.0 * r - dist(x[i], x[j])));
        if (ratio - 1.0).abs() < 0.01 {
            sliding += 1;
        } else {
            assert!(ratio < 0.9, "pair ({i}, {j}): {ratio} of the limit");
            sticking += 1;
        }
    }
    assert!(
        sliding > 10 && sticking > 10,
        "{sliding} sliding, {sticking} sticking"
    );

    // The chain along the field: its ends pulled inwards, its middle's pulls cancelling,
    // the bead beside it pushed away (Eq. 2.2-51), the far one untouched.
    let f = vec3s(&npy::read_any(&suite.join("dipole_chain/dipoles/reference"), "force").unwrap());
    assert!(f[0][1] > 1e-7 && f[4][1] < -1e-7, "{f:?}");
    assert!(f[2][1].abs() < 1e-10 * f[0][1], "{f:?}");
    assert!(f[5][0] > 1e-8, "{f:?}");
    assert_eq!(f[7], [0.0; 3]);

    // A DEM output off by more than its tolerance fails on that output alone.
    let cand = dir("dem-candidate");
    reference_as_candidate(&suite, &cand);
    let at = cand.join("contact_pack/dem_step");
    let mut v = npy::read_any(&at, "velocities").unwrap();
    v.data[7] += 1e-9;
    npy::write(&at, "velocities", &v).unwrap();
    let (ok, text, report) = check(&suite, &cand);
    assert!(!ok, "{text}");
    assert_eq!(
        failed_outputs(&report),
        ["contact_pack/dem_step/velocities"],
        "{text}"
    );
    for d in [suite, cand] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// `fluid_column`'s stage run by magbed from the suite's input with `edit` applied to its
/// case.toml, written as a candidate's outputs into `cand`.
fn resolved_candidate(suite: &Path, cand: &Path, stage: &str, edit: impl Fn(String) -> String) {
    let input = suite.join("fluid_column").join(stage).join("input");
    let changed = cand.join("inputs").join(stage);
    std::fs::create_dir_all(&changed).unwrap();
    for e in std::fs::read_dir(&input).unwrap().flatten() {
        std::fs::copy(e.path(), changed.join(e.file_name())).unwrap();
    }
    let toml = std::fs::read_to_string(changed.join("case.toml")).unwrap();
    let edited = edit(toml.clone());
    assert_ne!(edited, toml, "the edit changed nothing");
    std::fs::write(changed.join("case.toml"), edited).unwrap();
    let out = magbed(&[
        "oracle",
        "stage",
        stage,
        "--in",
        changed.to_str().unwrap(),
        "--out",
        cand.join("fluid_column").join(stage).to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(cand.join("inputs"));
}

/// Replaces the line `key = …` of the TOML section `[section]` by `key = value`.
fn set_key(toml: &str, section: &str, key: &str, value: &str) -> String {
    let mut inside = false;
    toml.lines()
        .map(|l| {
            if l.starts_with('[') {
                inside = l.trim() == format!("[{section}]");
            }
            if inside && l.split('=').next().is_some_and(|k| k.trim() == key) {
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
        + "\n"
}

#[test]
fn the_fluid_cases_bound_convergence_and_catch_a_wrong_output() {
    // What is checked: (1) the momentum systems of fluid_column are strictly diagonally
    // dominant, as the u* tolerance's reason says (margin min(a_P − Σ a_nb) ≥ 5e-3 kg/s);
    // (2) another implementation of the same solves, SOR with other ω (1.2, 0.6, 1.1 for
    // x, y, z, 1.5 for P'), so another path to the converged solution, passes every output
    // of both stages; (3) solves stopped at the thesis's tolerances (0.01 and 0.05 of the
    // first sweep's residual) fail on exactly the outputs that depend on a solve (u*, the
    // y-, z-momentum and P' b, the step's p and u) and pass on the others; (4) one element
    // of a coefficient output and of the step's p moved beyond its tolerance fails on
    // exactly that output.
    let suite = write_suite("fluid");
    let reference = suite.join("fluid_column/coefficients/reference");
    for e in ["x_momentum", "y_momentum", "z_momentum"] {
        let a = |part: &str| npy::read_any(&reference, &format!("{e}_{part}")).unwrap();
        let a_p = a("a_p");
        let nb: Vec<_> = ["a_w", "a_e", "a_s", "a_n", "a_b", "a_f"]
            .iter()
            .map(|p| a(p))
            .collect();
        let margin = (0..a_p.data.len())
            .filter(|&l| a_p.data[l] != 0.0)
            .map(|l| a_p.data[l] - nb.iter().map(|n| n.data[l]).sum::<f64>())
            .fold(f64::INFINITY, f64::min);
        assert!(margin >= 5e-3, "{e}: margin {margin}");
    }

    let other = dir("fluid-other-omega");
    for stage in ["coefficients", "fluid_step"] {
        resolved_candidate(&suite, &other, stage, |t| {
            let t = set_key(&t, "relaxation", "x", "1.2");
            let t = set_key(&t, "relaxation", "y", "0.6");
            let t = set_key(&t, "relaxation", "z", "1.1");
            set_key(&t, "relaxation", "pc", "1.5")
        });
    }
    let (ok, text, report) = check(&suite, &other);
    assert_eq!(
        failed_outputs(&report),
        Vec::<String>::new(),
        "other ω: {text}"
    );
    // Only the fluid case was given: the others are listed as not given, and it passes.
    assert!(ok, "{text}");

    let loose = dir("fluid-thesis-tolerances");
    for stage in ["coefficients", "fluid_step"] {
        resolved_candidate(&suite, &loose, stage, |t| {
            let mut t = t;
            for key in ["ux", "uy", "uz", "mass"] {
                t = set_key(&t, "tolerances.absolute", key, "1e-7");
                let norm = if key == "mass" { "0.05" } else { "0.01" };
                t = set_key(&t, "tolerances.normalized", key, norm);
            }
            t
        });
    }
    let (ok, text, report) = check(&suite, &loose);
    assert!(!ok, "{text}");
    assert_eq!(
        failed_outputs(&report),
        [
            "fluid_column/coefficients/y_momentum_b",
            "fluid_column/coefficients/z_momentum_b",
            "fluid_column/coefficients/pressure_correction_b",
            "fluid_column/coefficients/u_x_star",
            "fluid_column/coefficients/u_y_star",
            "fluid_column/coefficients/u_z_star",
            "fluid_column/fluid_step/p",
            "fluid_column/fluid_step/u_x",
            "fluid_column/fluid_step/u_y",
            "fluid_column/fluid_step/u_z"
        ],
        "{text}"
    );

    // The reference as the candidate, one element moved beyond its tolerance: a_E of
    // x-momentum by 1e-10 of its largest (the tolerance is 1e-14 of a bound about 5 times
    // a_P's largest), the step's p by 1e-6 Pa (its tolerance 4.8e-9 Pa).
    let cand = dir("fluid-perturbed");
    reference_as_candidate(&suite, &cand);
    let at = cand.join("fluid_column/coefficients");
    let mut a_e = npy::read_any(&at, "x_momentum_a_e").unwrap();
    let largest = a_e.data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let l = a_e.data.iter().position(|v| *v != 0.0).unwrap();
    a_e.data[l] += 1e-10 * largest;
    npy::write(&at, "x_momentum_a_e", &a_e).unwrap();
    let at = cand.join("fluid_column/fluid_step");
    let mut p = npy::read_any(&at, "p").unwrap();
    p.data[100] += 1e-6;
    npy::write(&at, "p", &p).unwrap();
    let (ok, text, report) = check(&suite, &cand);
    assert!(!ok, "{text}");
    assert_eq!(
        failed_outputs(&report),
        [
            "fluid_column/coefficients/x_momentum_a_e",
            "fluid_column/fluid_step/p"
        ],
        "{text}"
    );
    for d in [suite, other, loose, cand] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// `coupled_column`'s `coupled_step` run by magbed from the suite's input, the input's
/// case.toml edited by `edit` and its arrays by `perturb`, into `out`; returns `out`.
fn coupled_run(
    suite: &Path,
    out: &Path,
    edit: impl Fn(String) -> String,
    perturb: impl Fn(&str, &mut npy::Array),
) -> PathBuf {
    let input = suite.join("coupled_column/coupled_step/input");
    let changed = out.with_extension("input");
    let _ = std::fs::remove_dir_all(&changed);
    std::fs::create_dir_all(&changed).unwrap();
    for e in std::fs::read_dir(&input).unwrap().flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        if let Some(array) = name.strip_suffix(".npy") {
            let mut a = npy::read_any(&input, array).unwrap();
            perturb(array, &mut a);
            npy::write(&changed, array, &a).unwrap();
        } else {
            std::fs::copy(e.path(), changed.join(&name)).unwrap();
        }
    }
    let toml = std::fs::read_to_string(changed.join("case.toml")).unwrap();
    std::fs::write(changed.join("case.toml"), edit(toml)).unwrap();
    let o = magbed(&[
        "oracle",
        "stage",
        "coupled_step",
        "--in",
        changed.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&changed);
    out.to_path_buf()
}

#[test]
fn the_coupled_case_holds_its_margins_and_its_tolerances_catch_a_wrong_step() {
    // What is checked: (1) at the positions of every sub-step of coupled_column (the
    // sub-steps' beads do not depend on DTRATIO: the fluid they meet is the input's, so the
    // stage with DTRATIO k gives the beads after k sub-steps; k = 2 is the case's own) and
    // at its end every pair is more than 1e-9 m
    // from touching or parting and every bead more than 1e-9 m from touching or leaving a
    // wall, as the tolerances' reason says; (2) the same step from inputs each moved by up to
    // 4 ulp (seeded; as a candidate's other order of round-off would) passes every output;
    // (3) the
    // step without the chaining correction (a drag 1/Д times larger) fails on the bed's and
    // the fluid's outputs, and the reference moved by one element fails on that element's
    // output alone.
    let suite = write_suite("coupled");
    let input = suite.join("coupled_column/coupled_step/input");
    let parameters: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(input.join("parameters.json")).unwrap())
            .unwrap();
    let r = parameters["radius"].as_f64().unwrap();
    let hi: Vec<f64> = parameters["dem"]["domain_hi"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let work = dir("coupled-work");
    std::fs::create_dir_all(&work).unwrap();
    let mut margin = f64::INFINITY;
    for k in 0..3 {
        let x = if k == 0 {
            npy::read_any(&input, "positions").unwrap()
        } else {
            let out = coupled_run(
                &suite,
                &work.join(format!("sub{k}")),
                |t| set_key(&t, "control", "dt_ratio", &k.to_string()),
                |_, _| {},
            );
            npy::read_any(&out, "positions").unwrap()
        };
        let x = vec3s(&x);
        for i in 0..x.len() {
            for j in i + 1..x.len() {
                margin = margin.min((dist(x[i], x[j]) - 2.0 * r).abs());
            }
            for a in 0..3 {
                margin = margin
                    .min((x[i][a] - r).abs())
                    .min((hi[a] - x[i][a] - r).abs());
            }
        }
    }
    assert!(
        margin > 1e-9,
        "a contact within {margin:e} m of its threshold"
    );

    // The drag coefficients K = |F_D|/|u − v| of the beads at the first sub-step, through
    // the voidage, interpolation and fluid-force stages, below the bound the reaction's
    // tolerance is formed with (1e-3 kg/s) by a factor of 5.
    let chain = |name: &str, from: &[(&Path, &str, &str)]| -> PathBuf {
        let (stage_in, stage_out) = (work.join(name).join("in"), work.join(name).join("out"));
        std::fs::create_dir_all(&stage_in).unwrap();
        std::fs::copy(input.join("case.toml"), stage_in.join("case.toml")).unwrap();
        for (folder, array, as_name) in from {
            let a = npy::read_any(folder, array).unwrap();
            npy::write(&stage_in, as_name, &a).unwrap();
        }
        let o = magbed(&[
            "oracle",
            "stage",
            name,
            "--in",
            stage_in.to_str().unwrap(),
            "--out",
            stage_out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        stage_out
    };
    let void = chain("voidage", &[(&input, "positions", "positions")]);
    let mut from: Vec<(&Path, &str, &str)> = vec![
        (&input, "positions", "positions"),
        (&input, "eps", "eps_old"),
        (&void, "eps", "eps"),
    ];
    for axis in ["u_x", "u_y", "u_z"] {
        from.push((&input, axis, axis));
    }
    let at = chain("interpolation", &from);
    let forces = chain(
        "fluid_forces",
        &[
            (&at, "voidage", "voidage"),
            (&at, "fluid_velocity", "fluid_velocity"),
            (&at, "fluid_vorticity", "fluid_vorticity"),
            (&input, "velocities", "velocities"),
            (&input, "spins", "spins"),
        ],
    );
    let drag = vec3s(&npy::read_any(&forces, "drag").unwrap());
    let u = vec3s(&npy::read_any(&at, "fluid_velocity").unwrap());
    let v = vec3s(&npy::read_any(&input, "velocities").unwrap());
    let k_max = (0..drag.len())
        .map(|i| norm(drag[i]) / dist(u[i], v[i]))
        .fold(0.0f64, f64::max);
    assert!(k_max > 1e-6 && k_max < 2e-4, "K up to {k_max:e} kg/s");

    // (2) Every float of every input array moved by up to 4 ulp.
    let cand = dir("coupled-ulp");
    let seed = std::cell::Cell::new(0x9e37_79b9_7f4a_7c15u64);
    let next = || {
        let s = seed
            .get()
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        seed.set(s);
        (s >> 33) as f64 / (1u64 << 31) as f64 * 2.0 - 1.0
    };
    coupled_run(
        &suite,
        &cand.join("coupled_column/coupled_step"),
        |t| t,
        |name, a| {
            if name != "pairs" && name != "clock" {
                for v in &mut a.data {
                    *v *= 1.0 + 4.0 * f64::EPSILON * next();
                }
            }
        },
    );
    let (ok, text, report) = check(&suite, &cand);
    assert!(ok, "4 ulp: {text}");
    assert_eq!(failed_outputs(&report), Vec::<String>::new(), "{text}");

    // (3) Without the chaining correction.
    let wrong = dir("coupled-uncorrected");
    coupled_run(
        &suite,
        &wrong.join("coupled_column/coupled_step"),
        |t| set_key(&t, "method", "drag_correction", "false"),
        |_, _| {},
    );
    let (ok, text, report) = check(&suite, &wrong);
    assert!(!ok, "{text}");
    let failed = failed_outputs(&report);
    for output in ["positions", "velocities", "force", "force_y", "p", "u_y"] {
        let name = format!("coupled_column/coupled_step/{output}");
        assert!(failed.contains(&name), "{name} passed: {text}");
    }
    let moved = dir("coupled-moved");
    reference_as_candidate(&suite, &moved);
    let at = moved.join("coupled_column/coupled_step");
    let mut v = npy::read_any(&at, "velocities").unwrap();
    v.data[7] += 1e-8;
    npy::write(&at, "velocities", &v).unwrap();
    let (ok, text, report) = check(&suite, &moved);
    assert!(!ok, "{text}");
    assert_eq!(
        failed_outputs(&report),
        ["coupled_column/coupled_step/velocities"],
        "{text}"
    );
    for d in [suite, work, cand, wrong, moved] {
        let _ = std::fs::remove_dir_all(d);
    }
}
