//! DEM benchmark of the particle engine: a settled bed of the thesis's beads
//! (d_p 2.63 mm, ρ_p 1181 kg/m³, χ_P 0.264) in the 0.10 × 0.45 × 0.05 m column, gravity, Hooke
//! contacts k_n 80, k_t 8 N/m, e 0.9, γ 0.3 (dashpots from the effective mass, K-6),
//! Δt = 2·10⁻⁴ s, forward Euler, no fluid; measured with the field off and on (uniform
//! B0 = 15.3 mT along +y, the thesis's highest field, non-interacting dipoles, cutoff
//! 6 r_p = 3 d_p).
//!
//! ```text
//! cargo run --release --bin bench_dem -- [--n 10000,50000] [--steps 200] [--repeats 5] [--settle 4000] [--field off|on|both]
//!     [--skin S] [--save-settled PREFIX | --load-settled PREFIX]
//! ```
//!
//! (`--help` lists them; an unknown flag or a bad value is an error naming it.)
//!
//! For each N: a hexagonal close pack (gap 0.1 %) on the floor is settled for `--settle`
//! steps with the field off (untimed); from that state, for field off and on, `--repeats`
//! runs of `--steps` steps each are timed (wall clock, one thread); each run starts from the
//! same settled state with a fresh engine whose first step (building the lists from scratch)
//! is not timed; list rebuilds during the timed steps are. Prints the median particle-steps per
//! second of wall-clock time over the repeats (and min/max), the median per CPU second of
//! the process (from `/proc/self/stat`; on a shared machine the wall clock also counts time
//! spent waiting for the CPU), the median share of each phase (`Engine::phase_times`), the
//! number of magnetic pairs within the cutoff in the last step and the number of list
//! rebuilds in the last repeat's timed steps.
//!
//! After each field's runs it prints two SHA-256 digests of the final engine (the same for
//! every repeat, which is checked): `state` over the bits of the ids, positions, velocities,
//! spins, forces, torques and wall histories in array order, and `snapshot` over the postcard
//! bytes of [`Engine::snapshot`] (which adds the contact list with every pair's history, the
//! magnetic list and the Verlet positions). A change meant to be bit-identical must leave both
//! unchanged (the engine is a reference others compare against).
//!
//! `--skin S` fixes the Verlet skin of the timed runs at `S d_p` (default: the engine's
//! adaptive skin, 0.1–0.5 d_p; settling always uses the default).
//!
//! `--save-settled PREFIX` writes each settled bed to `PREFIX.<N>.txt` (one particle a line:
//! position, velocity, spin, nine numbers in Rust's shortest round-trip notation), and
//! `--load-settled PREFIX` starts from such a file instead of settling — to profile the timed
//! steps alone (e.g. under `valgrind --tool=callgrind`, where settling would take most of the
//! run). A loaded bed lacks the wall-contact histories of the settled one (the engine
//! has no setter for them), so its first steps differ slightly from an in-process settle.

use std::time::Instant;

use clap::Parser;
use sha2::{Digest, Sha256};

mod common;
use common::{Fields, at_least_one, median};

use magbed::Vec3;
use magbed::particles::state::close_pack;
use magbed::particles::{BedMagnetics, Domain, Engine, EngineConfig, ParticleState};
use magbed::properties::Particle;

/// The particle engine's particle-steps per second on a settled bed of the thesis's beads,
/// field off and on.
#[derive(Debug, Parser)]
#[command(name = "bench_dem")]
struct Args {
    /// Particle counts, comma-separated.
    #[arg(long = "n", value_delimiter = ',', default_value = "10000,50000")]
    n: Vec<usize>,
    /// Timed steps per repeat (≥ 1).
    #[arg(long, default_value_t = 200, value_parser = at_least_one_u64)]
    steps: u64,
    /// Timed repeats (≥ 1).
    #[arg(long, default_value_t = 5, value_parser = at_least_one)]
    repeats: usize,
    /// Untimed settling steps of the close pack, field off.
    #[arg(long, default_value_t = 4000)]
    settle: u64,
    /// Field off, on, or both.
    #[arg(long, value_enum, default_value_t = Fields::Both)]
    field: Fields,
    /// A fixed Verlet skin for the timed runs, in particle diameters (default: the engine's
    /// adaptive skin, 0.1–0.5 d_p).
    #[arg(long, value_parser = non_negative_finite)]
    skin: Option<f64>,
    /// Write each settled bed to PREFIX.{N}.txt (N the particle count).
    #[arg(
        long = "save-settled",
        value_name = "PREFIX",
        conflicts_with = "load_settled"
    )]
    save_settled: Option<String>,
    /// Start from PREFIX.{N}.txt instead of settling.
    #[arg(long = "load-settled", value_name = "PREFIX")]
    load_settled: Option<String>,
}

