//! `magbed settle`: the case's beads poured at random into the liquid at rest settle into a
//! random packing of frictional spheres, and the bed file it writes starts a run.
//!
//! What a settled bed must show, from published random packings: at jamming, frictional
//! spheres pack from a solid fraction ≈ 0.64 (μ = 0, random close packing) down to ≈ 0.55
//! (μ → ∞, random loose packing), with coordination numbers from ≈ 6 down to ≈ 4 (Silbert,
//! Soft Matter 6, 2918, 2010). The thesis's beads have μ = 0.3 (App. B.4), so the bed's
//! interior — away from the walls' ordering and the loose surface — must lie inside those
//! bounds: voidage in [0.36, 0.45], coordination in [4, 6]. The tolerance is the published
//! range itself; the small bed's interior holds ≈ 200 beads, whose voidage scatters by ≈ 0.01.
//! Its soft contacts (k_n 80 N/m) carry at most a few bead weights in a bed a few beads deep:
//! overlaps stay below 1 % of d_p.
//!
//! The pour of 1000 beads takes 6 s in a release build and over 3 min unoptimised, so it is
//! left out of the default suite: `cargo test --release --test settle -- --ignored` runs it.
//! The default suite checks the same bounds on the sample's settled bed of 48 750 beads that
//! `fixtures/particlex/INPUTPARTLOC.TXT` ships (made by `magbed settle`), and settles a bed of
//! 200 beads for the mechanics (the rest criterion, the bed file, a run started from it).

mod common;

use magbed::analysis::packing::packing_figures;
use magbed::case::{Case, InitialPositions};
use magbed::particles::state::{format_bed, parse_bed};
use magbed::run::RunError;
use magbed::run::settle::{SettleOptions, settle, settling_case};
use magbed::{Vec3, run};

/// 1000 of the thesis's beads in the default case's 0.03 × 0.12 × 0.03 m column, poured from
/// the lowest 0.05 m (a solid fraction of 0.21 there), field off.
fn pour_case() -> Case {
    let mut case = Case::default_case();
    case.particles.count = 1000;
    case.magnetic_field.enabled = false;
    case.method.initial_positions = InitialPositions::Random { height: Some(0.05) };
    case
}

/// The figures a random packing of the thesis's frictional beads must show (module doc).
fn assert_random_packing(f: &magbed::analysis::packing::PackingFigures, what: &str) {
    assert!(f.beads >= 100, "{what}: an interior of {} beads", f.beads);
    assert!(
        (0.36..=0.45).contains(&f.voidage),
        "{what}: interior voidage {}",
        f.voidage
    );
    assert!(
        (4.0..=6.0).contains(&f.coordination),
        "{what}: coordination {}",
        f.coordination
    );
    assert!(
        f.max_overlap < 0.01,
        "{what}: largest overlap {} d_p",
        f.max_overlap
    );
}

#[test]
#[ignore = "3 min unoptimised; cargo test --release --test settle -- --ignored (6 s)"]
fn a_poured_bed_settles_into_a_random_packing_of_frictional_spheres() {
    let case = pour_case();
    let options = SettleOptions::default();
    let (run, report) = settle(
        &case,
        std::path::Path::new("."),
        &options,
        None,
        &mut |_| {},
    )
    .unwrap();
    eprintln!("{report:?}");
    assert!(report.kinetic <= options.tolerance);
    assert!(report.time < 5.0, "settled in {} s", report.time);
    let interior = report.interior.expect("an interior");
    assert_random_packing(&interior, "1000 beads poured");
    // The figures are those of the beads the run holds (recomputed from its state).
    let st = run.engine().state();
    let [lo, hi] = report.interior_box.unwrap();
    let again = packing_figures(
        st.positions(),
        case.particles.radius,
        Vec3::from(lo),
        Vec3::from(hi),
    )
    .unwrap();
    assert_eq!(again, interior);
}

