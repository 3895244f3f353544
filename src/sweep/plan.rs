//! A sweep's jobs ([`plan()`]) and their files ([`write()`]): one folder per run holding its
//! self-contained `case.toml`; `beds/` with the settling cases; `settle_jobs.txt` and
//! `jobs.txt`, one shell command a line (`parallel -j N < DIR/jobs.txt`, or `sh -c LINE`);
//! `slurm.sh`, a job array whose task runs line `$SLURM_ARRAY_TASK_ID` of the list it is
//! given; and `plan.md`, the campaign's arithmetic and workflow.
//!
//! Every run starts from a settled bed (`method.initial_positions = { kind = "file" }`):
//! one per cross-section and seed, since every condition shares the beads and the column.
//! The settle jobs must have finished before the runs start.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use super::SweepError;
use super::spec::{CorrectionChoice, DragExchange, Resolved, THESIS_SECTION};
use crate::bed::experiment::Condition;
use crate::case::{Case, InitialPositions};

/// The folder of the settled beds inside a sweep's folder.
pub const BEDS: &str = "beds";

/// The solid fraction the settling beads are poured at by default, of the region their
/// centres may take (random sequential addition jams near 0.38, and sooner in a narrow
/// column; [`crate::run::settle`]).
const POUR_SOLID_FRACTION: f64 = 0.25;

/// A settled bed to make before the runs (`magbed settle`).
#[derive(Debug, Clone)]
pub struct BedJob {
    /// File stem inside `beds/`: `<section>_seed<seed>`.
    pub name: String,
    /// The case settled (the section's column and beads, no field, the seed).
    pub case: Case,
    /// Top of the pour, m.
    pub fill_height: f64,
    /// Simulated seconds after which an unsettled bed is an error.
    pub max_time: f64,
    /// The kinetic energy per bead, in `m g' d_p`, below which it is at rest.
    pub tolerance: f64,
}

/// One run of a sweep.
#[derive(Debug, Clone)]
pub struct Job {
    /// The job's folder name: `<section>_<flow>LPM_<current>A_<on|off>[_seed<seed>]`,
    /// and `_<exchange>` ([`DragExchange::suffix`]) by another drag exchange than the base
    /// case's.
    pub name: String,
    /// `reduced` (the spec's section) or `full` (the thesis's 0.10 × 0.05 m).
    pub section: String,
    /// The condition of Table 5.1.
    pub condition: Condition,
    /// With the chaining correction (Eq. 5.2-4).
    pub correction: bool,
    /// `method.seed` (of the settled bed it starts from).
    pub seed: u64,
    /// How the drag is exchanged.
    pub drag: DragExchange,
    /// The settled bed it starts from ([`BedJob::name`]).
    pub bed: String,
    /// The run's case.
    pub case: Case,
}

/// The arithmetic of one group of runs of equal size (a section).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Group {
    /// `reduced`, `reduced, extra seeds`, `reduced, another drag exchange` or `full`.
    pub section: String,
    /// Cross-section, width × depth, m.
    pub area: [f64; 2],
    /// Runs.
    pub runs: usize,
    /// Beads per run.
    pub beads: usize,
    /// Simulated seconds per run.
    pub simulated_s: f64,
    /// Particle-steps per run (beads × DEM sub-steps).
    pub particle_steps: f64,
    /// Estimated CPU seconds of the group (all its runs).
    pub cpu_s: f64,
}

/// A sweep's jobs and what they cost.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The spec resolved.
    pub resolved: Resolved,
    /// The settled beds, in the order of `settle_jobs.txt`.
    pub beds: Vec<BedJob>,
    /// The runs, in the order of `jobs.txt`.
    pub jobs: Vec<Job>,
    /// The runs' arithmetic by section.
    pub groups: Vec<Group>,
    /// The settle jobs' particle-steps at most (each to its `max_time`).
    pub settle_particle_steps_at_most: f64,
}

