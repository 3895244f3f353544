//! Sweeps: many runs of one base case over the conditions of Table 5.1, planned as
//! self-contained jobs that any batch engine runs (`magbed sweep plan|job|status|report`).
//!
//! - [`spec`]: the sweep's specification (a TOML file), read with every bad value named by
//!   file, line, key, value and what is allowed.
//! - [`plan`]: the jobs of a spec — one folder per run holding its `case.toml`, the
//!   settle jobs that make the settled beds the runs start from, `jobs.txt` (one
//!   resumable command a line, for `parallel -j N < jobs.txt`), `slurm.sh` (a job array
//!   running line `$SLURM_ARRAY_TASK_ID`) and `plan.md` (the arithmetic of the campaign).
//! - [`job`]: what a job's folder says of it (not started, running, interrupted, failed,
//!   completed) and so what `magbed sweep job` does with it (nothing, a restart from its
//!   newest checkpoint, a fresh start).
//! - [`report`]: the window means of the runs' time series with their block-averaged
//!   standard errors, beside the steady-bed model and Table 5.1's measured voidage, as
//!   `report/report.csv`, `report/report.md` and PNG plots.

pub mod job;
pub mod plan;
pub mod report;
pub mod spec;

use std::path::PathBuf;

pub use crate::case::Place;

/// Why a sweep's spec, plan, job or report cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SweepError {
    /// A file could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating system's reason (with what was being done).
        reason: String,
    },
    /// The spec does not parse or does not fit the spec's schema (an unknown key, a wrong
    /// type); toml's message carries the line, the column and the key.
    #[error("{file}: {message}")]
    Toml {
        /// The spec file.
        file: String,
        /// toml's message.
        message: String,
    },
    /// A value of the spec outside what is allowed.
    #[error("{place}: {key} = {value} is not allowed; allowed: {allowed}")]
    BadValue {
        /// The spec file and line.
        place: Place,
        /// The key (`section.width`, `full_section[1].condition`).
        key: String,
        /// The value as read.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// The base case, or a job's case, does not pass the case's checks.
    #[error("{0}")]
    Case(#[from] crate::case::CaseError),
    /// A job's or a run's folder holds something that cannot be used (a summary that does
    /// not read, a time series without its columns).
    #[error("{path}: {reason}")]
    Data {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// A plot could not be drawn.
    #[error("{0}")]
    Plot(#[from] crate::plot::PlotError),
}

impl SweepError {
    /// An [`SweepError::Io`] for `path` with `what` was being done and the system's error.
    pub(crate) fn io(path: &std::path::Path, what: &str, e: impl std::fmt::Display) -> Self {
        SweepError::Io {
            path: path.to_path_buf(),
            reason: format!("{what}: {e}"),
        }
    }
}
