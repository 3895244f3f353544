//! A sweep's report (`magbed sweep report DIR`): per run, the window means of its time
//! series with their standard errors, beside the steady-bed model and Table 5.1's measured
//! voidage; the share of conditions within 10 % with the correction and the largest
//! over-expansion without it; the parity and height-error plots (Figs. 5.15–5.17).
//!
//! **The window** is the last `window` simulated seconds the run reached: the plan starts
//! each case's radial map (`output.radial_start`, App. E) where its averaging window
//! starts, so the window's length is the case's `end_time − radial_start`. A run that has
//! not completed is reported over the same length up to where it got, marked `partial`.
//!
//! **The standard error** of a window mean is found by block averaging (Flyvbjerg and
//! Petersen 1989): the window's rows are cut into blocks of 1, 2, 4, … rows, as long as at
//! least [`MIN_BLOCKS`] blocks remain, and the standard error of the mean of the block means
//! is taken at each block length; the largest is reported (it grows with the block length
//! until the blocks are longer than the series' correlation time, then levels off: the
//! largest is the conservative reading of that plateau).
//!
//! **The height drift** is the mean bed height over the window's second half minus that over
//! its first half, over the window's mean height.
//!
//! **The height ratio** `(1 − ε_meas)/(1 − ε_sim)` is the simulated bed's height over the
//! experiment's for the same beads per unit area (ε_sim the voidage from the 95 % height):
//! above 1 the simulated bed is higher. Its error `ratio − 1` is what "within 10 %" and
//! "over-expands by as much as 70 %" read.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use plotters::prelude::*;

use super::SweepError;
use super::job::{State, status};
use super::spec::DragExchange;
use crate::bed::steady::{BedProperties, Correction, solve};
use crate::case::Case;
use crate::fluid_forces::drag::DragCorrection;
use crate::plot::{DrawError, canvas, chart, fail, legend};
use crate::properties::{Fluid, Particle};

/// The fewest blocks a block length may leave for its standard error to be taken.
pub const MIN_BLOCKS: usize = 8;

/// The height error within which a condition counts as agreeing (the thesis's "below 10 %").
pub const AGREEMENT: f64 = 0.10;

/// A window mean and its standard error.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Mean {
    /// The mean.
    pub mean: f64,
    /// The standard error of the mean by block averaging (module doc); `None` with fewer
    /// than [`MIN_BLOCKS`] rows.
    pub se: Option<f64>,
    /// Rows averaged.
    pub n: usize,
}

/// The mean of `values` with its block-averaged standard error (module doc); `None` for no
/// values.
pub fn window_mean(values: &[f64]) -> Option<Mean> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let mut se: Option<f64> = None;
    let mut block = 1;
    while n / block >= MIN_BLOCKS {
        let m = n / block;
        // The last m whole blocks (the window's start gives up the remainder).
        let tail = &values[n - m * block..];
        let means: Vec<f64> = tail
            .chunks(block)
            .map(|c| c.iter().sum::<f64>() / block as f64)
            .collect();
        let mu = means.iter().sum::<f64>() / m as f64;
        let var = means.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (m - 1) as f64;
        let this = (var / m as f64).sqrt();
        se = Some(se.map_or(this, |s: f64| s.max(this)));
        block *= 2;
    }
    Some(Mean {
        mean,
        se,
        n: values.len(),
    })
}

/// One run of the report.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Row {
    /// The job's folder name.
    pub job: String,
    /// Table 5.1's label.
    pub case: String,
    /// `reduced` or `full` (from the job's name).
    pub section: String,
    /// `method.drag_correction`.
    pub correction: bool,
    /// `method.seed`.
    pub seed: u64,
    /// How the drag is exchanged (`method.implicit_drag`, `method.implicit_drag_particles`).
    pub drag: DragExchange,
    /// Nominal flow rate, LPM.
    pub flow_lpm: u32,
    /// Superficial velocity, m/s.
    pub u0: f64,
    /// Applied field, T.
    pub b0: f64,
    /// Table 5.1's chain strength Б.
    pub chain_strength: f64,
    /// The run's state (`completed`, `interrupted`, …).
    pub status: String,
    /// Whether the run has not reached its end time (reported from what it reached).
    pub partial: bool,
    /// Simulated time reached, s.
    pub simulated_s: f64,
    /// The window averaged, s (from, to).
    pub window: [f64; 2],
    /// Table 5.1's measured voidage.
    pub voidage_measured: f64,
    /// The steady-bed model's voidage for the run's condition and correction.
    pub voidage_model: Option<f64>,
    /// ε from the 95 % height.
    pub voidage_height: Option<Mean>,
    /// ε of the interior (absent where the series has no such column or the bed none).
    pub voidage_interior: Option<Mean>,
    /// ε from the virtual probe (absent where the bed does not cover the probe's window).
    pub voidage_probe: Option<Mean>,
    /// The share of the bed's weight the fluid carries.
    pub weight_carried: Option<Mean>,
    /// The bed height, m.
    pub bed_height: Option<Mean>,
    /// The height drift across the window (module doc).
    pub height_drift: Option<f64>,
    /// `(1 − ε_meas)/(1 − ε_height)`.
    pub height_ratio: Option<f64>,
    /// Its standard error (from ε_height's).
    pub height_ratio_se: Option<f64>,
    /// The steady-bed model's `(1 − ε_meas)/(1 − ε_model)`.
    pub height_ratio_model: Option<f64>,
    /// `(1 − ε_meas)/(1 − ε_interior)`: the height the bed would have at its interior's
    /// voidage, away from the floor and the free surface (the 95 % height also counts the
    /// denser floor and the spread of the surface).
    pub height_ratio_interior: Option<f64>,
}