/// The label of a condition as a file name part: `8LPM 60A` → `8LPM_60A`.
fn stem(c: &Condition) -> String {
    c.case.replace(' ', "_")
}

/// The jobs of a resolved spec: for each planned condition the corrections asked for (a
/// condition without a field once), on the spec's section with the base seed; then the
/// extra seeds at their conditions; then the reduced section's runs by the drag exchanges
/// of full-section runs other than the base case's; then the full-section runs.
pub fn plan(resolved: &Resolved) -> Result<Plan, SweepError> {
    let spec = &resolved.spec;
    let base = &resolved.base;
    let seed0 = base.method.seed;
    let drag0 = DragExchange::of(base);
    let corrections = |c: &Condition| -> Vec<bool> {
        match (spec.correction, c.b0 > 0.0) {
            (CorrectionChoice::Both, true) => vec![true, false],
            (CorrectionChoice::Off, _) => vec![false],
            _ => vec![true],
        }
    };
    let reduced = [spec.section.width, spec.section.depth];
    let beads_reduced = match spec.section.particles {
        Some(n) => n,
        None => (spec.section.beads_per_area * reduced[0] * reduced[1]).round() as usize,
    };
    let beads_full = (beads_reduced as f64 * THESIS_SECTION[0] * THESIS_SECTION[1]
        / (reduced[0] * reduced[1]))
        .round() as usize;
    let mut beds: Vec<BedJob> = Vec::new();
    let mut jobs = Vec::new();
    let mut add = |section: &str,
                   area: [f64; 2],
                   beads: usize,
                   c: &Condition,
                   correction: bool,
                   seed: u64,
                   drag: DragExchange|
     -> Result<(), SweepError> {
        let bed = format!("{section}_seed{seed}");
        let mut case = section_case(resolved, area, beads, seed, c.flow_lpm);
        if !beds.iter().any(|b| b.name == bed) {
            beds.push(bed_job(resolved, &bed, &case));
        }
        let name = format!(
            "{section}_{}_{}{}{}",
            stem(c),
            if correction { "on" } else { "off" },
            if seed == seed0 {
                String::new()
            } else {
                format!("_seed{seed}")
            },
            if drag == drag0 {
                String::new()
            } else {
                drag.suffix()
            }
        );
        case.name = format!(
            "{} {section} section, correction {}, seed {seed}{}",
            c.case,
            if correction { "on" } else { "off" },
            if drag == drag0 {
                String::new()
            } else {
                format!(", drag exchange {}", drag.word())
            }
        );
        drag.apply(&mut case);
        case.column.u_inlet = c.u0;
        case.magnetic_field.enabled = c.b0 > 0.0;
        case.magnetic_field.b0 = [0.0, c.b0, 0.0];
        case.method.drag_correction = correction;
        case.method.initial_positions = InitialPositions::File {
            path: format!("../{BEDS}/{bed}.txt"),
        };
        jobs.push(Job {
            name,
            section: section.to_string(),
            condition: c.clone(),
            correction,
            seed,
            drag,
            bed,
            case,
        });
        Ok(())
    };
    for c in &resolved.conditions {
        for corr in corrections(c) {
            add("reduced", reduced, beads_reduced, c, corr, seed0, drag0)?;
        }
    }
    for seed in &spec.seeds.extra {
        for c in resolved
            .conditions
            .iter()
            .filter(|c| spec.seeds.conditions.contains(&c.case))
        {
            for corr in corrections(c) {
                add("reduced", reduced, beads_reduced, c, corr, *seed, drag0)?;
            }
        }
    }
    let table = crate::bed::experiment::table_5_1();
    let mut full = Vec::new();
    for run in &spec.full_section {
        let c = table
            .iter()
            .find(|c| c.case == run.condition)
            .ok_or_else(|| SweepError::BadValue {
                place: crate::case::Place {
                    file: resolved.file.clone(),
                    line: None,
                },
                key: "full_section.condition".into(),
                value: run.condition.clone(),
                allowed: "a label of Table 5.1".into(),
            })?;
        full.push((c, run.correction, run.drag.unwrap_or(drag0)));
    }
    // The reduced runs by another exchange first, so that each full run by it has its
    // counterpart by the same method.
    for &(c, corr, drag) in full.iter().filter(|f| f.2 != drag0) {
        add("reduced", reduced, beads_reduced, c, corr, seed0, drag)?;
    }
    for &(c, corr, drag) in &full {
        add("full", THESIS_SECTION, beads_full, c, corr, seed0, drag)?;
    }
    let dt = base.control.dt;
    let steps = (spec.end_time / dt).round();
    let group_of = |j: &Job| -> &'static str {
        match (j.section.as_str(), j.seed != seed0, j.drag != drag0) {
            ("full", _, _) => "full",
            (_, true, _) => "reduced, extra seeds",
            (_, _, true) => "reduced, another drag exchange",
            _ => "reduced",
        }
    };
    let mut groups = Vec::new();
    for (label, area, beads) in [
        ("reduced", reduced, beads_reduced),
        ("reduced, extra seeds", reduced, beads_reduced),
        ("reduced, another drag exchange", reduced, beads_reduced),
        ("full", THESIS_SECTION, beads_full),
    ] {
        let runs = jobs.iter().filter(|j| group_of(j) == label).count();
        if runs > 0 {
            let per_run = beads as f64 * steps;
            groups.push(Group {
                section: label.into(),
                area,
                runs,
                beads,
                simulated_s: spec.end_time,
                particle_steps: per_run,
                cpu_s: runs as f64 * per_run / spec.particle_steps_per_second,
            });
        }
    }
    let settle_particle_steps_at_most = beds
        .iter()
        .map(|b| b.case.particles.count as f64 * (b.max_time / dt).round())
        .sum();
    Ok(Plan {
        resolved: resolved.clone(),
        beds,
        jobs,
        groups,
        settle_particle_steps_at_most,
    })
}

