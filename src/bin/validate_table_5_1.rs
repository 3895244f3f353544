//! Validation of the 3-D coupled model against Table 5.1 (VALIDATION.md, "What the 3-D
//! simulation must show"): runs a subset of the 56 conditions in a reduced column, with the
//! field and the chaining correction (Eq. 5.2-4), with the field and without the correction,
//! and writes measured against simulated voidage.
//!
//! ```text
//! cargo run --release --bin validate_table_5_1 -- [--cases "5LPM 0A,5LPM 60A,8LPM 0A,8LPM 60A"] [--n 2000] [--time 3] [--avg 1] [--out validation/results]
//! ```
//!
//! Each run: the embedded default case's settings (`fixtures/cases/default.toml`: thesis
//! beads, Hooke contacts, DTRATIO 50, lift) in a 0.03 × 0.15 × 0.03 m column on 5 mm cells with
//! 10 mm voidage cells (CELLRATIO 2), `--n` beads close-packed, a constant inlet at the row's
//! u0, the field B0 along +y (non-interacting dipoles) and the drag treated implicitly (the
//! explicit coupling diverges without the field's drag reduction, docs/DEVIATIONS.md R-14).
//! Over the last `--avg` seconds of `--time`, averaged per fluid step: the voidage from the 95 %
//! bed height `1 − N V_p/(A H)`, the interior voidage (bead count between 0.2 H and 0.7 H),
//! the virtual probe's voidage (Eq. 5.1-2 on the centre line over 0.2 H .. 0.7 H, where it is
//! defined), and the share of the bed's weight the fluid carries.
//! Writes `table_5_1_3d.csv` and `table_5_1_3d.md` into `--out`.

use std::fmt::Write as _;
use std::path::Path;

use magbed::Vec3;
use magbed::bed::steady::{BedProperties, Correction, solve};
use magbed::case::Case;
use magbed::drag::DragCorrection;

fn arg(args: &[String], name: &str) -> Option<String> {
    args.iter()
        .position(|a| a == name)
        .and_then(|k| args.get(k + 1).cloned())
}

struct Row {
    case: String,
    correction: bool,
    u0: f64,
    b0: f64,
    measured: f64,
    steady: f64,
    from_height: f64,
    interior: f64,
    probe: Option<f64>,
    support: f64,
    wall_seconds: f64,
}

