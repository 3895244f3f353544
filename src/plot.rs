//! PNG plots of the steady-bed table (`magbed bed --plot DIR`), like Figs. 5.7–5.17.
//!
//! Drawn with plotters' bitmap backend and a bundled DejaVu Sans font rendered in pure Rust
//! (ab_glyph), so plotting builds on a machine with nothing but the Rust toolchain: no
//! system font or graphics library is looked up.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Once;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::FontStyle;

use crate::bed::conditions::Prediction;
use crate::bed::experiment::Condition;
use crate::fluid_forces::drag::DragCorrection;

/// A plot could not be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot write plot {path}: {reason}")]
pub struct PlotError {
    /// The file being written.
    pub path: PathBuf,
    /// What went wrong.
    pub reason: String,
}

pub(crate) const FONT: &str = "sans-serif";

pub(crate) fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bundled font is valid TrueType; were it not, text would be missing, not a crash.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
    });
}

/// The picture a plot is drawn on.
pub(crate) type Canvas<'p> = DrawingArea<BitMapBackend<'p>, Shift>;
/// A chart with two real axes.
pub(crate) type Chart<'c, 'p> =
    ChartContext<'c, BitMapBackend<'p>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// What drawing on the bitmap backend can fail with.
pub(crate) type DrawError =
    DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>;

pub(crate) fn fail(path: &Path) -> impl Fn(DrawError) -> PlotError + '_ {
    move |e| PlotError {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// A white canvas of `size` pixels that will be written to `path`, with the bundled font
/// registered.
pub(crate) fn canvas(path: &Path, size: (u32, u32)) -> Result<Canvas<'_>, DrawError> {
    register_font();
    let root = BitMapBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)?;
    Ok(root)
}

/// A chart on `root` in the layout every plot shares: the caption, 20 px margins, the label
/// areas, and a mesh with the axis descriptions `x_desc` and `y_desc`.
pub(crate) fn chart<'c, 'p>(
    root: &'c Canvas<'p>,
    caption: &str,
    x: Range<f64>,
    y: Range<f64>,
    descs: (&str, &str),
) -> Result<Chart<'c, 'p>, DrawError> {
    chart_with_labels(root, caption, x, y, descs, 70)
}

/// [`chart`] with a y label area `y_labels` px wide (room for long tick labels).
pub(crate) fn chart_with_labels<'c, 'p>(
    root: &'c Canvas<'p>,
    caption: &str,
    x: Range<f64>,
    y: Range<f64>,
    (x_desc, y_desc): (&str, &str),
    y_labels: u32,
) -> Result<Chart<'c, 'p>, DrawError> {
    let mut chart = ChartBuilder::on(root)
        .caption(caption, (FONT, 26))
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(y_labels)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .label_style((FONT, 18))
        .axis_desc_style((FONT, 22))
        .draw()?;
    Ok(chart)
}

/// Draws the legend of `chart`'s labelled series, boxed, at `position`.
pub(crate) fn legend<'c, 'p: 'c>(
    chart: &mut Chart<'c, 'p>,
    position: SeriesLabelPosition,
) -> Result<(), DrawError> {
    chart
        .configure_series_labels()
        .position(position)
        .label_font((FONT, 18))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
}

/// Measured vs predicted voidage with and without the chaining correction (Figs. 5.15/5.17
/// in spirit): the diagonal and a ±`band` corridor mark agreement.
pub fn parity(rows: &[Prediction], band: f64, path: &Path) -> Result<(), PlotError> {
    draw_parity(rows, band, path).map_err(fail(path))
}