/// The report: its rows and its summary figures.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Report {
    /// One per job with a time series, in `jobs.txt`'s order.
    pub rows: Vec<Row>,
    /// Jobs without a time series yet (not started), by name.
    pub missing: Vec<String>,
}

/// The steady-bed model's properties for a case's beads and liquid.
fn properties(case: &Case) -> BedProperties {
    let p = &case.particles;
    BedProperties {
        particle: Particle {
            d_p: 2.0 * p.radius,
            rho_p: p.density,
            chi_p: p.susceptibility,
        },
        fluid: Fluid {
            rho_f: case.fluid.density,
            mu_f: case.fluid.viscosity,
        },
        g: crate::Vec3::from(case.gravity.g).norm(),
        ..BedProperties::thesis()
    }
}

/// The columns of a time series read for the report.
struct Series {
    time: Vec<f64>,
    height: Vec<f64>,
    eps_height: Vec<f64>,
    eps_probe: Vec<Option<f64>>,
    eps_interior: Option<Vec<Option<f64>>>,
    carried: Vec<f64>,
}

fn read_series(path: &Path) -> Result<Series, SweepError> {
    let data = |reason: String| SweepError::Data {
        path: path.to_path_buf(),
        reason,
    };
    let mut reader = csv::Reader::from_path(path).map_err(|e| data(e.to_string()))?;
    let headers = reader.headers().map_err(|e| data(e.to_string()))?.clone();
    let col = |name: &str| headers.iter().position(|h| h == name);
    let need = |name: &str| col(name).ok_or_else(|| data(format!("no column {name}")));
    let (t, h, e, p, w) = (
        need("time_s")?,
        need("bed_height_m")?,
        need("voidage_from_height")?,
        need("probe_voidage")?,
        need("weight_carried")?,
    );
    let interior = col("voidage_interior");
    let mut s = Series {
        time: Vec::new(),
        height: Vec::new(),
        eps_height: Vec::new(),
        eps_probe: Vec::new(),
        eps_interior: interior.map(|_| Vec::new()),
        carried: Vec::new(),
    };
    for (n, record) in reader.records().enumerate() {
        let record = record.map_err(|e| data(format!("row {}: {e}", n + 2)))?;
        let number = |k: usize| -> Result<f64, SweepError> {
            let field = record.get(k).unwrap_or("");
            field
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    data(format!(
                        "row {}, column {}: '{field}' is not a finite number",
                        n + 2,
                        &headers[k]
                    ))
                })
        };
        let optional = |k: usize| -> Result<Option<f64>, SweepError> {
            match record.get(k).unwrap_or("") {
                "" => Ok(None),
                _ => number(k).map(Some),
            }
        };
        s.time.push(number(t)?);
        s.height.push(number(h)?);
        s.eps_height.push(number(e)?);
        s.eps_probe.push(optional(p)?);
        s.carried.push(number(w)?);
        if let (Some(k), Some(v)) = (interior, s.eps_interior.as_mut()) {
            v.push(optional(k)?);
        }
    }
    Ok(s)
}