/// A step count of at least 1.
fn at_least_one_u64(s: &str) -> Result<u64, String> {
    at_least_one(s).map(|n| n as u64)
}

/// A finite number ≥ 0.
fn non_negative_finite(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x >= 0.0 && x.is_finite() => Ok(x),
        _ => Err(format!("{s:?} is not a finite number ≥ 0")),
    }
}

/// CPU time (user + system) of this process in seconds from `/proc/self/stat`, assuming the
/// usual Linux clock tick of 100 Hz (`getconf CLK_TCK`); `None` where it cannot be read.
/// The process is single-threaded, so this is the engine's thread time: unlike the wall
/// clock it does not count time the thread waited for the CPU on a busy machine.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    let rest = &stat[stat.rfind(')')? + 1..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let utime: f64 = f.get(11)?.parse().ok()?;
    let stime: f64 = f.get(12)?.parse().ok()?;
    Some((utime + stime) / 100.0)
}

/// Writes positions, velocities and spins, one particle a line.
fn save_state(path: &str, s: &ParticleState) -> std::io::Result<()> {
    use std::fmt::Write as _;
    let mut out = String::new();
    for k in 0..s.len() {
        let (x, v, w) = (s.positions()[k], s.velocities()[k], s.spins()[k]);
        let _ = writeln!(
            out,
            "{} {} {} {} {} {} {} {} {}",
            x.x, x.y, x.z, v.x, v.y, v.z, w.x, w.y, w.z
        );
    }
    std::fs::write(path, out)
}

/// Reads a file of [`save_state`] back into a bed at rest with those velocities and spins.
fn load_state(path: &str, bead: Particle) -> Result<ParticleState, Box<dyn std::error::Error>> {
    let text = std::fs::read_to_string(path)?;
    let mut rows: Vec<[f64; 9]> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let f: Vec<f64> = line
            .split_whitespace()
            .map(|t| t.parse())
            .collect::<Result<_, _>>()?;
        let row: [f64; 9] = f
            .try_into()
            .map_err(|_| format!("{path}:{}: expected 9 numbers", k + 1))?;
        rows.push(row);
    }
    let x = rows.iter().map(|r| Vec3::new(r[0], r[1], r[2])).collect();
    let mut s = ParticleState::at_rest(bead, x)?;
    for (k, r) in rows.iter().enumerate() {
        s.velocities_mut()[k] = Vec3::new(r[3], r[4], r[5]);
        s.spins_mut()[k] = Vec3::new(r[6], r[7], r[8]);
    }
    Ok(s)
}

