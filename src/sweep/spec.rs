//! The specification of a sweep (`magbed sweep plan SPEC.toml`): which base case, which
//! conditions of Table 5.1, with or without the chaining correction, on which cross-section
//! with how many beads, for how long, averaged over which window, and the extra runs (other
//! seeds, the thesis's full cross-section). Every key has a default; the defaults are the
//! campaign of Table 5.1 on the reduced cross-section (`docs/SWEEP.md`).
//!
//! Read like a case ([`crate::case::check`]): an unknown key or a wrong type is toml's
//! message with its line; every value outside its range is a [`SweepError::BadValue`]
//! naming the file, the line, the key, the value and what is allowed, all of them at once.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::SweepError;
use crate::bed::experiment::Condition;
use crate::case::Case;
use crate::case::check::line_of_key;

/// The thesis's beads per unit cross-section: 48 750 beads on 0.10 × 0.05 m² (App. B.4),
/// 1/m².
pub const THESIS_BEADS_PER_AREA: f64 = 48_750.0 / (0.10 * 0.05);

/// The thesis's cross-section, width × depth, m (Ch. 3.1.1, App. B.4 `COLUMNX`, `COLUMNZ`).
pub const THESIS_SECTION: [f64; 2] = [0.10, 0.05];

/// Particle-steps per wall-clock second of one core (one bead for one DEM sub-step): the
/// thesis's sample (48 750 beads, DTRATIO 50, explicit coupling) measured at 0.93 M on this
/// project's 2-core machine (docs/BENCHMARKS.md). The plan's CPU time is estimated with it.
pub const MEASURED_PARTICLE_STEPS_PER_SECOND: f64 = 0.93e6;

/// A sweep's specification (the spec file's top level).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Spec {
    /// The base case every job is made from: `"thesis-sample"` (the embedded sample input of
    /// App. B.4, B.5), `"default"` (the embedded default case) or a TOML case file (relative
    /// to the spec's folder). Its beads, liquid, contacts, time step, method and timeline are
    /// kept; the sweep sets the column, the inventory, the inlet, the field, the correction,
    /// the seed, the start and the end time.
    pub base: String,
    /// `"all"` (the 56 conditions of Table 5.1) or a list of its labels (`"8LPM 60A"`).
    pub conditions: Conditions,
    /// Which conditions with a field run with the chaining correction (Eq. 5.2-4): `"both"`
    /// (each twice), `"on"` or `"off"`. A condition without a field runs once (with the
    /// correction's setting `"on"` unless `"off"` is asked for; Д = 1 there either way).
    pub correction: CorrectionChoice,
    /// Simulated time of each run, s (the settled bed's start to the end of the window).
    pub end_time: f64,
    /// The averaging window of the report: the last this many simulated seconds, s.
    pub window: f64,
    /// Simulated seconds between a run's checkpoints (what an interrupted job resumes from).
    pub checkpoint_every: f64,
    /// Frames per simulated second each run writes (`output.frame_rate`; a frame of the
    /// thesis's 48 750 beads is ≈ 10 MB, so the default is 0.5; 0 writes the first and the
    /// last frame only). The run's radial map (App. E) gathers the frames of the window.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub frame_rate: Option<f64>,
    /// The virtual probe's window (`output.probe_window`, m); absent: the base case's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub probe_window: Option<[f64; 2]>,
    /// Particle-steps per wall-clock second of one core, for the plan's CPU-time estimate.
    pub particle_steps_per_second: f64,
    /// The cross-section and grid of the runs.
    pub section: Section,
    /// How the settled beds the runs start from are made.
    pub settle: Settle,
    /// Extra seeds at some conditions (each another settled bed: the seed places the beads
    /// that settle).
    pub seeds: Seeds,
    /// Extra runs on the thesis's full cross-section (0.10 × 0.05 m), to measure what the
    /// reduced section moves.
    pub full_section: Vec<FullRun>,
}

/// `"all"` or a list of Table 5.1's labels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Conditions {
    /// `"all"`.
    Word(String),
    /// Labels such as `"8LPM 60A"`.
    List(Vec<String>),
}

impl Default for Conditions {
    fn default() -> Self {
        Conditions::Word("all".into())
    }
}

/// Which runs of a condition with a field are made.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum CorrectionChoice {
    /// With and without the correction.
    #[default]
    Both,
    /// With it only.
    On,
    /// Without it only.
    Off,
}

