//! `magbed conformance write DIR` and `magbed conformance check DIR --candidate OUT`: a suite
//! of small seeded cases, each stage's inputs, magbed's reference outputs and a tolerance per
//! quantity with its reason; and the comparison of another implementation's outputs with
//! them (docs/ORACLE.md).
//!
//! The suite's layout: `DIR/suite.json` (the cases, their stages and the tolerances),
//! `DIR/<case>/<stage>/input/` (`case.toml`, `parameters.json`, the input arrays) and
//! `DIR/<case>/<stage>/reference/` (the outputs of [`super::stage::run`]). A candidate writes
//! `OUT/<case>/<stage>/<output>.npy`. Written twice, the suite is the same bytes.

use std::path::{Path, PathBuf};

use super::npy::{self, Array, Expect};
use super::stage::{self, Stage, StageError};
use crate::Vec3;
use crate::case::Case;
use crate::particles::state::SplitMix64;

/// The suite's format, in `suite.json`.
pub const FORMAT: u32 = 1;

/// How close a candidate's output must be: `|c − r| ≤ atol + rtol |r|` element by element.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Tolerance {
    /// The output array's name.
    pub output: String,
    /// Absolute tolerance, in the array's unit.
    pub atol: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Why these numbers.
    pub why: String,
}

/// One stage of a case in the suite.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SuiteStage {
    /// The stage ([`Stage::name`]).
    pub stage: String,
    /// Each output's tolerance.
    pub outputs: Vec<Tolerance>,
}

/// One case of the suite.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SuiteCase {
    /// The folder name.
    pub case: String,
    /// What it exercises.
    pub description: String,
    /// Its stages, in App. B.2's order.
    pub stages: Vec<SuiteStage>,
}

/// `suite.json`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Suite {
    /// [`FORMAT`].
    pub format: u32,
    /// The magbed version that wrote it.
    pub magbed_version: String,
    /// How to compare (the rule of [`Tolerance`]).
    pub rule: String,
    /// The cases.
    pub cases: Vec<SuiteCase>,
}

