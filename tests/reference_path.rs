//! Whole runs on the two coupling paths (`method.coupling_path`): the blocked one (blocks of
//! beads in vector instructions, the default) against the direct one (bead by bead with the
//! model functions themselves: `SolidVolume::add_sphere`, `SharedStencils::stencils`,
//! `fluid_force_composed`, each reaction given to the nodes in bead order after the engine's
//! step). They perform the same IEEE-754 operations in the same order, so a run must end in
//! the same state bit for bit: the same `state_sha256` in `summary.json` (the SHA-256 of the
//! whole engine and fluid state, floats as their bits) and the same `timeseries.csv` and
//! `final_bed.txt`, byte for byte. Tolerance: none — every stage is bit-identical, so any
//! difference is a failure (a reordered sum or a fused multiply–add changes the digest).
//! The engine's own step (contacts, magnetic forces, integration) is the same code on both
//! paths.
//!
//! The case: the embedded default (reduced 8 LPM / 60 A, field on with the chaining drag
//! correction, App. B.2's explicit coupling, zero-gradient particle boundary) with 300 beads
//! and 0.1 s (10 fluid steps of 50 particle steps), only the first and last frames; then the
//! field off, the mirror particle boundary, and the implicit drag, each run both ways.

use std::path::{Path, PathBuf};

use magbed::case::Case;
use magbed::coupling::{CouplingPath, ParticleBoundary};
use magbed::run::{Quiet, run};

/// The small default case of the module doc.
fn case() -> Case {
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.control.end_time = 0.1;
    case.output.frame_rate = 0.0;
    case
}

/// A fresh output folder for `tag` in this process.
fn out_dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-reference-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs `case` on both paths; asserts the same state digest and the same series and final
/// bed, byte for byte. Returns the digest.
fn same_both_ways(tag: &str, mut case: Case) -> String {
    let mut digests = Vec::new();
    let mut dirs = Vec::new();
    for path in [CouplingPath::Blocked, CouplingPath::Direct] {
        case.method.coupling_path = path;
        let out = out_dir(&format!("{tag}-{path:?}"));
        let summary = run(&case, Path::new("."), &out, &mut Quiet).unwrap();
        assert_eq!(summary.fluid_steps, 10, "{tag} {path:?}");
        // The run took the path asked for, and says so in summary.json.
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap())
                .unwrap();
        let name = match path {
            CouplingPath::Blocked => "blocked",
            CouplingPath::Direct => "direct",
        };
        assert_eq!(json["inputs"]["coupling_path"], name, "{tag}");
        digests.push(summary.state_sha256);
        dirs.push(out);
    }
    assert_eq!(
        digests[0], digests[1],
        "{tag}: the final state differs between the blocked and the direct path"
    );
    for file in ["timeseries.csv", "final_bed.txt"] {
        let a = std::fs::read(dirs[0].join(file)).unwrap();
        let b = std::fs::read(dirs[1].join(file)).unwrap();
        assert!(a == b, "{tag}: {file} differs between the paths");
    }
    for d in dirs {
        let _ = std::fs::remove_dir_all(d);
    }
    digests.remove(0)
}

#[test]
fn the_default_case_with_the_field_ends_in_the_same_state_on_both_paths() {
    let with_field = same_both_ways("field", case());
    // The cases below differ from this one; a digest that did not depend on the state would
    // pass every comparison, so the field-off run must end elsewhere.
    let mut off = case();
    off.magnetic_field.enabled = false;
    let without = same_both_ways("no-field", off);
    assert_ne!(with_field, without, "the digest follows the state");
}

#[test]
fn the_mirror_particle_boundary_ends_in_the_same_state_on_both_paths() {
    let mut c = case();
    c.method.particle_boundary = ParticleBoundary::Mirror;
    same_both_ways("mirror", c);
}

#[test]
fn the_implicit_drag_ends_in_the_same_state_on_both_paths() {
    let mut c = case();
    c.method.implicit_drag = true;
    same_both_ways("implicit", c);
    // Only the fluid's side implicit: the particles keep the explicit drag.
    let mut c = case();
    c.method.implicit_drag = true;
    c.method.implicit_drag_particles = false;
    same_both_ways("implicit-fluid", c);
}
