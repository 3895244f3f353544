//! One column of a CSV file against another as a PNG (`magbed plot FILE.csv --x COL --y COL`):
//! points joined in the file's order, with error bars from a third column if given. For the
//! tables a run or a campaign writes (`timeseries.csv`, App. E's `signature.csv`, the
//! campaign's `campaign.csv`), so that a column can be looked at without a spreadsheet.

use std::path::{Path, PathBuf};

use plotters::prelude::*;

use crate::plot::{DrawError, canvas, chart, fail};

/// A CSV file that cannot be plotted as asked: which file, where, and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CsvPlotError {
    /// The file could not be read or is not CSV.
    #[error("{path}: {reason}")]
    Read {
        /// The file.
        path: PathBuf,
        /// What failed.
        reason: String,
    },
    /// A column asked for is not in the header.
    #[error("{path}: no column {column:?}; the header has {header:?}")]
    NoColumn {
        /// The file.
        path: PathBuf,
        /// The column asked for.
        column: String,
        /// The header's columns.
        header: Vec<String>,
    },
    /// A cell of a plotted column is not a finite number.
    #[error(
        "{path}:{line}: column {column:?} holds {value:?}, not a finite number (an empty cell leaves the row out)"
    )]
    NotANumber {
        /// The file.
        path: PathBuf,
        /// 1-based line.
        line: u64,
        /// The column.
        column: String,
        /// The cell as written.
        value: String,
    },
    /// No row has all the plotted columns filled.
    #[error("{path}: no row has {columns:?} all filled")]
    Empty {
        /// The file.
        path: PathBuf,
        /// The plotted columns.
        columns: Vec<String>,
    },
    /// The picture could not be written.
    #[error(transparent)]
    Plot(#[from] crate::plot::PlotError),
}

/// What to plot: the columns, and the axis labels (the column names where not given).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CsvPlot {
    /// The x column.
    pub x: String,
    /// The y column.
    pub y: String,
    /// The column of y's error bars (± the value), if any.
    pub err: Option<String>,
    /// The caption; the file's name if not given.
    pub title: Option<String>,
}

/// The points `(x, y, ±err)` of `text` (the CSV `path`, for the errors), in row order. A row
/// with an empty cell in a plotted column is left out (a quantity that does not apply, as
/// `voidage_probe` where the bed does not cover the probe); any other cell that is not a
/// finite number is an error naming its line.
pub fn read_points(
    text: &str,
    path: &Path,
    plot: &CsvPlot,
) -> Result<Vec<(f64, f64, f64)>, CsvPlotError> {
    let read = |e: csv::Error| CsvPlotError::Read {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    let mut rows = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = rows
        .headers()
        .map_err(read)?
        .iter()
        .map(String::from)
        .collect();
    let index = |column: &str| {
        header
            .iter()
            .position(|h| h == column)
            .ok_or_else(|| CsvPlotError::NoColumn {
                path: path.to_path_buf(),
                column: column.to_string(),
                header: header.clone(),
            })
    };
    let columns: Vec<(String, usize)> = [Some(&plot.x), Some(&plot.y), plot.err.as_ref()]
        .into_iter()
        .flatten()
        .map(|c| Ok((c.clone(), index(c)?)))
        .collect::<Result<_, CsvPlotError>>()?;
    let mut points = Vec::new();
    for record in rows.records() {
        let record = record.map_err(read)?;
        let line = record.position().map_or(0, |p| p.line());
        let mut values = [0.0; 3];
        let mut filled = true;
        for (k, (name, at)) in columns.iter().enumerate() {
            let cell = record.get(*at).unwrap_or("");
            if cell.is_empty() {
                filled = false;
                continue;
            }
            match cell.parse::<f64>() {
                Ok(v) if v.is_finite() => values[k] = v,
                _ => {
                    return Err(CsvPlotError::NotANumber {
                        path: path.to_path_buf(),
                        line,
                        column: name.clone(),
                        value: cell.to_string(),
                    });
                }
            }
        }
        if filled {
            points.push((values[0], values[1], values[2].abs()));
        }
    }
    if points.is_empty() {
        return Err(CsvPlotError::Empty {
            path: path.to_path_buf(),
            columns: columns.into_iter().map(|(c, _)| c).collect(),
        });
    }
    Ok(points)
}

/// Reads the CSV file `csv_path` and draws `plot` into the PNG `out` (800 × 600 px).
pub fn plot_csv(csv_path: &Path, plot: &CsvPlot, out: &Path) -> Result<(), CsvPlotError> {
    let text = std::fs::read_to_string(csv_path).map_err(|e| CsvPlotError::Read {
        path: csv_path.to_path_buf(),
        reason: e.to_string(),
    })?;
    let points = read_points(&text, csv_path, plot)?;
    let title = plot.title.clone().unwrap_or_else(|| {
        csv_path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
    });
    draw(&points, plot, &title, out).map_err(fail(out))?;
    Ok(())
}

/// `lo..hi` widened by 5 % on each side (by 1 around a single value), so that no point sits
/// on the frame.
fn padded(lo: f64, hi: f64) -> std::ops::Range<f64> {
    let span = hi - lo;
    let pad = if span > 0.0 {
        0.05 * span
    } else {
        1.0_f64.max(lo.abs() * 0.05)
    };
    (lo - pad)..(hi + pad)
}

fn draw(
    points: &[(f64, f64, f64)],
    plot: &CsvPlot,
    title: &str,
    out: &Path,
) -> Result<(), DrawError> {
    let root = canvas(out, (800, 600))?;
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y, e) in points {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y - e);
        y1 = y1.max(y + e);
    }
    let y_desc = match &plot.err {
        Some(e) => format!("{} (± {e})", plot.y),
        None => plot.y.clone(),
    };
    let mut c = chart(
        &root,
        title,
        padded(x0, x1),
        padded(y0, y1),
        (&plot.x, &y_desc),
    )?;
    c.draw_series(LineSeries::new(
        points.iter().map(|&(x, y, _)| (x, y)),
        BLUE.stroke_width(2),
    ))?;
    c.draw_series(
        points
            .iter()
            .map(|&(x, y, _)| Circle::new((x, y), 4, BLUE.filled())),
    )?;
    if plot.err.is_some() {
        c.draw_series(
            points
                .iter()
                .map(|&(x, y, e)| ErrorBar::new_vertical(x, y - e, y, y + e, BLACK, 8)),
        )?;
    }
    root.present()?;
    Ok(())
}
