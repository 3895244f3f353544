//! Validation of the 3-D coupled model against Table 5.1 (VALIDATION.md, "What the 3-D
//! simulation must show"): runs a subset of the 56 conditions in a reduced column, with the
//! field and the chaining correction (Eq. 5.2-4), with the field and without the correction,
//! and writes measured against simulated voidage.
//!
//! ```text
//! cargo run --release --bin validate_table_5_1 -- [--cases "5LPM 0A,5LPM 60A,8LPM 0A,8LPM 60A"]
//!     [--column reduced|tall] [--formulation thesis|consistent]
//!     [--start settled|packed|random|steady] [--bed FILE] [--implicit-drag]
//!     [--particle-boundary mirror|zero-gradient] [--n N] [--time 3] [--avg 1]
//!     [--out validation/results]
//! ```
//!
//! (`--help` lists them; an unknown flag or a bad value is an error naming it.)
//!
//! Each run: the embedded default case's settings (`fixtures/cases/default.toml`: thesis
//! beads, Hooke contacts, DTRATIO 50, lift) on 5 mm cells with 10 mm voidage cells
//! (CELLRATIO 2), `--n` beads from a settled bed, a constant inlet at the row's u0, the field
//! B0 along +y (non-interacting dipoles) and App. B.2's explicit coupling (`--implicit-drag`
//! treats the drag implicitly on both sides instead, `method.implicit_drag`; from a settled
//! bed it is not needed, docs/DEVIATIONS.md R-11). The column:
//!
//! - `reduced` (default): 0.03 × 0.15 × 0.03 m, 2000 beads; the virtual probe (Eq. 5.1-2) is
//!   read on the centre line over 0.2 H .. 0.7 H (H the 95 % bed height), since the bed is
//!   lower than the experiment's window;
//! - `tall`: the thesis's height on the reduced cross-section, 0.03 × 0.45 × 0.03 m, with the
//!   thesis sample's beads per cross-section area (48 750 on 0.10 × 0.05 m², so 8775 beads):
//!   the bed is as high as the thesis's, and the probe is read as the experiment was, over
//!   0.05 < y < 0.25 m (Eq. 5.1-2).
//!
//! `--start` places the beads: `settled` (default) a random bed poured into the liquid at
//! rest and settled by the case's own model without field (`magbed settle`, R-18) once per
//! column and bead count, written to `OUT/settled_<column>_<n>.txt` and reused from there
//! (or read from `--bed FILE`), every condition starting from the same bed; `packed`
//! close-packed on the floor (a crystal no settled bed has, R-17), the bed expanding from
//! below; `random` at random in the whole column, settling onto the bed from
//! above; `steady` on a jittered lattice filled to the steady-bed model's voidage of the run
//! (with or without the correction), so the bed only relaxes to the 3-D model's own state.
//! Both `packed` and `random` take more than 5 s of simulated time to settle in the tall
//! column; the reported height drift says how steady the averaging window was.
//!
//! `--formulation` picks the fluid equations' form (K-3): the thesis's (default) or the
//! consistent one, whose dynamic pressure gradient is the manometer's.
//! `--particle-boundary` how the beads read the fluid beside the walls and the inlet
//! (`method.particle_boundary`, R-14): zero-gradient ghosts (default) or the no-slip mirror.
//! Over the last `--avg` seconds of `--time`, averaged per fluid step: the voidage from the 95 %
//! bed height `1 − N V_p/(A H)`, the interior voidage (bead count between 0.2 H and 0.7 H),
//! the virtual probe's voidage, and the share of the bed's weight the fluid carries.
//! Writes `table_5_1_3d[_tall][_consistent].csv` and `.md` into `--out`.

use std::fmt::Write as _;
use std::path::Path;

use clap::{Parser, ValueEnum};

use magbed::Vec3;
use magbed::bed::steady::{BedProperties, Correction, solve};
use magbed::case::Case;
use magbed::fluid_forces::drag::DragCorrection;

/// The column of a validation run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Column {
    /// 0.03 × 0.15 × 0.03 m, 2000 beads; the probe read over 0.2 H .. 0.7 H.
    Reduced,
    /// The thesis's height on the reduced cross-section, 0.03 × 0.45 × 0.03 m, 8775 beads;
    /// the probe read as the experiment was (0.05 < y < 0.25 m).
    Tall,
}

