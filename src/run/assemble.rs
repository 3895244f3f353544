//! The case turned into physics: the bed it starts from, the particle engine, the fluid
//! solver and their coupling ([`build`]), and the measures of a bed the run reports (its
//! 95 % height, the voidage that height and the interior's count imply).

use std::path::Path;

use super::coupled::{Coupled, CoupledConfig, RunError};

use crate::Vec3;
use crate::analysis::bed_height;
use crate::case::{Case, InitialPositions};
use crate::collision::{ContactLaw, effective_mass};
use crate::coupling::{FluidForceModel, drag_factor_for_field};
use crate::fluid::{
    FluidConfig, FluidSolver, FluidState, Grid, Inlet, InletFactor, sor::SorSettings,
};
use crate::fluid_forces::drag::DragCorrection;
use crate::particles::state::BedFile;
use crate::particles::{BedMagnetics, DipoleModel, Domain, Engine, EngineConfig, ParticleState};
use crate::properties::{Fluid, Particle};

/// Builds the coupled bed of a case. `base` is the folder relative paths in the case (a
/// positions file) are read from.
pub fn build(case: &Case, base: &Path) -> Result<Coupled, RunError> {
    let bed = initial_bed(case, base)?;
    let mut coupled = assemble(case, bed.positions)?;
    if let Some(v) = bed.velocities {
        let st = coupled.engine_mut().state_mut();
        if v.len() != st.len() {
            return Err(RunError::BedVelocities {
                velocities: v.len(),
                beads: st.len(),
            });
        }
        st.velocities_mut().copy_from_slice(&v);
    }
    Ok(coupled)
}

/// Random close packing of equal spheres: solid fraction ≈ 0.64, voidage ≈ 0.36 (Scott and
/// Kilgour 1969; the frictionless jamming point of Silbert 2010). A settled bed of frictional
/// spheres is looser (ε 0.36–0.45 from μ → 0 to μ → ∞, Silbert 2010).
pub const RANDOM_CLOSE_PACKING_VOIDAGE: f64 = 0.36;

/// The initial bed of a case (`method.initial_positions`, App. B.2 `CHOICEPARTICLEPOSITION`):
/// positions (m) and, from a file that gives them, velocities (m/s).
pub fn initial_bed(case: &Case, base: &Path) -> Result<BedFile, RunError> {
    let p = &case.particles;
    let d_p = 2.0 * p.radius;
    let c = &case.column;
    let domain = Domain::new(Vec3::zeros(), Vec3::new(c.width, c.height, c.depth))?;
    let positions = match &case.method.initial_positions {
        InitialPositions::ClosePack => {
            crate::particles::state::close_pack(&domain, p.count, d_p, 0.01)?
        }
        InitialPositions::Random { height } => {
            let region = Domain::new(
                Vec3::zeros(),
                Vec3::new(c.width, height.unwrap_or(c.height), c.depth),
            )?;
            crate::particles::state::random_without_overlap(
                &region,
                p.count,
                d_p,
                case.method.seed,
            )?
        }
        InitialPositions::File { path } => {
            return Ok(crate::particles::state::read_bed(&base.join(path))?);
        }
    };
    Ok(BedFile {
        positions,
        velocities: None,
    })
}

/// The bed height of beads at `positions` (m) as the time series reads it: per column of
/// 2 × 2 fluid cells of the case the height below which 95 % of its beads lie, averaged over
/// the columns ([`bed_height()`]); 0 without beads.
pub fn bed_height_95(positions: &[Vec3], case: &Case) -> Result<f64, RunError> {
    let c = &case.column;
    if positions.is_empty() {
        return Ok(0.0);
    }
    let columns = [c.cells[0].div_ceil(2).max(1), c.cells[2].div_ceil(2).max(1)];
    Ok(bed_height(positions, c.width, c.depth, columns, 0.95)?)
}

/// `1 − N V_p/(A H)`: the voidage of `n` beads of volume `v_p` (m³) in the case's column up to
/// `height` (m); 1 for a bed of no height.
pub(super) fn voidage_below(n: usize, v_p: f64, case: &Case, height: f64) -> f64 {
    let c = &case.column;
    if height > 0.0 {
        1.0 - n as f64 * v_p / (c.width * c.depth * height)
    } else {
        1.0
    }
}