/// The column height of the runs at `flow_lpm` on a section of `area` (width × depth, m)
/// with `beads` beads, m: the spec's height, raised where the loosest bed of Table 5.1 at
/// that flow rate would fill more than [`Section::max_fill`](super::spec::Section::max_fill)
/// of it at its measured voidage, `h = N V_p / (A (1 − ε))`, to the fewest whole cells
/// (a multiple of the cell ratio) that hold `h / max_fill`. Every condition of a flow rate
/// gets the same column, whichever of them are planned.
///
/// ```
/// # use magbed::sweep::{plan::column_height, spec::read_spec};
/// let r = read_spec("", "spec.toml", std::path::Path::new(".")).unwrap();
/// // 7800 beads of 2.63 mm on 0.04 × 0.02 m²: 0.0929 m of solid; at 14 LPM 0A (ε 0.824)
/// // a 0.528 m bed, which needs 0.621 m at 85 %: 125 cells of 5 mm.
/// assert!((column_height(&r, 14, [0.04, 0.02], 7800) - 0.625).abs() < 1e-12);
/// // 10 LPM 5A (ε 0.755) needs 0.446 m: the thesis's 0.45 m holds it.
/// assert_eq!(column_height(&r, 10, [0.04, 0.02], 7800), 0.45);
/// ```
pub fn column_height(resolved: &Resolved, flow_lpm: u32, area: [f64; 2], beads: usize) -> f64 {
    let r = resolved.base.particles.radius;
    let solid = beads as f64 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) / (area[0] * area[1]);
    let loosest = crate::bed::experiment::table_5_1()
        .iter()
        .filter(|c| c.flow_lpm == flow_lpm)
        .map(|c| c.voidage)
        .fold(f64::NAN, f64::max);
    if !loosest.is_finite() {
        return resolved.height;
    }
    let need = solid / (1.0 - loosest) / resolved.spec.section.max_fill;
    if need <= resolved.height {
        return resolved.height;
    }
    let step = resolved.cell_ratio.max(1);
    let cells = (need / resolved.cell_size - 1e-9).ceil() as usize;
    cells.div_ceil(step) as f64 * step as f64 * resolved.cell_size
}