/// The report's row of one job folder; `None` for a job without a time series.
pub fn row(folder: &Path) -> Result<Option<Row>, SweepError> {
    let st = status(folder)?;
    let series_path = folder.join("timeseries.csv");
    if !series_path.is_file() {
        return Ok(None);
    }
    let case = super::job::case_of(folder)?;
    let s = read_series(&series_path)?;
    let Some(&last) = s.time.last() else {
        return Ok(None);
    };
    let label_flow = crate::bed::experiment::table_5_1();
    let u0 = case.column.u_inlet;
    let b0 = if case.magnetic_field.enabled {
        crate::Vec3::from(case.magnetic_field.b0).norm()
    } else {
        0.0
    };
    let condition = label_flow
        .iter()
        .find(|c| (c.u0 - u0).abs() < 1e-12 && (c.b0 - b0).abs() < 1e-12)
        .ok_or_else(|| SweepError::Data {
            path: folder.join("case.toml"),
            reason: format!("u0 = {u0} m/s, B0 = {b0} T is no condition of Table 5.1"),
        })?;
    let window_len = case.control.end_time - case.output.radial_start;
    let from = last - window_len;
    let idx: Vec<usize> = (0..s.time.len())
        .filter(|&k| s.time[k] > from + 1e-9)
        .collect();
    let pick = |v: &[f64]| idx.iter().map(|&k| v[k]).collect::<Vec<f64>>();
    let heights = pick(&s.height);
    let bed_height = window_mean(&heights);
    let voidage_height = window_mean(&pick(&s.eps_height));
    let weight_carried = window_mean(&pick(&s.carried));
    let probe_top = case.output.probe_window[1];
    let probe_values: Vec<f64> = idx.iter().filter_map(|&k| s.eps_probe[k]).collect();
    let voidage_probe = match bed_height {
        Some(h) if h.mean >= probe_top => window_mean(&probe_values),
        _ => None,
    };
    let voidage_interior = s.eps_interior.as_ref().and_then(|v| {
        let values: Vec<f64> = idx.iter().filter_map(|&k| v[k]).collect();
        window_mean(&values)
    });
    let height_drift = (heights.len() >= 2).then(|| {
        let half = heights.len() / 2;
        let first = heights[..half].iter().sum::<f64>() / half as f64;
        let second = heights[half..].iter().sum::<f64>() / (heights.len() - half) as f64;
        (second - first) / bed_height.map_or(1.0, |h| h.mean)
    });
    let correction = if case.method.drag_correction {
        Correction::Chaining(DragCorrection::THESIS)
    } else {
        Correction::None
    };
    let voidage_model = solve(&properties(&case), u0, b0, correction)
        .ok()
        .map(|b| b.voidage);
    let measured = condition.voidage;
    let ratio = |eps: f64| (1.0 - measured) / (1.0 - eps);
    let name = st.name.clone();
    Ok(Some(Row {
        section: name.split('_').next().unwrap_or("").to_string(),
        job: name,
        case: condition.case.clone(),
        correction: case.method.drag_correction,
        seed: case.method.seed,
        drag: DragExchange::of(&case),
        flow_lpm: condition.flow_lpm,
        u0,
        b0,
        chain_strength: condition.chain_strength,
        status: st.state.word().to_string(),
        partial: st.state != State::Completed,
        simulated_s: last,
        window: [idx.first().map_or(last, |&k| s.time[k]), last],
        voidage_measured: measured,
        voidage_model,
        height_ratio: voidage_height.map(|e| ratio(e.mean)),
        height_ratio_se: voidage_height
            .and_then(|e| e.se.map(|se| ratio(e.mean) * se / (1.0 - e.mean))),
        height_ratio_model: voidage_model.map(ratio),
        height_ratio_interior: voidage_interior.map(|e| ratio(e.mean)),
        voidage_height,
        voidage_interior,
        voidage_probe,
        weight_carried,
        bed_height,
        height_drift,
    }))
}

/// The report of a sweep's folder: a row per job with a time series.
pub fn report(dir: &Path) -> Result<Report, SweepError> {
    let mut rows = Vec::new();
    let mut missing = Vec::new();
    for folder in super::job::job_folders(dir)? {
        match row(&folder)? {
            Some(r) => rows.push(r),
            None => missing.push(
                folder
                    .file_name()
                    .map(|n| n.to_string_lossy().to_string())
                    .unwrap_or_default(),
            ),
        }
    }
    Ok(Report { rows, missing })
}

/// The summary figures of the report's rows of one section with the base seed (the first
/// seed of each condition): with the correction, how many are within [`AGREEMENT`] of the
/// measured height; without it, the largest over-expansion and where.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Headline {
    /// The section read.
    pub section: String,
    /// Runs with the correction that have a height ratio.
    pub corrected: usize,
    /// Of those, within 10 % of the measured height.
    pub corrected_within: usize,
    /// Runs without the correction that have a height ratio.
    pub uncorrected: usize,
    /// The largest `height_ratio − 1` without the correction, and its condition.
    pub largest_over_expansion: Option<(f64, String)>,
    /// The same two figures for the steady-bed model at the same conditions.
    pub model_corrected_within: usize,
    /// The model's largest over-expansion without the correction.
    pub model_largest_over_expansion: Option<(f64, String)>,
    /// The same two figures from the interior's voidage
    /// ([`Row::height_ratio_interior`]).
    pub interior_corrected_within: usize,
    /// The largest over-expansion from the interior's voidage.
    pub interior_largest_over_expansion: Option<(f64, String)>,
    /// Runs with the correction whose bed holds still (`|height_drift| ≤`
    /// [`STEADY_DRIFT`]) and that have an interior height ratio.
    pub steady_corrected: usize,
    /// Of those, within 10 % of the measured height from the interior's voidage.
    pub steady_interior_corrected_within: usize,
}

/// The largest `|height_drift|` of a run that counts as holding still: VALIDATION's "long
/// enough that its bed height drifts ≤ 1 % across the averaging window".
pub const STEADY_DRIFT: f64 = 0.01;