/// The fluid equations' form (K-3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Formulation {
    /// The thesis's.
    Thesis,
    /// The consistent one, whose dynamic pressure gradient is the manometer's.
    Consistent,
}

/// Table 5.1's conditions in the 3-D coupled model (VALIDATION.md; see the module doc).
#[derive(Debug, Parser)]
#[command(name = "validate_table_5_1")]
struct Args {
    /// Conditions of Table 5.1, comma-separated (`<flow>LPM <current>A`).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "5LPM 0A,5LPM 60A,8LPM 0A,8LPM 60A"
    )]
    cases: Vec<String>,
    /// The column.
    #[arg(long, value_enum, default_value_t = Column::Reduced)]
    column: Column,
    /// The fluid equations' form (K-3).
    #[arg(long, value_enum, default_value_t = Formulation::Thesis)]
    formulation: Formulation,
    /// Beads (default 2000 in the reduced column, 8775 in the tall one).
    #[arg(long)]
    n: Option<usize>,
    /// The initial bed.
    #[arg(long, value_enum, default_value_t = Start::Settled)]
    start: Start,
    /// A settled bed file to start from (with `--start settled`) instead of settling one.
    #[arg(long, value_name = "FILE")]
    bed: Option<String>,
    /// Treat the drag implicitly on both sides (`method.implicit_drag`), not App. B.2's
    /// explicit coupling.
    #[arg(long)]
    implicit_drag: bool,
    /// How the beads read the fluid beside the walls and the inlet (`method.particle_boundary`).
    #[arg(long, value_enum, default_value_t = Boundary::ZeroGradient)]
    particle_boundary: Boundary,
    /// Simulated time, s.
    #[arg(long, default_value_t = 3.0, value_parser = positive_finite)]
    time: f64,
    /// Averaging window at the end of the run, s.
    #[arg(long, default_value_t = 1.0, value_parser = positive_finite)]
    avg: f64,
    /// Output folder.
    #[arg(long, default_value = "validation/results")]
    out: String,
}

/// A finite number > 0.
fn positive_finite(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x > 0.0 && x.is_finite() => Ok(x),
        _ => Err(format!("{s:?} is not a finite number > 0")),
    }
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
    /// The 95 % bed height's change between the two halves of the averaging window, relative
    /// to its mean: how far the bed still was from steady.
    drift: f64,
}

/// The column and fluid form of a validation run (see the module doc).
struct Setup {
    /// The thesis's column height (`tall`) instead of the reduced 0.15 m.
    tall: bool,
    /// The consistent fluid form (K-3) instead of the thesis's.
    consistent: bool,
    /// Beads.
    n: usize,
    /// How the beads start.
    start: Start,
    /// The settled bed file (with [`Start::Settled`]).
    bed: Option<String>,
    /// `method.implicit_drag`.
    implicit_drag: bool,
    /// `method.particle_boundary`.
    boundary: Boundary,
}

/// How the beads read the fluid beside the walls and the inlet (R-14).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Boundary {
    /// Zero-gradient ghosts for the tangential velocities and the voidage (the case default).
    ZeroGradient,
    /// The no-slip mirror ghosts the fluid solves with.
    Mirror,
}

/// The initial bed of a validation run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Start {
    /// A random bed settled in the liquid at rest (`magbed settle`), the same for every
    /// condition: the thesis's sample's start (`CHOICEPARTICLEPOSITION = 3`).
    Settled,
    /// Close-packed on the floor (the case's default): the bed expands from below.
    Packed,
    /// At random in the whole column: the beads settle onto the bed from above.
    Random,
    /// A lattice with a random jitter, filled to the steady-bed model's voidage (Eq. 5.2-4
    /// with or without the correction, as the run): the bed only relaxes to the 3-D model's
    /// own state.
    Steady,
}

