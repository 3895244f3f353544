//! A run's own pictures (`magbed plot RUN_DIR`, and at the end of every `magbed run`), drawn
//! from the files in the run folder into `RUN_DIR/plots/` with the look of `magbed bed --plot`:
//!
//! - `timeseries.png`: bed height; the voidage from the bed height and from the virtual
//!   pressure probe (Eq. 5.1-2); the bed pressure drop; each against time;
//! - `probe_profile.png`: the probe's pressure and dynamic pressure against height at the
//!   last frame, the rows of the fitted slope marked (as Figs. 5.1–5.4);
//! - `radial_map.png`: App. E's radial distribution map as a polar heat map, the field axis
//!   vertical and marked, the density normalised to 1 for a random bed.
//!
//! Only the files a run writes are read, so a folder copied elsewhere plots the same.

use std::path::{Path, PathBuf};

use plotters::prelude::*;
use plotters::style::colors::colormaps::ViridisRGB;

use plotters::coord::Shift;

use crate::plot::{Chart, DrawError, FONT, PlotError, canvas, chart, fail, legend};

/// A chart as [`chart`] draws it, with room for long tick labels on the y axis.
fn wide_chart<'c, 'p>(
    root: &'c DrawingArea<BitMapBackend<'p>, Shift>,
    caption: &str,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
    descs: (&str, &str),
) -> Result<Chart<'c, 'p>, DrawError> {
    crate::plot::chart_with_labels(root, caption, x, y, descs, 110)
}

/// A CSV file of a run, by column name.
struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    fn read(path: &Path) -> Result<Table, PlotError> {
        let err = |reason: String| PlotError {
            path: path.to_path_buf(),
            reason,
        };
        let mut reader = csv::Reader::from_path(path).map_err(|e| err(e.to_string()))?;
        let header = reader
            .headers()
            .map_err(|e| err(e.to_string()))?
            .iter()
            .map(String::from)
            .collect();
        let rows = reader
            .records()
            .map(|r| r.map(|r| r.iter().map(String::from).collect()))
            .collect::<Result<Vec<Vec<String>>, _>>()
            .map_err(|e| err(e.to_string()))?;
        Ok(Table { header, rows })
    }

    /// The column `name` as numbers (`None` where empty or not a number); an error naming
    /// the file if there is no such column.
    fn column(&self, name: &str, path: &Path) -> Result<Vec<Option<f64>>, PlotError> {
        let at = self
            .header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| PlotError {
                path: path.to_path_buf(),
                reason: format!("no column {name}"),
            })?;
        Ok(self
            .rows
            .iter()
            .map(|r| r.get(at).and_then(|v| v.parse().ok()))
            .collect())
    }
}

/// The range of the finite values, widened by 5 % on each side (and to a unit span around
/// a single value).
fn span(values: impl IntoIterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.into_iter().filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        return lo - 0.5..hi + 0.5;
    }
    let pad = 0.05 * (hi - lo);
    lo - pad..hi + pad
}

fn points(x: &[Option<f64>], y: &[Option<f64>]) -> Vec<(f64, f64)> {
    x.iter()
        .zip(y)
        .filter_map(|(a, b)| Some(((*a)?, (*b)?)))
        .collect()
}

/// Draws every picture of the run folder `run` into `run/plots/` (created if missing) and
/// returns the files written. The radial map is drawn only if the run wrote one.
pub fn write_all(run: &Path) -> Result<Vec<PathBuf>, PlotError> {
    let dir = run.join("plots");
    std::fs::create_dir_all(&dir).map_err(|e| PlotError {
        path: dir.clone(),
        reason: e.to_string(),
    })?;
    let mut written = Vec::new();
    let series = run.join("timeseries.csv");
    let path = dir.join("timeseries.png");
    draw_series(&Table::read(&series)?, &series, &path)?;
    written.push(path);
    if let Some(probe) = last_probe(run) {
        let path = dir.join("probe_profile.png");
        draw_probe(&Table::read(&probe)?, &probe, &path)?;
        written.push(path);
    }
    let radial = run.join("radial_map.csv");
    if radial.is_file() {
        let path = dir.join("radial_map.png");
        draw_radial_map(&radial, &path)?;
        written.push(path);
    }
    Ok(written)
}

/// The probe profile of the last numbered frame (`probe_NNNNN.csv` with the largest NNNNN).
fn last_probe(run: &Path) -> Option<PathBuf> {
    std::fs::read_dir(run)
        .ok()?
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .and_then(|n| n.strip_prefix("probe_"))
                .and_then(|n| n.strip_suffix(".csv"))
                .is_some_and(|n| !n.is_empty() && n.chars().all(|c| c.is_ascii_digit()))
        })
        .max()
}

