//! `magbed plot RUN_DIR` and the pictures every run draws into `RUN_DIR/plots/`: which files,
//! their size, and that they hold a drawing (a white page would not).
//!
//! The run: the embedded default with 300 beads and 0.03 s (a frame per fluid step), too
//! shallow a bed for the radial map, which is drawn from a map written by hand instead.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use magbed::case::Case;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("magbed-plots-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn magbed(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(args)
        .output()
        .expect("run magbed")
}

/// Width, height and the number of distinct colours of a PNG file: a chart's curves, text
/// and mesh give hundreds; a blank page one.
fn picture(path: &Path) -> (u32, u32, usize) {
    let img = image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8();
    let mut colours: Vec<[u8; 3]> = img.pixels().map(|p| p.0).collect();
    colours.sort_unstable();
    colours.dedup();
    (img.width(), img.height(), colours.len())
}

#[test]
fn a_run_draws_its_pictures_and_plot_draws_them_again() {
    let work = dir("run");
    let mut case = Case::default_case();
    case.particles.count = 300;
    case.control.end_time = 0.03;
    case.output.frame_rate = 100.0;
    let file = work.join("small.toml");
    std::fs::write(&file, toml::to_string(&case).unwrap()).unwrap();
    let out = work.join("out");
    let run = magbed(&[
        "run",
        &file.display().to_string(),
        "--out",
        &out.display().to_string(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let plots = out.join("plots");
    for (name, size) in [
        ("timeseries.png", (1000, 1200)),
        ("probe_profile.png", (1200, 800)),
    ] {
        let (w, h, colours) = picture(&plots.join(name));
        assert_eq!((w, h), size, "{name}");
        assert!(colours > 50, "{name}: {colours} colours");
    }
    // A map written by hand (1 everywhere, 10 at contact along the field) in the same
    // folder: `magbed plot` draws the map too, with its colour bar.
    let mut map = String::from("r_lo_rp,r_hi_rp,theta_lo_deg,theta_hi_deg,mean_count,density\n");
    for ir in 0..32 {
        for it in 0..18 {
            let d = if ir == 8 && it == 0 { 10.0 } else { 1.0 };
            map.push_str(&format!(
                "{},{},{},{},0.5,{d}\n",
                ir as f64 * 0.25,
                (ir + 1) as f64 * 0.25,
                it * 10,
                (it + 1) * 10
            ));
        }
    }
    std::fs::write(out.join("radial_map.csv"), map).unwrap();
    std::fs::remove_dir_all(&plots).unwrap();
    let again = magbed(&["plot", &out.display().to_string()]);
    assert!(
        again.status.success(),
        "{}",
        String::from_utf8_lossy(&again.stderr)
    );
    for name in ["timeseries.png", "probe_profile.png", "radial_map.png"] {
        assert!(plots.join(name).is_file(), "{name}");
    }
    let (w, h, colours) = picture(&plots.join("radial_map.png"));
    assert_eq!((w, h), (1000, 900));
    assert!(colours > 50, "radial_map.png: {colours} colours");
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn plot_names_the_file_it_misses() {
    let work = dir("empty");
    let out = magbed(&["plot", &work.display().to_string()]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&work.join("timeseries.csv").display().to_string()),
        "{stderr}"
    );
    let _ = std::fs::remove_dir_all(&work);
}

#[test]
fn plot_draws_one_csv_column_against_another() {
    // A table like App. E's signature.csv: B0 against the chain signature with its standard
    // error, one row with an empty signature (left out, not an error).
    let work = dir("csv");
    let csv = work.join("signature.csv");
    std::fs::write(
        &csv,
        "job,b0_t,signature,signature_se\n\
         a,0.0,0.82,0.009\n\
         b,0.00256,0.95,0.025\n\
         c,0.0051,,\n\
         d,0.0153,1.88,0.008\n",
    )
    .unwrap();
    let path = csv.display().to_string();
    let args = ["plot", &path, "--x", "b0_t", "--y", "signature"];
    let out = magbed(&[&args[..], &["--err", "signature_se"]].concat());
    assert!(out.status.success(), "{out:?}");
    // The default picture beside the CSV, named after it and the y column.
    let (w, h, colours) = picture(&work.join("signature_signature.png"));
    assert_eq!((w, h), (800, 600));
    assert!(colours > 50, "{colours} colours: a blank page?");

    // A column not in the header: the file, the column and the header's columns.
    let out = magbed(&["plot", &path, "--x", "b0", "--y", "signature"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&path) && stderr.contains("no column \"b0\"") && stderr.contains("b0_t"),
        "{stderr}"
    );
    // A cell that is not a number: the file's line and the column.
    std::fs::write(&csv, "b0_t,signature\n0.0,0.82\n0.01,high\n").unwrap();
    let out = magbed(&args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains(&format!("{path}:3")) && stderr.contains("\"high\""),
        "{stderr}"
    );
    // --y without --x is refused by the argument parser.
    assert!(
        !magbed(&["plot", &path, "--y", "signature"])
            .status
            .success()
    );
    let _ = std::fs::remove_dir_all(&work);
}