/// The volume of one of the case's beads, `π d_p³/6` (m³), as [`Particle::volume`] gives it.
pub(super) fn bead_volume(case: &Case) -> f64 {
    Particle {
        d_p: 2.0 * case.particles.radius,
        rho_p: case.particles.density,
        chi_p: case.particles.susceptibility,
    }
    .volume()
}

/// The voidage of a bed from its height as the time series reads it (`1 − N V_p/(A H)`, H
/// from [`bed_height_95`]).
pub fn voidage_from_height(positions: &[Vec3], case: &Case) -> Result<f64, RunError> {
    let h = bed_height_95(positions, case)?;
    Ok(voidage_below(positions.len(), bead_volume(case), case, h))
}

/// The packing of a bed's interior: the box two diameters in from the side walls, the floor
/// and the 95 % bed height ([`bed_height_95`], [`interior_box`]), solid
/// volumes cut exactly ([`crate::analysis::packing::packing_figures`]), with the box
/// (`lo`, `hi`, m); `None` for a bed too shallow or narrow to have one.
pub fn interior_packing(
    positions: &[Vec3],
    case: &Case,
) -> Result<Option<(crate::analysis::packing::PackingFigures, [Vec3; 2])>, RunError> {
    if positions.is_empty() {
        return Ok(None);
    }
    let c = &case.column;
    let h = bed_height_95(positions, case)?;
    let r = case.particles.radius;
    Ok(match interior_box(r, c.width, c.depth, h) {
        Some((lo, hi)) => Some((
            crate::analysis::packing::packing_figures(positions, r, lo, hi)?,
            [lo, hi],
        )),
        None => None,
    })
}

/// The voidage of a bed's interior (the box of [`interior_packing`], solid volumes cut
/// exactly: [`crate::analysis::packing::box_voidage`]); `None` for a bed too shallow or
/// narrow to have one. A wall orders the beads beside it and loosens them, so in a narrow
/// column the bulk voidage from the height reads above the interior's.
pub fn interior_voidage(positions: &[Vec3], case: &Case) -> Result<Option<f64>, RunError> {
    if positions.is_empty() {
        return Ok(None);
    }
    interior_voidage_below(positions, case, bed_height_95(positions, case)?)
}

/// [`interior_voidage`] of a bed whose 95 % height ([`bed_height_95`]) is `height` (m).
pub(super) fn interior_voidage_below(
    positions: &[Vec3],
    case: &Case,
    height: f64,
) -> Result<Option<f64>, RunError> {
    let c = &case.column;
    let r = case.particles.radius;
    match interior_box(r, c.width, c.depth, height) {
        Some((lo, hi)) if !positions.is_empty() => Ok(Some(crate::analysis::packing::box_voidage(
            positions, r, lo, hi,
        )?)),
        _ => Ok(None),
    }
}

/// The warning for a close-packed start denser than random close packing (a crystal: stiffer
/// than any settled bed), or `None`; `voidage` is the start's interior voidage
/// ([`interior_voidage`]), else its voidage from height ([`voidage_from_height`]).
pub fn dense_start_warning(case: &Case, voidage: f64) -> Option<String> {
    (matches!(case.method.initial_positions, InitialPositions::ClosePack)
        && voidage < RANDOM_CLOSE_PACKING_VOIDAGE)
        .then(|| {
            format!(
                "the close-packed start has a voidage of {voidage:.3}, below random close packing ({RANDOM_CLOSE_PACKING_VOIDAGE}): a crystal is denser and stiffer than any settled bed; `magbed settle` pours and settles the case's beads into a bed file for method.initial_positions = {{ kind = \"file\" }}"
            )
        })
}

/// The column of the case as the particle engine's domain (`build`'s): from the origin to
/// (width, height, depth), m.
pub fn column_domain(case: &Case) -> Result<Domain, RunError> {
    let c = &case.column;
    Ok(Domain::new(
        Vec3::zeros(),
        Vec3::new(c.width, c.height, c.depth),
    )?)
}