#[test]
fn the_shipped_sample_bed_is_a_random_packing() {
    // The thesis's sample (App. B.4): 48 750 beads of r_p 1.315 mm in 0.10 × 0.45 × 0.05 m,
    // settled by `magbed settle --particlex fixtures/particlex/sample_input.txt
    // --fill-height 0.30 --out fixtures/particlex/INPUTPARTLOC.TXT` (5.78 s simulated, 28 min).
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/fixtures/particlex/INPUTPARTLOC.TXT"
    );
    let bed = magbed::particles::state::read_bed(std::path::Path::new(path)).unwrap();
    assert_eq!(bed.positions.len(), 48_750);
    let r = 1.315e-3;
    // Inside the column, up to the wall overlap the contacts allow (the 2 % of d_p bound of
    // the pair overlaps below: the floor carries the bed's whole weight).
    let reach = r - 0.02 * 2.0 * r;
    for p in &bed.positions {
        assert!(
            p.x >= reach
                && p.x <= 0.1 - reach
                && p.z >= reach
                && p.z <= 0.05 - reach
                && p.y >= reach,
            "bead at {p:?} outside the column"
        );
    }
    // At rest by settle's criterion: the kinetic energy per bead below 1e-6 m g' d_p, i.e. an
    // rms speed below √(2 · 1e-6 · g' d_p) = 8.97e-5 m/s (g' = 9.81 (1 − 997/1181)); a few
    // beads of the surface may move faster than the rms.
    let v = bed.velocities.as_ref().expect("velocities");
    let v2: f64 = v.iter().map(|v| v.norm_squared()).sum();
    let rms = (v2 / v.len() as f64).sqrt();
    let g_reduced = 9.81 * (1.0 - 997.0 / 1181.0);
    assert!(
        rms <= (2.0 * 1e-6 * g_reduced * 2.0 * r).sqrt(),
        "rms speed {rms} m/s"
    );
    let top = bed.positions.iter().map(|p| p.y).fold(0.0, f64::max);
    let margin = 4.0 * r;
    let f = packing_figures(
        &bed.positions,
        r,
        Vec3::new(margin, margin, margin),
        Vec3::new(0.1 - margin, top - 2.0 * margin, 0.05 - margin),
    )
    .unwrap();
    // The bounds of a random packing, but for the overlaps: this bed is 57 beads deep, so a
    // bottom contact carries tens of bead weights (57 W over about three contacts below a
    // bead: 3e-4 N, 0.15 % of d_p at k_n 80 N/m), and a static packing's force network
    // carries up to several times its mean force. Measured: 1.38 % d_p largest, 0.17 % mean.
    assert!(
        f.max_overlap < 0.02,
        "largest overlap {} d_p",
        f.max_overlap
    );
    assert_random_packing(
        &magbed::analysis::packing::PackingFigures {
            max_overlap: 0.0,
            ..f
        },
        "the sample's settled bed",
    );
}

#[test]
fn a_small_pour_comes_to_rest_and_starts_a_run_from_its_file() {
    // 200 beads poured from the lowest 0.02 m: a bed two layers deep, for the mechanics.
    let mut case = pour_case();
    case.particles.count = 200;
    case.method.initial_positions = InitialPositions::Random { height: Some(0.02) };
    let options = SettleOptions::default();
    let mut steps = 0;
    let (run, report) = settle(&case, std::path::Path::new("."), &options, None, &mut |s| {
        steps += 1;
        assert!(s.kinetic.is_finite());
    })
    .unwrap();
    assert_eq!(steps, report.fluid_steps);
    assert!(report.kinetic <= options.tolerance);
    assert!(report.fluid_steps >= options.hold);
    assert_eq!(
        report.interior, None,
        "a bed two layers deep has no interior"
    );
    let st = run.engine().state();
    // At rest: no bead faster than the rms speed of 10 × the tolerance (a few beads may move
    // faster than the rms).
    let g_reduced = 9.81 * (1.0 - 997.0 / 1181.0);
    let v_rms = (2.0 * options.tolerance * g_reduced * 2.63e-3).sqrt();
    let v_max = st.velocities().iter().map(|v| v.norm()).fold(0.0, f64::max);
    assert!(
        v_max < 10.0 * v_rms * (200f64).sqrt(),
        "fastest bead {v_max} m/s"
    );
    let top = st.positions().iter().map(|p| p.y).fold(0.0, f64::max);
    assert!(top < 0.012, "all beads fell: the highest is at {top} m");

    // The bed file of the settled bed reads back bit for bit and starts a run from it.
    let text = format_bed(st.positions(), st.velocities(), "settled");
    let bed = parse_bed(&text, "settled").unwrap();
    assert_eq!(bed.positions, st.positions());
    assert_eq!(bed.velocities.as_deref(), Some(st.velocities()));
    let dir = common::out_dir("settle-start");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("bed.txt"), &text).unwrap();
    let mut from_file = case.clone();
    from_file.method.initial_positions = InitialPositions::File {
        path: "bed.txt".into(),
    };
    let started = run::build(&from_file, &dir).unwrap();
    assert_eq!(started.engine().state().positions(), st.positions());
    assert_eq!(started.engine().state().velocities(), st.velocities());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn settling_closes_the_inlet_and_pours_at_random() {
    let mut case = Case::default_case();
    assert!(case.column.u_inlet > 0.0 && !case.timeline.is_empty());
    let s = settling_case(&case, None);
    assert_eq!(s.column.u_inlet, 0.0);
    assert!(s.timeline.is_empty());
    assert_eq!(
        s.method.initial_positions,
        InitialPositions::Random { height: None }
    );
    // The pour height: the option, else the case's random start, else the column.
    case.method.initial_positions = InitialPositions::Random { height: Some(0.07) };
    let pour = |h| match settling_case(&case, h).method.initial_positions {
        InitialPositions::Random { height } => height,
        other => panic!("{other:?}"),
    };
    assert_eq!(pour(None), Some(0.07));
    assert_eq!(pour(Some(0.05)), Some(0.05));
}

