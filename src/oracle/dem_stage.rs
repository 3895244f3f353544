//! The DEM stages of `magbed oracle stage` (docs/ORACLE.md): `contacts`, `dipoles` and
//! `dem_step`, run on the particle engine of a [`crate::run::coupled::Coupled`] assembled from
//! the folder's `case.toml`, its state set from the arrays, through the engine's own methods
//! ([`Engine::contact_forces`], [`Engine::magnetic_forces`], [`Engine::step`]), with the
//! particles kept in the given order ([`Engine::keep_order`]) so that every sum is formed in
//! bead order.
//!
//! The contact history's arrays: `pairs (M, 2)` bead indices (float64 holding whole numbers),
//! `springs (M, 3)` the tangential spring δ_t of each pair as seen from its first bead (m),
//! `wall_springs (N, 6, 3)` each bead's springs on the six walls (x-low, x-high, y-low,
//! y-high, z-low, z-high; m).

use std::path::Path;

use super::npy::{self, Array, Expect};
use super::stage::{Stage, StageError, flat, per_bead, vectors};
use crate::Vec3;
use crate::particles::Engine;
use crate::run::coupled::RunError;

/// A particle-particle contact history: bead indices `(a, b)` and δ_t as seen from `a`, m.
type PairHistory = (usize, usize, Vec3);

fn particles_error(stage: Stage) -> impl Fn(crate::particles::ParticleError) -> StageError {
    move |e| StageError::Run {
        stage: stage.name(),
        source: RunError::from(e),
    }
}

fn value_error(dir: &Path, array: &str, index: Vec<u64>, reason: String) -> StageError {
    StageError::Value {
        path: dir.join(format!("{array}.npy")),
        array: array.to_string(),
        index,
        reason,
    }
}

/// `pairs (M, 2)` and `springs (M, 3)` of `dir` for `n` beads: each index a whole number in
/// `0..n`, the two of a row different, no pair twice (in either order).
fn read_pairs(dir: &Path, n: usize) -> Result<Vec<PairHistory>, StageError> {
    let pairs = npy::read(dir, "pairs", &Expect::Rows(vec![2]))?;
    let springs = npy::read(dir, "springs", &Expect::Rows(vec![3]))?;
    if springs.shape[0] != pairs.shape[0] {
        return Err(StageError::Rows {
            path: dir.join("springs.npy"),
            array: "springs".into(),
            found: springs.shape[0],
            expected: format!("{} (one row per row of `pairs`)", pairs.shape[0]),
        });
    }
    let mut out = Vec::with_capacity(pairs.shape[0] as usize);
    let mut seen = std::collections::BTreeMap::new();
    for (m, (p, s)) in pairs
        .data
        .chunks_exact(2)
        .zip(springs.data.chunks_exact(3))
        .enumerate()
    {
        let mut ij = [0usize; 2];
        for c in 0..2 {
            let v = p[c];
            if !(v >= 0.0 && v.fract() == 0.0 && v < n as f64) {
                return Err(value_error(
                    dir,
                    "pairs",
                    vec![m as u64, c as u64],
                    format!("{v} is not a bead index (a whole number in 0..{n})"),
                ));
            }
            ij[c] = v as usize;
        }
        if ij[0] == ij[1] {
            return Err(value_error(
                dir,
                "pairs",
                vec![m as u64],
                format!("bead {} paired with itself", ij[0]),
            ));
        }
        let key = (ij[0].min(ij[1]), ij[0].max(ij[1]));
        if let Some(first) = seen.insert(key, m) {
            return Err(value_error(
                dir,
                "pairs",
                vec![m as u64],
                format!(
                    "the pair ({}, {}) is already row {first} (a pair's history is given once)",
                    ij[0], ij[1]
                ),
            ));
        }
        out.push((ij[0], ij[1], Vec3::new(s[0], s[1], s[2])));
    }
    Ok(out)
}