fn draw_series(t: &Table, csv: &Path, path: &Path) -> Result<(), PlotError> {
    let time = t.column("time_s", csv)?;
    let height = t.column("bed_height_m", csv)?;
    let from_height = t.column("voidage_from_height", csv)?;
    let probe = t.column("probe_voidage", csv)?;
    let drop = t.column("pressure_drop_pa", csv)?;
    let draw = || -> Result<(), DrawError> {
        let root = canvas(path, (1000, 1200))?;
        let panels = root.split_evenly((3, 1));
        let x = span(time.iter().flatten().copied());
        let x = 0.0_f64.min(x.start)..x.end;
        let h = points(&time, &height);
        let mut c = wide_chart(
            &panels[0],
            "Bed height (95 % of the beads below it)",
            x.clone(),
            span(h.iter().map(|p| p.1)),
            ("time t [s]", "bed height H [m]"),
        )?;
        c.draw_series(LineSeries::new(h, BLUE.stroke_width(2)))?;

        let eh = points(&time, &from_height);
        let ep = points(&time, &probe);
        let mut c = wide_chart(
            &panels[1],
            "Voidage: from the bed height and from the probe (Eq. 5.1-2)",
            x.clone(),
            span(eh.iter().chain(&ep).map(|p| p.1)),
            ("time t [s]", "voidage ε [-]"),
        )?;
        c.draw_series(LineSeries::new(eh, BLUE.stroke_width(2)))?
            .label("from the bed height, 1 − N V_p/(A H)")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLUE.stroke_width(2)));
        c.draw_series(ep.iter().map(|&p| Circle::new(p, 3, RED.filled())))?
            .label(if ep.is_empty() {
                "from the probe: none in [0, 1] (thesis form, K-3)"
            } else {
                "from the probe's dynamic-pressure slope"
            })
            .legend(|(x, y)| Circle::new((x + 12, y), 3, RED.filled()));
        legend(&mut c, SeriesLabelPosition::LowerRight)?;

        let dp = points(&time, &drop);
        let mut c = wide_chart(
            &panels[2],
            "Bed pressure drop (centre line, first cell row − top row)",
            x,
            span(dp.iter().map(|p| p.1)),
            ("time t [s]", "pressure drop Δp [Pa]"),
        )?;
        c.draw_series(LineSeries::new(dp, BLACK.stroke_width(2)))?;
        root.present()
    };
    draw().map_err(fail(path))
}

fn draw_probe(t: &Table, csv: &Path, path: &Path) -> Result<(), PlotError> {
    let y = t.column("y_m", csv)?;
    let p = t.column("pressure_pa", csv)?;
    let pd = t.column("p_dynamic_pa", csv)?;
    let window = t.column("in_window", csv)?;
    let time = t.column("time_s", csv)?.first().copied().flatten();
    let draw = || -> Result<(), DrawError> {
        let root = canvas(path, (1200, 800))?;
        let (left, right) = root.split_horizontally(600);
        let when = time.map_or(String::new(), |t| format!(" at t = {t} s"));
        let heights = span(y.iter().flatten().copied());
        let heights = 0.0_f64.min(heights.start)..heights.end;
        for (area, values, title, desc) in [
            (
                &left,
                &p,
                format!("Probe pressure{when}"),
                "pressure P [Pa]",
            ),
            (
                &right,
                &pd,
                "Dynamic pressure (Eq. 5.1-1)".to_string(),
                "dynamic pressure P_d [Pa]",
            ),
        ] {
            let profile: Vec<(f64, f64)> = points(values, &y);
            let mut c = chart(
                area,
                &title,
                span(profile.iter().map(|q| q.0)),
                heights.clone(),
                (desc, "height y [m]"),
            )?;
            c.draw_series(LineSeries::new(profile.clone(), BLUE.stroke_width(2)))?
                .label("centre line, per cell row")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLUE.stroke_width(2)));
            let fitted: Vec<(f64, f64)> = profile
                .iter()
                .zip(&window)
                .filter(|(_, w)| **w == Some(1.0))
                .map(|(q, _)| *q)
                .collect();
            c.draw_series(fitted.iter().map(|&q| Circle::new(q, 5, RED.filled())))?
                .label("rows of the fitted slope (probe window)")
                .legend(|(x, y)| Circle::new((x + 12, y), 5, RED.filled()));
            legend(&mut c, SeriesLabelPosition::UpperRight)?;
        }
        root.present()
    };
    draw().map_err(fail(path))
}

