//! ParaView's file-series index: `particles.vtk.series` and `fluid.vtk.series`, JSON files
//! that list a run's frames with their simulated times, so that ParaView (5.5 and later)
//! opens the frames as one time series and its time slider shows seconds, not frame
//! numbers. Legacy `.vtk` frames cannot be listed in a `.pvd` collection (that one names XML
//! frames), so the JSON form is the one written.
//!
//! ```json
//! { "file-series-version": "1.0",
//!   "files": [ { "name": "particles_00000.vtk", "time": 0.0 }, … ] }
//! ```

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::{OutputError, write_atomically};

/// One frame of the index.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// The frame's file name, relative to the index.
    pub name: String,
    /// Simulated time, s.
    pub time: f64,
}

/// The index file's content.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Always `1.0`.
    #[serde(rename = "file-series-version")]
    pub version: String,
    /// The frames, in order.
    pub files: Vec<Entry>,
}

/// Adds frame `name` at `time` (s) to the index `dir/index`, atomically. The frames listed
/// before it whose names sort before `name` are kept; those from `name` on (a restart's
/// frames written again, or another run's frames in the folder) are replaced, so that the
/// index holds exactly the frames written in order. An index that does not read is started
/// afresh.
pub fn record(dir: &Path, index: &str, name: &str, time: f64) -> Result<(), OutputError> {
    let path = dir.join(index);
    let mut files: Vec<Entry> = std::fs::read(&path)
        .ok()
        .and_then(|bytes| serde_json::from_slice::<Series>(&bytes).ok())
        .map(|s| s.files)
        .unwrap_or_default();
    files.retain(|e| e.name.as_str() < name);
    files.push(Entry {
        name: name.to_string(),
        time,
    });
    let series = Series {
        version: "1.0".into(),
        files,
    };
    let mut text = serde_json::to_string_pretty(&series).map_err(|e| OutputError::Data {
        what: index.to_string(),
        reason: e.to_string(),
    })?;
    text.push('\n');
    write_atomically(&path, text.as_bytes())
}

/// The simulated time `time` (s) of a run whose fluid step is `step` (s), as a frame shows
/// it: rounded to the decimals of the step, which is what the count of steps can resolve, so
/// that 70 steps of 0.01 s read 0.7, not the 0.7000000000000001 of their binary product.
/// The run's own time is not changed. A step with more than 15 decimals leaves the time as
/// it is.
pub fn frame_time(time: f64, step: f64) -> f64 {
    let shortest = format!("{step}");
    let decimals = match shortest.split_once('e') {
        Some((mantissa, exp)) => {
            let frac = mantissa.split_once('.').map_or(0, |(_, f)| f.len()) as i64;
            frac - exp.parse::<i64>().unwrap_or(0)
        }
        None => shortest.split_once('.').map_or(0, |(_, f)| f.len()) as i64,
    };
    if !(0..=15).contains(&decimals) || !time.is_finite() {
        return time;
    }
    format!("{time:.*}", decimals as usize)
        .parse()
        .unwrap_or(time)
}