/// Lower-case hex of a digest.
fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The two digests of the module doc: `(state, snapshot)`.
fn digests(e: &Engine) -> Result<(String, String), Box<dyn std::error::Error>> {
    let s = e.state();
    let mut h = Sha256::new();
    for id in s.ids() {
        h.update(id.to_le_bytes());
    }
    for arr in [
        s.positions(),
        s.velocities(),
        s.spins(),
        s.forces(),
        s.torques(),
    ] {
        for v in arr {
            for c in v.iter() {
                h.update(c.to_bits().to_le_bytes());
            }
        }
    }
    for w in s.wall_histories() {
        for v in w {
            for c in v.iter() {
                h.update(c.to_bits().to_le_bytes());
            }
        }
    }
    let bytes = postcard::to_stdvec(&e.snapshot())?;
    Ok((hex(&h.finalize()), hex(&Sha256::digest(&bytes))))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let (ns, steps, repeats, settle, skin) =
        (args.n, args.steps, args.repeats, args.settle, args.skin);
    let fields = args.field.settings();
    let (save, load) = (args.save_settled, args.load_settled);
    let bead = Particle::thesis();
    let domain = Domain::column();
    println!(
        "magbed bench_dem: steps {steps} x repeats {repeats}, settle {settle}, dt 2e-4 s, one thread"
    );
    for &n in &ns {
        let base = EngineConfig::thesis(&bead, domain)?;
        let settled = if let Some(prefix) = &load {
            let path = format!("{prefix}.{n}.txt");
            let s = load_state(&path, bead)?;
            println!("N = {n}: loaded {path} ({} particles)", s.len());
            s
        } else {
            let x = close_pack(&domain, n, bead.d_p, 1.0e-3)?;
            let mut settling = Engine::new(ParticleState::at_rest(bead, x)?, base)?;
            let t = Instant::now();
            settling.run(settle)?;
            let top = settling
                .state()
                .positions()
                .iter()
                .fold(0.0f64, |m, p| m.max(p.y));
            println!(
                "N = {n}: settled {settle} steps in {:.1} s, bed top {:.4} m, KE {:.3e} J, contacts p-p {} p-w {}",
                t.elapsed().as_secs_f64(),
                top,
                settling.state().kinetic_energy(),
                settling.last_report().counts.particle_particle,
                settling.last_report().counts.particle_wall
            );
            settling.state().clone()
        };
        if let Some(prefix) = &save {
            save_state(&format!("{prefix}.{n}.txt"), &settled)?;
        }
        for &field_on in &fields {
            let mut cfg = base;
            if let Some(s) = skin {
                cfg.skin = s * bead.d_p;
                cfg.skin_adapt = None;
            }
            if field_on {
                cfg.magnetics = Some(BedMagnetics::thesis(Vec3::new(0.0, 0.0153, 0.0), bead.d_p));
            }
            let mut rates = Vec::new();
            let mut cpu_rates = Vec::new();
            let mut shares = [Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new()];
            let mut pairs = 0;
            let mut rebuilds = 0;
            let mut digest: Option<(String, String)> = None;
            for _ in 0..repeats {
                let mut e = Engine::new(settled.clone(), cfg)?;
                // The first step builds the lists from scratch: set-up, not timed.
                e.step()?;
                let before = e.phase_times();
                let c0 = cpu_seconds();
                let t = Instant::now();
                rebuilds = 0;
                for _ in 0..steps {
                    rebuilds += e.step()?.rebuilt as usize;
                }
                let secs = t.elapsed().as_secs_f64();
                rates.push((n as f64) * steps as f64 / secs);
                if let (Some(a), Some(b)) = (c0, cpu_seconds())
                    && b > a
                {
                    cpu_rates.push((n as f64) * steps as f64 / (b - a));
                }
                let p = e.phase_times();
                let b = before;
                let tot = (p.total() - b.total()).as_secs_f64();
                for (k, d) in [
                    p.neighbours - b.neighbours,
                    p.contacts - b.contacts,
                    p.walls - b.walls,
                    p.magnetics - b.magnetics,
                    p.integrate - b.integrate,
                ]
                .iter()
                .enumerate()
                {
                    shares[k].push(100.0 * d.as_secs_f64() / tot);
                }
                pairs = e.last_report().magnetic_pairs;
                let d = digests(&e)?;
                if let Some(first) = &digest
                    && *first != d
                {
                    return Err(format!("N = {n}: repeats ended in different states").into());
                }
                digest = Some(d);
            }
            let (lo, hi) = rates
                .iter()
                .fold((f64::INFINITY, 0.0f64), |(a, b), &r| (a.min(r), b.max(r)));
            let med = median(&mut rates);
            let cpu_med = median(&mut cpu_rates);
            let s: Vec<f64> = shares.iter_mut().map(|v| median(v)).collect();
            println!(
                "N = {n} field {}: median {:.3} M particle-steps/s (min {:.3}, max {:.3}; per CPU second {:.3}); phases % neighbours {:.1} contacts {:.1} walls {:.1} magnetics {:.1} integrate {:.1}; magnetic pairs {}, list rebuilds {}",
                if field_on { "on " } else { "off" },
                med / 1e6,
                lo / 1e6,
                hi / 1e6,
                cpu_med / 1e6,
                s[0],
                s[1],
                s[2],
                s[3],
                s[4],
                pairs,
                rebuilds
            );
            if let Some((state, snap)) = &digest {
                println!(
                    "N = {n} field {}: digest state {state} snapshot {snap}",
                    if field_on { "on " } else { "off" }
                );
            }
        }
    }
    Ok(())
}
