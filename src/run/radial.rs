//! `magbed radial`: App. E's radial distribution map of a finished run's last seconds, from
//! its checkpoints.
//!
//! Each checkpoint is one frame, its beads added to one map with the axis and the box a
//! run's own map takes ([`add_radial_frame_of`]: the applied field, or y without one; the
//! column up to the beads' 95 % bed height). The map's reach is chosen (`extent_rp` particle
//! radii, radial sectors of r_p/4, polar sectors of 10°), so that a column too narrow for the
//! run's 8 r_p still gives a map. Written into the output folder:
//!
//! - `radial_map.csv` — the run's columns ([`write_radial_map_of`]);
//! - `radial_map.png` — the polar picture of the normalised density
//!   ([`crate::output::plots::draw_radial_map`]);
//! - `radial_summary.json` — [`RadialSummary`]: frames, centres, the reach, the axis and the
//!   chain signature ([`RadialMap::chain_signature`]) with its standard error from the
//!   per-frame signatures.

use std::path::{Path, PathBuf};

use serde::Serialize;

use super::assemble::{bed_height_95, column_domain};
use super::checkpoint::{Checkpoint, CheckpointError, case_hash};
use super::coupled::RunError;
use super::frames::{add_radial_frame_of, radial_axis, radial_map_of, write_radial_map_of};
use crate::Vec3;
use crate::analysis::RadialMap;
use crate::case::Case;

/// The contact shell of the chain signature, in particle radii.
pub const SIGNATURE_SHELL_RP: [f64; 2] = [1.75, 2.5];

/// Why `magbed radial` could not make its map.
#[derive(Debug, thiserror::Error)]
pub enum RadialError {
    /// No checkpoint was given.
    #[error("no checkpoint given: name one or more .mbck files of one run")]
    NoCheckpoints,
    /// A checkpoint could not be read (the error names the file).
    #[error("{0}")]
    Checkpoint(#[from] CheckpointError),
    /// A checkpoint is of another case than the first.
    #[error(
        "{path}: a checkpoint of another case than {first} (case hash {found}, not {expected}); the frames of one map must come from one case"
    )]
    OtherCase {
        /// The checkpoint refused.
        path: PathBuf,
        /// The first checkpoint, whose case the others must share.
        first: PathBuf,
        /// The refused checkpoint's case hash.
        found: String,
        /// The first checkpoint's case hash.
        expected: String,
    },
    /// The extent is not usable.
    #[error(
        "--extent {extent}: the map must reach the contact shell (at least 2.5 particle radii) in sectors of r_p/4 (a multiple of 0.25)"
    )]
    Extent {
        /// The extent asked for, in particle radii.
        extent: f64,
    },
    /// No bead centre lies far enough inside the bed.
    #[error(
        "{files}: the radial map is empty: 0 centres among {beads} beads in {frames} frame(s), since no bead lies {extent} r_p ({reach_mm:.2} mm) inside the walls, the floor and the bed surface (column {width} m × {depth} m, bed height {height:.4} m); the extent may be too large for the column: try a smaller --extent"
    )]
    Empty {
        /// The checkpoints, named.
        files: String,
        /// Beads per frame (the first frame's).
        beads: usize,
        /// Frames added.
        frames: usize,
        /// The extent, particle radii.
        extent: f64,
        /// The extent, mm.
        reach_mm: f64,
        /// Column width, m.
        width: f64,
        /// Column depth, m.
        depth: f64,
        /// The last frame's 95 % bed height, m.
        height: f64,
    },
    /// Counting a frame failed (a bead not finite, a degenerate column).
    #[error("{path}: {source}")]
    Frame {
        /// The checkpoint of the frame.
        path: PathBuf,
        /// What failed.
        source: RunError,
    },
    /// `radial_map.csv` could not be written (the error names the file).
    #[error("{0}")]
    Map(RunError),
    /// `radial_map.png` could not be drawn (the error names the file).
    #[error("{0}")]
    Plot(#[from] crate::plot::PlotError),
    /// `radial_summary.json` could not be written (the error names the file).
    #[error("{0}")]
    Write(#[from] crate::output::OutputError),
    /// The folder could not be made, or the summary not serialised.
    #[error("{path}: cannot write: {reason}")]
    Output {
        /// The file or folder.
        path: PathBuf,
        /// What failed.
        reason: String,
    },
}

/// The chain signature of a map ([`RadialMap::chain_signature`]) with its error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Signature {
    /// The contact shell, particle radii (from, to).
    pub shell_rp: [f64; 2],
    /// Normalised density in the shell within 30° of the axis (either end).
    pub along: Option<f64>,
    /// Normalised density in the shell within 60°–120° of the axis.
    pub across: Option<f64>,
    /// `along / across` of the whole map; `None` without a neighbour across.
    pub ratio: Option<f64>,
    /// The standard error of `ratio` from the per-frame ratios, `s / √n` over the `n`
    /// frames that have one; `None` for fewer than two.
    pub standard_error: Option<f64>,
    /// The per-frame ratios (`None` where a frame has no centre or no neighbour across).
    pub per_frame: Vec<Option<f64>>,
}