/// The [`Headline`] of the rows of `section` (the first run of each condition and
/// correction only, of the reduced section by the campaign's drag exchange, `by_campaign`;
/// runs that have not reached their end time left out).
pub fn headline(rows: &[Row], section: &str) -> Headline {
    let mut seen: Vec<(String, bool)> = Vec::new();
    let chosen: Vec<&Row> = rows
        .iter()
        .filter(|r| r.section == section && !r.partial && by_campaign(rows, r))
        .filter(|r| {
            let key = (r.case.clone(), r.correction);
            let first = !seen.contains(&key);
            seen.push(key);
            first
        })
        .collect();
    let within =
        |r: &&Row, f: fn(&Row) -> Option<f64>| f(r).is_some_and(|h| (h - 1.0).abs() <= AGREEMENT);
    let largest = |f: fn(&Row) -> Option<f64>| {
        chosen
            .iter()
            .filter(|r| !r.correction)
            .filter_map(|r| f(r).map(|h| (h - 1.0, r.case.clone())))
            .max_by(|a, b| a.0.total_cmp(&b.0))
    };
    Headline {
        section: section.to_string(),
        corrected: chosen
            .iter()
            .filter(|r| r.correction && r.height_ratio.is_some())
            .count(),
        corrected_within: chosen
            .iter()
            .filter(|r| r.correction && within(r, |r| r.height_ratio))
            .count(),
        uncorrected: chosen
            .iter()
            .filter(|r| !r.correction && r.height_ratio.is_some())
            .count(),
        largest_over_expansion: largest(|r| r.height_ratio),
        model_corrected_within: chosen
            .iter()
            .filter(|r| r.correction && within(r, |r| r.height_ratio_model))
            .count(),
        model_largest_over_expansion: largest(|r| r.height_ratio_model),
        interior_corrected_within: chosen
            .iter()
            .filter(|r| r.correction && within(r, |r| r.height_ratio_interior))
            .count(),
        interior_largest_over_expansion: largest(|r| r.height_ratio_interior),
        steady_corrected: chosen
            .iter()
            .filter(|r| r.correction && steady(r) && r.height_ratio_interior.is_some())
            .count(),
        steady_interior_corrected_within: chosen
            .iter()
            .filter(|r| r.correction && steady(r) && within(r, |r| r.height_ratio_interior))
            .count(),
    }
}

/// The trend with Б per flow rate as a Markdown table: a row per flow rate, a column per
/// current (Б grows with it), each cell the interior's height ratio with the correction and
/// without it (`on / off`; the first run of each condition, of the reduced section by the
/// campaign's drag exchange, runs that have not reached their end time left out; `*` marks
/// a run whose bed still drifts by more than [`STEADY_DRIFT`]).
pub fn trend_table(rows: &[Row], section: &str) -> String {
    let chosen: Vec<&Row> = rows
        .iter()
        .filter(|r| r.section == section && !r.partial && by_campaign(rows, r))
        .collect();
    let table = crate::bed::experiment::table_5_1();
    let current_of = |case: &str| table.iter().find(|c| c.case == case).map(|c| c.current_a);
    let mut flows: Vec<u32> = chosen.iter().map(|r| r.flow_lpm).collect();
    flows.sort_unstable();
    flows.dedup();
    let mut currents: Vec<u32> = chosen.iter().filter_map(|r| current_of(&r.case)).collect();
    currents.sort_unstable();
    currents.dedup();
    if flows.is_empty() {
        return String::new();
    }
    let cell = |flow: u32, amps: u32, correction: bool| {
        chosen
            .iter()
            .find(|r| {
                r.flow_lpm == flow
                    && current_of(&r.case) == Some(amps)
                    && r.correction == correction
            })
            .and_then(|r| {
                r.height_ratio_interior
                    .map(|h| format!("{h:.2}{}", if steady(r) { "" } else { "*" }))
            })
    };
    let mut md = String::from(
        "Bed height over the experiment's from the interior's voidage, with the correction / without it (`*`: still drifting by more than 1 %):\n\n| flow |",
    );
    for a in &currents {
        let _ = write!(md, " {a} A |");
    }
    md.push_str("\n|---|");
    md.push_str(&"---|".repeat(currents.len()));
    md.push('\n');
    for f in &flows {
        let _ = write!(md, "| {f} LPM |");
        for &a in &currents {
            let on = cell(*f, a, true).unwrap_or_else(|| "–".into());
            let text = match cell(*f, a, false) {
                Some(off) => format!("{on} / {off}"),
                None => on,
            };
            let _ = write!(md, " {text} |");
        }
        md.push('\n');
    }
    md.push('\n');
    md
}

/// What the reduced section moves, as a Markdown table: each completed run of another
/// section (the thesis's full one) beside the reduced section's run of the same condition,
/// correction, seed and drag exchange, with the difference of the interior's voidage and,
/// where the reduced section ran the condition with more seeds, the standard deviation over
/// those seeds (what a difference between runs is to be read against; the seeds of the
/// exchange that has the most of them, named when it is not the run's). Empty without such
/// a run.
pub fn section_table(rows: &[Row]) -> String {
    let others: Vec<&Row> = rows
        .iter()
        .filter(|r| r.section != "reduced" && !r.partial)
        .collect();
    if others.is_empty() {
        return String::new();
    }
    let mean = |m: &Option<Mean>| m.map(|m| m.mean);
    let mut md = String::from(
        "The interior's ε of each run on the other section beside the reduced section's run of the same condition, correction, seed and drag exchange (± block standard errors); the seeds' sd: the standard deviation of the interior's ε over the reduced section's seeds of that condition and correction (`–` with one seed; by the exchange named where it is not the run's):\n\n| section | condition | correction | drag exchange | ε interior | reduced | difference | seeds' sd | ε height | reduced | carried | reduced | drift |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in others {
        let reduced: Vec<&Row> = rows
            .iter()
            .filter(|o| {
                o.section == "reduced"
                    && !o.partial
                    && o.case == r.case
                    && o.correction == r.correction
            })
            .collect();
        let same = reduced
            .iter()
            .find(|o| o.seed == r.seed && o.drag == r.drag);
        // The seeds of the exchange with the most of them (the run's own on a tie).
        let of = |d: DragExchange| reduced.iter().filter(|o| o.drag == d).count();
        let seeds_drag = reduced
            .iter()
            .map(|o| o.drag)
            .fold(r.drag, |best, d| if of(d) > of(best) { d } else { best });
        let seeds: Vec<f64> = reduced
            .iter()
            .filter(|o| o.drag == seeds_drag)
            .filter_map(|o| mean(&o.voidage_interior))
            .collect();
        let sd = sample_sd(&seeds).map_or("–".into(), |sd| {
            if seeds_drag == r.drag {
                format!("{sd:.4}")
            } else {
                format!("{sd:.4} ({})", seeds_drag.word())
            }
        });
        let difference = match (
            mean(&r.voidage_interior),
            same.and_then(|o| mean(&o.voidage_interior)),
        ) {
            (Some(a), Some(b)) => format!("{:+.4}", a - b),
            _ => "–".into(),
        };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {difference} | {sd} | {} | {} | {} | {} | {} |",
            r.section,
            r.case,
            r.correction,
            r.drag.word(),
            f4(&r.voidage_interior),
            same.map_or("–".into(), |o| f4(&o.voidage_interior)),
            f4(&r.voidage_height),
            same.map_or("–".into(), |o| f4(&o.voidage_height)),
            f4(&r.weight_carried),
            same.map_or("–".into(), |o| f4(&o.weight_carried)),
            r.height_drift.map_or("–".into(), pct),
        );
    }
    md.push('\n');
    md
}

