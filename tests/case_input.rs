//! Case input: the TOML case schema, Particle-X's input file (App. B.4) and timeline
//! (App. B.5).
//!
//! Checks:
//! - the thesis's sample input, read as Particle-X prints it and as the converted TOML case,
//!   gives the same case;
//! - the sample timeline's inlet factor is the cubic ramp `300 t² − 2000 t³` up to 0.1 s
//!   (0.5 at 0.05 s, 1 at 0.1 s: exact in binary to round-off, so 1e-12) and 1 afterwards;
//! - each of the eight event types evaluates its stated form;
//! - every file under `fixtures/cases/bad/`, `fixtures/particlex/bad/` and
//!   `fixtures/particlex/bad_timeline/` is refused with the error its first line states
//!   (`# expect: …` / `! expect: …`), and never a panic;
//! - the pre-run warnings: the Δt_max check (Eq. 4.2-21) and the cell-size check.

use std::path::Path;

use magbed::case::particlex::read_input;
use magbed::case::{Case, CaseError, Event, EventKind, Place, Timeline, Variable};

fn fixture(path: &str) -> String {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
    std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{}: {e}", full.display()))
}

#[test]
fn the_sample_input_reads_the_same_both_ways() {
    let toml = Case::thesis_sample();
    let px = read_input(
        &fixture("fixtures/particlex/sample_input.txt"),
        "sample_input.txt",
    )
    .expect("App. B.4 reads");
    let mut from_px = px.case;
    from_px.timeline = Timeline::from_particlex(
        &fixture("fixtures/particlex/sample_timeline.txt"),
        "sample_timeline.txt",
    )
    .expect("App. B.5 reads")
    .events;
    from_px.name = toml.name.clone();
    assert_eq!(from_px, toml);
    // The keys magbed accepts but does not model are listed, not silently dropped.
    for key in [
        "MAXITERENERGY",
        "CHOICEDRAGMODEL",
        "WISDOMLEVEL",
        "FINGERPRINT",
    ] {
        assert!(
            px.notes.iter().any(|n| n.starts_with(key)),
            "{key}: {:?}",
            px.notes
        );
    }
    assert_eq!(toml.particles.count, 48_750);
    assert_eq!(toml.column.cells, [20, 90, 10]);
    assert_eq!(toml.magnetic_field.b0, [0.0, 0.0153, 0.0]);
}

#[test]
fn sample_timeline_ramps_the_inlet_factor() {
    let t = Case::thesis_sample().timeline();
    let schedule = t.inlet_schedule("the sample").unwrap();
    let f = |time: f64| schedule.value(time);
    assert_eq!(f(0.0), 0.0);
    // 300 · 0.05² − 2000 · 0.05³ = 0.75 − 0.25 = 0.5.
    assert!((f(0.05) - 0.5).abs() < 1e-12);
    assert!((f(0.1) - 1.0).abs() < 1e-12);
    assert_eq!(f(5.0), 1.0);
    // Beyond the last event (1 until 60 s) the factor is 1 by default, not the event's law.
    assert_eq!(f(61.0), 1.0);
    assert_eq!(schedule.pieces.len(), 2);
    assert_eq!(t, Timeline::thesis());
}

#[test]
fn the_eight_event_types() {
    let ev = |kind, parameters: Vec<f64>| Event {
        var: Variable::InletFactor,
        start: 1.0,
        end: 3.0,
        kind,
        active: true,
        parameters,
    };
    let t = 2.0;
    let place = Place {
        file: "t.toml".into(),
        line: None,
    };
    let cases = [
        (ev(EventKind::Constant, vec![0.4]), 0.4),
        (ev(EventKind::Linear, vec![0.5, 0.25]), 0.5 + 0.25 * t),
        (ev(EventKind::LinearTwoPoint, vec![0.2, 1.0]), 0.6),
        (
            ev(EventKind::Quadratic, vec![1.0, 2.0, 3.0]),
            1.0 + 2.0 * t + 3.0 * t * t,
        ),
        (
            ev(EventKind::Cubic, vec![1.0, 2.0, 3.0, 4.0]),
            1.0 + 2.0 * t + 3.0 * t * t + 4.0 * t * t * t,
        ),
        (
            ev(EventKind::Exponential, vec![1.0, 2.0, -0.5]),
            1.0 + 2.0 * (-1.0f64).exp(),
        ),
        (
            ev(EventKind::Power, vec![1.0, 2.0, 0.5]),
            1.0 + 2.0 * 2.0f64.sqrt(),
        ),
        (
            ev(EventKind::Sine, vec![0.8, 0.2, 0.0, 62.8318]),
            0.8 + 0.2 * (62.8318f64 * t).sin(),
        ),
    ];
    for (e, expected) in cases {
        let law = e.law(&place).unwrap();
        assert!(
            (law.value(t, e.start, e.end) - expected).abs() < 1e-12,
            "{:?}",
            e.kind
        );
        assert_eq!(
            EventKind::from_particlex(&e.kind.particlex_name().to_lowercase()),
            Some(e.kind)
        );
    }
    // An inactive event is ignored.
    let mut off = ev(EventKind::Constant, vec![0.4]);
    off.active = false;
    let tl = Timeline { events: vec![off] };
    let schedule = tl.inlet_schedule("t.toml").unwrap();
    assert!(schedule.pieces.is_empty());
    assert_eq!(schedule.value(2.0), 1.0);
    // An event with another number of parameters than its type takes is refused, naming the
    // file, the key and what is allowed.
    let wrong = Timeline {
        events: vec![ev(EventKind::Cubic, vec![1.0, 2.0])],
    };
    let e = wrong.inlet_schedule("t.toml").unwrap_err().to_string();
    assert!(
        e.contains("t.toml") && e.contains("PARAMETERS") && e.contains("4 finite numbers"),
        "{e}"
    );
}