#[test]
fn settle_refuses_options_out_of_range_and_reports_an_unsettled_bed() {
    // Each refusal is a typed error carrying its evidence (the option and the value, the
    // time and the energy reached, the densities), and its message says the same.
    let case = pour_case();
    let base = std::path::Path::new(".");
    let error = |case: &Case, o: SettleOptions| match settle(case, base, &o, None, &mut |_| {}) {
        Ok(_) => panic!("settled against {o:?}"),
        Err(e) => e,
    };
    let bad = |o: SettleOptions| error(&case, o);
    let d = SettleOptions::default();
    let option = |e: &RunError| match e {
        RunError::BadOption { option, value, .. } => (*option, value.clone()),
        other => panic!("{other:?}"),
    };
    let e = bad(SettleOptions {
        tolerance: 0.0,
        ..d.clone()
    });
    assert_eq!(option(&e), ("settle tolerance", "0".to_string()));
    assert!(e.to_string().contains("tolerance 0"), "{e}");
    let e = bad(SettleOptions {
        hold: 0,
        ..d.clone()
    });
    assert_eq!(option(&e), ("settle hold", "0".to_string()));
    let e = bad(SettleOptions {
        max_time: f64::NAN,
        ..d.clone()
    });
    assert_eq!(option(&e), ("settle max time", "NaN s".to_string()));
    assert!(e.to_string().contains("max time NaN"), "{e}");
    // Two fluid steps are not enough for beads that start 0.05 m up to come to rest.
    let e = bad(SettleOptions {
        max_time: 0.02,
        ..d.clone()
    });
    match &e {
        RunError::NotSettled {
            time,
            kinetic,
            tolerance,
        } => {
            // 2 fluid steps of 0.01 s; the time is a sum of steps, so to round-off.
            assert!((time - 0.02).abs() < 1e-12, "{e}");
            assert!(kinetic > tolerance && *tolerance == d.tolerance, "{e}");
        }
        other => panic!("{other:?}"),
    }
    assert!(e.to_string().contains("not at rest after 0.02 s"), "{e}");
    let mut floating = case.clone();
    floating.particles.density = 990.0;
    let e = error(&floating, d.clone());
    assert!(
        matches!(e, RunError::Buoyant { particle_density, fluid_density, .. }
            if particle_density == 990.0 && fluid_density == case.fluid.density),
        "{e:?}"
    );
    assert!(e.to_string().contains("do not settle"), "{e}");
}

#[test]
fn a_signal_stops_the_settling_with_the_bed_reached() {
    // A handler's flag already set (SIGTERM = 15): the settling ends after its first fluid
    // step, says so, and hands back that bed, not an error.
    let case = pour_case();
    let stop = std::sync::atomic::AtomicUsize::new(15);
    let options = SettleOptions::default();
    let (run, report) = settle(
        &case,
        std::path::Path::new("."),
        &options,
        Some(&stop),
        &mut |_| {},
    )
    .unwrap();
    assert_eq!(
        report.status,
        magbed::run::settle::SettleStatus::Interrupted(15)
    );
    assert_eq!(report.fluid_steps, 1);
    assert!(report.kinetic > options.tolerance, "{}", report.kinetic);
    assert_eq!(run.engine().step_count(), 50);
    let header = magbed::run::settle::settled_header(&case, &options, &report);
    assert!(
        header.contains("NOT yet at rest: stopped by signal 15"),
        "{header}"
    );
}

#[test]
fn a_stopped_settling_goes_on_from_its_bed_file() {
    // Stopped after two fluid steps (a set flag), written, then settled on from that file:
    // the second settling starts from the first one's positions and velocities and comes to
    // rest by the same criterion.
    let mut case = pour_case();
    case.particles.count = 200;
    case.method.initial_positions = InitialPositions::Random { height: Some(0.02) };
    let base = std::path::Path::new(".");
    let options = SettleOptions {
        max_time: 0.02,
        ..SettleOptions::default()
    };
    let stop = std::sync::atomic::AtomicUsize::new(0);
    let mut steps = 0;
    let (first, report) = settle(&case, base, &options, Some(&stop), &mut |_| {
        steps += 1;
        if steps == 2 {
            stop.store(2, std::sync::atomic::Ordering::SeqCst);
        }
    })
    .unwrap();
    assert_eq!(report.fluid_steps, 2);
    let st = first.engine().state();
    let dir = common::out_dir("settle-from");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("stopped.txt");
    std::fs::write(
        &file,
        format_bed(st.positions(), st.velocities(), "stopped"),
    )
    .unwrap();
    let on = SettleOptions {
        from: Some(file.display().to_string()),
        ..SettleOptions::default()
    };
    let mut first_step = None;
    let (_, done) = settle(&case, base, &on, None, &mut |s| {
        first_step.get_or_insert(s.kinetic);
    })
    .unwrap();
    assert_eq!(done.status, magbed::run::settle::SettleStatus::Settled);
    assert!(done.kinetic <= on.tolerance);
    // It went on from the moving beads (not from rest on the floor): energy in its first
    // step of the order of the stopped bed's.
    assert!(first_step.unwrap() > 1e-4, "{first_step:?}");
    let header = magbed::run::settle::settled_header(&case, &on, &done);
    assert!(header.contains("settled on from the bed file"), "{header}");
    let _ = std::fs::remove_dir_all(dir);
}