/// The cross-section, the column and the grid of the runs (`[section]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Section {
    /// Column width along x, m.
    pub width: f64,
    /// Column depth along z, m.
    pub depth: f64,
    /// Column height, m; absent: the base case's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub height: Option<f64>,
    /// Fluid cell edge, m, dividing the width, the depth and the height; absent: the base
    /// case's cell width.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cell_size: Option<f64>,
    /// Fluid cells per voidage cell (`column.cell_ratio`); absent: the base case's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cell_ratio: Option<usize>,
    /// Beads per unit cross-section, 1/m²: N = round(beads_per_area · width · depth).
    pub beads_per_area: f64,
    /// The bead count itself, instead of `beads_per_area` (the full section's then scales
    /// by the area).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub particles: Option<usize>,
    /// The largest share of the column's height a bed may fill at the measured voidage of
    /// Table 5.1, `N V_p / (A (1 − ε)) ≤ max_fill · height`, in (0, 1]. A flow rate whose
    /// loosest condition would fill more runs in a column raised to hold it (the same one
    /// for every condition of that flow rate; [`crate::sweep::plan::column_height`]).
    pub max_fill: f64,
}

/// The default [`Section::max_fill`]: a bed at the measured voidage fills at most 85 % of
/// its column, so that its top, which rises and falls by a few per cent of its height,
/// stays clear of the outlet. In the thesis's 0.45 m column with its 48 750 beads per
/// 0.005 m² (App. B.4) the beds at 14 LPM would fill 88–117 % of it (ε 0.766–0.824); run
/// there, the 0–10 A beds pressed against the outlet (the fluid carried 1.04–1.10 of their
/// weight) and lost beads through it (validation/README.md).
pub const MAX_FILL: f64 = 0.85;

impl Default for Section {
    fn default() -> Self {
        Section {
            width: 0.04,
            depth: 0.02,
            height: None,
            cell_size: None,
            cell_ratio: None,
            beads_per_area: THESIS_BEADS_PER_AREA,
            particles: None,
            max_fill: MAX_FILL,
        }
    }
}

/// How the settled beds are made (`[settle]`, `magbed settle`'s options).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Settle {
    /// Top of the region the beads are poured from, m; absent: the height at which the
    /// poured beads fill 30 % of the column's volume below it (random sequential addition
    /// jams near 38 %), at most the column's height.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fill_height: Option<f64>,
    /// Simulated seconds after which an unsettled bed is an error, s.
    pub max_time: f64,
    /// At rest when the kinetic energy per bead stays below this many `m g' d_p`
    /// (`magbed settle --tolerance`).
    pub tolerance: f64,
}

impl Default for Settle {
    fn default() -> Self {
        Settle {
            fill_height: None,
            max_time: 30.0,
            tolerance: 1e-6,
        }
    }
}

/// Extra seeds (`[seeds]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Seeds {
    /// The conditions (labels of Table 5.1, among those planned) run again with each extra
    /// seed, with the same correction settings.
    pub conditions: Vec<String>,
    /// The extra seeds (`method.seed`), other than the base case's.
    pub extra: Vec<u64>,
}

/// One extra run on the thesis's full cross-section (`[[full_section]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FullRun {
    /// A label of Table 5.1.
    pub condition: String,
    /// With the chaining correction (Eq. 5.2-4).
    pub correction: bool,
    /// How the drag is exchanged; absent: the base case's. A run by another exchange than
    /// the base case's brings the reduced section's run of its condition, correction and seed
    /// by that exchange too, so that what the section moves is measured by one method.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag: Option<DragExchange>,
}

/// How the fluid and the beads exchange the drag in a run (`method.implicit_drag`,
/// `method.implicit_drag_particles`; docs/DEVIATIONS.md ).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DragExchange {
    /// App. B.2's: both sides explicit, the drag of the last fluid step.
    Explicit,
    /// The fluid's side implicit (the drag coefficient in the momentum matrix), the beads'
    /// side explicit as App. B.2's.
    ImplicitFluid,
    /// Both sides implicit.
    Implicit,
}

impl DragExchange {
    /// The exchange a case runs with.
    pub fn of(case: &Case) -> Self {
        match (
            case.method.implicit_drag,
            case.method.implicit_drag_particles,
        ) {
            (false, _) => DragExchange::Explicit,
            (true, false) => DragExchange::ImplicitFluid,
            (true, true) => DragExchange::Implicit,
        }
    }