/// The base case on a section of `area` (width × depth, m) with `beads` beads and `seed`,
/// for the conditions at `flow_lpm`: the column ([`column_height`]), the grid, the
/// inventory, the end time, the outputs.
fn section_case(
    resolved: &Resolved,
    area: [f64; 2],
    beads: usize,
    seed: u64,
    flow_lpm: u32,
) -> Case {
    let spec = &resolved.spec;
    let mut case = resolved.base.clone();
    let height = column_height(resolved, flow_lpm, area, beads);
    let c = &mut case.column;
    c.width = area[0];
    c.depth = area[1];
    c.height = height;
    let cells = |l: f64| (l / resolved.cell_size).round() as usize;
    c.cells = [cells(area[0]), cells(height), cells(area[1])];
    c.cell_ratio = resolved.cell_ratio;
    case.particles.count = beads;
    case.method.seed = seed;
    case.control.end_time = spec.end_time;
    if let Some(f) = spec.frame_rate {
        case.output.frame_rate = f;
    }
    if let Some(w) = spec.probe_window {
        case.output.probe_window = w;
    }
    // The radial map (App. E) over the averaging window.
    case.output.radial_start = spec.end_time - spec.window;
    case
}

/// The settle job of a section's case: its beads poured without the field or the inlet.
fn bed_job(resolved: &Resolved, name: &str, case: &Case) -> BedJob {
    let mut settling = case.clone();
    settling.name = format!("settled bed {name}");
    settling.magnetic_field.enabled = false;
    settling.magnetic_field.b0 = [0.0; 3];
    settling.method.drag_correction = false;
    let col = &settling.column;
    let p = &settling.particles;
    let d = 2.0 * p.radius;
    let solid = p.count as f64 * 4.0 / 3.0 * std::f64::consts::PI * p.radius.powi(3);
    // The centres keep a radius from every wall: the region they fill is a diameter
    // narrower, shallower and lower than the column's.
    let pour = d + solid / ((col.width - d) * (col.depth - d) * POUR_SOLID_FRACTION);
    let fill_height = resolved
        .spec
        .settle
        .fill_height
        .unwrap_or(pour.min(col.height));
    settling.method.initial_positions = InitialPositions::Random {
        height: Some(fill_height),
    };
    BedJob {
        name: name.to_string(),
        case: settling,
        fill_height,
        max_time: resolved.spec.settle.max_time,
        tolerance: resolved.spec.settle.tolerance,
    }
}

/// What [`write()`] wrote.
#[derive(Debug, Clone)]
pub struct Written {
    /// The sweep's folder (absolute).
    pub dir: PathBuf,
    /// `settle_jobs.txt`, `jobs.txt`, `slurm.sh`, `plan.md`.
    pub files: Vec<PathBuf>,
    /// The text of `plan.md` (the arithmetic and the workflow).
    pub plan_md: String,
}

/// A path or a word quoted for a POSIX shell (unchanged when it needs no quotes).
fn quote(text: &str) -> Result<String, SweepError> {
    shlex::try_quote(text)
        .map(|q| q.into_owned())
        .map_err(|e| SweepError::Data {
            path: PathBuf::from(text),
            reason: format!("cannot be written as a shell word: {e}"),
        })
}

/// Writes `text` to `path` unless it holds it already; a different content is refused when
/// `guard` (a job's case, which its checkpoints are tied to).
fn put(path: &Path, text: &str, guard: bool) -> Result<(), SweepError> {
    if let Ok(old) = std::fs::read_to_string(path) {
        if old == text {
            return Ok(());
        }
        if guard {
            return Err(SweepError::Data {
                path: path.to_path_buf(),
                reason: "holds another case than this plan's (an earlier plan's job, whose checkpoints belong to it); plan into another folder, or remove the job's folder first".into(),
            });
        }
    }
    crate::output::write_atomically(path, text.as_bytes())
        .map_err(|e| SweepError::io(path, "cannot write", e))
}

