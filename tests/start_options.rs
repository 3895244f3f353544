//! How a run starts and what it leaves for the next one (App. B.2 `CHOICEPARTICLEPOSITION`,
//! `READPARTLOC`, `WRITEPARTLOC`).
//!
//! Expected:
//! - every run ends by writing `final_bed.txt`, a bed file of its final positions and
//!   velocities, the same bits as the state its final checkpoint holds;
//! - a run started from that file starts from those positions and velocities;
//! - the close pack reports its voidage (from its height, and of its interior two diameters
//!   from the walls, the floor and the surface) and, below random close packing (0.36),
//!   warns; the default case's crystal of 3000 beads has an interior of 0.281 ± 0.02
//!   (hexagonal close packing with a 1 % gap is 1 − 0.7405/1.01³ = 0.281; the box cuts the
//!   lattice at arbitrary planes, a few % of a cell), while its height, in a column only 11
//!   diameters wide, reads 0.36 (the walls' gaps); a random start gives no such warning;
//! - Particle-X's `CHOICEPARTICLEPOSITION = 3` reads `INPUTPARTLOC.TXT` beside the input
//!   file when it exists, and falls back to the close pack with a note when it does not.

mod common;

use std::path::Path;

use common::{out_dir, small_case};
use magbed::case::particlex::read_input_file;
use magbed::case::{Case, InitialPositions};
use magbed::particles::state::read_bed;
use magbed::run::case_run::{
    RANDOM_CLOSE_PACKING_VOIDAGE, dense_start_warning, initial_bed, interior_voidage,
    voidage_from_height,
};
use magbed::run::{Checkpoint, Quiet, RunOptions, run_with};

#[test]
fn a_run_leaves_its_final_bed_for_the_next() {
    let out = out_dir("final-bed");
    let case = small_case();
    let options = RunOptions {
        checkpoint_every: Some(1.0),
        ..RunOptions::default()
    };
    let summary = run_with(&case, Path::new("."), &out, &options, None, &mut Quiet).unwrap();
    let path = out.join("final_bed.txt");
    assert_eq!(summary.final_bed.as_deref(), Some(path.to_str().unwrap()));
    let bed = read_bed(&path).unwrap();
    let ck = Checkpoint::read(Path::new(summary.final_checkpoint.as_deref().unwrap())).unwrap();
    let st = ck.state.engine.state();
    assert_eq!(bed.positions, st.positions());
    assert_eq!(bed.velocities.as_deref(), Some(st.velocities()));
    assert!(
        st.velocities().iter().any(|v| v.norm() > 0.0),
        "the beads moved"
    );

    // The next run starts from it.
    let mut next = case.clone();
    next.method.initial_positions = InitialPositions::File {
        path: "final_bed.txt".into(),
    };
    let start = initial_bed(&next, &out).unwrap();
    assert_eq!(start.positions, st.positions());
    let run = magbed::run::build(&next, &out).unwrap();
    assert_eq!(run.engine().state().velocities(), st.velocities());
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn a_crystal_start_is_reported_and_warned_about() {
    let case = Case::default_case();
    assert_eq!(case.method.initial_positions, InitialPositions::ClosePack);
    let bed = initial_bed(&case, Path::new(".")).unwrap();
    let from_height = voidage_from_height(&bed.positions, &case).unwrap();
    let eps = interior_voidage(&bed.positions, &case).unwrap().unwrap();
    assert!(
        (eps - 0.281).abs() < 0.02,
        "the crystal's interior voidage {eps}"
    );
    assert!(from_height > eps, "{from_height} from the height");
    let w = dense_start_warning(&case, eps).expect("a warning");
    assert!(w.contains(&format!("{eps:.3}")), "{w}");
    assert!(w.contains(&RANDOM_CLOSE_PACKING_VOIDAGE.to_string()), "{w}");
    // A run says it too, in its summary.
    let out = out_dir("crystal-start");
    let mut short = case.clone();
    short.control.end_time = 0.01;
    short.output.frame_rate = 0.0;
    let summary = magbed::run::run(&short, Path::new("."), &out, &mut Quiet).unwrap();
    assert_eq!(summary.start_voidage_from_height, from_height);
    assert_eq!(summary.start_voidage_interior, Some(eps));
    assert!(summary.warnings.iter().any(|x| x == &w));
    let _ = std::fs::remove_dir_all(out);
    // A random start is not warned about, whatever its voidage (it has yet to fall).
    let mut random = case.clone();
    random.method.initial_positions = InitialPositions::Random { height: None };
    assert_eq!(dense_start_warning(&random, 0.1), None);
}

#[test]
fn particlex_choice_3_reads_inputpartloc_beside_the_input() {
    let dir = out_dir("inputpartloc");
    std::fs::create_dir_all(&dir).unwrap();
    let input = dir.join("input.txt");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/particlex/sample_input.txt"),
        &input,
    )
    .unwrap();
    // Without the file: the close pack, and a note that says so and how to make one.
    let read = read_input_file(&input).unwrap();
    assert_eq!(
        read.case.method.initial_positions,
        InitialPositions::ClosePack
    );
    assert!(read.positions_from_file);
    let note = read
        .notes
        .iter()
        .find(|n| n.starts_with("CHOICEPARTICLEPOSITION"))
        .unwrap();
    assert!(
        note.contains("does not exist") && note.contains("magbed settle"),
        "{note}"
    );
    // With the file: read from it, relative to the input's folder.
    std::fs::write(dir.join("INPUTPARTLOC.TXT"), "0.05 0.01 0.025\n").unwrap();
    let read = read_input_file(&input).unwrap();
    assert_eq!(
        read.case.method.initial_positions,
        InitialPositions::File {
            path: "INPUTPARTLOC.TXT".into()
        }
    );
    let bed = initial_bed(&read.case, &dir).unwrap();
    assert_eq!(bed.positions, vec![magbed::Vec3::new(0.05, 0.01, 0.025)]);
    // Another choice does not look for it.
    let text = std::fs::read_to_string(&input)
        .unwrap()
        .replace("CHOICEPARTICLEPOSITION = 3", "CHOICEPARTICLEPOSITION = 1");
    std::fs::write(&input, text).unwrap();
    let read = read_input_file(&input).unwrap();
    assert!(!read.positions_from_file);
    assert_eq!(
        read.case.method.initial_positions,
        InitialPositions::ClosePack
    );
    let _ = std::fs::remove_dir_all(dir);
}