/// The expected error of a bad fixture: its first line after `# expect:` or `! expect:`.
fn expected_error(text: &str) -> String {
    let first = text.lines().next().unwrap_or("");
    first
        .trim_start_matches(['#', '!'])
        .trim()
        .strip_prefix("expect:")
        .unwrap_or_else(|| panic!("bad fixture lacks an 'expect:' first line: {first}"))
        .trim()
        .to_string()
}

fn check_bad_dir(dir: &str, read: impl Fn(&str, &str) -> Result<(), CaseError>) -> usize {
    let full = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut files: Vec<_> = std::fs::read_dir(&full)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        let name = path.file_name().unwrap().to_string_lossy().to_string();
        let expected = expected_error(&text);
        let err = read(&text, &name).expect_err(&format!("{name} must be refused"));
        let msg = err.to_string();
        assert!(
            msg.contains(&expected),
            "{name}: got «{msg}», expected it to contain «{expected}»"
        );
        assert!(
            msg.contains(&name),
            "{name}: the error must name the file: {msg}"
        );
    }
    files.len()
}

#[test]
fn bad_toml_cases_are_refused_with_their_stated_error() {
    let n = check_bad_dir("fixtures/cases/bad", |text, name| {
        Case::from_toml(text, name).map(|_| ())
    });
    assert!(n >= 9);
}

#[test]
fn bad_particlex_inputs_are_refused_with_their_stated_error() {
    let n = check_bad_dir("fixtures/particlex/bad", |text, name| {
        read_input(text, name).map(|_| ())
    });
    assert!(n >= 9);
}

#[test]
fn bad_timelines_are_refused_with_their_stated_error() {
    let n = check_bad_dir("fixtures/particlex/bad_timeline", |text, name| {
        Timeline::from_particlex(text, name).map(|_| ())
    });
    assert!(n >= 6);
}

#[test]
fn errors_name_the_line() {
    let text = "[Column]\nCOLUMNX = 0.1\nLVI = twenty\n";
    let err = read_input(text, "in.txt").unwrap_err().to_string();
    assert!(err.starts_with("in.txt:3:"), "{err}");
    assert!(
        err.contains("LVI = twenty") && err.contains("non-negative integer"),
        "{err}"
    );
}

#[test]
fn pre_run_warnings() {
    let mut case = Case::thesis_sample();
    // The sample's DT = 2e-4 s is inside Δt_max = 2.36e-4 s (Eq. 4.2-21) and its cells
    // (5 mm) are larger than a bead (2.63 mm).
    assert!(case.warnings().is_empty(), "{:?}", case.warnings());
    case.control.dt = 3e-4;
    case.column.cells = [40, 180, 20];
    let w = case.warnings();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].contains("Eq. 4.2-21") && w[1].contains("particle diameter"));
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 300, rng_seed: proptest::test_runner::RngSeed::Fixed(45), ..Default::default() })]

    /// Arbitrary text never panics any reader.
    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,400}") {
        let _ = read_input(&text, "fuzz.txt");
        let _ = Timeline::from_particlex(&text, "fuzz.txt");
        let _ = Case::from_toml(&text, "fuzz.toml");
    }

    /// Lines that look like input, with random keys and values, never panic either.
    #[test]
    fn structured_but_wrong_lines_never_panic(
        lines in proptest::collection::vec(("[A-Z]{1,12}", "[-.0-9A-Za-z ]{0,12}"), 0..30)
    ) {
        let mut text = String::from("[Column]\n");
        for (k, v) in &lines {
            text.push_str(&format!("{k} = {v}\n"));
        }
        let _ = read_input(&text, "fuzz.txt");
    }
}

#[test]
fn a_case_round_trips_through_toml() {
    let case = Case::thesis_sample();
    let text = toml::to_string(&case).expect("a case serialises");
    assert_eq!(Case::from_toml(&text, "round-trip.toml").unwrap(), case);
}

#[test]
fn magbed_check_reads_particlex_input_and_refuses_bad_files() {
    let dir = env!("CARGO_MANIFEST_DIR");
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(["check", "--particlex", "--timeline"])
        .arg(format!("{dir}/fixtures/particlex/sample_timeline.txt"))
        .arg(format!("{dir}/fixtures/particlex/sample_input.txt"))
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let printed = String::from_utf8(out.stdout).unwrap();
    let case = Case::from_toml(&printed, "stdout").expect("check prints a valid TOML case");
    assert_eq!(case.particles.count, 48_750);
    assert_eq!(case.timeline.len(), 2);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_magbed"))
        .args(["check"])
        .arg(format!("{dir}/fixtures/cases/bad/negative_dt.toml"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("control.dt"));
}

#[test]
fn the_fluid_inlet_follows_the_case_timeline() {
    use magbed::fluid::InletFactor;
    // App. B.5 read as a timeline and the fluid solver's closed-form ramp 3s² − 2s³,
    // s = t/0.1 s, are the same function (300t² − 2000t³ = 3s² − 2s³): round-off apart.
    let from_case = InletFactor::Schedule(
        Case::thesis_sample()
            .timeline()
            .inlet_schedule("the sample")
            .unwrap(),
    );
    let ramp = InletFactor::CubicRamp { t_ramp: 0.1 };
    for t in [0.0, 0.013, 0.05, 0.0999, 0.1, 0.5, 30.0] {
        assert!((from_case.at(t) - ramp.at(t)).abs() < 1e-12, "t = {t}");
    }
}