    /// Sets `case` to run with this exchange (explicit leaves `implicit_drag_particles`
    /// as it is: without `implicit_drag` it has no effect).
    pub fn apply(self, case: &mut Case) {
        case.method.implicit_drag = self != DragExchange::Explicit;
        if self != DragExchange::Explicit {
            case.method.implicit_drag_particles = self == DragExchange::Implicit;
        }
    }

    /// The part of a job's name that tells a run by this exchange from the base case's
    /// (`_implicit_fluid`).
    pub fn suffix(self) -> String {
        format!("_{}", self.word().replace('-', "_"))
    }

    /// The spec's word for it (`implicit-fluid`).
    pub fn word(self) -> &'static str {
        match self {
            DragExchange::Explicit => "explicit",
            DragExchange::ImplicitFluid => "implicit-fluid",
            DragExchange::Implicit => "implicit",
        }
    }
}

impl Default for Spec {
    fn default() -> Self {
        Spec {
            base: "thesis-sample".into(),
            conditions: Conditions::default(),
            correction: CorrectionChoice::Both,
            end_time: 8.0,
            window: 2.0,
            checkpoint_every: 0.5,
            frame_rate: Some(0.5),
            probe_window: None,
            particle_steps_per_second: MEASURED_PARTICLE_STEPS_PER_SECOND,
            section: Section::default(),
            settle: Settle::default(),
            seeds: Seeds::default(),
            full_section: Vec::new(),
        }
    }
}

/// A spec read and checked, with what it names resolved: the base case and the conditions.
#[derive(Debug, Clone)]
pub struct Resolved {
    /// The spec as read.
    pub spec: Spec,
    /// The spec file (as named), for messages.
    pub file: String,
    /// The base case.
    pub base: Case,
    /// The planned conditions of Table 5.1, in the table's order.
    pub conditions: Vec<Condition>,
    /// Column height, m.
    pub height: f64,
    /// Fluid cell edge, m.
    pub cell_size: f64,
    /// Fluid cells per voidage cell.
    pub cell_ratio: usize,
}

/// What the value `n` (a count that should be a whole multiple) is, within round-off: the
/// whole number nearest it, if it is one to 1e-6 relative.
fn whole(n: f64) -> Option<usize> {
    let r = n.round();
    (r >= 1.0 && (n - r).abs() <= 1e-6 * r).then_some(r as usize)
}

/// Reads a spec file ([`read_spec`]).
pub fn read_spec_file(path: &Path) -> Result<Resolved, Vec<SweepError>> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| vec![SweepError::io(path, "cannot read the sweep spec", e)])?;
    let folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
    read_spec(&text, &file, &folder)
}

/// Reads and checks a spec: `text` is the file's content, `file` its name in messages,
/// `folder` the folder a base case's path is read from. Returns every error found (a schema
/// error alone, as toml stops at it; else every value outside its range, in the order of
/// the keys).
pub fn read_spec(text: &str, file: &str, folder: &Path) -> Result<Resolved, Vec<SweepError>> {
    let spec = parse_spec(text, file)?;
    let mut errors = Vec::new();
    let mut bad = |key: &str, value: String, allowed: String| {
        errors.push(SweepError::BadValue {
            place: crate::case::Place {
                file: file.to_string(),
                line: line_of_key(text, key),
            },
            key: key.to_string(),
            value,
            allowed,
        });
    };
    let base = resolve_base(&spec.base, folder, &mut bad);
    let table = crate::bed::experiment::table_5_1();
    let conditions = resolve_conditions(&spec.conditions, &table, &mut bad);
    check_run_times(&spec, &mut bad);
    check_section_lengths(&spec.section, &mut bad);
    let height = resolve_height(&spec.section, base.as_ref(), &mut bad);
    let dims = column_lengths(&spec, height);
    let cell_size = resolve_cell_size(&spec.section, base.as_ref(), height, &dims, &mut bad);
    let cell_ratio = resolve_cell_ratio(&spec.section, base.as_ref(), cell_size, &dims, &mut bad);
    check_section_beads(&spec.section, &mut bad);
    check_probe_window(spec.probe_window, height, &mut bad);
    check_settle(&spec.settle, height, &mut bad);
    check_seeds(&spec.seeds, &conditions, base.as_ref(), &mut bad);
    check_full_sections(
        &spec.full_section,
        &table,
        base.as_ref().map(DragExchange::of),
        &mut bad,
    );
    match base {
        Some(base) if errors.is_empty() => Ok(Resolved {
            spec,
            file: file.to_string(),
            base,
            conditions,
            height,
            cell_size,
            cell_ratio,
        }),
        _ => Err(errors),
    }
}