/// Why a suite could not be written or checked.
#[derive(Debug, thiserror::Error)]
pub enum ConformanceError {
    /// A stage of the suite.
    #[error(transparent)]
    Stage(#[from] StageError),
    /// An array.
    #[error(transparent)]
    Array(#[from] npy::ArrayError),
    /// A file or folder.
    #[error("{path}: {reason}")]
    File {
        /// The path.
        path: PathBuf,
        /// Why.
        reason: String,
    },
}

fn file_error(path: &Path, e: impl std::fmt::Display) -> ConformanceError {
    ConformanceError::File {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

// ---------------------------------------------------------------------------------------
// The cases.

/// The beads of the suite: the thesis's (App. B.4), r = 1.315 mm.
const RADIUS: f64 = 0.001315;

/// The base case of the suite: the embedded default case's liquid, beads and method in a
/// small column of 5 mm cells.
fn base_case(name: &str, n: usize, cells: [usize; 3], cell_ratio: usize) -> Case {
    let mut case = Case::default_case();
    case.name = format!("conformance: {name}");
    case.particles.count = n;
    case.particles.radius = RADIUS;
    case.column.cells = cells;
    case.column.cell_ratio = cell_ratio;
    case.column.width = cells[0] as f64 * 0.005;
    case.column.height = cells[1] as f64 * 0.005;
    case.column.depth = cells[2] as f64 * 0.005;
    case.method.initial_positions = crate::case::InitialPositions::ClosePack;
    case
}

/// The beads of `straddling`: on cell faces, edges and corners, through the walls, in the
/// column's corner, touching pairs (m).
fn straddling_beads() -> Vec<Vec3> {
    let r = RADIUS;
    let h = 0.005;
    vec![
        Vec3::new(h, 1.5 * h, 0.5 * h),       // centre on an x-face
        Vec3::new(h, 2.0 * h, 0.5 * h),       // on an x–y edge
        Vec3::new(h, 3.0 * h, h),             // on a cell corner
        Vec3::new(r, r, r),                   // in the column's corner, touching 3 walls
        Vec3::new(0.4 * r, 4.5 * h, 1.5 * h), // through the wall x = 0
        Vec3::new(3.5 * h, 0.3 * r, 1.5 * h), // through the inlet plane
        Vec3::new(4.0 * h - 0.5 * r, 5.8 * h, 2.0 * h - 0.2 * r), // through x = a and z = b
        Vec3::new(2.5 * h - r, 4.0 * h, 0.5 * h), // a touching pair across a face
        Vec3::new(2.5 * h + r, 4.0 * h, 0.5 * h),
        Vec3::new(1.5 * h, 5.5 * h - r, 1.5 * h), // a touching pair along y
        Vec3::new(1.5 * h, 5.5 * h + r, 1.5 * h),
    ]
}

/// The beads of `dense`: a cluster of touching beads filling one cell (the cell near
/// ε 0.3 of [`dense_case`]'s description), and a few around it.
fn dense_beads() -> Vec<Vec3> {
    let c = Vec3::new(0.0075, 0.0075, 0.0075);
    let s = 0.8 * RADIUS;
    let mut x = Vec::new();
    for dx in [-1.0, 1.0] {
        for dy in [-1.0, 1.0] {
            for dz in [-1.0, 1.0] {
                x.push(c + Vec3::new(dx, dy, dz) * s);
            }
        }
    }
    x.push(c);
    x.push(Vec3::new(0.0025, 0.0075, 0.0075));
    x.push(Vec3::new(0.0075, 0.0125, 0.0025));
    x
}

fn random_in(rng: &mut SplitMix64, lo: Vec3, hi: Vec3) -> Vec3 {
    Vec3::new(
        lo[0] + (hi[0] - lo[0]) * rng.next_f64(),
        lo[1] + (hi[1] - lo[1]) * rng.next_f64(),
        lo[2] + (hi[2] - lo[2]) * rng.next_f64(),
    )
}

fn random_beads(rng: &mut SplitMix64, n: usize, case: &Case) -> Vec<Vec3> {
    let c = &case.column;
    let lo = Vec3::new(RADIUS, RADIUS, RADIUS) * 0.5;
    let hi = Vec3::new(c.width, c.height, c.depth) - lo;
    (0..n).map(|_| random_in(rng, lo, hi)).collect()
}

/// A smooth velocity field with a seeded perturbation at every node (m/s): about
/// 0.05 m/s upward plus swirl, so that slips, shear and vorticity are all non-zero.
fn velocity_fields(rng: &mut SplitMix64, case: &Case) -> [Array; 3] {
    velocity_fields_scaled(rng, case, 1.0)
}

/// [`velocity_fields`] with the seeded perturbation scaled by `noise` (1: ±2 mm/s).
fn velocity_fields_scaled(rng: &mut SplitMix64, case: &Case, noise: f64) -> [Array; 3] {
    let g = crate::fluid::Grid {
        cells: case.column.cells,
        spacing: [0.005; 3],
    };
    std::array::from_fn(|d| {
        let dims = g.face_dims(d);
        let mut data = Vec::with_capacity(dims.iter().product());
        for i in 0..dims[0] {
            for j in 0..dims[1] {
                for k in 0..dims[2] {
                    let (x, y, z) = (i as f64 * 0.005, j as f64 * 0.005, k as f64 * 0.005);
                    let base = match d {
                        0 => 0.02 * (300.0 * y).sin() * (200.0 * z).cos(),
                        1 => 0.05 + 0.03 * (250.0 * x).cos() * (150.0 * z).sin(),
                        _ => 0.015 * (180.0 * x + 120.0 * y).sin(),
                    };
                    data.push(base + noise * 0.004 * (rng.next_f64() - 0.5));
                }
            }
        }
        Array::new(&dims, data)
    })
}

fn voidage_input(rng: &mut SplitMix64, case: &Case) -> Array {
    let dims = [
        case.column.cells[0] + 2,
        case.column.cells[1] + 2,
        case.column.cells[2] + 2,
    ];
    let n = dims.iter().product();
    Array::new(&dims, (0..n).map(|_| 0.4 + 0.55 * rng.next_f64()).collect())
}

fn vectors_array(v: &[Vec3]) -> Array {
    Array::new(
        &[v.len(), 3],
        v.iter().flat_map(|x| [x[0], x[1], x[2]]).collect(),
    )
}

/// The per-bead inputs of `force_branches`: each row picks a branch of the fluid-force
/// table (ε, u, ∇×u, v, ω).
fn branch_rows() -> Vec<(f64, Vec3, Vec3, Vec3, Vec3)> {
    let z = Vec3::zeros();
    let up = Vec3::new(0.0, 0.05, 0.0);
    vec![
        // no slip: no drag, no lift; spin gives torque only
        (
            0.5,
            up,
            Vec3::new(0.0, 0.0, 3.0),
            up,
            Vec3::new(1.0, 0.0, 0.0),
        ),
        // slip, no vorticity, no spin: drag only
        (0.45, up, z, z, z),
        // slip with shear inside Mei's range (Λ between 0.005 and 0.4)
        (
            0.6,
            up,
            Vec3::new(0.0, 0.0, 4.0),
            Vec3::new(0.0, 0.01, 0.0),
            z,
        ),
        // shear outside Mei's range (Λ > 0.4): the Saffman–Mei lift left out, Magnus kept
        (
            0.6,
            up,
            Vec3::new(0.0, 0.0, 400.0),
            Vec3::new(0.0, 0.01, 0.0),
            Vec3::new(0.0, 0.0, 50.0),
        ),
        // spin with Re_ω < 20: the low-Re torque
        (
            0.7,
            up,
            Vec3::new(1.0, 0.0, 0.0),
            z,
            Vec3::new(0.0, 0.0, 2.0),
        ),
        // Re_ω between 20 and 1000: Dennis
        (0.7, up, z, z, Vec3::new(0.0, 40.0, 30.0)),
        // Re_ω beyond 1000: Dennis carried on
        (0.8, up, z, z, Vec3::new(0.0, 0.0, 1200.0)),
        // a dense cell (ε 0.3) and an oblique slip
        (
            0.3,
            Vec3::new(0.01, 0.08, -0.02),
            Vec3::new(2.0, -1.0, 0.5),
            Vec3::new(-0.005, 0.0, 0.004),
            Vec3::new(3.0, -2.0, 1.0),
        ),
        // a nearly empty cell (ε 0.99)
        (
            0.99,
            Vec3::new(0.0, 0.1, 0.0),
            Vec3::new(0.0, 0.0, -1.5),
            z,
            Vec3::new(0.0, 0.0, 0.5),
        ),
    ]
}

/// The interpolation stage of beads at `x` in the fields `u`, `eps_old` and `eps`.
fn interpolation_stage(
    x: &[Vec3],
    [ux, uy, uz]: [Array; 3],
    eps_old: Array,
    eps: Array,
) -> (Stage, Vec<(String, Array)>) {
    (
        Stage::Interpolation,
        vec![
            ("positions".into(), vectors_array(x)),
            ("u_x".into(), ux),
            ("u_y".into(), uy),
            ("u_z".into(), uz),
            ("eps_old".into(), eps_old),
            ("eps".into(), eps),
        ],
    )
}

/// A case's stages with their input arrays (by name) before the references are computed.
struct Planned {
    name: &'static str,
    description: String,
    case: Case,
    stages: Vec<(Stage, Vec<(String, Array)>)>,
}

fn planned() -> Result<Vec<Planned>, ConformanceError> {
    let mut out = Vec::new();

    // 1. straddling: cell_ratio 1, hand-placed beads.
    let case = base_case("straddling", 11, [4, 6, 2], 1);
    let x = straddling_beads();
    let mut rng = SplitMix64::new(2101);
    let u = velocity_fields(&mut rng, &case);
    let eps = voidage_input(&mut rng, &case);
    let eps_old = voidage_input(&mut rng, &case);
    let [ux, uy, uz] = u;
    out.push(Planned {
        name: "straddling",
        description: "11 beads placed by hand in a 4 × 6 × 2-cell column of 5 mm: centres on a cell face, an edge and a corner; one in the column's corner touching three walls; through the wall x = 0, the inlet plane, and the walls x = a and z = b at once; two touching pairs. Random fields for the interpolation.".into(),
        case,
        stages: vec![
            (Stage::Voidage, vec![("positions".into(), vectors_array(&x))]),
            interpolation_stage(&x, [ux, uy, uz], eps_old, eps),
        ],
    });

    // 2. dense: a crowded cell.
    let case = base_case("dense", 11, [3, 3, 3], 1);
    out.push(Planned {
        name: "dense",
        description: "9 overlapping beads packed around the centre of cell (2, 2, 2) of a 3 × 3 × 3-cell column (the cell's ε about 0.3) and 2 more: a crowded cell of soft spheres.".into(),
        stages: vec![(Stage::Voidage, vec![("positions".into(), vectors_array(&dense_beads()))])],
        case,
    });

    // 3. random_coarse: 10 mm voidage cells, random beads and fields; the interpolation's
    //    outputs feed the fluid forces (the chain a sub-step runs).
    let mut case = base_case("random_coarse", 60, [4, 8, 4], 2);
    case.method.lift = true;
    let mut rng = SplitMix64::new(2102);
    let x = random_beads(&mut rng, 60, &case);
    let [ux, uy, uz] = velocity_fields(&mut rng, &case);
    let eps = voidage_input(&mut rng, &case);
    let eps_old = voidage_input(&mut rng, &case);
    let v: Vec<Vec3> = (0..60)
        .map(|_| {
            random_in(
                &mut rng,
                Vec3::new(-0.02, -0.02, -0.02),
                Vec3::new(0.02, 0.06, 0.02),
            )
        })
        .collect();
    let omega: Vec<Vec3> = (0..60)
        .map(|_| {
            random_in(
                &mut rng,
                Vec3::new(-30.0, -30.0, -30.0),
                Vec3::new(30.0, 30.0, 30.0),
            )
        })
        .collect();
    out.push(Planned {
        name: "random_coarse",
        description: "60 beads at seeded random places in a 4 × 8 × 4-cell column with 10 mm voidage cells (cell_ratio 2); seeded random fields; the fluid forces from the interpolation's reference outputs and seeded random bead velocities and spins, with lift; the reactions of those forces on the fluid's nodes (zero-gradient boundary: the ghosts' shares folded in).".into(),
        case,
        stages: vec![
            (Stage::Voidage, vec![("positions".into(), vectors_array(&x))]),
            interpolation_stage(&x, [ux, uy, uz], eps_old, eps),
            (
                Stage::FluidForces,
                vec![
                    ("velocities".into(), vectors_array(&v)),
                    ("spins".into(), vectors_array(&omega)),
                ],
            ),
            (Stage::Reaction, vec![]),
        ],
    });

    // 4. force_branches: one bead a branch of the fluid-force table, with the chaining
    //    correction (a field of 60 A's 0.0153 T).
    let rows = branch_rows();
    let mut case = base_case("force_branches", rows.len(), [2, 2, 2], 1);
    case.method.lift = true;
    case.method.drag_correction = true;
    case.magnetic_field.enabled = true;
    case.magnetic_field.b0 = [0.0, 0.0153, 0.0];
    let get = |f: fn(&(f64, Vec3, Vec3, Vec3, Vec3)) -> Vec3| {
        vectors_array(&rows.iter().map(f).collect::<Vec<_>>())
    };
    out.push(Planned {
        name: "force_branches",
        description: "One bead for each branch of the fluid-force table: no slip; slip without shear or spin; shear inside and outside Mei's range; Re_ω below 20, between 20 and 1000, beyond 1000; ε 0.3 with an oblique slip; ε 0.99. With the chaining correction (B0 = 0.0153 T along the flow).".into(),
        stages: vec![(
            Stage::FluidForces,
            vec![
                ("voidage".into(), Array::new(&[rows.len()], rows.iter().map(|r| r.0).collect())),
                ("fluid_velocity".into(), get(|r| r.1)),
                ("fluid_vorticity".into(), get(|r| r.2)),
                ("velocities".into(), get(|r| r.3)),
                ("spins".into(), get(|r| r.4)),
            ],
        )],
        case,
    });

    // 5.–7. The DEM stages: the suite's case with the default case's field (0.0153 T along
    //    the flow, non-interacting dipoles) and contact laws.
    let mut case = base_case("contact_edges", 0, [3, 4, 3], 1);
    let law = |c: &Case| {
        let p = &c.collision.pair;
        (p.k_n, p.k_t, p.friction)
    };
    let beads = contact_edges(RADIUS, law(&case));
    case.particles.count = beads.x.len();
    let mut rng = SplitMix64::new(2105);
    out.push(Planned {
        name: "contact_edges",
        description: "Contacts placed by hand in a 3 × 4 × 3-cell column of 5 mm: two beads touching at rest (overlap 20 µm, no history); a pair mid-slide (a spring of 1.5 times the Coulomb limit and a slip along it: it slides and the spring is truncated to γ|F_n|/k_t); a pair at rest with an oblique normal and a spring at 0.97 of the limit (it sticks); an old spring out of the tangent plane, rotated back, with normal and tangential slip and spins, given from the pair's second bead; a separated pair and a far pair with springs (dropped); a bead on the wall x = 0 spinning; a bead in the corner on three walls sliding on the floor; a bead on the wall x = a touching another. The field on.".into(),
        stages: beads.stages(&mut rng, body_force_of(&case)),
        case,
    });

    let mut case = base_case("dipole_chain", 0, [3, 6, 3], 1);
    let beads = dipole_chain(RADIUS);
    case.particles.count = beads.x.len();
    let mut rng = SplitMix64::new(2106);
    out.push(Planned {
        name: "dipole_chain",
        description: "Dipoles in the field of 60 A (0.0153 T along y) in a 3 × 6 × 3-cell column of 5 mm: a chain of five beads along the field touching (overlap 1 µm), a bead side by side with its middle 0.3 mm apart, a bead at 45° above its top at 2.2 d_p, and one beyond the cutoff of 6 r_p from all.".into(),
        stages: beads.stages(&mut rng, body_force_of(&case)),
        case,
    });

    let mut case = base_case("contact_pack", 0, [3, 3, 3], 1);
    let mut rng = SplitMix64::new(2107);
    let beads = contact_pack(&mut rng, 40, RADIUS, law(&case))?;
    case.particles.count = beads.x.len();
    out.push(Planned {
        name: "contact_pack",
        description: "40 beads of a close pack compressed by 0.4 % (overlaps about 10 µm, up to 12 contacts a bead) and jittered, seeded velocities and spins, every contact with a seeded spring of 0.2–0.85 or 1.2–2 times its Coulomb limit in a seeded direction (sticking and sliding), and springs of a few pairs that do not touch; the field on.".into(),
        stages: beads.stages(&mut rng, body_force_of(&case)),
        case,
    });

    // 8. fluid_column: the fluid step's assembly and the step itself, its solves run to
    //    their round-off floor.
    let mut case = base_case("fluid_column", 0, [4, 6, 3], 1);
    case.timeline.clear();
    case.iterations = crate::case::Iterations {
        x: FLUID_CAPS[0],
        y: FLUID_CAPS[0],
        z: FLUID_CAPS[0],
        pressure_correction: FLUID_CAPS[1],
        accept_cap: true,
    };
    let never = crate::case::Residuals {
        ux: 1e-300,
        uy: 1e-300,
        uz: 1e-300,
        mass: 1e-300,
    };
    case.tolerances = crate::case::Tolerances {
        absolute: never.clone(),
        normalized: never,
    };
    let mut rng = SplitMix64::new(2108);
    let inputs = fluid_inputs(&mut rng, &case);
    out.push(Planned {
        name: "fluid_column",
        description: format!(
            "The fluid step's assembly (coefficients) and the whole step (fluid_step) in a 4 × 6 × 3-cell column of 5 mm, water, Δt_f = 0.01 s, the uniform inlet of 0.0287 m/s, the thesis's K-3 formulation: seeded fields (ε 0.4–0.95 with ε_old within ±0.01 of it, a discretely solenoidal swirl of up to 0.08 m/s plus ±1 mm/s of seeded noise, a near-hydrostatic P with the outlet row at P0 = 0, particle forces of ±50 µN and implicit coefficients K of 0–1 mN·s/m on the unknown nodes). Every SOR solve runs to its cap ({} sweeps of each momentum equation, {} of P'; tolerances 1e-300, so none stops early), far beyond the sweeps that bring its residual to the round-off floor, so the outputs are the solves' converged values to round-off",
            FLUID_CAPS[0], FLUID_CAPS[1]
        ),
        stages: vec![(Stage::Coefficients, inputs.clone()), (Stage::FluidStep, inputs)],
        case: case.clone(),
    });

    // 9. coupled_column: one whole coupled fluid step, the bed of contact_pack's kind in
    //    fluid_column's column with its solves run to their caps.
    case.name = "conformance: coupled_column".into();
    case.control.dt_ratio = COUPLED_SUBSTEPS;
    let mut rng = SplitMix64::new(2109);
    let mut beads = contact_pack(&mut rng, 20, RADIUS, law(&case))?;
    let mut u = || rng.next_f64() - 0.5;
    // A bead resting on the floor, sliding, and one on the wall x = 0, away from the pack.
    let on_floor = beads.add(
        Vec3::new(0.017, RADIUS - 5e-6, 0.005),
        Vec3::new(2e-3, 0.0, 1e-3),
        Vec3::new(u(), u(), u()) * 4.0,
    );
    beads.walls[on_floor][2] = Vec3::new(1e-6, 0.0, -0.5e-6);
    beads.add(
        Vec3::new(RADIUS - 3e-6, 0.022, 0.008),
        Vec3::new(0.0, 1e-3, 0.0),
        Vec3::new(u(), u(), u()) * 4.0,
    );
    case.particles.count = beads.x.len();
    let fluid = fluid_inputs(&mut rng, &case);
    let mut inputs = vec![
        ("positions".to_string(), vectors_array(&beads.x)),
        ("velocities".to_string(), vectors_array(&beads.v)),
        ("spins".to_string(), vectors_array(&beads.omega)),
    ];
    inputs.extend(beads.history_arrays());
    inputs.extend(
        fluid.into_iter().filter(|(name, _)| {
            ["p", "u_x", "u_y", "u_z", "eps", "clock"].contains(&name.as_str())
        }),
    );
    out.push(Planned {
        name: "coupled_column",
        description: format!(
            "One coupled fluid step ({COUPLED_SUBSTEPS} sub-steps of voidage, interpolation, fluid forces, DEM step and reaction, then the fluid step) in fluid_column's column with seeded fields of its kind and its solver settings (every SOR solve to its cap), Δt_f = 2 Δt = 0.4 ms: 20 beads of a close pack compressed by 0.4 % with seeded springs (sticking and sliding) as contact_pack's, a bead sliding on the floor with a wall spring, a bead on the wall x = 0; the field on, the chaining correction, lift and torque, App. B.2's explicit coupling, forward Euler"
        ),
        stages: vec![(Stage::CoupledStep, inputs)],
        case,
    });
    Ok(out)
}

/// An upper bound of a bead's drag coefficient `K = |F_D|/|u − v|` in `coupled_column`,
/// kg/s (measured below 2e-4 by tests/conformance.rs).
const COUPLED_DRAG_COEFFICIENT: f64 = 1e-3;

/// The particle sub-steps of `coupled_column`'s fluid step (`DTRATIO`).
const COUPLED_SUBSTEPS: usize = 2;

/// The SOR caps of `fluid_column` (each momentum equation, the pressure correction).
const FLUID_CAPS: [usize; 2] = [300, 3000];

/// The inputs of the fluid stages for `case` (see `fluid_column`'s description).
fn fluid_inputs(rng: &mut SplitMix64, case: &Case) -> Vec<(String, Array)> {
    let cells = case.column.cells;
    let g = crate::fluid::Grid {
        cells,
        spacing: [0.005; 3],
    };
    let [ux, uy, uz] = velocity_fields_scaled(rng, case, 0.5);
    let eps = voidage_input(rng, case);
    let mut eps_old = eps.clone();
    for v in &mut eps_old.data {
        *v = (*v + 0.02 * (rng.next_f64() - 0.5)).min(1.0);
    }
    let dims = g.cell_dims();
    let rho_g = case.fluid.density * 9.81;
    let mut p = Vec::with_capacity(dims.iter().product());
    for _ in 0..dims[0] {
        for j in 0..dims[1] {
            for _ in 0..dims[2] {
                let depth = (cells[1] as f64 - j as f64) * 0.005;
                let v = if j == cells[1] {
                    0.0
                } else {
                    1.2 * rho_g * depth + 2.0 * (rng.next_f64() - 0.5)
                };
                p.push(v);
            }
        }
    }
    let mut out = vec![
        ("p".to_string(), Array::new(&dims, p)),
        ("u_x".to_string(), ux),
        ("u_y".to_string(), uy),
        ("u_z".to_string(), uz),
        ("eps".to_string(), eps),
        ("eps_old".to_string(), eps_old),
    ];
    let mut unknown_field = |d: usize, size: f64, signed: bool| {
        let dims = g.face_dims(d);
        let (lo, hi) = g.velocity_box(d);
        let mut data = Vec::with_capacity(dims.iter().product());
        for i in 0..dims[0] {
            for j in 0..dims[1] {
                for k in 0..dims[2] {
                    let n = [i, j, k];
                    let inside = (0..3).all(|a| lo[a] <= n[a] && n[a] <= hi[a]);
                    let r = rng.next_f64();
                    let v = if !inside {
                        0.0
                    } else if signed {
                        size * (2.0 * r - 1.0)
                    } else {
                        size * r
                    };
                    data.push(v);
                }
            }
        }
        Array::new(&dims, data)
    };
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        out.push((format!("force_{axis}"), unknown_field(d, 5e-5, true)));
    }
    for (d, axis) in ["x", "y", "z"].into_iter().enumerate() {
        out.push((format!("coefficient_{axis}"), unknown_field(d, 1e-3, false)));
    }
    let dt_f = case.control.dt * case.control.dt_ratio as f64;
    let steps = 5.0;
    out.push((
        "clock".to_string(),
        Array::new(&[3], vec![steps * dt_f, 0.0, steps]),
    ));
    out
}

// ---------------------------------------------------------------------------------------
// The DEM cases.

/// The beads of a DEM case: positions (m), velocities (m/s), spins (rad/s), the pair
/// histories `(a, b, δ_t seen from a)` (m) and the wall histories (m).
struct Beads {
    x: Vec<Vec3>,
    v: Vec<Vec3>,
    omega: Vec<Vec3>,
    pairs: Vec<(usize, usize, Vec3)>,
    walls: Vec<[Vec3; 6]>,
}

impl Beads {
    fn new() -> Self {
        Beads {
            x: Vec::new(),
            v: Vec::new(),
            omega: Vec::new(),
            pairs: Vec::new(),
            walls: Vec::new(),
        }
    }

    /// Adds a bead; returns its index.
    fn add(&mut self, x: Vec3, v: Vec3, omega: Vec3) -> usize {
        self.x.push(x);
        self.v.push(v);
        self.omega.push(omega);
        self.walls.push([Vec3::zeros(); 6]);
        self.x.len() - 1
    }

    /// Adds two beads of radius `r` around `c` along the unit `n` overlapping by `overlap`
    /// (m; negative: a gap), the first at `c − n (r − overlap/2)`; returns their indices.
    fn pair(
        &mut self,
        c: Vec3,
        n: Vec3,
        overlap: f64,
        r: f64,
        v: [Vec3; 2],
        omega: [Vec3; 2],
    ) -> (usize, usize) {
        let h = r - 0.5 * overlap;
        let a = self.add(c - h * n, v[0], omega[0]);
        let b = self.add(c + h * n, v[1], omega[1]);
        (a, b)
    }

    /// The contact-history arrays.
    fn history_arrays(&self) -> Vec<(String, Array)> {
        let m = self.pairs.len();
        let ij = self
            .pairs
            .iter()
            .flat_map(|&(a, b, _)| [a as f64, b as f64])
            .collect();
        let springs: Vec<Vec3> = self.pairs.iter().map(|p| p.2).collect();
        let w = self
            .walls
            .iter()
            .flat_map(|row| row.iter().flat_map(|h| [h[0], h[1], h[2]]))
            .collect();
        vec![
            ("pairs".into(), Array::new(&[m, 2], ij)),
            ("springs".into(), vectors_array(&springs)),
            (
                "wall_springs".into(),
                Array::new(&[self.walls.len(), 6, 3], w),
            ),
        ]
    }

    /// The stages `contacts`, `dipoles` and `dem_step` of these beads, each with every
    /// input given (so none is taken from an earlier stage's outputs); `dem_step`'s external
    /// force is `−0.9` of the body force `body` (N) plus a seeded ±1 µN, its torque a seeded
    /// ±0.1 nN·m, its implicit drag coefficient a seeded 0 … 1 mN·s/m (what a sub-step
    /// hands over from the fluid).
    fn stages(&self, rng: &mut SplitMix64, body: Vec3) -> Vec<(Stage, Vec<(String, Array)>)> {
        let n = self.x.len();
        let mut state = vec![
            ("positions".to_string(), vectors_array(&self.x)),
            ("velocities".to_string(), vectors_array(&self.v)),
            ("spins".to_string(), vectors_array(&self.omega)),
        ];
        state.extend(self.history_arrays());
        let mut r = || rng.next_f64() - 0.5;
        let f: Vec<Vec3> = (0..n)
            .map(|_| -0.9 * body + Vec3::new(r(), r(), r()) * 2e-6)
            .collect();
        let t: Vec<Vec3> = (0..n).map(|_| Vec3::new(r(), r(), r()) * 2e-10).collect();
        let k: Vec<f64> = (0..n).map(|_| 1e-3 * (r() + 0.5)).collect();
        let mut step = state.clone();
        step.push(("external_force".into(), vectors_array(&f)));
        step.push(("external_torque".into(), vectors_array(&t)));
        step.push(("implicit_drag".into(), Array::new(&[n], k)));
        vec![
            (Stage::Contacts, state),
            (
                Stage::Dipoles,
                vec![("positions".into(), vectors_array(&self.x))],
            ),
            (Stage::DemStep, step),
        ]
    }
}

/// The body force `m_p g − V_p ρf g` (N) of the suite's beads in `case` (for the external
/// force that nearly balances it; the reference is computed by the engine).
fn body_force_of(case: &Case) -> Vec3 {
    let p = &case.particles;
    let v = 4.0 / 3.0 * std::f64::consts::PI * p.radius.powi(3);
    Vec3::from(case.gravity.g) * (v * (p.density - case.fluid.density))
}

/// `contact_edges`: hand-placed contacts, one per edge of the contact law (see its
/// description); `law` the pair law's `(k_n, k_t, γ)`.
fn contact_edges(r: f64, (k_n, k_t, gamma): (f64, f64, f64)) -> Beads {
    let mm = 1e-3;
    let z = Vec3::zeros();
    let at = |x: f64, y: f64, zz: f64| Vec3::new(x * mm, y * mm, zz * mm);
    // The spring length at the Coulomb limit of a pair at rest with overlap δ: γ k_n δ / k_t.
    let limit = |delta: f64| gamma * k_n * delta / k_t;
    let mut b = Beads::new();
    // Touching beads at rest, overlap 20 µm, no history: the normal spring alone.
    let (a0, _) = b.pair(at(4.0, 4.0, 4.0), Vec3::x(), 2e-5, r, [z, z], [z, z]);
    // Mid-slide: a spring of 1.5 times the Coulomb limit and a tangential slip of 0.02 m/s
    // along it: slides, the spring truncated to γ|F_n|/k_t along the slip.
    let (p, q) = b.pair(
        at(11.0, 4.0, 4.0),
        Vec3::y(),
        1e-5,
        r,
        [Vec3::new(0.01, 0.0, 0.0), Vec3::new(-0.01, 0.0, 0.0)],
        [z, z],
    );
    b.pairs.push((p, q, Vec3::new(1.5 * limit(1e-5), 0.0, 0.0)));
    // Just below the limit: at rest, an oblique normal, a tangential spring of 0.97 of it:
    // sticks, the spring kept.
    let n = Vec3::new(1.0, 1.0, 0.0) / 2f64.sqrt();
    let (p, q) = b.pair(at(4.0, 10.0, 4.0), n, 1.5e-5, r, [z, z], [z, z]);
    b.pairs
        .push((p, q, Vec3::new(0.0, 0.0, 0.97 * limit(1.5e-5))));
    // An old spring out of the tangent plane (rotated back into it), normal and tangential
    // relative velocity, both beads spinning; given from the second bead (negated).
    let n = Vec3::new(0.48, 0.6, 0.64);
    let t = Vec3::new(0.8, -0.64, 0.0) / (0.8f64.hypot(0.64));
    let (p, q) = b.pair(
        at(11.0, 10.0, 4.0),
        n,
        1e-5,
        r,
        [
            Vec3::new(0.003, -0.004, 0.001),
            Vec3::new(-0.002, 0.001, 0.0),
        ],
        [Vec3::new(10.0, 0.0, -5.0), Vec3::new(0.0, 8.0, 3.0)],
    );
    b.pairs.push((q, p, -(0.5 * limit(1e-5)) * (t + 0.3 * n)));
    // Separated by 0.1 mm with a spring given: dropped.
    let (p, q) = b.pair(at(4.0, 16.0, 4.0), Vec3::z(), -1e-4, r, [z, z], [z, z]);
    b.pairs.push((p, q, Vec3::new(2e-6, 0.0, 0.0)));
    // A spring given for two far beads: dropped.
    b.pairs.push((a0, p, Vec3::new(0.0, 1e-6, 0.0)));
    // On the wall x = 0, overlap 15 µm, sliding down it and spinning, its spring sticking.
    let w = b.add(
        at(r / mm - 0.015, 16.0, 11.0),
        Vec3::new(-0.001, 0.002, 0.0),
        Vec3::new(0.0, 0.0, 20.0),
    );
    b.walls[w][0] = Vec3::new(0.0, 3e-6, 0.0);
    // In the corner on three walls (x = 0, the floor, z = 0), skidding along x on the floor
    // with a floor spring of twice the limit: slides on the floor.
    let c = b.add(
        Vec3::new(r - 1e-5, r - 2e-5, r - 5e-6),
        Vec3::new(0.005, 0.0, 0.0),
        z,
    );
    b.walls[c][2] = Vec3::new(2.0 * limit(2e-5), 0.0, 0.0);
    // On the wall x = 15 mm and touching a bead beside it.
    let (p, q) = b.pair(
        Vec3::new(0.015 - r + 1e-5 - (r - 5e-6), 0.016, 0.011),
        Vec3::x(),
        1e-5,
        r,
        [z, Vec3::new(0.0, 0.0, 0.002)],
        [z, Vec3::new(5.0, 0.0, 0.0)],
    );
    b.walls[q][1] = Vec3::new(0.0, 0.0, 1e-6);
    b.pairs.push((p, q, Vec3::new(0.0, 4e-7, 0.0)));
    b
}

/// `dipole_chain`: five beads in a chain along the field, one beside it, one at 45° above
/// its top, one beyond the cutoff.
fn dipole_chain(r: f64) -> Beads {
    let z = Vec3::zeros();
    let mut b = Beads::new();
    let d = 2.0 * r - 1e-6;
    let base = Vec3::new(0.0075, 0.005, 0.0075);
    for k in 0..5 {
        b.add(base + Vec3::new(0.0, k as f64 * d, 0.0), z, z);
    }
    b.add(base + Vec3::new(2.0 * r + 3e-4, 2.0 * d, 0.0), z, z);
    let top = base + Vec3::new(0.0, 4.0 * d, 0.0);
    let s = 2.2 * 2.0 * r / 2f64.sqrt();
    b.add(top + Vec3::new(0.0, s, s), z, z);
    b.add(Vec3::new(0.003, 0.027, 0.003), z, z);
    b
}

/// `contact_pack`: `n` beads of a close pack in the box `[2, 13]³` mm compressed by 0.4 %
/// towards their centroid and jittered by ±2 µm, seeded velocities (±1 mm/s) and spins (±2
/// rad/s), and for each overlapping pair a spring in a seeded direction of 0.2 … 0.85 or 1.2
/// … 2 times the Coulomb limit γ k_n δ_n/k_t (so that no contact is within 10 % of it), and
/// springs for a few pairs that do not touch.
fn contact_pack(
    rng: &mut SplitMix64,
    n: usize,
    r: f64,
    (k_n, k_t, gamma): (f64, f64, f64),
) -> Result<Beads, ConformanceError> {
    let region = crate::particles::Domain::new(Vec3::repeat(0.002), Vec3::repeat(0.013))
        .map_err(|e| file_error(Path::new("contact_pack"), e))?;
    let x = crate::particles::state::close_pack(&region, n, 2.0 * r, 0.0)
        .map_err(|e| file_error(Path::new("contact_pack"), e))?;
    let centroid = x.iter().fold(Vec3::zeros(), |s, p| s + p) / n as f64;
    let mut b = Beads::new();
    let mut u = || rng.next_f64() - 0.5;
    for p in &x {
        let jitter = Vec3::new(u(), u(), u()) * 4e-6;
        let at = centroid + (p - centroid) * (1.0 - 0.004) + jitter;
        let v = Vec3::new(u(), u(), u()) * 2e-3;
        let w = Vec3::new(u(), u(), u()) * 4.0;
        b.add(at, v, w);
    }
    let mut far = 0;
    for i in 0..n {
        for j in i + 1..n {
            let dist = (b.x[j] - b.x[i]).norm();
            let delta = 2.0 * r - dist;
            if delta > 0.0 {
                let dir = Vec3::new(u(), u(), u()).normalize();
                let f = if u() < 0.0 {
                    0.2 + 0.65 * (u() + 0.5)
                } else {
                    1.2 + 0.8 * (u() + 0.5)
                };
                b.pairs.push((i, j, dir * (f * gamma * k_n * delta / k_t)));
            } else if dist < 3.0 * r && far < 4 {
                far += 1;
                b.pairs.push((j, i, Vec3::new(1e-6, -2e-6, 0.5e-6)));
            }
        }
    }
    Ok(b)
}

/// The tolerance of each output, scaled by the reference's largest magnitude `scale`; the DEM
/// stages' from the case's parameters `p` and the largest magnitudes `scales` of the stage's
/// outputs by name.
fn tolerance(
    stage: Stage,
    output: &str,
    scale: f64,
    p: &stage::Parameters,
    scales: &std::collections::BTreeMap<String, f64>,
) -> Tolerance {
    let t = |atol: f64, rtol: f64, why: &str| Tolerance {
        output: output.to_string(),
        atol,
        rtol,
        why: why.to_string(),
    };
    match (stage, output) {
        (Stage::Voidage, _) => t(
            1e-13,
            0.0,
            "ε = 1 − ΣV/V_cell with each sphere–box volume a closed form of a few square roots and arctangents (each within a few ulp): a bead's share is exact to about 1e-15 of its own volume, and a cell holds at most about 10 beads (0.11 of a 5 mm cell each); 1e-13 is a hundred times that, and a wrong term (a missing corner, a cap) moves ε by 1e-4 or more",
        ),
        (Stage::Interpolation, "voidage") => t(
            1e-14,
            0.0,
            "a convex combination of eight ε in (0, 1] with weights that are products of three fractions: round-off of a few ulp of 1",
        ),
        (Stage::Interpolation, "fluid_velocity") => t(
            1e-13 * scale,
            0.0,
            "a convex combination of eight node values (the inlet face's divided by ε first): a few ulp of the field's largest speed; 1e-13 of it leaves a factor of about 200",
        ),
        (Stage::Interpolation, _) => t(
            1e-11 * scale,
            0.0,
            "central differences of velocities over a 5 mm cell, interpolated: the difference of two nodes cancels their leading digits, so the round-off is a few ulp of the largest speed over Δ (about 1e-14 of the largest |∇×u| here); 1e-11 of the largest |∇×u| allows for another order of the differences",
        ),
        (Stage::FluidForces, _) => t(
            1e-12 * scale,
            1e-12,
            "closed forms through pow, exp, log10 and square roots, each within a few ulp in any libm: a few tens of ulp in all (an independent NumPy implementation agrees to 1e-15); the absolute part, 1e-12 of the array's largest magnitude, covers components that vanish in the reference",
        ),
        (Stage::Contacts | Stage::Dipoles | Stage::DemStep, _) => {
            dem_tolerance(stage, output, scale, p, scales)
        }
        (Stage::Coefficients, _) => coefficient_tolerance(output, scale, p, scales),
        (Stage::FluidStep, _) => fluid_step_tolerance(output, scale, scales),
        (Stage::CoupledStep, _) => coupled_step_tolerance(output, scale, p, scales),
        (Stage::Reaction, _) => t(
            1e-12 * scale.max(f64::MIN_POSITIVE),
            1e-12,
            "sums over the beads around a node of trilinear weights times forces (or coefficients): each term exact to a few ulp, the sum to a few ulp of the largest term times the number of beads (tens); 1e-12 of the array's largest magnitude, absolute and relative",
        ),
    }
}

/// The tolerance of an output of a DEM stage (`contacts`, `dipoles`, `dem_step`; the same
/// output name is the same quantity in each), scaled by its largest magnitude `scale` and,
/// for the integrated state, by the stage's force and torque `scales`.
fn dem_tolerance(
    stage: Stage,
    output: &str,
    scale: f64,
    p: &stage::Parameters,
    scales: &std::collections::BTreeMap<String, f64>,
) -> Tolerance {
    let t = |atol: f64, rtol: f64, why: &str| Tolerance {
        output: output.to_string(),
        atol,
        rtol,
        why: why.to_string(),
    };
    let d = &p.dem;
    let (pp, pw) = (&d.law_pair, &d.law_wall);
    // The floor of a contact force's round-off: 1e-12 of k_n·2r (see `force`'s reason).
    let e_f = 1e-12 * pp.k_n.max(pw.k_n) * 2.0 * p.radius;
    let e_t = p.radius * e_f;
    let spring = pp.gamma.max(pw.gamma) * e_f / pp.k_t.min(pw.k_t).max(f64::MIN_POSITIVE);
    let of = |name: &str| scales.get(name).copied().unwrap_or(0.0);
    // Errors of the step's force and torque carried into the velocities and spins.
    let dv = (e_f + 1e-11 * of("force")) * d.dt / d.mass;
    let dw = (e_t + 1e-11 * of("torque")) * d.dt / d.inertia;
    match output {
        "force" if stage != Stage::Dipoles => t(
            e_f + 1e-11 * scale,
            1e-11,
            "each contact's overlap δ_n = 2r − |x_j − x_i| cancels the leading digits of the centre distance, so a distance rounded differently by a few ulp of 2r (4.3e-19 m for these beads) moves k_n δ_n by about 4e-17 N whatever the overlap; the absolute part, 1e-12 of k_n·2r (2.1e-13 N), allows hundreds of such ulp on each of a bead's dozen contacts; the relative 1e-11 (and 1e-11 of the array's largest) covers the products and square roots of the law and the order of summing a bead's contacts, walls, dipoles, body and external forces. magbed's direct path is deterministic: a candidate's differences can only come from such round-off, while a wrong term (a dashpot, the spring's rotation, the Coulomb limit) moves a force by 1e-7 N or more in these cases",
        ),
        "force" => t(
            1e-12 * scale,
            1e-12,
            "the closed form of Eq. 2.2-44 per pair (one square root, one division, a few tens of products: a few ulp) summed over the partners within 6 r_p (at most a few tens): 1e-12 relative, and 1e-12 of the largest force absolute for beads whose pair forces cancel (the middle of a chain along the field)",
        ),
        "torque" => t(
            e_t + 1e-11 * scale,
            1e-11,
            "r n̂ × F_ct per contact: the force's bounds (see `force`) times r",
        ),
        "moments" => t(
            1e-14 * scale,
            1e-14,
            "(α/μ0) B0 at each centre (Eq. 2.2-50): a product of a few numbers, each a few ulp in any order of evaluation",
        ),
        "springs" | "wall_springs" => t(
            spring + 1e-11 * scale,
            1e-11,
            "a sticking spring is the old one rotated into the tangent plane plus V_ct Δt (a few ulp); a sliding one is γ|F_n|/k_t, so it carries the normal force's cancellation (see `force`): γ/k_t times its absolute bound, and 1e-11 relative",
        ),
        "pairs" => t(
            0.0,
            0.0,
            "bead indices: exact. The pairs whose centres overlap at the positions the contacts are evaluated at, |x_j − x_i|² < (2r)², ordered by i < j; in these cases every pair is at least 1e-7 m (10⁸ ulp) from touching, so the set cannot depend on round-off",
        ),
        "velocities" => t(
            dv + 1e-14 * scale,
            1e-12,
            "v' = v + Δt F/m (with the implicit drag divided by 1 + Δt K/m): the force's bounds times Δt/m, plus a few ulp",
        ),
        "spins" => t(
            dw + 1e-14 * scale,
            1e-12,
            "ω' = ω + Δt T/I_p: the torque's bounds times Δt/I_p, plus a few ulp",
        ),
        "positions" => t(
            dv * d.dt + 1e-15 * scale,
            0.0,
            "x' = x + Δt v': the velocity's bound times Δt, plus a few ulp of the column's size",
        ),
        "previous_acceleration" => t(dv / d.dt, 1e-11, "a = F/m_p: the force's bounds over m_p"),
        "previous_angular_acceleration" => {
            t(dw / d.dt, 1e-11, "α = T/I_p: the torque's bounds over I_p")
        }
        _ => t(0.0, 0.0, "the velocities before the step, copied: exact"),
    }
}

/// The largest magnitude of an array.
fn largest(a: &Array) -> f64 {
    a.data.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

/// The scales the tolerances are formed from, by name: each output's largest magnitude
/// (`NAME`), each input's (`input:NAME`), the smallest nonzero magnitude of each output
/// (`min:NAME`), and for an output that is also an input of its shape the largest change
/// `|out − in|` (`change:NAME`).
fn scales_of(
    inputs: &[(String, Array)],
    outputs: &[(String, Array)],
) -> std::collections::BTreeMap<String, f64> {
    let mut m = std::collections::BTreeMap::new();
    for (name, a) in outputs {
        m.insert(name.clone(), largest(a));
        let smallest = a
            .data
            .iter()
            .filter(|v| **v != 0.0)
            .fold(f64::INFINITY, |m, v| m.min(v.abs()));
        m.insert(format!("min:{name}"), smallest);
        if let Some((_, i)) = inputs.iter().find(|(n, i)| n == name && i.shape == a.shape) {
            let change = a
                .data
                .iter()
                .zip(&i.data)
                .fold(0.0f64, |m, (o, i)| m.max((o - i).abs()));
            m.insert(format!("change:{name}"), change);
        }
    }
    for (name, a) in inputs {
        m.insert(format!("input:{name}"), largest(a));
    }
    m
}

/// The tolerance of an output of `coefficients` (round-off, see docs/ORACLE.md), from the
/// case's parameters `p` and the stage's `scales`.
fn coefficient_tolerance(
    output: &str,
    scale: f64,
    p: &stage::Parameters,
    scales: &std::collections::BTreeMap<String, f64>,
) -> Tolerance {
    let t = |atol: f64, rtol: f64, why: String| Tolerance {
        output: output.to_string(),
        atol,
        rtol,
        why,
    };
    let of = |name: &str| scales.get(name).copied().unwrap_or(0.0);
    let h = p.spacing;
    let dv = h[0] * h[1] * h[2];
    let area = [h[1] * h[2], h[0] * h[2], h[0] * h[1]];
    let a_max = area.iter().fold(0.0f64, |m, v| m.max(*v));
    let h_min = h.iter().fold(f64::INFINITY, |m, v| m.min(*v));
    let (rho, mu, dt) = (p.fluid_density, p.fluid_viscosity, p.fluid.dt);
    let g = p.fluid.gravity.iter().map(|v| v * v).sum::<f64>().sqrt();
    let inlet = p
        .fluid
        .inlet_profile
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    let u = ["u_x", "u_y", "u_z"].iter().fold(inlet, |m, a| {
        m.max(of(&format!("input:{a}")))
            .max(of(&format!("{a}_star")))
    });
    let k = ["x", "y", "z"]
        .iter()
        .fold(0.0f64, |m, a| m.max(of(&format!("input:coefficient_{a}"))));
    // The sum of the magnitudes of a momentum a_P's terms, bounded from above (ε ≤ 1): six
    // neighbours and up to five folded ghosts, each ≤ ρUA + 2μA/Δ; three net fluxes, each
    // ≤ 2ρUA; the transient ρΔV/Δt; K.
    let s_a = rho * dv / dt + 17.0 * rho * u * a_max + 22.0 * mu * a_max / h_min + k;
    let d = ["x_", "y_", "z_"]
        .iter()
        .position(|a| output.starts_with(a));
    let ulp = f64::EPSILON / 2.0;
    match (d, output.strip_suffix("_star")) {
        (_, Some(_)) => t(
            1e-12 * u,
            0.0,
            format!(
                "u* after a momentum solve run to its round-off floor: the system is strictly diagonally dominant (a_P − Σ a_nb, the transient ρ ε ΔV/Δt plus the net flux of the lagged field plus K, is 5.6e-3 kg/s or more in fluid_column, its condition about 2), so two solutions of it differ by the floor's residual (tens of ulp of the largest term of b) over that margin, about 1e-14 of the largest speed U = {u:.3e} m/s; 1e-12 of U"
            ),
        ),
        (Some(d), None) if output.ends_with("_momentum_b") => {
            let s_b = rho * u * dv / dt
                + 2.0 * of("input:p") * area[d]
                + 8.0 * mu * u * a_max / h[d]
                + rho * g * dv
                + of(&format!("input:force_{}", ["x", "y", "z"][d]));
            let (factor, why) = if d == 0 {
                (
                    1e-14,
                    "every term from the step's inputs: the transient term, the pressure difference (which cancels the leading digits of P: a few ulp of the largest |P| times the face area), the cross viscous terms, gravity, the particle force",
                )
            } else {
                (
                    1e-12,
                    "as x-momentum's b, but its cross viscous terms read the velocities solved before it (u_x*, and u_y* for z), a solve's converged value to about 1e-14 of U (see u_x_star): 8μA/Δ times that, and 1e-12 of the bound S for it",
                )
            };
            t(
                factor * s_b,
                0.0,
                format!(
                    "{why}. S = ρUΔV/Δt + 2|P|A_d + 8μUA/Δ_d + ρ|g|ΔV + |F| = {s_b:.3e} N bounds the sum of the magnitudes of b's terms; each term is a product of at most five factors and b a sum of nine, so its round-off is at most about 15 ulp of S ({:.1e} S); the tolerance is {factor:e} S",
                    15.0 * ulp
                ),
            )
        }
        (Some(_), None) => t(
            1e-14 * s_a,
            0.0,
            format!(
                "from the step's inputs and λ-free: S = ρΔV/Δt + 17ρUA + 22μA/Δ + K = {s_a:.3e} kg/s bounds the sum of the magnitudes of a_P's terms (six neighbours and up to five folded ghosts, three net fluxes, the transient term, K); each is a product of at most six factors and a_P a sum of at most twenty, so the round-off is at most 26 ulp of S ({:.1e} S); the tolerance is 1e-14 S. A neighbour coefficient is one such term. max(0, ±F) is continuous, so a flux within round-off of 0 cannot jump",
                26.0 * ulp
            ),
        ),
        (None, _) if output == "pressure_correction_b" => {
            let s_pc = dv / dt + 6.0 * u * a_max;
            t(
                1e-12 * s_pc,
                0.0,
                format!(
                    "b = −[(ε − ε_old)ΔV/Δt + Σ (εu*A)_plus − (εu*A)_minus] (Eq. 4.2-19 with K-2): S = ΔV/Δt + 6UA = {s_pc:.3e} m³/s bounds its terms' magnitudes (ε ≤ 1); the fluxes read u*, a solve's converged value to about 1e-14 of U (see u_x_star), and cancel to the mass residual; 1e-12 S"
                ),
            )
        }
        (None, _) => {
            let ratio = ["x", "y", "z"].iter().fold(0.0f64, |m, a| {
                m.max(s_a / of(&format!("min:{a}_momentum_a_p")))
            });
            let rtol = (1e-14 * ratio).max(1e-14);
            t(
                rtol * scale,
                rtol,
                format!(
                    "ε_face λ A with λ = φA/a_P (Eq. 4.2-13; a_P of the momentum system, see x_momentum_a_p): a_P's round-off, 1e-14 of S (the bound of its terms), relative to the smallest a_P is at most {rtol:.1e}, and the product and the sum of six add a few ulp; that relative bound, and the same of the array's largest as the absolute part"
                ),
            )
        }
    }
}

/// The tolerance of an output of `fluid_step` in a case whose solves run to their caps at
/// the round-off floor (`fluid_column`), from the stage's `scales`.
fn fluid_step_tolerance(
    output: &str,
    scale: f64,
    scales: &std::collections::BTreeMap<String, f64>,
) -> Tolerance {
    let of = |name: &str| scales.get(name).copied().unwrap_or(0.0);
    let t = |atol: f64, rtol: f64, why: String| Tolerance {
        output: output.to_string(),
        atol,
        rtol,
        why,
    };
    let converged = "every SOR solve of the case runs to its cap, hundreds of sweeps beyond those that bring its residual Σ|Σa_nb x_nb + b − a_P x_P| to the round-off floor (the momentum sweeps with ω = 0.9 contract the error by 0.11 each, the P' sweeps with ω = 1.8 by 0.8: the floor is reached within about 20 and 200 sweeps), so each output is the converged solution of its system to round-off: a momentum system is strictly diagonally dominant (condition about 2 in the ∞-norm), the P' system a Laplacian on 4 × 5 × 3 unknowns fixed only through the outlet row (condition 220 in the ∞-norm), so the round-off floor of P' is at most that condition times tens of ulp, about 1e-12 of its largest value, which the tolerances exceed a hundred times; re-solving with other ω (1.2, 0.6, 1.1 and 1.5 for P') moves p by 1e-15 of its change and u by 1e-16 m/s. A candidate converging its own solves to their round-off floor (in any order of sweeps, with any ω) agrees to that; one stopping at the thesis's tolerances (0.01 and 0.05 of the first sweep's residual) misses by 1e-4 or more and fails";
    match output {
        "p" => {
            let change = of("change:p");
            t(
                1e-13 * scale + 1e-10 * change,
                0.0,
                format!(
                    "P = P* + RELAXP·P': a few ulp of the largest |P| ({scale:.3e} Pa) for the sum, and 1e-10 of the largest change over the step ({change:.3e} Pa) for P'. {converged}"
                ),
            )
        }
        "clock" => t(
            0.0,
            1e-15,
            "[time, step_origin, steps]: the count exact, the time step_origin + (steps + 1)·Δt_f two roundings".into(),
        ),
        _ => {
            let change = of(&format!("change:{output}"));
            t(
                1e-11 * scale.max(change),
                0.0,
                format!(
                    "u = u* + λ(P'_minus − P'_plus) (Eq. 4.2-14..16): u* and P' converged (below), λ a few ulp; 1e-11 of the larger of the largest speed and the largest change over the step ({:.3e} m/s). {converged}",
                    scale.max(change)
                ),
            )
        }
    }
}

/// The folder of a case's stage in a suite (or a candidate's output).
pub fn stage_dir(root: &Path, case: &str, stage: Stage) -> PathBuf {
    root.join(case).join(stage.name())
}

fn create(dir: &Path) -> Result<(), ConformanceError> {
    std::fs::create_dir_all(dir).map_err(|e| file_error(dir, format!("cannot create: {e}")))
}

fn write_text(path: &Path, text: &str) -> Result<(), ConformanceError> {
    std::fs::write(path, text).map_err(|e| file_error(path, e))
}

/// Writes the suite into `dir`; returns its [`Suite`].
pub fn write(dir: &Path) -> Result<Suite, ConformanceError> {
    let mut suite = Suite {
        format: FORMAT,
        magbed_version: crate::run::checkpoint::MAGBED_VERSION.to_string(),
        rule: "element by element |candidate − reference| ≤ atol + rtol·|reference|; a NaN fails"
            .into(),
        cases: Vec::new(),
    };
    for p in planned()? {
        let case_toml = crate::run::checkpoint::case_toml(&p.case);
        let mut stages = Vec::new();
        // Every array of the case's earlier stages, inputs and reference outputs, by name:
        // a later stage's inputs not given are taken from them (the chain a sub-step runs).
        let mut previous: std::collections::BTreeMap<String, Array> = Default::default();
        for (st, mut inputs) in p.stages {
            for name in st.inputs() {
                if !inputs.iter().any(|(n, _)| n == name)
                    && let Some(a) = previous.get(*name)
                {
                    inputs.push((name.to_string(), a.clone()));
                }
            }
            for (name, a) in &inputs {
                previous.insert(name.clone(), a.clone());
            }
            let base = stage_dir(dir, p.name, st);
            let input = base.join("input");
            let reference = base.join("reference");
            create(&input)?;
            create(&reference)?;
            write_text(&input.join("case.toml"), &case_toml)?;
            inputs.sort_by(|a, b| a.0.cmp(&b.0));
            for (name, a) in &inputs {
                npy::write(&input, name, a)?;
            }
            let (outputs, parameters) = stage::evaluate(st, &input)?;
            write_text(
                &input.join("parameters.json"),
                &stage::parameters_json(&parameters),
            )?;
            let scales = scales_of(&inputs, &outputs);
            let mut tolerances = Vec::new();
            for (name, a) in &outputs {
                npy::write(&reference, name, a)?;
                let scale = a.data.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                tolerances.push(tolerance(st, name, scale, &parameters, &scales));
            }
            for (name, a) in outputs {
                previous.insert(name, a);
            }
            stages.push(SuiteStage {
                stage: st.name().to_string(),
                outputs: tolerances,
            });
        }
        suite.cases.push(SuiteCase {
            case: p.name.to_string(),
            description: p.description,
            stages,
        });
    }
    let mut text = serde_json::to_string_pretty(&suite).map_err(|e| file_error(dir, e))?;
    text.push('\n');
    write_text(&dir.join("suite.json"), &text)?;
    Ok(suite)
}

// ---------------------------------------------------------------------------------------
// The check.

/// One output compared.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Comparison {
    /// The case.
    pub case: String,
    /// The stage.
    pub stage: String,
    /// The output.
    pub output: String,
    /// `pass`, `fail`, or why it could not be compared (`missing`, a refused array).
    pub verdict: String,
    /// The largest `|c − r|`.
    pub max_abs: Option<f64>,
    /// The largest `|c − r| / |r|` over the elements with `r ≠ 0`.
    pub max_rel: Option<f64>,
    /// The element where `|c − r| − (atol + rtol |r|)` is largest (its multi-index).
    pub worst_index: Option<Vec<u64>>,
    /// The tolerance.
    pub atol: f64,
    /// The tolerance.
    pub rtol: f64,
    /// The candidate's file or what was wrong with it.
    pub note: String,
}

/// The report of a check (written as JSON).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CheckReport {
    /// The suite checked.
    pub suite: PathBuf,
    /// The candidate's folder.
    pub candidate: PathBuf,
    /// Every output of every stage the candidate gave.
    pub comparisons: Vec<Comparison>,
    /// Stages the candidate did not give (no `OUT/<case>/<stage>/` folder), `case/stage`.
    pub not_given: Vec<String>,
    /// Whether every output given passed and at least one was compared.
    pub passed: bool,
}

fn compare(c: &Array, r: &Array, tol: &Tolerance) -> (bool, f64, Option<f64>, Vec<u64>) {
    let mut ok = true;
    let (mut max_abs, mut max_rel) = (0.0f64, None::<f64>);
    let (mut worst, mut worst_excess) = (0usize, f64::NEG_INFINITY);
    for (k, (cv, rv)) in c.data.iter().zip(&r.data).enumerate() {
        let diff = (cv - rv).abs();
        let allowed = tol.atol + tol.rtol * rv.abs();
        if diff.is_nan() || diff > allowed {
            ok = false;
        }
        let excess = if diff.is_nan() {
            f64::INFINITY
        } else {
            diff - allowed
        };
        if excess > worst_excess {
            worst_excess = excess;
            worst = k;
        }
        max_abs = max_abs.max(diff);
        if *rv != 0.0 {
            let rel = diff / rv.abs();
            max_rel = Some(max_rel.map_or(rel, |m: f64| m.max(rel)));
        }
    }
    (ok, max_abs, max_rel, npy::unravel(worst as u64, &r.shape))
}

/// Reads a suite's `suite.json`.
pub fn read_suite(dir: &Path) -> Result<Suite, ConformanceError> {
    let path = dir.join("suite.json");
    let text = std::fs::read_to_string(&path).map_err(|e| file_error(&path, e))?;
    serde_json::from_str(&text).map_err(|e| file_error(&path, format!("not a suite: {e}")))
}

/// Compares the candidate's outputs in `candidate` with the suite in `dir`.
pub fn check(dir: &Path, candidate: &Path) -> Result<CheckReport, ConformanceError> {
    let suite = read_suite(dir)?;
    let mut comparisons = Vec::new();
    let mut not_given = Vec::new();
    for case in &suite.cases {
        for st in &case.stages {
            let stage = Stage::from_name(&st.stage).ok_or_else(|| {
                file_error(
                    &dir.join("suite.json"),
                    format!("unknown stage {}", st.stage),
                )
            })?;
            let given = candidate.join(&case.case).join(stage.name());
            if !given.is_dir() {
                not_given.push(format!("{}/{}", case.case, stage.name()));
                continue;
            }
            let reference_dir = stage_dir(dir, &case.case, stage).join("reference");
            for tol in &st.outputs {
                let r = npy::read_any(&reference_dir, &tol.output)?;
                let mut row = Comparison {
                    case: case.case.clone(),
                    stage: stage.name().to_string(),
                    output: tol.output.clone(),
                    verdict: String::new(),
                    max_abs: None,
                    max_rel: None,
                    worst_index: None,
                    atol: tol.atol,
                    rtol: tol.rtol,
                    note: given
                        .join(format!("{}.npy", tol.output))
                        .display()
                        .to_string(),
                };
                // The candidate's array may hold NaN (a failure to report, not to refuse).
                match read_candidate(&given, &tol.output, &r.shape) {
                    Ok(c) => {
                        let (ok, max_abs, max_rel, worst) = compare(&c, &r, tol);
                        row.verdict = if ok { "pass" } else { "fail" }.into();
                        row.max_abs = Some(max_abs);
                        row.max_rel = max_rel;
                        row.worst_index = Some(worst);
                    }
                    Err(e) => {
                        row.verdict = "refused".into();
                        row.note = e.to_string();
                    }
                }
                comparisons.push(row);
            }
        }
    }
    let passed = !comparisons.is_empty() && comparisons.iter().all(|c| c.verdict == "pass");
    Ok(CheckReport {
        suite: dir.to_path_buf(),
        candidate: candidate.to_path_buf(),
        comparisons,
        not_given,
        passed,
    })
}

/// The candidate's array of the reference's shape; NaN and infinities are kept (compared,
/// and so failed, rather than refused).
fn read_candidate(dir: &Path, name: &str, shape: &[u64]) -> Result<Array, npy::ArrayError> {
    match npy::read(dir, name, &Expect::Exactly(shape.to_vec())) {
        Err(npy::ArrayError::NotFinite { .. }) => npy::read_unchecked(dir, name, shape),
        other => other,
    }
}

/// The report as text: one line per output.
pub fn report_text(r: &CheckReport) -> String {
    let mut s = String::new();
    let g = |v: Option<f64>| v.map_or("—".to_string(), |x| format!("{x:.2e}"));
    s.push_str("case/stage/output: verdict, max |c − r|, max |c − r|/|r|, atol, rtol\n");
    for c in &r.comparisons {
        s.push_str(&format!(
            "{}/{}/{}: {}, {}, {}, {:.1e}, {:.1e}",
            c.case,
            c.stage,
            c.output,
            c.verdict,
            g(c.max_abs),
            g(c.max_rel),
            c.atol,
            c.rtol
        ));
        if c.verdict == "fail" {
            s.push_str(&format!(
                " (worst at {:?})",
                c.worst_index.clone().unwrap_or_default()
            ));
        }
        if c.verdict == "refused" {
            s.push_str(&format!(" ({})", c.note));
        }
        s.push('\n');
    }
    if !r.not_given.is_empty() {
        s.push_str(&format!("not given: {}\n", r.not_given.join(", ")));
    }
    let failed: Vec<String> = r
        .comparisons
        .iter()
        .filter(|c| c.verdict != "pass")
        .map(|c| format!("{}/{}/{}", c.case, c.stage, c.output))
        .collect();
    if r.passed {
        s.push_str(&format!(
            "passed: {} outputs within tolerance\n",
            r.comparisons.len()
        ));
    } else if r.comparisons.is_empty() {
        s.push_str("failed: the candidate gave no stage of the suite\n");
    } else {
        s.push_str(&format!("failed: {}\n", failed.join(", ")));
    }
    s
}

/// The tolerance of an output of `coupled_step`, from the stages it chains (see
/// docs/ORACLE.md): the bed's outputs as `dem_step`'s with the bounds carried over the
/// sub-steps, the fluid's as `voidage`'s, `reaction`'s and `fluid_step`'s.
fn coupled_step_tolerance(
    output: &str,
    scale: f64,
    p: &stage::Parameters,
    scales: &std::collections::BTreeMap<String, f64>,
) -> Tolerance {
    let t = |atol: f64, rtol: f64, why: String| Tolerance {
        output: output.to_string(),
        atol,
        rtol,
        why,
    };
    let d = &p.dem;
    let substeps = (p.fluid.dt / d.dt).round();
    // A force error δF held over s sub-steps moves v by s δF Δt/m and x by at most
    // s² δF Δt²/m; the contacts turn that displacement back into a force of k_n times it,
    // at most s² (k_n Δt²/m) δF more per sub-step.
    let stiffness = d.law_pair.k_n.max(d.law_wall.k_n) * d.dt * d.dt / d.mass;
    let carried = substeps * (1.0 + substeps * substeps * stiffness);
    let of_dem = |name: &str| {
        let dem = dem_tolerance(Stage::DemStep, name, scale, p, scales);
        (dem.atol, dem.rtol, dem.why)
    };
    let over_substeps = format!(
        "{substeps} sub-steps, each with dem_step's bounds: a force error δF held over s sub-steps moves v by s δF Δt/m and x by at most s² δF Δt²/m, which the contacts give back as at most s² k_n Δt²/m = {:.3} δF more per sub-step; so dem_step's absolute bounds times s (1 + s² k_n Δt²/m) = {carried:.3} (and once more s for the positions). The fluid forces' own round-off (1e-12 of their largest, fluid_forces' bound) is inside dem_step's 1e-11 of the largest force. Every pair and wall contact of the case is more than 1e-9 m from touching or parting at every sub-step and at the end (tests/conformance.rs), so the contact set cannot depend on round-off",
        substeps * substeps * stiffness
    );
    match output {
        "pairs" | "moments" => {
            let (atol, rtol, why) = of_dem(output);
            t(atol, rtol, format!("as dem_step's: {why}"))
        }
        "positions" => {
            let (atol, rtol, why) = of_dem(output);
            t(atol * carried * substeps, rtol, format!("{over_substeps}. dem_step's: {why}"))
        }
        "velocities" | "spins" | "force" | "torque" | "springs" | "wall_springs" => {
            let (atol, rtol, why) = of_dem(output);
            t(atol * carried, rtol, format!("{over_substeps}. dem_step's: {why}"))
        }
        "eps" => t(
            1e-13,
            0.0,
            "the voidage stage's bound (the last sub-step's beads, whose positions carry errors of about 1e-18 m, which move ε by about 1e-16)".into(),
        ),
        "force_x" | "force_y" | "force_z" => {
            // The sub-steps' beads carry the velocities' bound δv, which moves a bead's
            // drag by K δv.
            let dv = of_dem("velocities").0 * carried;
            t(
                1e-12 * scale + COUPLED_DRAG_COEFFICIENT * dv,
                1e-12,
                format!(
                    "the reaction stage's round-off (1e-12 of the array's largest magnitude, absolute and relative: sums over the beads around a node of trilinear weights times forces, a few ulp of the largest term times tens of beads, and their mean over the sub-steps), plus the drag's change K δv with the velocities the beads carry from sub-step to sub-step within their bound δv ({dv:.3e} m/s, above): K = |F_D|/|u − v| of a bead is below {COUPLED_DRAG_COEFFICIENT:e} kg/s in this case (tests/conformance.rs computes it at the first sub-step: below 2e-4), and a node's weights sum to at most 1 per bead"
                ),
            )
        }
        "coefficient_x" | "coefficient_y" | "coefficient_z" => t(
            1e-12 * scale,
            1e-12,
            "App. B.2's explicit coupling gives the fluid no implicit coefficients: exactly 0".into(),
        ),
        _ => {
            let f = fluid_step_tolerance(output, scale, scales);
            let why = format!(
                "fluid_step's bound; the particle force it is given carries the reaction's bound (above), which moves u by that force times Δt_f/(ρf ε ΔV), about 3e-13 m/s here, inside it. {}",
                f.why
            );
            t(f.atol, f.rtol, why)
        }
    }
}