/// `n` beads of diameter `d_p` (m) in a `width` × `depth` (m) column on a lattice whose mean
/// solid fraction is `1 − eps`: `m × m` beads per layer, `m` the count nearest to a cubic
/// lattice (spacing `(V_p/(1 − ε))^⅓`) among those whose spacings are all at least `d_p`,
/// layers spaced to give the fraction, each bead moved at random by up to ± half the gap to
/// its lattice neighbours (so no two overlap). Returns the positions, m, or an error when no
/// lattice of that fraction fits (solid fraction above ≈ 0.5).
fn steady_lattice(
    n: usize,
    d_p: f64,
    width: f64,
    depth: f64,
    eps: f64,
    seed: u64,
) -> Result<Vec<Vec3>, String> {
    let vp = std::f64::consts::PI / 6.0 * d_p.powi(3);
    let solid = 1.0 - eps;
    let side = width.min(depth);
    let layer_spacing = |m: usize| vp * (m * m) as f64 / (solid * width * depth);
    let cubic = (vp / solid).cbrt();
    let m_max = (side / d_p).floor() as usize;
    let m = ((side / cubic).round() as usize).clamp(1, m_max.max(1));
    // More beads per layer spread the layers (their spacing grows as m²).
    let m = (m..=m_max)
        .find(|&m| layer_spacing(m) >= d_p)
        .ok_or_else(|| format!("no lattice of solid fraction {solid:.3} fits beads of {d_p} m"))?;
    let (ax, ay, az) = (width / m as f64, layer_spacing(m), depth / m as f64);
    let mut rng = magbed::particles::SplitMix64::new(seed);
    let mut jitter = |gap: f64| (rng.next_f64() - 0.5) * gap;
    Ok((0..n)
        .map(|k| {
            let (layer, cell) = (k / (m * m), k % (m * m));
            let (i, j) = (cell % m, cell / m);
            Vec3::new(
                (i as f64 + 0.5) * ax + jitter(ax - d_p),
                (layer as f64 + 0.5) * ay + jitter(ay - d_p),
                (j as f64 + 0.5) * az + jitter(az - d_p),
            )
        })
        .collect())
}

impl Setup {
    /// The probe's window (m) for a bed of 95 % height `h`.
    fn probe_window(&self, h: f64) -> (f64, f64) {
        if self.tall {
            (0.05, 0.25)
        } else {
            (0.2 * h, 0.7 * h)
        }
    }

    fn describe(&self) -> String {
        format!(
            "{} beads {}, 0.03 × {} × 0.03 m, {} form (K-3), {}, {} particle boundary, probe over {}",
            self.n,
            match self.start {
                Start::Settled => "from a settled random bed",
                Start::Packed => "from a close pack",
                Start::Random => "from random positions in the column",
                Start::Steady => "from a jittered lattice at the steady-bed voidage",
            },
            if self.tall { "0.45" } else { "0.15" },
            if self.consistent {
                "consistent"
            } else {
                "thesis"
            },
            if self.implicit_drag {
                "drag implicit on both sides"
            } else {
                "App. B.2's explicit coupling"
            },
            match self.boundary {
                Boundary::Mirror => "mirror",
                Boundary::ZeroGradient => "zero-gradient",
            },
            if self.tall {
                "0.05 < y < 0.25 m (Eq. 5.1-2)"
            } else {
                "0.2 H .. 0.7 H"
            }
        )
    }
}

/// The column of a run as a case: the embedded default case's settings with `setup`'s
/// column, beads and cells (5 mm cells, 10 mm voidage cells).
fn column_case(setup: &Setup) -> Case {
    let mut case = Case::default_case();
    case.particles.count = setup.n;
    if setup.tall {
        case.column.height = 0.45;
        case.column.cells = [6, 90, 6];
    } else {
        case.column.height = 0.15;
        case.column.cells = [6, 30, 6];
    }
    case.column.cell_ratio = 2;
    case
}

/// The settled bed of `setup`'s column and bead count: `OUT/settled_<column>_<n>.txt` if an
/// earlier validation wrote it, else poured and settled now without field (`magbed settle`'s
/// criterion and defaults, R-18) and written there. Returns its path.
fn settled_bed(setup: &Setup, out: &str) -> Result<String, Box<dyn std::error::Error>> {
    use magbed::run::settle::{SettleOptions, settle, settled_header};
    let file = Path::new(out).join(format!(
        "settled_{}_{}.txt",
        if setup.tall { "tall" } else { "reduced" },
        setup.n
    ));
    if file.exists() {
        println!("settled bed: {} (reused)", file.display());
        return Ok(file.display().to_string());
    }
    let mut case = column_case(setup);
    case.name = format!("validation column, {} beads", setup.n);
    case.magnetic_field.enabled = false;
    case.method.drag_correction = false;
    case.method.implicit_drag = setup.implicit_drag;
    let options = SettleOptions::default();
    println!(
        "settling {} beads into {} (the liquid at rest, no field) ...",
        setup.n,
        file.display()
    );
    let (run, report) = settle(&case, Path::new("."), &options, None, &mut |_| {})?;
    let st = run.engine().state();
    let text = magbed::particles::state::format_bed(
        st.positions(),
        st.velocities(),
        &settled_header(&case, &options, &report),
    );
    std::fs::create_dir_all(out)?;
    std::fs::write(&file, text)?;
    println!(
        "settled after {} s ({:.0} s): voidage from the 95 % height {:.4}",
        report.time, report.wall_seconds, report.voidage_from_height
    );
    Ok(file.display().to_string())
}

