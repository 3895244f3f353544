//! Checkpoints of a coupled run: the complete state, written atomically, read
//! back refusing anything from another format, another magbed or another case.
//!
//! # File layout (`*.mbck`)
//!
//! ```text
//! bytes 0..8      magic  "MAGBEDCK"
//! bytes 8..12     format version, u32 little-endian (FORMAT_VERSION)
//! bytes 12..n-32  payload: a `Checkpoint` in postcard (serde), floats as their IEEE bits
//! bytes n-32..n   SHA-256 of bytes 0..n-32
//! ```
//!
//! The payload holds the magbed version that wrote it, the case (as TOML) and its hash,
//! the run's counters ([`RunCounters`]: fluid steps, frames, next frame and checkpoint time,
//! the length of `timeseries.csv` so far, the last row) and the state ([`CoupledSnapshot`]:
//! particles with velocities, spins, moments and integrator history, every pair and wall
//! tangential history, the neighbour lists and Verlet positions, the fluid fields of the
//! current and previous step with the voidage, the time). Floats are stored bit for bit,
//! so a restart continues bit-identically.
//!
//! The case hash is the SHA-256 of the case as TOML with `control.end_time` set to zero:
//! extending the end time is allowed; any other change (a parameter, the grid, the
//! timeline, the output rate) is a different case and is refused.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::records::SeriesRow;
use super::snapshot::CoupledSnapshot;
use crate::analysis::RadialMap;
use crate::case::Case;

/// The first eight bytes of every checkpoint.
pub const MAGIC: &[u8; 8] = b"MAGBEDCK";
/// The layout version this magbed writes and reads.
pub const FORMAT_VERSION: u32 = 5;
/// The magbed version written into checkpoints; a checkpoint of another version is refused
/// (the arithmetic may differ, so the continuation would not be the same run).
pub const MAGBED_VERSION: &str = env!("CARGO_PKG_VERSION");

/// Why a checkpoint cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CheckpointError {
    /// Reading or writing the file failed.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The system's message.
        reason: String,
    },
    /// The file does not start with the magic bytes.
    #[error("{path}: not a magbed checkpoint (no \"MAGBEDCK\" at the start)")]
    NotACheckpoint {
        /// The file.
        path: PathBuf,
    },
    /// The file has another layout version.
    #[error("{path}: checkpoint format version {found}; this magbed reads version {expected}")]
    FormatVersion {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: u32,
        /// Version this build reads.
        expected: u32,
    },
    /// The checksum does not match or the payload does not decode (a truncated or changed
    /// file).
    #[error("{path}: corrupt checkpoint ({reason})")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// What failed.
        reason: String,
    },
    /// Written by another magbed version.
    #[error(
        "{path}: written by magbed {found}; this is magbed {expected} (restart with the version that wrote it)"
    )]
    MagbedVersion {
        /// The file.
        path: PathBuf,
        /// Version in the file.
        found: String,
        /// This build's version.
        expected: String,
    },
    /// The case given differs from the checkpoint's.
    #[error(
        "{path}: the checkpoint is of another case (case hash {found}, the case given hashes to {expected}); only control.end_time may change on a restart"
    )]
    CaseMismatch {
        /// The file.
        path: PathBuf,
        /// Hash in the file.
        found: String,
        /// Hash of the case given.
        expected: String,
    },
}

/// The run's own counters at a checkpoint (besides the state).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunCounters {
    /// Fluid steps completed.
    pub fluid_steps: usize,
    /// Frames written (the next frame's number).
    pub frames: usize,
    /// Simulated time of the next frame, s.
    pub next_frame: f64,
    /// Simulated time of the next periodic checkpoint, s.
    pub next_checkpoint: f64,
    /// Bytes of `timeseries.csv` written (header included), to cut it back on a restart.
    pub series_bytes: u64,
    /// The last row of the time series.
    pub last_row: Option<SeriesRow>,
    /// The radial distribution map accumulated so far (App. E).
    pub radial: RadialMap,
}

/// Everything a checkpoint file holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// Version of magbed that wrote it.
    pub magbed_version: String,
    /// [`case_hash`] of the case.
    pub case_hash: String,
    /// The case, as TOML (so that `magbed run --restart FILE` needs nothing else).
    pub case_toml: String,
    /// The run's counters.
    pub counters: RunCounters,
    /// The state.
    pub state: CoupledSnapshot,
}

/// The case's TOML, as stored in checkpoints.
pub fn case_toml(case: &Case) -> String {
    // A case read by magbed always serialises (every field is plain data); an error here
    // would be a bug, and it is reported in the text rather than panicking.
    toml::to_string(case).unwrap_or_else(|e| format!("# case not serialisable: {e}"))
}

/// SHA-256 (hex) of the case as TOML with `control.end_time` zeroed (see the module doc).
pub fn case_hash(case: &Case) -> String {
    let mut c = case.clone();
    c.control.end_time = 0.0;
    super::sha256_hex(case_toml(&c).as_bytes())
}