/// Parses the spec's text against the schema: a syntax error, an unknown key, a wrong type
/// or a missing key of a `[[full_section]]` is toml's message (with its line), the only
/// error returned.
fn parse_spec(text: &str, file: &str) -> Result<Spec, Vec<SweepError>> {
    toml::from_str(text).map_err(|e| {
        vec![SweepError::Toml {
            file: file.to_string(),
            message: e.to_string().trim_end().to_string(),
        }]
    })
}

/// Whether `v` is finite and above zero.
fn positive(v: f64) -> bool {
    v.is_finite() && v > 0.0
}

/// What a label of Table 5.1 looks like, for the messages on `conditions`, `full_section`.
fn labels(table: &[Condition]) -> String {
    format!(
        "a label of Table 5.1, \"<flow>LPM <current>A\", from \"{}\" to \"{}\" (`magbed bed` lists the 56)",
        table[0].case,
        table[table.len() - 1].case
    )
}

/// Whether `label` is one of Table 5.1's.
fn known(table: &[Condition], label: &str) -> bool {
    table.iter().any(|c| c.case == label)
}

/// Resolves `base`: `"thesis-sample"` or `"default"` (the embedded cases), else a TOML case
/// file read from `folder`; one that does not read is an error carrying the case's own
/// message, and no base case.
fn resolve_base(
    base: &str,
    folder: &Path,
    bad: &mut impl FnMut(&str, String, String),
) -> Option<Case> {
    match base {
        "thesis-sample" => Some(Case::thesis_sample()),
        "default" => Some(Case::default_case()),
        other => {
            let path: PathBuf = folder.join(other);
            match Case::from_toml_file(&path) {
                Ok(case) => Some(case),
                Err(e) => {
                    bad(
                        "base",
                        format!("\"{other}\""),
                        format!(
                            "\"thesis-sample\", \"default\" or a TOML case file that reads ({e})"
                        ),
                    );
                    None
                }
            }
        }
    }
}

/// Resolves `conditions` to the planned rows of Table 5.1, in the table's order: `"all"`
/// (any other word is an error) or a non-empty list of the table's labels, each once
/// (every unknown or repeated label is an error at its index).
fn resolve_conditions(
    conditions: &Conditions,
    table: &[Condition],
    bad: &mut impl FnMut(&str, String, String),
) -> Vec<Condition> {
    match conditions {
        Conditions::Word(w) if w == "all" => table.to_vec(),
        Conditions::Word(w) => {
            bad(
                "conditions",
                format!("\"{w}\""),
                format!("\"all\" or a list of labels, each {}", labels(table)),
            );
            Vec::new()
        }
        Conditions::List(list) => {
            for (k, label) in list.iter().enumerate() {
                if !known(table, label) {
                    bad(
                        &format!("conditions[{k}]"),
                        format!("\"{label}\""),
                        labels(table),
                    );
                } else if list[..k].contains(label) {
                    bad(
                        &format!("conditions[{k}]"),
                        format!("\"{label}\""),
                        "each condition once".into(),
                    );
                }
            }
            if list.is_empty() {
                bad(
                    "conditions",
                    "[]".into(),
                    "\"all\" or at least one label".into(),
                );
            }
            table
                .iter()
                .filter(|c| list.contains(&c.case))
                .cloned()
                .collect()
        }
    }
}

/// Checks the run's times and rates: `end_time` > 0, `window` > 0 and at most `end_time`,
/// `checkpoint_every` > 0, `frame_rate` (if given) ≥ 0, `particle_steps_per_second` > 0,
/// each finite.
fn check_run_times(spec: &Spec, bad: &mut impl FnMut(&str, String, String)) {
    if !positive(spec.end_time) {
        bad(
            "end_time",
            spec.end_time.to_string(),
            "> 0 s (finite)".into(),
        );
    }
    if !(positive(spec.window) && spec.window <= spec.end_time) {
        bad(
            "window",
            spec.window.to_string(),
            format!("> 0 s and at most end_time ({} s)", spec.end_time),
        );
    }
    if !positive(spec.checkpoint_every) {
        bad(
            "checkpoint_every",
            spec.checkpoint_every.to_string(),
            "> 0 s (finite)".into(),
        );
    }
    if let Some(f) = spec.frame_rate
        && !(f.is_finite() && f >= 0.0)
    {
        bad(
            "frame_rate",
            f.to_string(),
            "≥ 0 frames per simulated second".into(),
        );
    }
    if !positive(spec.particle_steps_per_second) {
        bad(
            "particle_steps_per_second",
            spec.particle_steps_per_second.to_string(),
            "> 0 particle-steps per second".into(),
        );
    }
}

