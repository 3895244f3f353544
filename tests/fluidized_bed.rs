//! A bed of the thesis's beads fluidized without field in the coupled solver (Fig. 4.1),
//! against the steady-bed model `Д · F_D(ε, u0) = W` with Д = 1 (Eqs. 2.2-10..12,
//! `magbed::bed::steady`, itself pinned against Table 5.1 by `table_5_1_predictions.rs`).
//!
//! Exact expectation: in a steady, uniform bed the fluid's continuity gives the interstitial
//! velocity `u0/ε`, and every bead floats: its Di Felice drag at `(ε, u0/ε)` equals its
//! buoyant weight `W = (ρp − ρf) g V_p`. Under both K-3 formulations the particle side is the
//! same (hydrostatic buoyancy, Eq. 2.2-5), so both must give the same ε; only the pressure
//! differs. At 5 LPM (u0 = 0.0170 m/s, Table 3.1) the steady bed has ε = 0.5766.
//!
//! The tests:
//!
//! 1. `a_fluidized_bed_rests_on_nothing` (CI): the thesis's method from a settled bed at 5
//!    and 8 LPM: the fluid carries the bed's buoyant weight within 2 %, and Δp·A equals it
//!    within 2 % under the consistent form.
//! 2. `a_bed_at_the_steady_voidage_is_carried_by_the_drag` (CI): 288 beads on a simple cubic
//!    lattice whose spacing makes every voidage cell exactly ε = 0.5766 (each cell holds
//!    2 × 2 × 2 whole spheres), with the inlet at u0 from the start, read through the no-slip
//!    mirror. After 0.1 s the fluid has settled to `u0/ε` in the bed and the beads of the
//!    bed's interior cell rows must feel a drag equal to their weight; the mirror's shortfall
//!    beside the walls and at the inlet is pinned.
//! 3. `a_zero_gradient_reading_carries_the_wall_and_bottom_beads` (CI): the same lattice read
//!    through zero-gradient ghosts (the default), on 5 mm and 10 mm voidage cells.
//! 4. `a_packed_bed_expands_to_the_steady_voidage` (`#[ignore]`, ≈ 25 s in release, far
//!    beyond CI in the debug profile): 2000 beads close-packed in a 0.03 × 0.10 × 0.03 m
//!    column fluidized at 5 LPM for 3 s, voidage time-averaged over the last second.
//!    `cargo test --release --test fluidized_bed -- --ignored --nocapture`.
//!
//! What the coupled model gives (findings, docs/DEVIATIONS.md R-14): read through the
//! fluid solver's own ghosts (the no-slip mirror, the superficial inlet velocity, ε = 1 below
//! the inlet), the beads beside the walls and in the first cell row feel 30–70 % of their
//! weight and the floor carries them: 6–10 % of the bed's weight, the bed 12–20 % low.
//! Read through zero-gradient ghosts the bed rests on nothing. The voidage from the 95 % bed
//! height `1 − N V_p/(A H)` reads below the steady-bed value by its definition (centres,
//! 95 %: a uniform bed of 0.5766 in test 4's column reads 0.543).

use std::path::Path;

use magbed::Vec3;
use magbed::bed::steady::{BedProperties, Correction, solve};
use magbed::case::{Case, Formulation, InitialPositions};
use magbed::run::Coupled;

/// 5 LPM of Table 3.1, in the fluidized range without field.
const U0: f64 = 0.0170;

fn steady_voidage() -> f64 {
    solve(&BedProperties::thesis(), U0, 0.0, Correction::None)
        .expect("5 LPM fluidizes the thesis's beads")
        .voidage
}

/// The embedded default case without field, correction or inlet ramp (a constant inlet
/// at `U0`), drag treated implicitly: the explicit coupling of App. B.2 diverges without the
/// field's drag reduction.
fn no_field_case() -> Case {
    let mut case = Case::default_case();
    case.magnetic_field.enabled = false;
    case.method.drag_correction = false;
    case.method.implicit_drag = true;
    case.column.u_inlet = U0;
    case.timeline.clear();
    case.output.frame_rate = 0.0;
    case
}

/// Vertical fluid force over W (the last sub-step's drag + lift, as the engine applied it),
/// summed per fluid cell row, separately for the beads between a side wall and the first
/// cell centres (`ring`, within `half` of a wall) and the others (`inner`).
#[derive(Debug, Clone, Copy, Default)]
struct RowForce {
    inner: (usize, f64),
    ring: (usize, f64),
}