/// Whether row `r` of `rows` counts in the headline, the trend and the plots: every run of
/// another section; of the reduced section those by the drag exchange of its first run (in
/// `jobs.txt`'s order: the campaign's, the base case's). A reduced run by another exchange
/// is the counterpart of a full-section run by it, in the section table only.
fn by_campaign(rows: &[Row], r: &Row) -> bool {
    r.section != "reduced"
        || rows
            .iter()
            .find(|o| o.section == "reduced")
            .is_none_or(|o| o.drag == r.drag)
}

/// The sample standard deviation of `values` (n − 1 in the denominator); `None` for fewer
/// than two.
fn sample_sd(values: &[f64]) -> Option<f64> {
    if values.len() < 2 {
        return None;
    }
    let mu = values.iter().sum::<f64>() / values.len() as f64;
    let var = values.iter().map(|x| (x - mu).powi(2)).sum::<f64>() / (values.len() - 1) as f64;
    Some(var.sqrt())
}

/// Whether a run's bed holds still across its window ([`STEADY_DRIFT`]).
fn steady(r: &Row) -> bool {
    r.height_drift.is_some_and(|d| d.abs() <= STEADY_DRIFT)
}

fn opt(v: Option<f64>) -> String {
    v.map_or(String::new(), |x| format!("{x}"))
}

/// The report's CSV: one row per run, units in the headers.
pub fn csv_text(report: &Report) -> Result<String, SweepError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = [
        "job",
        "case",
        "section",
        "correction",
        "seed",
        "flow_lpm",
        "u0_m_per_s",
        "b0_t",
        "chain_strength",
        "status",
        "partial",
        "simulated_s",
        "window_from_s",
        "window_to_s",
        "voidage_measured",
        "voidage_model",
        "voidage_height",
        "voidage_height_se",
        "voidage_interior",
        "voidage_interior_se",
        "voidage_probe",
        "voidage_probe_se",
        "weight_carried",
        "weight_carried_se",
        "bed_height_m",
        "bed_height_se_m",
        "height_drift",
        "height_ratio",
        "height_ratio_se",
        "height_ratio_model",
        "height_ratio_interior",
        "drag_exchange",
    ];
    let err = |e: csv::Error| SweepError::Data {
        path: PathBuf::from("report.csv"),
        reason: e.to_string(),
    };
    w.write_record(header).map_err(err)?;
    for r in &report.rows {
        let m = |x: &Option<Mean>| opt(x.map(|m| m.mean));
        let se = |x: &Option<Mean>| opt(x.and_then(|m| m.se));
        w.write_record([
            r.job.clone(),
            r.case.clone(),
            r.section.clone(),
            r.correction.to_string(),
            r.seed.to_string(),
            r.flow_lpm.to_string(),
            r.u0.to_string(),
            r.b0.to_string(),
            r.chain_strength.to_string(),
            r.status.clone(),
            r.partial.to_string(),
            r.simulated_s.to_string(),
            r.window[0].to_string(),
            r.window[1].to_string(),
            r.voidage_measured.to_string(),
            opt(r.voidage_model),
            m(&r.voidage_height),
            se(&r.voidage_height),
            m(&r.voidage_interior),
            se(&r.voidage_interior),
            m(&r.voidage_probe),
            se(&r.voidage_probe),
            m(&r.weight_carried),
            se(&r.weight_carried),
            m(&r.bed_height),
            se(&r.bed_height),
            opt(r.height_drift),
            opt(r.height_ratio),
            opt(r.height_ratio_se),
            opt(r.height_ratio_model),
            opt(r.height_ratio_interior),
            r.drag.word().to_string(),
        ])
        .map_err(err)?;
    }
    let bytes = w.into_inner().map_err(|e| SweepError::Data {
        path: PathBuf::from("report.csv"),
        reason: e.to_string(),
    })?;
    String::from_utf8(bytes).map_err(|e| SweepError::Data {
        path: PathBuf::from("report.csv"),
        reason: e.to_string(),
    })
}