/// `radial_summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RadialSummary {
    /// Frames (checkpoints) in the map.
    pub frames: usize,
    /// Bead centres counted (over all frames).
    pub centres: u64,
    /// The map's reach, particle radii.
    pub r_max_rp: f64,
    /// The particle radius, m.
    pub r_p_m: f64,
    /// The polar axis, unit vector.
    pub axis: [f64; 3],
    /// What the axis is: `"b0"` (the applied field) or `"y"` (no field).
    pub axis_from: String,
    /// The chain signature.
    pub signature: Signature,
    /// The checkpoints, in the order given.
    pub checkpoints: Vec<PathBuf>,
    /// Each checkpoint's simulated time, s.
    pub times_s: Vec<f64>,
}

impl RadialSummary {
    /// The one-line summary `magbed radial` prints.
    pub fn line(&self) -> String {
        let fmt = |v: Option<f64>| v.map_or("none".to_string(), |v| format!("{v:.3}"));
        let se = self
            .signature
            .standard_error
            .map_or(String::new(), |s| format!(" ± {s:.3}"));
        format!(
            "radial map: {} frames, {} centres, r_max {} r_p, axis {} [{:.3}, {:.3}, {:.3}]; chain signature (contact shell, along / across) {}{se} (along {}, across {})",
            self.frames,
            self.centres,
            self.r_max_rp,
            self.axis_from,
            self.axis[0],
            self.axis[1],
            self.axis[2],
            fmt(self.signature.ratio),
            fmt(self.signature.along),
            fmt(self.signature.across),
        )
    }
}

/// The standard error of the mean of `values`, `s / √n` (`s` with `n − 1`); `None` for
/// fewer than two values.
pub fn standard_error(values: &[f64]) -> Option<f64> {
    let n = values.len();
    if n < 2 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
    Some((var / n as f64).sqrt())
}

/// The signature of `total` with the standard error of the per-frame maps' ratios.
pub fn signature(total: &RadialMap, frames: &[RadialMap], r_p: f64) -> Signature {
    let densities = total.chain_densities(r_p);
    let per_frame: Vec<Option<f64>> = frames.iter().map(|m| m.chain_signature(r_p)).collect();
    let finite: Vec<f64> = per_frame.iter().flatten().copied().collect();
    Signature {
        shell_rp: SIGNATURE_SHELL_RP,
        along: densities.map(|d| d.0),
        across: densities.map(|d| d.1),
        ratio: total.chain_signature(r_p),
        standard_error: standard_error(&finite),
        per_frame,
    }
}