/// `wall_springs (N, 6, 3)` of `dir`.
fn read_wall_springs(dir: &Path, n: usize) -> Result<Vec<[Vec3; 6]>, StageError> {
    let a = per_bead(dir, "wall_springs", &[6, 3], n)?;
    Ok(a.data
        .chunks_exact(18)
        .map(|row| std::array::from_fn(|w| Vec3::new(row[3 * w], row[3 * w + 1], row[3 * w + 2])))
        .collect())
}

/// The history outputs: `pairs`, `springs` (the overlapping pairs at `x`, the positions the
/// contacts were evaluated at) and `wall_springs`.
fn history_outputs(engine: &Engine, x: &[Vec3]) -> Vec<(String, Array)> {
    let pairs = engine.overlapping_contacts(x);
    let m = pairs.len();
    let ij: Vec<f64> = pairs
        .iter()
        .flat_map(|&(i, j, _)| [i as f64, j as f64])
        .collect();
    let springs: Vec<Vec3> = pairs.iter().map(|p| p.2).collect();
    let walls = engine.state().wall_histories();
    let w: Vec<f64> = walls
        .iter()
        .flat_map(|row| row.iter().flat_map(|h| [h[0], h[1], h[2]]))
        .collect();
    vec![
        ("pairs".to_string(), Array::new(&[m, 2], ij)),
        ("springs".to_string(), Array::new(&[m, 3], flat(&springs))),
        (
            "wall_springs".to_string(),
            Array::new(&[walls.len(), 6, 3], w),
        ),
    ]
}

/// The beads' velocities, spins and contact histories from `dir` into `engine` (positions
/// already set), the order kept.
fn set_state(engine: &mut Engine, dir: &Path, stage: Stage) -> Result<(), StageError> {
    let n = engine.state().len();
    let v = vectors(&per_bead(dir, "velocities", &[3], n)?);
    let omega = vectors(&per_bead(dir, "spins", &[3], n)?);
    let pairs = read_pairs(dir, n)?;
    let walls = read_wall_springs(dir, n)?;
    engine.keep_order();
    let st = engine.state_mut();
    st.velocities_mut().copy_from_slice(&v);
    st.spins_mut().copy_from_slice(&omega);
    engine
        .set_contact_histories(&pairs, &walls)
        .map_err(particles_error(stage))
}

/// The moments of `dir` (`moments (N, 3)`, A·m²) into `engine` when its dipoles interact
/// (the starting guess of the solve; then required), else not read.
fn set_moments(engine: &mut Engine, dir: &Path, stage: Stage) -> Result<(), StageError> {
    let interacting = engine
        .config()
        .magnetics
        .is_some_and(|m| matches!(m.model, crate::particles::DipoleModel::Interacting { .. }));
    if interacting {
        let n = engine.state().len();
        let m = vectors(&per_bead(dir, "moments", &[3], n)?);
        engine.set_moments(&m).map_err(particles_error(stage))?;
    }
    Ok(())
}

/// The three arrays of Adams–Bashforth 2's previous step, all or none.
const PREVIOUS: [&str; 3] = [
    "previous_acceleration",
    "previous_angular_acceleration",
    "previous_velocity",
];

/// `contacts`: the contact forces and torques of the beads at their positions (the
/// engine's [`Engine::contact_forces`]) and the histories after them.
pub(super) fn contacts(
    engine: &mut Engine,
    dir: &Path,
) -> Result<Vec<(String, Array)>, StageError> {
    let stage = Stage::Contacts;
    let n = engine.state().len();
    let x = engine.state().positions().to_vec();
    set_state(engine, dir, stage)?;
    let (force, torque, _) = engine.contact_forces().map_err(particles_error(stage))?;
    let mut out = vec![
        ("force".to_string(), Array::new(&[n, 3], flat(&force))),
        ("torque".to_string(), Array::new(&[n, 3], flat(&torque))),
    ];
    out.extend(history_outputs(engine, &x));
    Ok(out)
}

/// `dipoles`: the moments and magnetic forces of the beads at their positions (the engine's
/// [`Engine::magnetic_forces`]).
pub(super) fn dipoles(engine: &mut Engine, dir: &Path) -> Result<Vec<(String, Array)>, StageError> {
    let stage = Stage::Dipoles;
    let n = engine.state().len();
    engine.keep_order();
    set_moments(engine, dir, stage)?;
    let force = engine.magnetic_forces().map_err(particles_error(stage))?;
    let moments = engine.state().moments();
    Ok(vec![
        ("force".to_string(), Array::new(&[n, 3], flat(&force))),
        ("moments".to_string(), Array::new(&[n, 3], flat(moments))),
    ])
}