fn pct(v: f64) -> String {
    format!("{:+.1} %", 100.0 * v)
}

fn f4(m: &Option<Mean>) -> String {
    match m {
        Some(Mean {
            mean, se: Some(se), ..
        }) => format!("{mean:.4} ± {se:.4}"),
        Some(Mean { mean, se: None, .. }) => format!("{mean:.4}"),
        None => "–".into(),
    }
}

/// The report as Markdown: the summary figures, the seeds' spread against the block
/// standard errors, and the table.
pub fn markdown(report: &Report) -> String {
    let mut md = String::from("# Sweep report\n\n");
    let _ = writeln!(
        md,
        "Window means over each run's last window; ± the standard error of the mean by block averaging (the largest over block lengths of 1, 2, 4, … rows leaving at least {MIN_BLOCKS} blocks). Height ratio `(1 − ε_meas)/(1 − ε_height)`: the simulated bed's height over the experiment's (above 1: higher); the interior's, `(1 − ε_meas)/(1 − ε_interior)`, the same at the voidage of the bed away from its floor and surface (the 95 % height also counts the denser floor and the spread of the surface). Drift: the window's second half's mean height minus its first half's, over the mean. A run marked *partial* has not reached its end time.\n"
    );
    let mut sections: Vec<String> = report.rows.iter().map(|r| r.section.clone()).collect();
    // The reduced section (the campaign) first.
    sections.sort_by(|a, b| b.cmp(a));
    sections.dedup();
    for section in &sections {
        let h = headline(&report.rows, section);
        let _ = writeln!(md, "## {section} section\n");
        let _ = writeln!(
            md,
            "- with the correction: {} of {} completed conditions within {:.0} % of the measured bed height from the interior's voidage (the headline: the experiment's ε is the bed interior's, read by the pressure probe); {} of the {} that hold still (|drift| ≤ {:.0} %); from the 95 % height {}; the steady-bed model: {} of them;",
            h.interior_corrected_within,
            h.corrected,
            100.0 * AGREEMENT,
            h.steady_interior_corrected_within,
            h.steady_corrected,
            100.0 * STEADY_DRIFT,
            h.corrected_within,
            h.model_corrected_within
        );
        match (&h.largest_over_expansion, &h.model_largest_over_expansion) {
            (Some((v, c)), model) => {
                let lead = match &h.interior_largest_over_expansion {
                    Some((i, ic)) => format!(
                        "from the interior's voidage {} at {ic} (from the 95 % height {} at {c})",
                        pct(*i),
                        pct(*v)
                    ),
                    None => format!("from the 95 % height {} at {c}", pct(*v)),
                };
                let _ = writeln!(
                    md,
                    "- without it ({} runs with a field): the largest over-expansion {lead}{}.\n",
                    h.uncorrected,
                    model.as_ref().map_or(String::new(), |(m, mc)| format!(
                        " (the steady-bed model: {} at {mc})",
                        pct(*m)
                    ))
                );
            }
            (None, _) => {
                let _ = writeln!(md, "- without it: no run.\n");
            }
        }
        md.push_str(&trend_table(&report.rows, section));
    }
    let sections_compared = section_table(&report.rows);
    if !sections_compared.is_empty() {
        let _ = writeln!(md, "## What the reduced section moves\n");
        md.push_str(&sections_compared);
    }
    // The seeds: the spread of a condition's window means over its seeds against their
    // block standard errors. The rows of each section, condition, correction and exchange,
    // in the order of their first row; those with more than one seed are the table's.
    let mut groups: Vec<(_, Vec<&Row>)> = Vec::new();
    for r in &report.rows {
        let key = (r.section.as_str(), r.case.as_str(), r.correction, r.drag);
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, these)) => these.push(r),
            None => groups.push((key, vec![r])),
        }
    }
    groups.retain(|(_, these)| these.len() > 1);
    if !groups.is_empty() {
        let _ = writeln!(
            md,
            "## Seeds\n\nThe standard deviation of the interior's ε over a condition's seeds, against the mean of their block standard errors (the two should be alike if the block errors are right).\n\n| section | condition | correction | seeds | ε_interior per seed | sd over seeds | mean block SE |\n|---|---|---|---|---|---|---|"
        );
        for ((section, case, corr, _), these) in &groups {
            let means: Vec<f64> = these
                .iter()
                .filter_map(|r| r.voidage_interior.map(|m| m.mean))
                .collect();
            let ses: Vec<f64> = these
                .iter()
                .filter_map(|r| r.voidage_interior.and_then(|m| m.se))
                .collect();
            let sd = sample_sd(&means).unwrap_or(f64::NAN);
            let _ = writeln!(
                md,
                "| {section} | {case} | {corr} | {} | {} | {sd:.4} | {:.4} |",
                these.len(),
                means
                    .iter()
                    .map(|m| format!("{m:.4}"))
                    .collect::<Vec<_>>()
                    .join(", "),
                ses.iter().sum::<f64>() / ses.len().max(1) as f64
            );
        }
        md.push('\n');
    }
    let _ = writeln!(
        md,
        "## Runs\n\n| job | status | simulated s | ε measured | ε model | ε height | ε interior | ε probe | carried | drift | height ratio | interior's | model's |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|"
    );
    for r in &report.rows {
        let _ = writeln!(
            md,
            "| {} | {}{} | {} | {:.3} | {} | {} | {} | {} | {} | {} | {} | {} | {} |",
            r.job,
            r.status,
            if r.partial { " (partial)" } else { "" },
            r.simulated_s,
            r.voidage_measured,
            r.voidage_model.map_or("–".into(), |v| format!("{v:.4}")),
            f4(&r.voidage_height),
            f4(&r.voidage_interior),
            f4(&r.voidage_probe),
            f4(&r.weight_carried),
            r.height_drift.map_or("–".into(), pct),
            r.height_ratio.map_or("–".into(), |v| format!("{v:.3}")),
            r.height_ratio_interior
                .map_or("–".into(), |v| format!("{v:.3}")),
            r.height_ratio_model
                .map_or("–".into(), |v| format!("{v:.3}")),
        );
    }
    if !report.missing.is_empty() {
        let _ = writeln!(
            md,
            "\nNot started (no time series): {}.",
            report.missing.join(", ")
        );
    }
    md
}