/// One map over the checkpoints `paths` (one frame each, all of one case) out to
/// `extent_rp` particle radii: the map, the case and the summary.
pub fn radial_map_of_checkpoints(
    paths: &[PathBuf],
    extent_rp: f64,
) -> Result<(RadialMap, Case, RadialSummary), RadialError> {
    let usable = extent_rp.is_finite()
        && (SIGNATURE_SHELL_RP[1]..=1e5).contains(&extent_rp)
        && (4.0 * extent_rp).fract() == 0.0;
    if !usable {
        return Err(RadialError::Extent { extent: extent_rp });
    }
    let first = paths.first().ok_or(RadialError::NoCheckpoints)?;
    let mut case: Option<(Case, String)> = None;
    let mut total: Option<RadialMap> = None;
    let mut frames = Vec::new();
    let mut times = Vec::new();
    let (mut beads, mut height) = (0, 0.0);
    for path in paths {
        let ck = Checkpoint::read(path)?;
        let this = ck.case(path)?;
        let hash = case_hash(&this);
        let case = match &case {
            Some((c, expected)) => {
                if *expected != hash {
                    return Err(RadialError::OtherCase {
                        path: path.clone(),
                        first: first.clone(),
                        found: hash,
                        expected: expected.clone(),
                    });
                }
                c
            }
            None => &case.insert((this, hash)).0,
        };
        let frame_err = |source: RunError| RadialError::Frame {
            path: path.clone(),
            source,
        };
        let positions = ck.state.engine.state().positions();
        let domain = column_domain(case).map_err(frame_err)?;
        let mut map = radial_map_of(case, extent_rp).map_err(frame_err)?;
        add_radial_frame_of(&mut map, positions, case, &domain).map_err(frame_err)?;
        if frames.is_empty() {
            beads = positions.len();
        }
        height = bed_height_95(positions, case).map_err(frame_err)?;
        match &mut total {
            Some(t) => t.merge(&map).map_err(|e| frame_err(RunError::from(e)))?,
            None => total = Some(map.clone()),
        }
        frames.push(map);
        times.push(ck.state.fluid.time);
    }
    let (Some(total), Some((case, _))) = (total, case) else {
        return Err(RadialError::NoCheckpoints);
    };
    let r_p = case.particles.radius;
    if total.centres == 0 {
        let files = match paths.len() {
            1 => first.display().to_string(),
            n => format!("{} and {} other checkpoint(s)", first.display(), n - 1),
        };
        return Err(RadialError::Empty {
            files,
            beads,
            frames: frames.len(),
            extent: extent_rp,
            reach_mm: extent_rp * r_p * 1e3,
            width: case.column.width,
            depth: case.column.depth,
            height,
        });
    }
    let axis = radial_axis(&case).normalize();
    let from_field = case.magnetic_field.enabled && Vec3::from(case.magnetic_field.b0).norm() > 0.0;
    let summary = RadialSummary {
        frames: frames.len(),
        centres: total.centres,
        r_max_rp: extent_rp,
        r_p_m: r_p,
        axis: [axis.x, axis.y, axis.z],
        axis_from: if from_field { "b0" } else { "y" }.to_string(),
        signature: signature(&total, &frames, r_p),
        checkpoints: paths.to_vec(),
        times_s: times,
    };
    Ok((total, case, summary))
}

/// `magbed radial`: the map of the checkpoints `paths` out to `extent_rp` particle radii,
/// written into `out` (created if missing) as `radial_map.csv`, `radial_map.png` and
/// `radial_summary.json`.
pub fn write_radial(
    paths: &[PathBuf],
    extent_rp: f64,
    out: &Path,
) -> Result<RadialSummary, RadialError> {
    let (map, _, summary) = radial_map_of_checkpoints(paths, extent_rp)?;
    let output = |path: &Path| {
        let path = path.to_path_buf();
        move |e: String| RadialError::Output { path, reason: e }
    };
    std::fs::create_dir_all(out).map_err(|e| output(out)(e.to_string()))?;
    write_radial_map_of(&map, extent_rp, out).map_err(RadialError::Map)?;
    crate::output::plots::draw_radial_map(
        &out.join("radial_map.csv"),
        &out.join("radial_map.png"),
    )?;
    let json_path = out.join("radial_summary.json");
    let json =
        serde_json::to_string_pretty(&summary).map_err(|e| output(&json_path)(e.to_string()))?;
    crate::output::write_atomically(&json_path, format!("{json}\n").as_bytes())?;
    Ok(summary)
}
