//! What a job's folder says of its run ([`status`]) and what `magbed sweep job` does with it
//! ([`next_action`]): a completed run is left alone, an interrupted one resumes from its
//! newest checkpoint, one never started (or stopped before its first checkpoint) starts
//! afresh, and a failed one is told, not repeated (the run is deterministic: it would fail
//! the same way) unless asked to retry from its last good state.

use std::path::{Path, PathBuf};

use super::SweepError;
use crate::case::Case;

/// The state of a job's run, read from its folder.
#[derive(Debug, Clone, PartialEq)]
pub enum State {
    /// No summary, no time series, no checkpoint.
    NotStarted,
    /// Outputs newer than the summary, or outputs and no summary: running now, or stopped
    /// without writing a summary (killed outright).
    Running,
    /// Stopped by a signal; its summary names the checkpoint written.
    Interrupted,
    /// Stopped by an error (the summary's).
    Failed {
        /// The summary's error.
        error: String,
    },
    /// Ran to its end time.
    Completed,
}

impl State {
    /// The word `magbed sweep status` shows.
    pub fn word(&self) -> &'static str {
        match self {
            State::NotStarted => "not started",
            State::Running => "running",
            State::Interrupted => "interrupted",
            State::Failed { .. } => "failed",
            State::Completed => "completed",
        }
    }
}

/// A job's state and how far it got.
#[derive(Debug, Clone, PartialEq)]
pub struct JobStatus {
    /// The job's folder name.
    pub name: String,
    /// The folder.
    pub folder: PathBuf,
    /// Its state.
    pub state: State,
    /// The simulated time reached, s: a completed run's summary's, else the time series'
    /// last row (the summary's without one).
    pub time: Option<f64>,
    /// The case's end time, s.
    pub end_time: f64,
    /// The newest checkpoint in `checkpoints/`, if any.
    pub checkpoint: Option<PathBuf>,
}

/// The job's case (`folder/case.toml`).
pub fn case_of(folder: &Path) -> Result<Case, SweepError> {
    Ok(Case::from_toml_file(&folder.join("case.toml"))?)
}

fn modified(path: &Path) -> Option<std::time::SystemTime> {
    std::fs::metadata(path).and_then(|m| m.modified()).ok()
}

/// The last simulated time of a time series (`time_s` of its last row), s.
pub fn last_time(series: &Path) -> Option<f64> {
    let mut reader = csv::Reader::from_path(series).ok()?;
    let col = reader.headers().ok()?.iter().position(|h| h == "time_s")?;
    reader
        .records()
        .filter_map(Result::ok)
        .last()
        .and_then(|r| r.get(col).and_then(|t| t.parse::<f64>().ok()))
}

/// What the folder of a job (holding its `case.toml`) says of its run.
pub fn status(folder: &Path) -> Result<JobStatus, SweepError> {
    let case = case_of(folder)?;
    let name = folder
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let summary_path = folder.join("summary.json");
    let series = folder.join("timeseries.csv");
    let checkpoint = crate::run::checkpoint::list(&folder.join("checkpoints"))
        .last()
        .cloned();
    let summary: Option<serde_json::Value> = match std::fs::read(&summary_path) {
        Ok(bytes) => Some(
            serde_json::from_slice(&bytes).map_err(|e| SweepError::Data {
                path: summary_path.clone(),
                reason: format!("does not read as JSON: {e}"),
            })?,
        ),
        Err(_) => None,
    };
    let newest_output = [Some(&series), checkpoint.as_ref()]
        .into_iter()
        .flatten()
        .filter_map(|p| modified(p))
        .max();
    let series_time = last_time(&series);
    let summary_time = summary.as_ref().and_then(|s| s["time"].as_f64());
    let state = match &summary {
        None if newest_output.is_none() => State::NotStarted,
        None => State::Running,
        Some(_)
            if newest_output
                .zip(modified(&summary_path))
                .is_some_and(|(o, s)| o > s) =>
        {
            State::Running
        }
        Some(s) => match s["status"].as_str() {
            Some("completed") => State::Completed,
            Some("interrupted") => State::Interrupted,
            Some("failed") => State::Failed {
                error: s["error"]
                    .as_str()
                    .unwrap_or("(no error given)")
                    .to_string(),
            },
            other => {
                return Err(SweepError::Data {
                    path: summary_path,
                    reason: format!(
                        "status {other:?}: expected \"completed\", \"failed\" or \"interrupted\""
                    ),
                });
            }
        },
    };
    // A completed run's time is its summary's; a run under way has got as far as its series.
    let time = match state {
        State::Completed => summary_time.or(series_time),
        _ => series_time.or(summary_time),
    };
    Ok(JobStatus {
        name,
        folder: folder.to_path_buf(),
        state,
        time,
        end_time: case.control.end_time,
        checkpoint,
    })
}

/// What `magbed sweep job` does with a job.
#[derive(Debug, Clone, PartialEq)]
pub enum Action {
    /// Nothing: the run completed (at this simulated time, s).
    Done(f64),
    /// Continue from this checkpoint.
    Resume(PathBuf),
    /// Start afresh (outputs of an attempt without a checkpoint removed first).
    Fresh,
    /// Nothing: the run failed with this error (and is not retried).
    Failed(String),
}

/// What to do with a job in `st`; `retry` resumes a failed run from its newest checkpoint
/// (its last good state) instead of reporting it.
pub fn next_action(st: &JobStatus, retry: bool) -> Action {
    match (&st.state, &st.checkpoint) {
        (State::Completed, _) => Action::Done(st.time.unwrap_or(st.end_time)),
        (State::Failed { error }, _) if !retry => Action::Failed(error.clone()),
        (_, Some(ck)) => Action::Resume(ck.clone()),
        (_, None) => Action::Fresh,
    }
}

/// The job folders of a sweep `dir`, in the order of its `jobs.txt` (each line's folder
/// argument), or, without it, every sub-folder holding a `case.toml`, sorted.
pub fn job_folders(dir: &Path) -> Result<Vec<PathBuf>, SweepError> {
    let list = dir.join("jobs.txt");
    if let Ok(text) = std::fs::read_to_string(&list) {
        let mut out = Vec::new();
        for (n, line) in text.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let words = shlex::split(line).unwrap_or_default();
            let folder = words
                .iter()
                .position(|w| w == "job")
                .and_then(|k| words.get(k + 1))
                .ok_or_else(|| SweepError::Data {
                    path: list.clone(),
                    reason: format!(
                        "line {}: not a `magbed sweep job FOLDER` line: {line}",
                        n + 1
                    ),
                })?;
            out.push(PathBuf::from(folder));
        }
        return Ok(out);
    }
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| SweepError::io(dir, "cannot read the sweep's folder", e))?
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.join("case.toml").is_file())
        .collect();
    out.sort();
    Ok(out)
}
