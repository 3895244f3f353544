//! Run outputs that ParaView and a spreadsheet open.
//!
//! - [`vtk`]: particle frames (points with per-particle fields) and grid frames (cells with
//!   per-cell fields) as legacy VTK files, written atomically (a temporary file renamed into
//!   place), so an interrupted run never leaves a truncated frame.
//! - [`plots`]: a run's pictures (time series, probe profile, radial map) from its files.
//! - [`series`]: the index of a run's frames with their times (`*.vtk.series`) for
//!   ParaView's time slider.

pub mod csv_plot;
pub mod plots;
pub mod series;
pub mod vtk;

use std::path::{Path, PathBuf};

/// An output file could not be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OutputError {
    /// The file system refused.
    #[error("{path}: cannot write: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The data are inconsistent (e.g. a field of the wrong length).
    #[error("{what}: {reason}")]
    Data {
        /// Which output.
        what: String,
        /// What is wrong.
        reason: String,
    },
}

/// Writes `bytes` to `path` atomically: into `path.tmp` first, then renamed over `path`. On
/// a failure (a full disk, a read-only folder) the temporary file is removed and `path` is
/// left as it was; the error names `path` and the operating system's reason.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    let io = |e: std::io::Error| OutputError::Io {
        path: path.to_path_buf(),
        reason: e.to_string(),
    };
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let written = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if let Err(e) = written {
        // What is left of the temporary file is of no use; it may not exist at all.
        let _ = std::fs::remove_file(&tmp);
        return Err(io(e));
    }
    Ok(())
}