/// A case as its self-contained TOML, checked as `magbed check` checks a case file.
fn case_text(case: &Case, path: &Path) -> Result<String, SweepError> {
    let text = toml::to_string(case).map_err(|e| SweepError::Data {
        path: path.to_path_buf(),
        reason: format!("the case does not serialise: {e}"),
    })?;
    let header = format!(
        "# Written by `magbed sweep plan`: a complete case (`magbed check` reads it as is).\n{text}"
    );
    match crate::case::check::check_toml(&header, &path.display().to_string()) {
        Ok(_) => Ok(header),
        Err(mut errors) => Err(errors.remove(0).into()),
    }
}

/// Writes the plan into `dir` (created if missing): `beds/<bed>.toml`, `<job>/case.toml`,
/// `settle_jobs.txt`, `jobs.txt`, `slurm.sh` and `plan.md`. `magbed` is the binary the
/// command lines call (written as an absolute path, so the lines run from any folder).
/// Each line starts with `exec`: the shell that runs it becomes magbed, so that a signal
/// sent to it (a batch engine's stop, a time limit) reaches the run, which checkpoints.
pub fn write(plan: &Plan, dir: &Path, magbed: &Path) -> Result<Written, SweepError> {
    std::fs::create_dir_all(dir.join(BEDS))
        .map_err(|e| SweepError::io(&dir.join(BEDS), "cannot create", e))?;
    let dir = std::path::absolute(dir).map_err(|e| SweepError::io(dir, "no absolute path", e))?;
    let exe = quote(&magbed.display().to_string())?;
    let spec = &plan.resolved.spec;
    let mut settle_lines = String::new();
    for bed in &plan.beds {
        let toml_path = dir.join(BEDS).join(format!("{}.toml", bed.name));
        put(&toml_path, &case_text(&bed.case, &toml_path)?, false)?;
        let out = dir.join(BEDS).join(format!("{}.txt", bed.name));
        writeln!(
            settle_lines,
            "exec {exe} settle {} --out {} --fill-height {} --max-time {} --tolerance {:e}",
            quote(&toml_path.display().to_string())?,
            quote(&out.display().to_string())?,
            bed.fill_height,
            bed.max_time,
            bed.tolerance
        )
        .ok();
    }
    let mut job_lines = String::new();
    for job in &plan.jobs {
        let folder = dir.join(&job.name);
        std::fs::create_dir_all(&folder)
            .map_err(|e| SweepError::io(&folder, "cannot create", e))?;
        let path = folder.join("case.toml");
        put(&path, &case_text(&job.case, &path)?, true)?;
        writeln!(
            job_lines,
            "exec {exe} sweep job {} --checkpoint-every {}",
            quote(&folder.display().to_string())?,
            spec.checkpoint_every
        )
        .ok();
    }
    let settle_path = dir.join("settle_jobs.txt");
    let jobs_path = dir.join("jobs.txt");
    put(&settle_path, &settle_lines, false)?;
    put(&jobs_path, &job_lines, false)?;
    let slurm_path = dir.join("slurm.sh");
    put(&slurm_path, &slurm_script(plan, &dir), false)?;
    set_executable(&slurm_path)?;
    let plan_md = plan_markdown(plan, &dir);
    let md_path = dir.join("plan.md");
    put(&md_path, &plan_md, false)?;
    Ok(Written {
        dir,
        files: vec![settle_path, jobs_path, slurm_path, md_path],
        plan_md,
    })
}

#[cfg(unix)]
fn set_executable(path: &Path) -> Result<(), SweepError> {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o755))
        .map_err(|e| SweepError::io(path, "cannot make executable", e))
}

#[cfg(not(unix))]
fn set_executable(_path: &Path) -> Result<(), SweepError> {
    Ok(())
}

