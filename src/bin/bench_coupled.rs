//! Coupled benchmark: particle-steps per second of the coupled CFD-DPM step
//! (Fig. 4.1) on the thesis's geometry, and the share of each phase.
//!
//! ```text
//! cargo run --release --bin bench_coupled -- [--n 10000,50000] [--field off|on|both] [--warm 20] [--steps 3] [--repeats 3]
//! ```
//!
//! The case is the thesis's sample input (`fixtures/cases/thesis_sample.toml`, App. B.4/B.5:
//! 0.10 × 0.45 × 0.05 m on 20 × 90 × 10 cells, Δt 2·10⁻⁴ s, DTRATIO 50, 9 LPM with the inlet
//! ramp, Hooke contacts, lift and torque) with `NP` set to each N, the drag treated
//! implicitly (`method.implicit_drag = true`; the sample's explicit coupling diverges,
//! docs/DEVIATIONS.md R-11) and the field off (`magnetic_field.enabled = false`) or on
//! (15.3 mT along +y, non-interacting dipoles). Beads start close-packed.
//!
//! For each N and field: `--warm` fluid steps untimed (the first builds the neighbour lists;
//! from the close pack the pressure correction runs into its 1000-sweep cap for about the
//! first 12 fluid steps, a start-up transient, while a developed run takes 20–60 sweeps per
//! step, as the sample's time series shows), then `--repeats` timed blocks of `--steps` fluid
//! steps (`DTRATIO` particle steps each). Printed: the median particle-steps per wall-clock
//! second over the blocks, the median share of each phase of `Coupled::fluid_step`
//! (particles, voidage, interpolation and coupling, fluid, with the median pressure-correction
//! sweeps per fluid step), and the engine's own step (no fluid forces) on a copy of the state
//! each block reached, timed right after that block over the same number of particle steps:
//! the median of the blocks' ratios coupled / engine per particle step (the target is
//! ≤ 1.5; timed back to back, so that a shift of the machine's load between blocks moves both
//! sides), and the ratio of the coupled step to its own particle phase (100 / its share; the
//! same engine doing the same step inside the same blocks). Then the digest of the final
//! coupled state after the warm-up and timed steps (`Coupled::state_sha256`, the SHA-256 of
//! the postcard bytes of `Coupled::snapshot()`, floats as their IEEE bits: what every run's
//! `summary.json` gives as `state_sha256`), so that a change meant to be bit-identical is
//! checked on the same run.

use std::time::Instant;

use clap::Parser;

mod common;
use common::{Fields, at_least_one, median};

use magbed::case::Case;
use magbed::particles::Engine;

/// The coupled step's particle-steps per second on the thesis's sample geometry, its phase
/// shares and the ratio to the particle engine alone.
#[derive(Debug, Parser)]
#[command(name = "bench_coupled")]
struct Args {
    /// Particle counts, comma-separated.
    #[arg(long = "n", value_delimiter = ',', default_value = "10000,50000")]
    n: Vec<usize>,
    /// Field off, on, or both.
    #[arg(long, value_enum, default_value_t = Fields::Both)]
    field: Fields,
    /// Untimed fluid steps first (the close pack's start-up transient).
    #[arg(long, default_value_t = 20)]
    warm: usize,
    /// Fluid steps per timed block (≥ 1).
    #[arg(long, default_value_t = 3, value_parser = at_least_one)]
    steps: usize,
    /// Timed blocks (≥ 1).
    #[arg(long, default_value_t = 3, value_parser = at_least_one)]
    repeats: usize,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let (ns, warm, steps, repeats) = (args.n, args.warm, args.steps, args.repeats);
    let fields = args.field.settings();
    println!(
        "magbed bench_coupled: thesis sample geometry 20 x 90 x 10 cells, DTRATIO 50, implicit drag; warm {warm}, {repeats} x {steps} fluid steps, one thread"
    );
    for &n in &ns {
        for &field_on in &fields {
            let mut case = Case::thesis_sample();
            case.particles.count = n;
            case.method.implicit_drag = true;
            case.magnetic_field.enabled = field_on;
            let mut run = magbed::run::build(&case, std::path::Path::new("."))?;
            for _ in 0..warm {
                run.fluid_step()?;
            }
            let sub = case.control.dt_ratio;
            let mut rates = Vec::new();
            let mut shares = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
            let mut sweeps = Vec::new();
            // Each timed block of the coupled run is followed by the engine alone on a copy of
            // the state just reached (gravity, buoyancy, contacts, magnetics; no fluid
            // forces), over as many particle steps: the two are timed back to back, so that a
            // change of the machine's load between blocks shifts both.
            let mut engine_per_step = Vec::new();
            let mut ratios = Vec::new();
            for _ in 0..repeats {
                let before = run.times();
                let t = Instant::now();
                for _ in 0..steps {
                    let report = run.fluid_step()?;
                    sweeps.push(report.fluid.passes.last().map_or(0, |p| p.sor[3].iter) as f64);
                }
                let secs = t.elapsed().as_secs_f64();
                let particle_steps = (n * sub * steps) as f64;
                rates.push(particle_steps / secs);
                let coupled = secs / (sub * steps) as f64;
                let after = run.times();
                let total = (after.total() - before.total()).as_secs_f64();
                for (k, d) in [
                    after.particles - before.particles,
                    after.voidage - before.voidage,
                    after.coupling - before.coupling,
                    after.fluid - before.fluid,
                ]
                .iter()
                .enumerate()
                {
                    shares[k].push(100.0 * d.as_secs_f64() / total);
                }
                let mut engine = Engine::new(run.engine().state().clone(), *run.engine().config())?;
                engine.step()?; // list build: set-up
                let t = Instant::now();
                engine.run((sub * steps) as u64)?;
                let alone = t.elapsed().as_secs_f64() / (sub * steps) as f64;
                engine_per_step.push(alone);
                ratios.push(coupled / alone);
            }
            let digest = run.state_sha256()?;
            let (lo, hi) = rates
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
            let med = median(&mut rates);
            let s: Vec<f64> = shares.iter_mut().map(|v| median(v)).collect();
            let engine_step = median(&mut engine_per_step);
            let ratio = median(&mut ratios);
            let pc_sweeps = median(&mut sweeps);
            println!(
                "N = {n} field {}: coupled median {:.3} M particle-steps/s (min {:.3}, max {:.3}); phases % particles {:.1} voidage {:.1} coupling {:.1} fluid {:.1} (pressure-correction sweeps per fluid step, median {pc_sweeps}); engine alone {:.3} M/s; coupled/engine per particle step, median of the blocks {ratio:.2}; coupled/its own particle phase {:.2}; state sha256 {digest}",
                if field_on { "on " } else { "off" },
                med / 1e6,
                lo / 1e6,
                hi / 1e6,
                s[0],
                s[1],
                s[2],
                s[3],
                n as f64 / engine_step / 1e6,
                100.0 / s[0]
            );
        }
    }
    Ok(())
}