impl Checkpoint {
    /// The file's bytes (layout in the module doc).
    pub fn to_bytes(&self) -> Result<Vec<u8>, String> {
        let mut out = Vec::with_capacity(64);
        out.extend_from_slice(MAGIC);
        out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
        let out = postcard::to_extend(self, out).map_err(|e| e.to_string())?;
        let mut out = out;
        let sum = Sha256::digest(&out);
        out.extend_from_slice(&sum);
        Ok(out)
    }

    /// Reads a checkpoint from its bytes; `path` names it in errors. Checks, in order: the
    /// magic, the format version, the checksum, the payload, the magbed version.
    pub fn from_bytes(bytes: &[u8], path: &Path) -> Result<Checkpoint, CheckpointError> {
        let path_buf = || path.to_path_buf();
        if bytes.len() < 12 || &bytes[..8] != MAGIC {
            return Err(CheckpointError::NotACheckpoint { path: path_buf() });
        }
        let mut v = [0u8; 4];
        v.copy_from_slice(&bytes[8..12]);
        let found = u32::from_le_bytes(v);
        if found != FORMAT_VERSION {
            return Err(CheckpointError::FormatVersion {
                path: path_buf(),
                found,
                expected: FORMAT_VERSION,
            });
        }
        if bytes.len() < 12 + 32 {
            return Err(CheckpointError::Corrupt {
                path: path_buf(),
                reason: format!("{} bytes, too short", bytes.len()),
            });
        }
        let (body, sum) = bytes.split_at(bytes.len() - 32);
        if Sha256::digest(body).as_slice() != sum {
            return Err(CheckpointError::Corrupt {
                path: path_buf(),
                reason: "checksum mismatch: truncated or changed".into(),
            });
        }
        let ck: Checkpoint =
            postcard::from_bytes(&body[12..]).map_err(|e| CheckpointError::Corrupt {
                path: path_buf(),
                reason: e.to_string(),
            })?;
        if ck.magbed_version != MAGBED_VERSION {
            return Err(CheckpointError::MagbedVersion {
                path: path_buf(),
                found: ck.magbed_version,
                expected: MAGBED_VERSION.into(),
            });
        }
        Ok(ck)
    }

    /// Reads a checkpoint file ([`Checkpoint::from_bytes`]).
    pub fn read(path: &Path) -> Result<Checkpoint, CheckpointError> {
        let bytes = std::fs::read(path).map_err(|e| CheckpointError::Io {
            path: path.to_path_buf(),
            reason: e.to_string(),
        })?;
        Checkpoint::from_bytes(&bytes, path)
    }

    /// Writes the checkpoint atomically (a temporary file in the same folder, then a rename).
    pub fn write(&self, path: &Path) -> Result<(), CheckpointError> {
        let io = |reason: String| CheckpointError::Io {
            path: path.to_path_buf(),
            reason,
        };
        let bytes = self.to_bytes().map_err(io)?;
        crate::output::write_atomically(path, &bytes).map_err(|e| match e {
            // The file is named once, by this error.
            crate::output::OutputError::Io { reason, .. } => io(format!("cannot write: {reason}")),
            other => io(other.to_string()),
        })
    }

    /// The case stored in the checkpoint; `path` names the file in errors.
    pub fn case(&self, path: &Path) -> Result<Case, CheckpointError> {
        let case: Case = toml::from_str(&self.case_toml).map_err(|e| CheckpointError::Corrupt {
            path: path.to_path_buf(),
            reason: format!("stored case: {e}"),
        })?;
        self.check_case(&case, path)?;
        Ok(case)
    }

    /// Refuses `case` unless it hashes like the checkpoint's ([`case_hash`]).
    pub fn check_case(&self, case: &Case, path: &Path) -> Result<(), CheckpointError> {
        let expected = case_hash(case);
        if expected != self.case_hash {
            return Err(CheckpointError::CaseMismatch {
                path: path.to_path_buf(),
                found: self.case_hash.clone(),
                expected,
            });
        }
        Ok(())
    }
}

/// The name of the checkpoint after `fluid_steps` fluid steps.
pub fn file_name(fluid_steps: usize) -> String {
    format!("checkpoint_{fluid_steps:08}.mbck")
}

/// The checkpoint files in `dir`, oldest (fewest steps) first.
pub fn list(dir: &Path) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("checkpoint_") && n.ends_with(".mbck"))
        })
        .collect();
    files.sort();
    files
}

/// Deletes all but the newest `keep` checkpoints in `dir` (at least one is kept).
pub fn prune(dir: &Path, keep: usize) {
    let files = list(dir);
    let keep = keep.max(1);
    if files.len() > keep {
        for f in &files[..files.len() - keep] {
            // A checkpoint that cannot be deleted is left; the newer ones are what matters.
            let _ = std::fs::remove_file(f);
        }
    }
}