/// The estimated wall time of the longest job at the spec's particle-steps per second, s.
fn longest_job_s(plan: &Plan) -> f64 {
    plan.groups
        .iter()
        .map(|g| g.particle_steps / plan.resolved.spec.particle_steps_per_second)
        .fold(0.0, f64::max)
}

/// `slurm.sh`: an array task runs line `$SLURM_ARRAY_TASK_ID` of the list given as its
/// argument (default `jobs.txt`), each task one core; the time limit twice the longest
/// job's estimate (a task stopped at its limit gets SIGTERM, finishes its fluid step,
/// checkpoints, and resumes when submitted again).
fn slurm_script(plan: &Plan, dir: &Path) -> String {
    let limit_min = (2.0 * longest_job_s(plan) / 60.0).ceil().max(10.0) as u64;
    let d = dir.display();
    format!(
        r#"#!/bin/sh
# A Slurm job array over a list of magbed commands, one a line (written by
# `magbed sweep plan`). Settle the beds first, then run the jobs after them:
#
#   S=$(sbatch --parsable --array=1-{nb} {d}/slurm.sh {d}/settle_jobs.txt)
#   sbatch --array=1-{nj} --dependency=afterok:$S {d}/slurm.sh {d}/jobs.txt
#
# Each job line is resumable: a task that ran out of time (Slurm sends SIGTERM; the run
# finishes its fluid step and checkpoints) continues from its newest checkpoint when submitted again, and a completed
# job does nothing.
#SBATCH --job-name=magbed-sweep
#SBATCH --array=1-{nj}
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --time={hh:02}:{mm:02}:00
#SBATCH --output=slurm-%A_%a.out
set -eu
list="${{1:-{d}/jobs.txt}}"
line=$(sed -n "${{SLURM_ARRAY_TASK_ID}}p" "$list")
if [ -z "$line" ]; then
    echo "no line $SLURM_ARRAY_TASK_ID in $list" >&2
    exit 1
fi
exec sh -c "$line"
"#,
        nb = plan.beds.len(),
        nj = plan.jobs.len(),
        hh = limit_min / 60,
        mm = limit_min % 60,
    )
}