fn simulate(
    c: &magbed::bed::experiment::Condition,
    correction: bool,
    setup: &Setup,
    time: f64,
    avg: f64,
) -> Result<Row, Box<dyn std::error::Error>> {
    let n = setup.n;
    // The steady-bed model's voidage of this run (Eq. 5.2-4 with or without the correction).
    let corr = if correction {
        Correction::Chaining(DragCorrection::THESIS)
    } else {
        Correction::None
    };
    let steady = solve(&BedProperties::thesis(), c.u0, c.b0, corr)?.voidage;
    let mut case = column_case(setup);
    case.name = format!("{} 3-D", c.case);
    match setup.start {
        Start::Settled => {
            let path = setup.bed.clone().expect("main settles the bed first");
            case.method.initial_positions = magbed::case::InitialPositions::File { path };
        }
        Start::Packed => {}
        Start::Random => {
            case.method.initial_positions = magbed::case::InitialPositions::Random { height: None }
        }
        Start::Steady => {
            let col = &case.column;
            let x = steady_lattice(
                n,
                2.0 * case.particles.radius,
                col.width,
                col.depth,
                steady,
                case.method.seed,
            )?;
            let file = std::env::temp_dir().join(format!(
                "magbed_validate_{}_{}.txt",
                std::process::id(),
                c.case.replace(' ', "_")
            ));
            let text: String = x
                .iter()
                .map(|p| format!("{:e} {:e} {:e}\n", p.x, p.y, p.z))
                .collect();
            std::fs::write(&file, text)?;
            case.method.initial_positions = magbed::case::InitialPositions::File {
                path: file.display().to_string(),
            };
        }
    }
    if setup.consistent {
        case.method.formulation = magbed::case::Formulation::Consistent;
    }
    case.column.u_inlet = c.u0;
    case.timeline.clear();
    case.control.end_time = time;
    case.method.implicit_drag = setup.implicit_drag;
    case.method.particle_boundary = match setup.boundary {
        Boundary::Mirror => magbed::coupling::ParticleBoundary::Mirror,
        Boundary::ZeroGradient => magbed::coupling::ParticleBoundary::ZeroGradient,
    };
    case.method.drag_correction = correction;
    case.magnetic_field.enabled = c.b0 > 0.0;
    case.magnetic_field.b0 = [0.0, c.b0, 0.0];
    let started = std::time::Instant::now();
    let mut run = magbed::run::build(&case, Path::new("."))?;
    let col = &case.column;
    let bead = magbed::properties::Particle::thesis();
    let (vp, area) = (bead.volume(), col.width * col.depth);
    let weight = (bead.rho_p - case.fluid.density) * 9.81 * vp;
    let dt = run.fluid().config.dt;
    let steps = (time / dt).round() as usize;
    let from = steps.saturating_sub((avg / dt).round() as usize);
    let (mut eh, mut ei, mut sup, mut k) = (0.0, 0.0, 0.0, 0.0);
    let (mut ep, mut kp) = (0.0, 0.0);
    // 95 % heights summed over the first and second half of the averaging window.
    let (mut h_first, mut h_second, mut k_first, mut k_second) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let g = run.fluid().grid;
    for step in 0..steps {
        let report = run.fluid_step()?;
        if step < from {
            continue;
        }
        let x = run.engine().state().positions();
        let h = magbed::analysis::bed_height(x, col.width, col.depth, [3, 3], 0.95)?;
        let (lo, hi) = (0.2 * h, 0.7 * h);
        let inside = x.iter().filter(|p| p.y >= lo && p.y < hi).count();
        let window = setup.probe_window(h);
        eh += 1.0 - n as f64 * vp / (area * h);
        if 2 * (step - from) < steps - from {
            h_first += h;
            k_first += 1.0;
        } else {
            h_second += h;
            k_second += 1.0;
        }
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
                    run.fluid().state.p.at([ic, j, kc]) + case.fluid.density * 9.81 * y,
                )
            })
            .collect();
        if let Ok(slope) = magbed::bed::pressure::dynamic_pressure_slope(&profile, window)
            && let Ok(e) =
                magbed::bed::voidage_from_gradient(slope, bead.rho_p, case.fluid.density, 9.81)
        {
            ep += e;
            kp += 1.0;
        }
    }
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
        drift: {
            let (a, b) = (h_first / k_first.max(1.0), h_second / k_second.max(1.0));
            (b - a) / (0.5 * (a + b))
        },
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let cases: Vec<String> = args.cases.iter().map(|s| s.trim().to_string()).collect();
    let tall = args.column == Column::Tall;
    let consistent = args.formulation == Formulation::Consistent;
    let n = args.n.unwrap_or(if tall { 8775 } else { 2000 });
    let (time, avg, out) = (args.time, args.avg, args.out);
    if avg > time {
        return Err(format!("--avg {avg} is longer than --time {time}").into());
    }
    let mut setup = Setup {
        tall,
        consistent,
        n,
        start: args.start,
        bed: args.bed,
        implicit_drag: args.implicit_drag,
        boundary: args.particle_boundary,
    };
    if setup.start == Start::Settled && setup.bed.is_none() {
        setup.bed = Some(settled_bed(&setup, &out)?);
    }
    let table = magbed::bed::experiment::table_5_1();
    let mut rows = Vec::new();
    for name in &cases {
        let c = table
            .iter()
            .find(|c| &c.case == name)
            .ok_or_else(|| format!("no condition `{name}` in Table 5.1"))?;
        let variants: &[bool] = if c.b0 > 0.0 { &[true, false] } else { &[false] };
        for &correction in variants {
            let row = simulate(c, correction, &setup, time, avg)?;
            println!(
                "{} correction {}: measured {:.3}, steady bed {:.4}, 3-D interior {:.4}, from 95 % height {:.4}, probe {}, fluid carries {:.3} of the weight, bed height drift {:+.1} % ({:.0} s)",
                row.case,
                if correction { "on " } else { "off" },
                row.measured,
                row.steady,
                row.interior,
                row.from_height,
                row.probe.map_or("—".to_string(), |p| format!("{p:.4}")),
                row.support,
                100.0 * row.drift,
                row.wall_seconds
            );
            rows.push(row);
        }
    }
    std::fs::create_dir_all(&out)?;
    let mut csv = String::from(
        "case,u0,b0,correction,voidage_measured,voidage_steady_bed,voidage_3d_interior,voidage_3d_from_height,voidage_3d_probe,fluid_share_of_weight,height_drift,wall_seconds\n",
    );
    let mut md = format!(
        "{}, {time} s, averaged over the last {avg} s\n\n| case | Д correction | ε measured | ε steady bed | ε 3-D interior | ε 3-D from 95 % height | ε 3-D probe | fluid carries | height drift |\n|---|---|---|---|---|---|---|---|---|\n",
        setup.describe()
    );
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{},{},{:.4},{:.4},{:.4},{},{:.4},{:.4},{:.1}",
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
            r.drift,
            r.wall_seconds
        )?;
        writeln!(
            md,
            "| {} | {} | {:.3} | {:.4} | {:.4} | {:.4} | {} | {:.3} | {:+.1} % |",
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
            r.support,
            100.0 * r.drift
        )?;
    }
    let stem = format!(
        "table_5_1_3d{}{}{}{}{}",
        if tall { "_tall" } else { "" },
        match setup.start {
            Start::Settled => "",
            Start::Packed => "_packed",
            Start::Random => "_random",
            Start::Steady => "_steady",
        },
        if consistent { "_consistent" } else { "" },
        if setup.implicit_drag { "_implicit" } else { "" },
        match setup.boundary {
            Boundary::Mirror => "_mirror",
            Boundary::ZeroGradient => "",
        }
    );
    std::fs::write(Path::new(&out).join(format!("{stem}.csv")), csv)?;
    std::fs::write(Path::new(&out).join(format!("{stem}.md")), md)?;
    Ok(())
}