/// Simulated voidage of the bed interior (the headline estimator, [`Row::voidage_interior`])
/// against measured, with and without the correction (Figs. 5.15/5.17):
/// the diagonal and the ±10 % height-error curves `ε = 1 − (1 − ε_meas)/(1 ± 0.1)`.
fn draw_parity(rows: &[Row], path: &Path) -> Result<(), DrawError> {
    let root = canvas(path, (900, 900))?;
    let all: Vec<f64> = rows
        .iter()
        .flat_map(|r| [Some(r.voidage_measured), r.voidage_interior.map(|m| m.mean)])
        .flatten()
        .collect();
    let lo = (all.iter().cloned().fold(1.0, f64::min) - 0.05).clamp(0.3, 0.9);
    let hi = (all.iter().cloned().fold(0.0, f64::max) + 0.05).clamp(lo + 0.1, 1.0);
    let mut chart = chart(
        &root,
        "CFD-DPM sweep: simulated vs measured voidage (Table 5.1)",
        lo..hi,
        lo..hi,
        (
            "measured voidage ε [-]",
            "simulated voidage ε of the bed interior [-]",
        ),
    )?;
    chart
        .draw_series(LineSeries::new([(lo, lo), (hi, hi)], BLACK.stroke_width(2)))?
        .label("simulated = measured")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK.stroke_width(2)));
    let grey = RGBColor(140, 140, 140);
    for f in [1.0 + AGREEMENT, 1.0 - AGREEMENT] {
        let curve: Vec<(f64, f64)> = (0..=100)
            .map(|k| lo + (hi - lo) * k as f64 / 100.0)
            .map(|m| (m, 1.0 - (1.0 - m) / f))
            .filter(|&(_, s)| s >= lo && s <= hi)
            .collect();
        let s = chart.draw_series(LineSeries::new(curve, grey.stroke_width(2)))?;
        if f > 1.0 {
            s.label(format!("bed height ±{:.0} %", 100.0 * AGREEMENT))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], grey.stroke_width(2))
                });
        }
    }
    let point = |r: &Row| r.voidage_interior.map(|m| (r.voidage_measured, m.mean));
    let full: Vec<&Row> = rows.iter().filter(|r| r.section != "reduced").collect();
    if !full.is_empty() {
        chart
            .draw_series(
                full.iter()
                    .filter_map(|r| point(r))
                    .map(|p| Circle::new(p, 10, BLACK.stroke_width(2))),
            )?
            .label("full section (ringed)")
            .legend(|(x, y)| Circle::new((x + 12, y), 8, BLACK.stroke_width(2)));
    }
    chart
        .draw_series(
            rows.iter()
                .filter(|r| !r.correction)
                .filter_map(point)
                .map(|p| TriangleMarker::new(p, 6, RED.filled())),
        )?
        .label("without correction (Д = 1)")
        .legend(|(x, y)| TriangleMarker::new((x + 12, y), 6, RED.filled()));
    chart
        .draw_series(
            rows.iter()
                .filter(|r| r.correction)
                .filter_map(point)
                .map(|p| Circle::new(p, 5, BLUE.filled())),
        )?
        .label("with Д = 1 − 0.56 Б^0.62 (Eq. 5.2-4)")
        .legend(|(x, y)| Circle::new((x + 12, y), 5, BLUE.filled()));
    legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present()
}

/// The rows that are the first (in `jobs.txt`'s order: the base seed) of their section,
/// condition and correction.
fn first_seed<'r>(rows: &[&'r Row]) -> Vec<&'r Row> {
    let mut seen: Vec<(&str, &str, bool)> = Vec::new();
    rows.iter()
        .filter(|r| {
            let key = (r.section.as_str(), r.case.as_str(), r.correction);
            let first = !seen.contains(&key);
            seen.push(key);
            first
        })
        .copied()
        .collect()
}

