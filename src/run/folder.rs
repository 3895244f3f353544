//! A run's output folder: which files are a run's outputs, refusing a folder that holds
//! another run's (unless they are to be cleared first), and clearing the frames a restart
//! writes again, so that a folder never holds a mixed series.

use std::path::{Path, PathBuf};

use super::RunError;
use crate::output::OutputError;

/// Whether `name` is the name of a file a run writes into its folder.
fn is_output(name: &str) -> bool {
    let name = name.strip_suffix(".tmp").unwrap_or(name);
    let numbered = |prefix: &str, ext: &str| {
        name.strip_prefix(prefix)
            .and_then(|r| r.strip_suffix(ext))
            .is_some_and(|n| n == "last_good" || n.chars().all(|c| c.is_ascii_digit()))
    };
    matches!(
        name,
        "summary.json"
            | "timeseries.csv"
            | "radial_map.csv"
            | "particles.vtk.series"
            | "fluid.vtk.series"
            | "particles.vtu.series"
            | "fluid.vtr.series"
    ) || numbered("particles_", ".vtk")
        || numbered("particles_", ".vtu")
        || numbered("fluid_", ".vtk")
        || numbered("fluid_", ".vtr")
        || numbered("probe_", ".csv")
}

/// The outputs of a run found in `dir`: its files and its `checkpoints/` and `plots/`
/// folders, sorted.
pub fn outputs(dir: &Path) -> Vec<PathBuf> {
    let mut found: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .filter(|e| {
            let name = e.file_name().to_string_lossy().to_string();
            let kind = e.file_type().ok();
            match kind {
                Some(k) if k.is_file() => is_output(&name),
                Some(k) if k.is_dir() => name == "checkpoints" || name == "plots",
                _ => false,
            }
        })
        .map(|e| e.path())
        .collect();
    found.sort();
    found
}

fn remove(path: &Path) -> Result<(), RunError> {
    let removed = if path.is_dir() {
        std::fs::remove_dir_all(path)
    } else {
        std::fs::remove_file(path)
    };
    removed.map_err(|e| {
        RunError::Output(OutputError::Io {
            path: path.to_path_buf(),
            reason: format!("cannot remove: {e}"),
        })
    })
}

/// Readies `dir` for a new run: refused if it holds another run's outputs ([`outputs`]),
/// unless `overwrite`, which removes them first (and nothing else of the folder).
pub fn prepare_new(dir: &Path, overwrite: bool) -> Result<(), RunError> {
    let found = outputs(dir);
    if found.is_empty() {
        return Ok(());
    }
    if !overwrite {
        let names: Vec<String> = found
            .iter()
            .take(4)
            .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().to_string()))
            .collect();
        let more = if found.len() > 4 {
            format!(" and {} more", found.len() - 4)
        } else {
            String::new()
        };
        return Err(RunError::Output(OutputError::Data {
            what: dir.display().to_string(),
            reason: format!(
                "holds the outputs of another run ({}{more}); give --overwrite to remove them first, or another folder with --out",
                names.join(", ")
            ),
        }));
    }
    found.iter().try_for_each(|p| remove(p))
}

/// Readies a run's own folder `dir` for its restart at frame number `next_frame`: removes
/// the numbered frames and probe profiles from `next_frame` on and the `last_good` frames,
/// which the restarted run writes again or which belong to a later state (the time series
/// is cut back by the run itself; checkpoints are kept).
pub fn prepare_restart(dir: &Path, next_frame: usize) -> Result<(), RunError> {
    for path in outputs(dir) {
        let Some(name) = path.file_name().map(|n| n.to_string_lossy().to_string()) else {
            continue;
        };
        let stem = name.strip_suffix(".tmp").unwrap_or(&name);
        let number = ["particles_", "fluid_", "probe_"]
            .iter()
            .find_map(|p| stem.strip_prefix(p))
            .and_then(|r| r.split('.').next());
        let later = match number {
            Some("last_good") => true,
            Some(n) => n.parse::<usize>().is_ok_and(|k| k >= next_frame),
            None => name.ends_with(".tmp"),
        };
        if later {
            remove(&path)?;
        }
    }
    Ok(())
}