/// Checks the cross-section: `section.width` and `section.depth` > 0 m, finite.
fn check_section_lengths(s: &Section, bad: &mut impl FnMut(&str, String, String)) {
    for (key, v) in [("section.width", s.width), ("section.depth", s.depth)] {
        if !positive(v) {
            bad(key, v.to_string(), "> 0 m".into());
        }
    }
}

/// Resolves the column's height: `section.height` (> 0 m, finite) or else the base case's;
/// NaN without either.
fn resolve_height(
    s: &Section,
    base: Option<&Case>,
    bad: &mut impl FnMut(&str, String, String),
) -> f64 {
    let height = s
        .height
        .or(base.map(|b| b.column.height))
        .unwrap_or(f64::NAN);
    if let Some(h) = s.height
        && !positive(h)
    {
        bad("section.height", h.to_string(), "> 0 m".into());
    }
    height
}

/// The lengths the fluid cell edge must divide, named for its message: the section's width
/// and depth and the column's `height`, and the full section's width and depth when there
/// are `[[full_section]]` runs.
fn column_lengths(spec: &Spec, height: f64) -> Vec<(&'static str, f64)> {
    let s = &spec.section;
    let mut dims = vec![
        ("section.width", s.width),
        ("section.depth", s.depth),
        ("section.height", height),
    ];
    if !spec.full_section.is_empty() {
        dims.push(("the full section's width", THESIS_SECTION[0]));
        dims.push(("the full section's depth", THESIS_SECTION[1]));
    }
    dims
}

/// Resolves the fluid cell edge: `section.cell_size` or else the base case's cell width;
/// it must be > 0 m and, when the height is known, divide every length of `dims` that is
/// > 0 (the misfits are named in the error).
fn resolve_cell_size(
    s: &Section,
    base: Option<&Case>,
    height: f64,
    dims: &[(&str, f64)],
    bad: &mut impl FnMut(&str, String, String),
) -> f64 {
    let cell_size = s
        .cell_size
        .or(base.map(|b| b.column.width / b.column.cells[0] as f64))
        .unwrap_or(f64::NAN);
    if !positive(cell_size) {
        bad("section.cell_size", cell_size.to_string(), "> 0 m".into());
    } else if positive(height) {
        let misfit: Vec<String> = dims
            .iter()
            .filter(|(_, d)| positive(*d) && whole(d / cell_size).is_none())
            .map(|(what, d)| format!("{what} {d} m"))
            .collect();
        if !misfit.is_empty() {
            bad(
                "section.cell_size",
                cell_size.to_string(),
                format!(
                    "a cell edge in m dividing every length of the column (it does not divide: {})",
                    misfit.join(", ")
                ),
            );
        }
    }
    cell_size
}

/// Resolves the fluid cells per voidage cell: `section.cell_ratio` or else the base case's
/// (1 without either); with a cell edge > 0 it must be ≥ 1 and divide the cell count along
/// every length of `dims` that the edge divides.
fn resolve_cell_ratio(
    s: &Section,
    base: Option<&Case>,
    cell_size: f64,
    dims: &[(&str, f64)],
    bad: &mut impl FnMut(&str, String, String),
) -> usize {
    let cell_ratio = s
        .cell_ratio
        .or(base.map(|b| b.column.cell_ratio))
        .unwrap_or(1);
    if positive(cell_size) {
        let counts: Vec<usize> = dims
            .iter()
            .filter_map(|(_, d)| whole(d / cell_size))
            .collect();
        if cell_ratio == 0 || counts.iter().any(|n| n % cell_ratio != 0) {
            bad(
                "section.cell_ratio",
                cell_ratio.to_string(),
                format!("≥ 1 and dividing every cell count ({counts:?})"),
            );
        }
    }
    cell_ratio
}