/// The bed-height error `height_ratio_interior − 1` (%, the headline estimator) against Б, one series per flow rate (Fig.
/// 5.16), of the runs with (`correction`) or without the correction, and those without a field.
fn draw_height_error(rows: &[Row], correction: bool, path: &Path) -> Result<(), DrawError> {
    let root = canvas(path, (900, 700))?;
    // A condition without a field runs once: Д = 1 with the correction or without, so it
    // belongs to both plots.
    let these: Vec<&Row> = rows
        .iter()
        .filter(|r| {
            (r.correction == correction || r.b0 == 0.0) && r.height_ratio_interior.is_some()
        })
        .collect();
    let errors: Vec<f64> = these
        .iter()
        .filter_map(|r| r.height_ratio_interior.map(|h| 100.0 * (h - 1.0)))
        .collect();
    let y_lo = errors.iter().cloned().fold(-15.0, f64::min) - 5.0;
    let top = errors.iter().cloned().fold(15.0, f64::max) + 5.0;
    // Room above the points for the legend (ten entries: about 40 % of the plot).
    let y_hi = top + 0.75 * (top - y_lo);
    let x_hi = these.iter().map(|r| r.chain_strength).fold(0.1, f64::max) * 1.1;
    let mut chart = chart(
        &root,
        &format!(
            "Bed height error {} the correction",
            if correction { "with" } else { "without" }
        ),
        -0.01..x_hi,
        y_lo..y_hi,
        (
            "chain strength Б [-]",
            "bed height error (1−ε_meas)/(1−ε_interior) − 1 [%]",
        ),
    )?;
    let grey = RGBColor(140, 140, 140);
    chart.draw_series(LineSeries::new([(-0.01, 0.0), (x_hi, 0.0)], BLACK))?;
    for v in [100.0 * AGREEMENT, -100.0 * AGREEMENT] {
        let s = chart.draw_series(LineSeries::new(
            [(-0.01, v), (x_hi, v)],
            grey.stroke_width(2),
        ))?;
        if v > 0.0 {
            s.label(format!("±{:.0} %", 100.0 * AGREEMENT))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 24, y)], grey.stroke_width(2))
                });
        }
    }
    let first = first_seed(&these);
    let point = |r: &&Row| {
        r.height_ratio_interior
            .map(|h| (r.chain_strength, 100.0 * (h - 1.0)))
    };
    let mut flows: Vec<u32> = these.iter().map(|r| r.flow_lpm).collect();
    flows.sort();
    flows.dedup();
    for (k, flow) in flows.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        let of_flow = |r: &&&Row| r.flow_lpm == *flow;
        // The reduced section's first seed joined by a line; other seeds as smaller dots;
        // the full section as rings.
        let mut line: Vec<(f64, f64)> = first
            .iter()
            .filter(of_flow)
            .filter(|r| r.section == "reduced")
            .filter_map(point)
            .collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        chart.draw_series(LineSeries::new(line.clone(), colour.stroke_width(1)))?;
        chart
            .draw_series(line.into_iter().map(|p| Circle::new(p, 5, colour.filled())))?
            .label(format!("{flow} LPM"))
            .legend(move |(x, y)| Circle::new((x + 12, y), 5, colour.filled()));
        let others = these
            .iter()
            .filter(of_flow)
            .filter(|r| r.section == "reduced" && !first.iter().any(|f| std::ptr::eq(*f, **r)))
            .filter_map(point);
        chart.draw_series(others.map(|p| Circle::new(p, 3, colour.filled())))?;
        let full = these
            .iter()
            .filter(of_flow)
            .filter(|r| r.section != "reduced")
            .filter_map(point);
        chart.draw_series(full.map(|p| Circle::new(p, 8, colour.stroke_width(2))))?;
    }
    if these.iter().any(|r| r.section != "reduced") {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("full section (rings)")
            .legend(|(x, y)| Circle::new((x + 12, y), 7, BLACK.stroke_width(2)));
    }
    if these.len() > first.len() {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label("other seeds (small dots)")
            .legend(|(x, y)| Circle::new((x + 12, y), 3, BLACK.filled()));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    root.present()
}

/// Writes `report/report.csv`, `report/report.md`, `report/parity.png`,
/// `report/height_error_corrected.png` and `report/height_error_uncorrected.png` into the
/// sweep's folder; returns their paths.
pub fn write(report: &Report, dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    let out = dir.join("report");
    std::fs::create_dir_all(&out).map_err(|e| SweepError::io(&out, "cannot create", e))?;
    let mut written = Vec::new();
    let put = |name: &str, text: &str| -> Result<PathBuf, SweepError> {
        let path = out.join(name);
        crate::output::write_atomically(&path, text.as_bytes())
            .map_err(|e| SweepError::io(&path, "cannot write", e))?;
        Ok(path)
    };
    written.push(put("report.csv", &csv_text(report)?)?);
    written.push(put("report.md", &markdown(report))?);
    // The pictures show the runs that reached their end time; of the reduced section those
    // by its first run's drag exchange (the campaign's: a run by another is a comparison of
    // methods, in the section table, not another seed).
    let done: Vec<Row> = report
        .rows
        .iter()
        .filter(|r| !r.partial && by_campaign(&report.rows, r))
        .cloned()
        .collect();
    let path = out.join("parity.png");
    draw_parity(&done, &path).map_err(fail(&path))?;
    written.push(path);
    for (correction, name) in [
        (true, "height_error_corrected.png"),
        (false, "height_error_uncorrected.png"),
    ] {
        let path = out.join(name);
        draw_height_error(&done, correction, &path).map_err(fail(&path))?;
        written.push(path);
    }
    Ok(written)
}