fn simulate(
    c: &magbed::experiment::Condition,
    correction: bool,
    n: usize,
    time: f64,
    avg: f64,
) -> Result<Row, Box<dyn std::error::Error>> {
    let mut case = Case::default_case();
    case.name = format!("{} 3-D", c.case);
    case.particles.count = n;
    case.column.height = 0.15;
    case.column.cells = [6, 30, 6];
    case.column.cell_ratio = 2;
    case.column.u_inlet = c.u0;
    case.timeline.clear();
    case.control.end_time = time;
    case.method.implicit_drag = true;
    case.method.drag_correction = correction;
    case.magnetic_field.enabled = c.b0 > 0.0;
    case.magnetic_field.b0 = [0.0, c.b0, 0.0];
    let started = std::time::Instant::now();
    let mut run = magbed::run::build(&case, Path::new("."))?;
    let col = &case.column;
    let bead = magbed::properties::Particle::thesis();
    let (vp, area) = (bead.volume(), col.width * col.depth);
    let weight = (bead.rho_p - case.fluid.density) * 9.81 * vp;
    let dt = run.fluid.config.dt;
    let steps = (time / dt).round() as usize;
    let from = steps.saturating_sub((avg / dt).round() as usize);
    let (mut eh, mut ei, mut sup, mut k) = (0.0, 0.0, 0.0, 0.0);
    let (mut ep, mut kp) = (0.0, 0.0);
    let g = run.fluid.grid;
    for step in 0..steps {
        let report = run.fluid_step()?;
        if step < from {
            continue;
        }
        let x = run.engine.state().positions();
        let h = magbed::analysis::bed_height(x, col.width, col.depth, [3, 3], 0.95)?;
        let (lo, hi) = (0.2 * h, 0.7 * h);
        let inside = x.iter().filter(|p| p.y >= lo && p.y < hi).count();
        eh += 1.0 - n as f64 * vp / (area * h);
        ei += 1.0 - inside as f64 * vp / (area * (hi - lo));
        sup += -report.force_on_fluid.y / (n as f64 * weight);
        k += 1.0;
        // The virtual probe on the centre line (Eq. 5.1-2), as the run's time series reads it.
        let (ic, kc) = (g.cells[0].div_ceil(2), g.cells[2].div_ceil(2));
        let profile: Vec<(f64, f64)> = (1..=g.cells[1])
            .map(|j| {
                let y = g.cell_centre(1, j);
                (
                    y,
                    run.fluid.state.p.at([ic, j, kc]) + case.fluid.density * 9.81 * y,
                )
            })
            .collect();
        if let Ok(slope) = magbed::bed::pressure::dynamic_pressure_slope(&profile, (lo, hi))
            && let Ok(e) =
                magbed::bed::voidage_from_gradient(slope, bead.rho_p, case.fluid.density, 9.81)
        {
            ep += e;
            kp += 1.0;
        }
    }
    let props = BedProperties::thesis();
    let corr = if correction {
        Correction::Chaining(DragCorrection::THESIS)
    } else {
        Correction::None
    };
    let steady = solve(&props, c.u0, c.b0, corr)?.voidage;
    let _ = Vec3::zeros();
    Ok(Row {
        case: c.case.clone(),
        correction,
        u0: c.u0,
        b0: c.b0,
        measured: c.voidage,
        steady,
        from_height: eh / k,
        interior: ei / k,
        probe: (kp > 0.0).then(|| ep / kp),
        support: sup / k,
        wall_seconds: started.elapsed().as_secs_f64(),
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let cases: Vec<String> = arg(&args, "--cases")
        .unwrap_or_else(|| "5LPM 0A,5LPM 60A,8LPM 0A,8LPM 60A".to_string())
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    let n: usize = arg(&args, "--n").map_or(Ok(2000), |s| s.parse())?;
    let time: f64 = arg(&args, "--time").map_or(Ok(3.0), |s| s.parse())?;
    let avg: f64 = arg(&args, "--avg").map_or(Ok(1.0), |s| s.parse())?;
    let out = arg(&args, "--out").unwrap_or_else(|| "validation/results".to_string());
    let table = magbed::experiment::table_5_1();
    let mut rows = Vec::new();
    for name in &cases {
        let c = table
            .iter()
            .find(|c| &c.case == name)
            .ok_or_else(|| format!("no condition `{name}` in Table 5.1"))?;
        let variants: &[bool] = if c.b0 > 0.0 { &[true, false] } else { &[false] };
        for &correction in variants {
            let row = simulate(c, correction, n, time, avg)?;
            println!(
                "{} correction {}: measured {:.3}, steady bed {:.4}, 3-D interior {:.4}, from 95 % height {:.4}, probe {}, fluid carries {:.3} of the weight ({:.0} s)",
                row.case,
                if correction { "on " } else { "off" },
                row.measured,
                row.steady,
                row.interior,
                row.from_height,
                row.probe.map_or("—".to_string(), |p| format!("{p:.4}")),
                row.support,
                row.wall_seconds
            );
            rows.push(row);
        }
    }
    std::fs::create_dir_all(&out)?;
    let mut csv = String::from(
        "case,u0,b0,correction,voidage_measured,voidage_steady_bed,voidage_3d_interior,voidage_3d_from_height,voidage_3d_probe,fluid_share_of_weight,wall_seconds\n",
    );
    let mut md = format!(
        "{n} beads, 0.03 × 0.15 × 0.03 m, {time} s, averaged over the last {avg} s\n\n| case | Д correction | ε measured | ε steady bed | ε 3-D interior | ε 3-D from 95 % height | ε 3-D probe | fluid carries |\n|---|---|---|---|---|---|---|---|\n"
    );
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{},{},{:.4},{:.4},{:.4},{},{:.4},{:.1}",
            r.case,
            r.u0,
            r.b0,
            r.correction,
            r.measured,
            r.steady,
            r.interior,
            r.from_height,
            r.probe.map_or(String::new(), |p| format!("{p:.4}")),
            r.support,
            r.wall_seconds
        )?;
        writeln!(
            md,
            "| {} | {} | {:.3} | {:.4} | {:.4} | {:.4} | {} | {:.3} |",
            r.case,
            if r.b0 == 0.0 {
                "— (no field)"
            } else if r.correction {
                "on"
            } else {
                "off"
            },
            r.measured,
            r.steady,
            r.interior,
            r.from_height,
            r.probe.map_or("—".to_string(), |p| format!("{p:.4}")),
            r.support
        )?;
    }
    std::fs::write(Path::new(&out).join("table_5_1_3d.csv"), csv)?;
    std::fs::write(Path::new(&out).join("table_5_1_3d.md"), md)?;
    Ok(())
}