fn add_force_per_row(run: &mut Coupled, cell: f64, width: f64, weight: f64, rows: &mut [RowForce]) {
    let x: Vec<Vec3> = run.engine().state().positions().to_vec();
    let v: Vec<Vec3> = run.engine().state().velocities().to_vec();
    // With the implicit drag the external force holds `K u + lift` and the engine adds
    // `−K v'` at the new velocity: the fluid force the bead felt is their sum.
    let k: Vec<f64> = run.engine_mut().implicit_drag_mut().to_vec();
    let (f_ext, _) = run.engine_mut().external_mut();
    let f: Vec<Vec3> = (0..x.len()).map(|i| f_ext[i] - k[i] * v[i]).collect();
    let half = 0.5 * cell;
    for (p, fi) in x.iter().zip(f.iter()) {
        let j = ((p.y / cell) as usize).min(rows.len() - 1);
        let wall = p.x.min(width - p.x).min(p.z).min(width - p.z);
        let slot = if wall < half {
            &mut rows[j].ring
        } else {
            &mut rows[j].inner
        };
        slot.0 += 1;
        slot.1 += fi.y / weight;
    }
}

fn mean(s: (usize, f64)) -> f64 {
    s.1 / s.0.max(1) as f64
}

/// The lattice bed of `a_bed_at_the_steady_voidage_is_carried_by_the_drag` (288 beads on a
/// simple cubic lattice whose voidage cells are exactly the steady ε, 4 × 8 × 4 cells, the
/// inlet at u0 from the start) run for [`STEPS`] fluid steps with the beads read through
/// `boundary`; the per-row forces of the second half, the run, the cell width, the column
/// width and the number of bed rows.
fn lattice_bed(
    boundary: magbed::coupling::ParticleBoundary,
    cell_ratio: usize,
) -> (Vec<RowForce>, Coupled, f64, f64, usize) {
    let eps = steady_voidage();
    let bead = magbed::properties::Particle::thesis();
    // Simple cubic spacing a with V_p / a³ = 1 − ε; voidage cells of 2a hold 8 whole beads
    // (r = 1.315 mm < a/2 = 1.41 mm), so every bed cell is exactly ε.
    let a = (bead.volume() / (1.0 - eps)).cbrt();
    let cell = 2.0 * a;
    let (nx, ny_bed, ny) = (4, 4, 8);
    let mut positions = String::new();
    let mut count = 0;
    for j in 0..2 * ny_bed {
        for i in 0..2 * nx {
            for k in 0..2 * nx {
                let p = |n: usize| (n as f64 + 0.5) * a;
                positions.push_str(&format!("{} {} {}\n", p(i), p(j), p(k)));
                count += 1;
            }
        }
    }
    let dir = std::env::temp_dir().join(format!(
        "magbed-fluidized-{boundary:?}-{cell_ratio}-{}",
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("lattice.txt"), positions).unwrap();
    let mut case = no_field_case();
    let width = nx as f64 * cell;
    case.particles.count = count;
    case.column.width = width;
    case.column.depth = width;
    case.column.height = ny as f64 * cell;
    case.column.cells = [nx, ny, nx];
    case.column.cell_ratio = cell_ratio;
    case.method.particle_boundary = boundary;
    case.method.initial_positions = InitialPositions::File {
        path: "lattice.txt".into(),
    };
    let mut run = magbed::run::build(&case, &dir).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    // Every bed cell starts at exactly the steady voidage (round-off of the sphere–box
    // volumes): the set-up is what the test claims. (With 10 mm voidage cells the top
    // fluid row of the bed interpolates toward the empty cells above it.)
    for j in 1..=ny_bed + 1 - cell_ratio {
        let e = run.fluid().state.eps.at([2, j, 2]);
        assert!((e - eps).abs() < 1e-12, "cell row {j}: ε = {e}");
    }
    let weight = (bead.rho_p - 997.0) * 9.81 * bead.volume();
    let mut rows = vec![RowForce::default(); ny_bed];
    for step in 0..STEPS {
        run.fluid_step().unwrap();
        if step >= STEPS / 2 {
            add_force_per_row(&mut run, cell, width, weight, &mut rows);
        }
    }
    (rows, run, cell, width, ny_bed)
}

#[test]
fn a_bed_at_the_steady_voidage_is_carried_by_the_drag() {
    let (rows, run, _cell, _width, ny_bed) =
        lattice_bed(magbed::coupling::ParticleBoundary::Mirror, 1);
    let nx = 4;
    // Continuity: the superficial velocity ε u_y through the interior faces of the bed
    // (faces 1..3, ε on a face the mean of its two cells), averaged over the cross-section,
    // is u0. Tolerance 6 %: the bed is still expanding after its start (the flux falls
    // upward, 0.0168, 0.0164, 0.0161 m/s at faces 1–3: the transient voidage term of
    // Eq. 4.2-19 takes the difference), and the pressure correction stops at its normalised
    // mass tolerance (0.05 of the first residual, App. B.4).
    let s = &run.fluid().state;
    for f in 1..ny_bed {
        let mut flux = 0.0;
        for i in 1..=nx {
            for k in 1..=nx {
                let e = 0.5 * (s.eps.at([i, f, k]) + s.eps.at([i, f + 1, k]));
                flux += e * s.u[1].at([i, f, k]);
            }
        }
        let superficial = flux / (nx * nx) as f64;
        eprintln!("face {f}: superficial velocity {superficial:.5} m/s");
        assert!(
            (superficial / U0 - 1.0).abs() < 0.06,
            "face {f}: superficial velocity {superficial} vs u0 {U0}"
        );
    }
    for (j, r) in rows.iter().enumerate() {
        eprintln!(
            "cell row {}: inner {} bead-samples F/W {:.4}; wall ring {} F/W {:.4}",
            j + 1,
            r.inner.0,
            mean(r.inner),
            r.ring.0,
            mean(r.ring)
        );
    }
    // The inner beads of the two interior rows, where neither the inlet nor the surface
    // enters their stencils: on average the drag carries their weight. Tolerance 15 %: the
    // measured spread (1.00 in row 2, 1.21 in row 3 at 0.05–0.1 s; 1.11 together) is the flow the wall
    // ring gives up (below) moving to the centre; this is the spread the findings explain,
    // not a discretisation error bound.
    let inner = (rows[1].inner.1 + rows[2].inner.1) / (rows[1].inner.0 + rows[2].inner.0) as f64;
    assert!((inner - 1.0).abs() < 0.15, "inner beads F/W = {inner}");
    // Finding R-14 (pinned): a bead within half a cell of a side wall interpolates u_y between
    // the first cell centre and its no-slip mirror ghost (−u): at a/2 = Δ/4 from the wall it
    // sees u/2 (corner beads u/4), and its drag (∝ slip^1.6–1.7 here) drops to ≈ 0.3 of the
    // inner beads'. Asserted: the ring carries less than 0.8 of the inner beads' force in each
    // interior row. The bottom row's inner beads interpolate between the inlet face (u0, not
    // u0/ε) and ε = 1 in the inlet ghost: below 0.8 W.
    for (j, row) in rows.iter().enumerate().take(3).skip(1) {
        let ratio = mean(row.ring) / mean(row.inner);
        assert!(ratio < 0.8, "row {}: ring/inner = {ratio}", j + 1);
    }
    assert!(
        mean(rows[0].inner) < 0.8,
        "bottom row: {}",
        mean(rows[0].inner)
    );
}

/// Fluid steps of the lattice test (0.1 s); forces sampled over the second half.
const STEPS: usize = 10;

/// Mean over time of a few bed figures.
#[derive(Default, Debug)]
struct Averages {
    from_height: f64,
    interior: f64,
    support: f64,
    samples: f64,
}

fn expand(formulation: Formulation) -> Averages {
    let mut case = no_field_case();
    case.method.formulation = formulation;
    case.particles.count = 2000;
    case.column.height = 0.10;
    case.column.cells = [6, 20, 6];
    let mut run = magbed::run::build(&case, Path::new(".")).unwrap();
    let (n, c) = (case.particles.count, &case.column);
    let bead = magbed::properties::Particle::thesis();
    let (vp, area) = (bead.volume(), c.width * c.depth);
    let weight = (bead.rho_p - 997.0) * 9.81 * vp;
    let mut avg = Averages::default();
    for step in 0..300 {
        let report = run.fluid_step().unwrap();
        if step < 200 {
            continue;
        }
        let x = run.engine().state().positions();
        let h = magbed::analysis::bed_height(x, c.width, c.depth, [3, 3], 0.95).unwrap();
        // Interior: beads with centres in 0.2 H .. 0.7 H (away from floor and surface).
        let (lo, hi) = (0.2 * h, 0.7 * h);
        let inside = x.iter().filter(|p| p.y >= lo && p.y < hi).count();
        avg.from_height += 1.0 - n as f64 * vp / (area * h);
        avg.interior += 1.0 - inside as f64 * vp / (area * (hi - lo));
        avg.support += -report.force_on_fluid.y / (n as f64 * weight);
        avg.samples += 1.0;
    }
    let k = 1.0 / avg.samples;
    avg.from_height *= k;
    avg.interior *= k;
    avg.support *= k;
    avg
}

#[test]
#[ignore = "≈ 25 s in release; minutes in the debug profile"]
fn a_packed_bed_expands_to_the_steady_voidage() {
    let eps = steady_voidage();
    // A uniform bed of ε with the 95 % height of its centres: N V_p = (1 − ε) A H,
    // H95 = r + 0.95 (H − 2r); what 1 − N V_p/(A H95) reads for it.
    let (n, area, r) = (2000.0, 0.03 * 0.03, 0.001315);
    let vp = magbed::properties::Particle::thesis().volume();
    let h = n * vp / ((1.0 - eps) * area);
    let uniform_reading = 1.0 - n * vp / (area * (r + 0.95 * (h - 2.0 * r)));
    for formulation in [Formulation::Thesis, Formulation::Consistent] {
        let avg = expand(formulation);
        eprintln!(
            "{formulation:?}: steady ε {eps:.4}; interior {:.4}, from 95 % height {:.4} (a uniform bed reads {uniform_reading:.4}), drag carries {:.3} of the weight",
            avg.interior, avg.from_height, avg.support
        );
        // Tolerance 0.015: the interior count over 0.5 H (about two 10 mm voidage cells)
        // fluctuates by ±0.005 over the averaging second, the beads order in bands at the
        // voidage-cell scale, and the walls (11 d_p apart) loosen the packing next to them.
        assert!(
            (avg.interior - eps).abs() < 0.015,
            "interior voidage {} vs steady {eps}",
            avg.interior
        );
    }
}

/// R-14's first two causes under `method.particle_boundary = "zero-gradient"`: the beads
/// beside the side walls read the fluid as the first cell centres do, and the bottom row the
/// interstitial inlet velocity and its own voidage. On the same lattice bed (every cell at
/// the steady voidage, so every bead's drag should equal its weight), the wall ring now
/// carries what the inner beads carry (ring/inner within 2 %; measured 0.997–1.001 in rows
/// 1–3 on 5 mm voidage cells and 0.995–1.001 on 10 mm ones, where the mirror gives
/// 0.32–0.58), and the bottom row's inner beads their weight within 5 % (measured 1.0005
/// and 1.0106, the mirror 0.60; the interior rows still move by up to 26 % 0.05–0.1 s after
/// the start as the flow redistributes, which the 5 % leaves room for).
#[rstest::rstest]
#[case::on_5_mm_voidage_cells(1)]
#[case::on_10_mm_voidage_cells(2)]
fn a_zero_gradient_reading_carries_the_wall_and_bottom_beads(#[case] cell_ratio: usize) {
    let (rows, _run, _cell, _width, _ny) =
        lattice_bed(magbed::coupling::ParticleBoundary::ZeroGradient, cell_ratio);
    for (j, r) in rows.iter().enumerate() {
        eprintln!(
            "CELLRATIO {cell_ratio}, cell row {}: inner F/W {:.4}; wall ring F/W {:.4}",
            j + 1,
            mean(r.inner),
            mean(r.ring)
        );
    }
    for (j, row) in rows.iter().enumerate().take(3) {
        let ratio = mean(row.ring) / mean(row.inner);
        assert!(
            (ratio - 1.0).abs() < 0.02,
            "row {}: ring/inner = {ratio}",
            j + 1
        );
    }
    assert!(
        (mean(rows[0].inner) - 1.0).abs() < 0.05,
        "bottom row: {}",
        mean(rows[0].inner)
    );
}

/// What the time series records each fluid step, collected.
#[derive(Default)]
struct Series(Vec<magbed::run::SeriesRow>);

impl magbed::run::Progress for Series {
    fn update(&mut self, _time: f64, _end: f64, row: &magbed::run::SeriesRow) {
        self.0.push(row.clone());
    }
}

/// The mean of `x` and its standard error from `blocks` block means (the blocks long
/// against the bed's fluctuation time, so that their means are close to independent).
fn mean_and_error(x: &[f64], blocks: usize) -> (f64, f64) {
    let n = x.len() / blocks;
    let means: Vec<f64> = x
        .chunks_exact(n)
        .map(|b| b.iter().sum::<f64>() / n as f64)
        .collect();
    let m = means.iter().sum::<f64>() / means.len() as f64;
    let var = means.iter().map(|b| (b - m).powi(2)).sum::<f64>() / (means.len() - 1) as f64;
    (m, (var / means.len() as f64).sqrt())
}

/// A fluidized bed rests on nothing (the textbook criterion; the manometer of Ch. 3 reads
/// it): in a steady bed without field the beads' vertical fluid force (drag, lift, buoyancy)
/// equals their buoyant weight, and under the consistent form (K-3: the fluid's pressure
/// and gravity terms without ε) the dynamic Δp·A across the bed equals it too.
///
/// The thesis's method from its first step: 711 beads settled in the liquid at rest
/// (`fixtures/beds/narrow_711.txt`, `magbed settle`, interior ε 0.415), App. B.2's explicit
/// coupling (DTRATIO 50, no implicit drag), the beads reading the fluid through
/// zero-gradient ghosts (`method.particle_boundary`, the default; R-14), a 0.02 × 0.08 ×
/// 0.02 m column of 5 mm cells and voidage cells, the inlet at u0 from the start, at two flow
/// rates of Table 3.1 (5 and 8 LPM). The bed expands for about 1.5 s; the figures are
/// averaged over the last 2 s of 4 (200 fluid steps; 4 blocks of 0.5 s give the standard
/// error of the mean).
///
/// Tolerance 2 % on both (the figure asked of a fluidized bed), against measured means
/// 0.9954 ± 0.0017 and 1.0090 ± 0.0025 (5 LPM), 0.9996 ± 0.0003 and 1.0102 ± 0.0008 (8 LPM).
/// With the no-slip mirror instead the same bed reads 0.899 and 0.830: the test
/// fails on the reading it replaced. On 10 mm voidage cells this narrow column holds only
/// 2 × 2 of them and its figures wander by ±0.009 between 0.5 s blocks; R-14 gives their
/// balance in the wider column (0.988–1.000 over 15 s), and
/// `a_zero_gradient_reading_carries_the_wall_and_bottom_beads` tests the reading on them.
#[rstest::rstest]
#[case::five_lpm_on_5_mm_voidage_cells(0.0170, 1)]
#[case::eight_lpm_on_5_mm_voidage_cells(0.0287, 1)]
fn a_fluidized_bed_rests_on_nothing(#[case] u0: f64, #[case] cell_ratio: usize) {
    let cases = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/cases");
    let mut case = Case::from_toml_file(&cases.join("narrow_bed.toml")).unwrap();
    // The shipped case is what the test claims: the thesis's method, without field.
    assert!(!case.method.implicit_drag && !case.magnetic_field.enabled);
    assert_eq!(
        case.method.particle_boundary,
        magbed::coupling::ParticleBoundary::ZeroGradient
    );
    assert_eq!(case.particles.count, 711);
    case.method.formulation = Formulation::Consistent;
    case.column.cell_ratio = cell_ratio;
    case.column.u_inlet = u0;
    case.control.end_time = 4.0;
    let out = std::env::temp_dir().join(format!(
        "magbed-rests-on-nothing-{u0}-{cell_ratio}-{}",
        std::process::id()
    ));
    let mut series = Series::default();
    let summary = magbed::run::run(&case, &cases, &out, &mut series).unwrap();
    let _ = std::fs::remove_dir_all(&out);
    assert_eq!(summary.status, "completed");
    let window: Vec<&magbed::run::SeriesRow> =
        series.0.iter().filter(|r| r.time > 2.0 + 1e-9).collect();
    assert_eq!(window.len(), 200);
    let carried: Vec<f64> = window.iter().map(|r| r.weight_carried).collect();
    let dp: Vec<f64> = window.iter().map(|r| r.dp_over_weight).collect();
    let (wc, wc_se) = mean_and_error(&carried, 4);
    let (dpw, dp_se) = mean_and_error(&dp, 4);
    eprintln!(
        "u0 {u0} m/s, CELLRATIO {cell_ratio}: fluid carries {wc:.4} ± {wc_se:.4} of the buoyant weight, Δp·A {dpw:.4} ± {dp_se:.4} of it; ε from height {:.4}",
        summary.voidage_from_height
    );
    assert!((wc - 1.0).abs() < 0.02, "weight carried {wc} ± {wc_se}");
    assert!((dpw - 1.0).abs() < 0.02, "Δp·A / W = {dpw} ± {dp_se}");
}