/// `plan.md`: the arithmetic (runs, beads, simulated seconds, particle-steps, CPU time at
/// the stated rate) and the workflow.
pub fn plan_markdown(plan: &Plan, dir: &Path) -> String {
    let spec = &plan.resolved.spec;
    let base = &plan.resolved.base;
    let rate = spec.particle_steps_per_second;
    let dt = base.control.dt;
    let mut md = String::new();
    let total_runs: usize = plan.groups.iter().map(|g| g.runs).sum();
    let total_cpu: f64 = plan.groups.iter().map(|g| g.cpu_s).sum();
    let _ = writeln!(md, "# Sweep plan\n");
    let _ = writeln!(
        md,
        "From `{}` (base case `{}`): {} conditions of Table 5.1, correction `{}`; {} runs.\n",
        plan.resolved.file,
        spec.base,
        plan.resolved.conditions.len(),
        serde_json::to_value(spec.correction)
            .ok()
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default(),
        total_runs
    );
    let _ = writeln!(md, "## Arithmetic\n");
    let _ = writeln!(
        md,
        "A particle-step is one bead for one DEM sub-step (Δt = {dt} s, DTRATIO {}); the CPU time is estimated at {:.3} M particle-steps per second of one core (`particle_steps_per_second`; measured 0.93 M for the thesis's sample on this project's machine, explicit coupling).\n",
        base.control.dt_ratio,
        rate / 1e6
    );
    let _ = writeln!(
        md,
        "| section | width × depth, m | runs | beads | simulated s | particle-steps per run | CPU s | CPU h |\n|---|---|---|---|---|---|---|---|"
    );
    for g in &plan.groups {
        let _ = writeln!(
            md,
            "| {} | {} × {} | {} | {} | {} | {:.3e} = {} × {} | {:.0} | {:.2} |",
            g.section,
            g.area[0],
            g.area[1],
            g.runs,
            g.beads,
            g.simulated_s,
            g.particle_steps,
            g.beads,
            (g.simulated_s / dt).round(),
            g.cpu_s,
            g.cpu_s / 3600.0
        );
    }
    let _ = writeln!(
        md,
        "| all | | {total_runs} | | | | {total_cpu:.0} | {:.2} |\n",
        total_cpu / 3600.0
    );
    let _ = writeln!(
        md,
        "Settling: {} bed(s), at most {:.3e} particle-steps ({:.0} CPU s, {:.2} CPU h) if each took its whole `settle.max_time` of {} s; a bed usually settles well before.\n",
        plan.beds.len(),
        plan.settle_particle_steps_at_most,
        plan.settle_particle_steps_at_most / rate,
        plan.settle_particle_steps_at_most / rate / 3600.0,
        spec.settle.max_time
    );
    let _ = writeln!(
        md,
        "Each run: {} s from its settled bed, averaged over the last {} s, checkpointed every {} s. The reduced section keeps the thesis's column height ({} m) and its beads per unit area ({:.4e} /m², 48 750 on 0.10 × 0.05 m²), so each bed is as high as the experiment's and covers the probe's window where it did; only the cross-section, and with it the cost, shrinks (walls two to four cells away order and loosen the beads beside them, which the full-section runs measure).\n",
        spec.end_time,
        spec.window,
        spec.checkpoint_every,
        plan.resolved.height,
        spec.section.beads_per_area
    );
    let mut raised: Vec<(u32, f64)> = Vec::new();
    for j in &plan.jobs {
        let key = (j.condition.flow_lpm, j.case.column.height);
        if key.1 != plan.resolved.height && !raised.contains(&key) {
            raised.push(key);
        }
    }
    if !raised.is_empty() {
        let list: Vec<String> = raised
            .iter()
            .map(|(f, h)| format!("{f} LPM in {h} m"))
            .collect();
        let _ = writeln!(
            md,
            "Taller columns: a flow rate whose loosest bed of Table 5.1 would fill more than {} of the column at its measured voidage runs all its conditions in a column raised to hold it (`section.max_fill`; the settled bed is the same): {}.\n",
            spec.section.max_fill,
            list.join(", ")
        );
    }
    let d = dir.display();
    let _ = writeln!(md, "## Workflow\n");
    let _ = writeln!(
        md,
        "Settle first (every run starts from a settled bed), then the runs, then the report:\n"
    );
    let _ = writeln!(
        md,
        "```sh\nparallel -j 2 < {d}/settle_jobs.txt\nparallel -j 2 < {d}/jobs.txt\nmagbed sweep status {d}\nmagbed sweep report {d}\n```\n"
    );
    let _ = writeln!(
        md,
        "With Slurm, the runs after the settling (`--dependency=afterok`):\n\n```sh\nS=$(sbatch --parsable --array=1-{} {d}/slurm.sh {d}/settle_jobs.txt)\nsbatch --array=1-{} --dependency=afterok:$S {d}/slurm.sh {d}/jobs.txt\n```\n",
        plan.beds.len(),
        plan.jobs.len()
    );
    let _ = writeln!(
        md,
        "A job line run again does nothing once its run completed, and resumes from its newest checkpoint after an interruption; `magbed sweep status` tells which is which.\n"
    );
    let _ = writeln!(md, "## Jobs\n");
    let _ = writeln!(
        md,
        "| job | condition | section | correction | seed | drag exchange | beads | u0, m/s | B0, T |\n|---|---|---|---|---|---|---|---|---|"
    );
    for j in &plan.jobs {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            j.name,
            j.condition.case,
            j.section,
            j.correction,
            j.seed,
            j.drag.word(),
            j.case.particles.count,
            j.condition.u0,
            j.condition.b0
        );
    }
    md
}