fn draw_parity(rows: &[Prediction], band: f64, path: &Path) -> Result<(), DrawError> {
    let root = canvas(path, (900, 900))?;
    let (lo, hi) = (0.45, 0.85);
    let mut chart = chart(
        &root,
        "Steady bed: predicted vs measured voidage (Table 5.1)",
        lo..hi,
        lo..hi,
        ("measured voidage ε [-]", "predicted voidage ε [-]"),
    )?;
    chart
        .draw_series(LineSeries::new([(lo, lo), (hi, hi)], BLACK.stroke_width(2)))?
        .label("predicted = measured")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLACK.stroke_width(2)));
    let grey = RGBColor(140, 140, 140);
    for sign in [-1.0, 1.0] {
        let s = chart.draw_series(LineSeries::new(
            [(lo, lo + sign * band), (hi, hi + sign * band)],
            grey.stroke_width(1),
        ))?;
        if sign > 0.0 {
            s.label(format!("±{band} corridor"))
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 24, y)], grey));
        }
    }
    chart
        .draw_series(rows.iter().map(|r| {
            TriangleMarker::new((r.voidage_measured, r.voidage_uncorrected), 6, RED.filled())
        }))?
        .label("without correction (Д = 1)")
        .legend(|(x, y)| TriangleMarker::new((x + 12, y), 6, RED.filled()));
    chart
        .draw_series(
            rows.iter()
                .map(|r| Circle::new((r.voidage_measured, r.voidage_predicted), 5, BLUE.filled())),
        )?
        .label("with Д = 1 − 0.56 Б^0.62 (Eq. 5.2-4)")
        .legend(|(x, y)| Circle::new((x + 12, y), 5, BLUE.filled()));
    legend(&mut chart, SeriesLabelPosition::UpperLeft)?;
    root.present()
}

/// Drag factor Д against chain strength Б for one flow rate (Figs. 5.7–5.14): the table's
/// Д (computed from the measured voidage) and the model curve of Eq. 5.2-4.
pub fn drag_factor(
    flow_lpm: u32,
    conditions: &[&Condition],
    model: DragCorrection,
    path: &Path,
) -> Result<(), PlotError> {
    draw_drag_factor(flow_lpm, conditions, model, path).map_err(fail(path))
}

fn draw_drag_factor(
    flow_lpm: u32,
    conditions: &[&Condition],
    model: DragCorrection,
    path: &Path,
) -> Result<(), DrawError> {
    let root = canvas(path, (900, 700))?;
    let mut chart = chart(
        &root,
        &format!("Drag correction factor, {flow_lpm} LPM runs"),
        0.0..0.6,
        0.4..1.05,
        ("chain strength Б [-]", "drag correction factor Д [-]"),
    )?;
    let curve: Vec<(f64, f64)> = (0..=116)
        .filter_map(|k| {
            let b = 0.005 * k as f64;
            model.factor(b).ok().map(|d| (b, d))
        })
        .collect();
    chart
        .draw_series(LineSeries::new(curve, BLUE.stroke_width(2)))?
        .label(format!("Д = 1 − {} Б^{} (Eq. 5.2-4)", model.k1, model.k2))
        .legend(|(x, y)| PathElement::new([(x, y), (x + 24, y)], BLUE.stroke_width(2)));
    chart
        .draw_series(
            conditions
                .iter()
                .map(|c| Circle::new((c.chain_strength, c.drag_factor), 6, BLACK.filled())),
        )?
        .label("Table 5.1 (from measured ε)")
        .legend(|(x, y)| Circle::new((x + 12, y), 6, BLACK.filled()));
    legend(&mut chart, SeriesLabelPosition::LowerLeft)?;
    root.present()
}

/// Writes every plot of the table into `dir` (created if missing) and returns the paths:
/// `parity.png` and `drag_factor_{N}lpm.png` for each flow rate.
pub fn write_all(
    rows: &[Prediction],
    conditions: &[Condition],
    band: f64,
    dir: &Path,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|e| PlotError {
        path: dir.to_path_buf(),
        reason: e.to_string(),
    })?;
    let mut written = Vec::new();
    let path = dir.join("parity.png");
    parity(rows, band, &path)?;
    written.push(path);
    let mut flows: Vec<u32> = conditions.iter().map(|c| c.flow_lpm).collect();
    flows.dedup();
    for flow in flows {
        let these: Vec<&Condition> = conditions.iter().filter(|c| c.flow_lpm == flow).collect();
        let path = dir.join(format!("drag_factor_{flow}lpm.png"));
        drag_factor(flow, &these, DragCorrection::THESIS, &path)?;
        written.push(path);
    }
    Ok(written)
}