/// Draws the radial map of the file `csv` (a `radial_map.csv`, of a run or of `magbed
/// radial`) into the PNG `path`: a polar heat map of the normalised density, r in particle
/// radii, the field axis vertical and marked, with a colour bar.
pub fn draw_radial_map(csv: &Path, path: &Path) -> Result<(), PlotError> {
    draw_radial(&Table::read(csv)?, csv, path)
}

fn draw_radial(t: &Table, csv: &Path, path: &Path) -> Result<(), PlotError> {
    let r_lo = t.column("r_lo_rp", csv)?;
    let r_hi = t.column("r_hi_rp", csv)?;
    let th_lo = t.column("theta_lo_deg", csv)?;
    let th_hi = t.column("theta_hi_deg", csv)?;
    let density = t.column("density", csv)?;
    let sectors: Vec<[f64; 5]> = (0..t.rows.len())
        .filter_map(|k| {
            Some([
                r_lo[k]?,
                r_hi[k]?,
                th_lo[k]?.to_radians(),
                th_hi[k]?.to_radians(),
                density[k]?,
            ])
        })
        .collect();
    let r_max = sectors.iter().map(|s| s[1]).fold(0.0, f64::max).max(1.0);
    let top = sectors.iter().map(|s| s[4]).fold(0.0, f64::max).max(1e-9);
    let draw = || -> Result<(), DrawError> {
        let root = canvas(path, (1000, 900))?;
        let (map_area, bar_area) = root.split_horizontally(840);
        let lim = r_max * 1.08;
        let mut c = chart(
            &map_area,
            "Radial distribution map (App. E), normalised density",
            -lim..lim,
            -lim..lim,
            (
                "across the field, distance / r_p",
                "along the field, distance / r_p",
            ),
        )?;
        // Each sector is symmetric about the field axis: drawn on both sides, as App. E's
        // maps are.
        let colour = |d: f64| ViridisRGB::get_color_normalized(d, 0.0, top);
        for s in &sectors {
            let [r0, r1, t0, t1, d] = *s;
            for side in [1.0, -1.0] {
                let arc = |r: f64, a: f64, b: f64| {
                    (0..=6).map(move |i| {
                        let th = a + (b - a) * i as f64 / 6.0;
                        (side * r * th.sin(), r * th.cos())
                    })
                };
                let mut outline: Vec<(f64, f64)> = arc(r1, t0, t1).collect();
                outline.extend(arc(r0, t1, t0));
                c.draw_series(std::iter::once(Polygon::new(outline, colour(d).filled())))?;
            }
        }
        // The field axis and the contact distance 2 r_p.
        c.draw_series(LineSeries::new(
            [(0.0, -lim), (0.0, lim)],
            RED.stroke_width(2),
        ))?
        .label("field axis B0")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], RED.stroke_width(2)));
        c.draw_series(std::iter::once(PathElement::new(
            (0..=72)
                .map(|i| {
                    let a = std::f64::consts::TAU * i as f64 / 72.0;
                    (2.0 * a.sin(), 2.0 * a.cos())
                })
                .collect::<Vec<_>>(),
            WHITE.stroke_width(1),
        )))?
        .label("contact, 2 r_p")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK.stroke_width(1)));
        c.draw_series(std::iter::once(Text::new(
            "B0 ↑",
            (0.04 * lim, 0.93 * lim),
            (FONT, 22).into_font().color(&RED),
        )))?;
        legend(&mut c, SeriesLabelPosition::LowerRight)?;
        // The colour bar.
        let bar = bar_area.margin(80, 80, 0, 60);
        let mut b = ChartBuilder::on(&bar)
            .y_label_area_size(50)
            .build_cartesian_2d(0.0..1.0, 0.0..top)?;
        b.configure_mesh()
            .disable_x_mesh()
            .disable_x_axis()
            .y_desc("density (1: random bed)")
            .label_style((FONT, 16))
            .axis_desc_style((FONT, 18))
            .draw()?;
        let steps = 100;
        b.draw_series((0..steps).map(|i| {
            let (a, z) = (
                top * i as f64 / steps as f64,
                top * (i + 1) as f64 / steps as f64,
            );
            Rectangle::new([(0.0, a), (1.0, z)], colour(0.5 * (a + z)).filled())
        }))?;
        root.present()
    };
    draw().map_err(fail(path))
}