/// The coupled bed of a case with the particles at `positions` (m), at rest.
pub(crate) fn assemble(case: &Case, positions: Vec<Vec3>) -> Result<Coupled, RunError> {
    let p = &case.particles;
    let species = Particle {
        d_p: 2.0 * p.radius,
        rho_p: p.density,
        chi_p: p.susceptibility,
    };
    let fluid = Fluid {
        rho_f: case.fluid.density,
        mu_f: case.fluid.viscosity,
    };
    let c = &case.column;
    let domain = column_domain(case)?;
    let m = species.mass();
    let law = |cp: &crate::case::ContactParameters, m_eff: f64| {
        ContactLaw::from_restitution(cp.k_n, cp.k_t, cp.restitution, cp.friction, m_eff)
    };
    let b0 = Vec3::from(case.magnetic_field.b0);
    let magnetics = (case.magnetic_field.enabled && case.magnetic_field.interparticle).then(|| {
        let mut mag = BedMagnetics::thesis(b0, species.d_p);
        mag.field.gradient =
            nalgebra::Matrix3::from_diagonal(&Vec3::from(case.magnetic_field.gradient));
        if case.method.interacting_dipoles {
            mag.model = DipoleModel::Interacting {
                tol: 1e-6,
                max_iter: 200,
            };
        }
        mag
    });
    let engine_config = EngineConfig {
        dt: case.control.dt,
        integrator: case.method.integrator,
        law_pp: law(&case.collision.pair, effective_mass(m, m))?,
        law_pw: law(&case.collision.wall, effective_mass(m, f64::INFINITY))?,
        gravity: Vec3::from(case.gravity.g),
        fluid: Some(fluid),
        domain,
        walls: true,
        magnetics,
        ..EngineConfig::thesis(&species, domain)?
    };
    let engine = Engine::new(ParticleState::at_rest(species, positions)?, engine_config)?;

    let grid = Grid::with_extent(c.cells, [c.width, c.height, c.depth])?;
    let it = &case.iterations;
    let tol = &case.tolerances;
    let r = &case.relaxation;
    let sor = |omega: f64, max_iter: usize, tol_abs: f64, tol_norm: f64| SorSettings {
        omega,
        max_iter,
        tol_abs,
        tol_norm,
        accept_cap: it.accept_cap,
    };
    let fluid_config = FluidConfig {
        fluid,
        gravity: case.gravity.g,
        dt: case.control.dt * case.control.dt_ratio as f64,
        formulation: case.method.formulation,
        sor_momentum: [
            sor(r.x, it.x, tol.absolute.ux, tol.normalized.ux),
            sor(r.y, it.y, tol.absolute.uy, tol.normalized.uy),
            sor(r.z, it.z, tol.absolute.uz, tol.normalized.uz),
        ],
        sor_pressure: sor(
            r.pc,
            it.pressure_correction,
            tol.absolute.mass,
            tol.normalized.mass,
        ),
        relax_p: r.p,
        ..FluidConfig::thesis()
    };
    let mut inlet = Inlet::uniform(&grid, c.u_inlet);
    if !case.timeline.is_empty() {
        inlet.factor = InletFactor::Schedule(case.timeline().inlet_schedule("the case")?);
    }
    let solver = FluidSolver::new(
        grid,
        fluid_config,
        inlet,
        FluidState::at_rest(&grid, 0.0, |_| 1.0),
    )?;
    let b_mag = if case.magnetic_field.enabled {
        b0.norm()
    } else {
        0.0
    };
    let correction = case
        .method
        .drag_correction
        .then_some(DragCorrection::THESIS);
    let g = Vec3::from(case.gravity.g).norm();
    let forces = FluidForceModel {
        drag_factor: drag_factor_for_field(b_mag, &species, fluid.rho_f, g, correction)?,
        lift: case.method.lift,
        torque: true,
    };
    Coupled::new(
        engine,
        solver,
        CoupledConfig {
            dt_ratio: case.control.dt_ratio,
            cell_ratio: c.cell_ratio,
            forces,
            implicit_drag: case.method.implicit_drag,
            implicit_particle_drag: case.method.implicit_drag_particles,
            particle_boundary: case.method.particle_boundary,
            path: case.method.coupling_path,
        },
    )
}

/// The interior of a bed of beads of radius `r` (m) at `x` (m) in a column `width × depth`
/// (m): two diameters in from the side walls and the floor, and two below the bed's surface
/// (the 95 % height of [`voidage_from_height`]'s definition, `surface`, m) — where neither a
/// wall's ordering nor the loose surface layer enters the figures. `None` if nothing is left.
pub fn interior_box(r: f64, width: f64, depth: f64, surface: f64) -> Option<(Vec3, Vec3)> {
    let margin = 4.0 * r;
    let lo = Vec3::new(margin, margin, margin);
    let hi = Vec3::new(width - margin, surface - margin, depth - margin);
    (0..3).all(|a| hi[a] > lo[a]).then_some((lo, hi))
}