/// The bead state of `dir` into `engine` (positions already set), the order kept:
/// velocities, spins, contact histories, with interacting dipoles the moments, and with
/// Adams–Bashforth 2 the previous step's arrays where given (all three or none).
pub(super) fn set_bed(engine: &mut Engine, dir: &Path, stage: Stage) -> Result<(), StageError> {
    let n = engine.state().len();
    set_state(engine, dir, stage)?;
    set_moments(engine, dir, stage)?;
    let ab2 = engine.config().integrator == crate::integrators::Integrator::AdamsBashforth2;
    if ab2
        && PREVIOUS
            .iter()
            .any(|a| dir.join(format!("{a}.npy")).exists())
    {
        // All three or none: a missing one is refused by its reading.
        let mut rows = Vec::new();
        for name in PREVIOUS {
            rows.push(vectors(&per_bead(dir, name, &[3], n)?));
        }
        engine
            .set_previous_step(&rows[0], &rows[1], &rows[2])
            .map_err(particles_error(stage))?;
    }
    Ok(())
}

/// The bed's outputs after a step: positions, velocities, spins, the step's force and
/// torque, the moments, the contact history (the pairs overlapping at `x`, the positions the
/// step's contacts were evaluated at) and with Adams–Bashforth 2 the previous step's arrays.
pub(super) fn bed_outputs(engine: &Engine, x: &[Vec3]) -> Vec<(String, Array)> {
    let st = engine.state();
    let n = st.len();
    let mut out = vec![
        (
            "positions".to_string(),
            Array::new(&[n, 3], flat(st.positions())),
        ),
        (
            "velocities".to_string(),
            Array::new(&[n, 3], flat(st.velocities())),
        ),
        ("spins".to_string(), Array::new(&[n, 3], flat(st.spins()))),
        ("force".to_string(), Array::new(&[n, 3], flat(st.forces()))),
        (
            "torque".to_string(),
            Array::new(&[n, 3], flat(st.torques())),
        ),
        (
            "moments".to_string(),
            Array::new(&[n, 3], flat(st.moments())),
        ),
    ];
    out.extend(history_outputs(engine, x));
    let ab2 = engine.config().integrator == crate::integrators::Integrator::AdamsBashforth2;
    if ab2 && let Some((a, alpha, v)) = st.previous_step() {
        for (name, rows) in PREVIOUS.into_iter().zip([a, alpha, v]) {
            out.push((name.to_string(), Array::new(&[n, 3], flat(rows))));
        }
    }
    out
}

/// `dem_step`: one engine step ([`Engine::step`]) from the state of `dir` with its external
/// force, torque and implicit drag coefficient held over the step.
pub(super) fn dem_step(
    engine: &mut Engine,
    dir: &Path,
) -> Result<Vec<(String, Array)>, StageError> {
    let stage = Stage::DemStep;
    let n = engine.state().len();
    let x = engine.state().positions().to_vec();
    set_bed(engine, dir, stage)?;
    let f_ext = vectors(&per_bead(dir, "external_force", &[3], n)?);
    let t_ext = vectors(&per_bead(dir, "external_torque", &[3], n)?);
    let k = per_bead(dir, "implicit_drag", &[], n)?.data;
    if let Some(i) = k.iter().position(|&v| v < 0.0) {
        return Err(value_error(
            dir,
            "implicit_drag",
            vec![i as u64],
            format!("{} is negative (K ≥ 0 kg/s; 0 for none)", k[i]),
        ));
    }
    {
        let (f, t) = engine.external_mut();
        f.copy_from_slice(&f_ext);
        t.copy_from_slice(&t_ext);
    }
    engine.implicit_drag_mut().copy_from_slice(&k);
    engine.step().map_err(particles_error(stage))?;
    Ok(bed_outputs(engine, &x))
}