/// Checks the section's beads: `section.beads_per_area` > 0 (finite), `section.max_fill`
/// in (0, 1], `section.particles` (if given) at least 1.
fn check_section_beads(s: &Section, bad: &mut impl FnMut(&str, String, String)) {
    if !positive(s.beads_per_area) {
        bad(
            "section.beads_per_area",
            s.beads_per_area.to_string(),
            "> 0 beads per m²".into(),
        );
    }
    if !(s.max_fill > 0.0 && s.max_fill <= 1.0) {
        bad(
            "section.max_fill",
            s.max_fill.to_string(),
            "a share of the column's height in (0, 1]".into(),
        );
    }
    if s.particles == Some(0) {
        bad(
            "section.particles",
            "0".into(),
            "at least 1 bead (or leave it out to use beads_per_area)".into(),
        );
    }
}

/// Checks `probe_window` (if given, and the column's height is known): 0 ≤ its bottom < its
/// top ≤ the column's height.
fn check_probe_window(
    probe_window: Option<[f64; 2]>,
    height: f64,
    bad: &mut impl FnMut(&str, String, String),
) {
    if let (Some([lo, hi]), true) = (probe_window, positive(height))
        && !(lo.is_finite() && lo >= 0.0 && hi > lo && hi <= height)
    {
        bad(
            "probe_window",
            format!("[{lo}, {hi}]"),
            format!("0 ≤ probe_window[0] < probe_window[1] ≤ the column's height ({height} m)"),
        );
    }
}

/// Checks `[settle]`: `fill_height` (if given) > 0 m and at most the column's height,
/// `max_time` > 0 s, `tolerance` > 0, each finite.
fn check_settle(settle: &Settle, height: f64, bad: &mut impl FnMut(&str, String, String)) {
    if let Some(f) = settle.fill_height
        && !(positive(f) && f <= height)
    {
        bad(
            "settle.fill_height",
            f.to_string(),
            format!("> 0 m and at most the column's height ({height} m)"),
        );
    }
    if !positive(settle.max_time) {
        bad(
            "settle.max_time",
            settle.max_time.to_string(),
            "> 0 s".into(),
        );
    }
    if !positive(settle.tolerance) {
        bad(
            "settle.tolerance",
            settle.tolerance.to_string(),
            "> 0 (a kinetic energy per bead in m g' d_p)".into(),
        );
    }
}

/// Checks `[seeds]`: each of `seeds.conditions` among the planned `conditions`; each of
/// `seeds.extra` other than the base case's seed and the extra seeds before it.
fn check_seeds(
    seeds: &Seeds,
    conditions: &[Condition],
    base: Option<&Case>,
    bad: &mut impl FnMut(&str, String, String),
) {
    for (k, label) in seeds.conditions.iter().enumerate() {
        if !conditions.iter().any(|c| &c.case == label) {
            bad(
                &format!("seeds.conditions[{k}]"),
                format!("\"{label}\""),
                "one of the planned conditions (`conditions`)".into(),
            );
        }
    }
    let base_seed = base.map(|b| b.method.seed);
    for (k, seed) in seeds.extra.iter().enumerate() {
        if Some(*seed) == base_seed || seeds.extra[..k].contains(seed) {
            bad(
                &format!("seeds.extra[{k}]"),
                seed.to_string(),
                format!(
                    "a seed other than the base case's ({}) and the other extra seeds",
                    base_seed.unwrap_or_default()
                ),
            );
        }
    }
}

/// Checks the `[[full_section]]` runs: each one's condition a label of Table 5.1, and no
/// run twice (the same condition, correction and drag exchange, an absent `drag` being the
/// base case's `drag0`).
fn check_full_sections(
    full_section: &[FullRun],
    table: &[Condition],
    drag0: Option<DragExchange>,
    bad: &mut impl FnMut(&str, String, String),
) {
    for (k, run) in full_section.iter().enumerate() {
        if !known(table, &run.condition) {
            bad(
                &format!("full_section[{k}].condition"),
                format!("\"{}\"", run.condition),
                labels(table),
            );
        }
        let same = |o: &FullRun| {
            o.condition == run.condition
                && o.correction == run.correction
                && o.drag.or(drag0) == run.drag.or(drag0)
        };
        if let Some(first) = full_section[..k].iter().position(same) {
            bad(
                &format!("full_section[{k}]"),
                format!(
                    "{{ condition = \"{}\", correction = {}{} }}",
                    run.condition,
                    run.correction,
                    run.drag
                        .map_or(String::new(), |d| format!(", drag = \"{}\"", d.word()))
                ),
                format!("a run listed once (this is full_section[{first}] again)"),
            );
        }
    }
}
