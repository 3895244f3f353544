//! One fluid step of the Particle-X main loop (Fig. 4.1, App. B.2):
//!
//! 1. the present voidage becomes the old one (for the transient term of continuity,
//!    Eq. 4.2-19 with K-2);
//! 2. `DTRATIO` times: the voidage of every fluid cell from the particles
//!    ([`VoidageMap`]); the fluid velocity and voidage at each particle (trilinear on the
//!    staggered fields); the fluid's drag (with the run's Д), lift and torque on it
//!    ([`fluid_force`]), handed to the particle engine as external forces; the reaction
//!    `−(drag + lift)` distributed with the same weights to the momentum control volumes and
//!    accumulated; one particle step (collisions, magnetic forces, gravity and buoyancy,
//!    integration);
//! 3. the accumulated reaction divided by `DTRATIO` becomes the fluid's particle force
//!    `F` (App. B.2: "the final result needs to be divided by DTRATIO");
//! 4. one fluid step (x-, y-, z-momentum, pressure correction; Tables 4.1–4.4).
//!
//! The fluid velocity seen by the particles during the sub-steps is the one of the previous
//! fluid step, as in Particle-X; so is its vorticity `∇×u` (cell-centre differences,
//! [`crate::coupling::fluid_fields::vorticity`], interpolated like ε), which the lift forces
//! and the relative spin `ω − ½∇×u` use.

use std::time::{Duration, Instant};

use crate::coupling::{FluidForceModel, FluidLattices, VoidageMap, fluid_force};
use crate::fluid::{Field, FluidError, FluidSolver, StepReport};
use crate::particles::{Engine, ParticleError};
use crate::{ModelError, Vec3};

/// Why a coupled step stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The particle engine stopped (a particle left the column, a NaN, …).
    #[error("particles: {0}")]
    Particles(#[from] ParticleError),
    /// The fluid solver stopped (not converged, a NaN at a node, …).
    #[error("fluid: {0}")]
    Fluid(#[from] FluidError),
    /// A model function refused its input (e.g. a cell's voidage out of range).
    #[error("{0}")]
    Model(#[from] ModelError),
    /// The parts do not fit together.
    #[error("setup: {0}")]
    Setup(String),
}

/// The coupling settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CoupledConfig {
    /// Particle sub-steps per fluid step (`DTRATIO`), ≥ 1.
    pub dt_ratio: usize,
    /// Fluid cells per voidage cell (`CELLRATIO`), ≥ 1.
    pub cell_ratio: usize,
    /// Drag factor and which fluid forces act.
    pub forces: FluidForceModel,
    /// Treat the particles' drag on the fluid implicitly: each particle's drag coefficient
    /// `K = |F_D|/|u − v|` (kg/s) goes into a_P of the momentum CVs around it and `K v` into
    /// their source, so the fluid sees `−K (u_new − v)` instead of the explicit
    /// `−K (u_old − v)` of App. B.2. Off reproduces the thesis; on lifts the stability limit of
    /// the explicit coupling (docs/DEVIATIONS.md R-11). The particles still feel the drag of
    /// the interpolated previous fluid velocity, so the two phases' momenta agree to
    /// `K (u_new − u_old)`, not to round-off.
    pub implicit_drag: bool,
}

/// What one coupled fluid step did.
#[derive(Debug, Clone, PartialEq)]
pub struct CoupledReport {
    /// The fluid step's report.
    pub fluid: StepReport,
    /// Particles whose Saffman–Mei lift was left out (Λ outside Mei's range), summed over
    /// the sub-steps.
    pub lift_skipped: usize,
    /// Particles whose torque used Dennis's law beyond Re_ω = 1000, summed over sub-steps.
    pub torque_extrapolated: usize,
    /// Solid volume on the grid at the last sub-step, m³ (equals N V_p to round-off).
    pub solid_volume: f64,
    /// Total force the particles gave the fluid, averaged over the sub-steps, N.
    pub force_on_fluid: Vec3,
}

/// Wall-clock time spent in each phase of [`Coupled::fluid_step`], summed over all steps
/// (for the coupled benchmark, `src/bin/bench_coupled.rs`).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CoupledTimes {
    /// Particle engine steps (collisions, magnetic forces, gravity, integration).
    pub particles: Duration,
    /// Voidage from the particles (and its boundary conditions).
    pub voidage: Duration,
    /// Interpolation to the particles, fluid forces and their reaction (with the vorticity).
    pub coupling: Duration,
    /// The fluid step (momentum and pressure-correction solves).
    pub fluid: Duration,
}

impl CoupledTimes {
    /// The sum of the four phases.
    pub fn total(&self) -> Duration {
        self.particles + self.voidage + self.coupling + self.fluid
    }
}

/// A coupled bed: the particle engine and the fluid solver on the same column.
pub struct Coupled {
    /// The particles.
    pub engine: Engine,
    /// The fluid.
    pub fluid: FluidSolver,
    config: CoupledConfig,
    lattices: FluidLattices,
    voidage: VoidageMap,
    accumulated: [Field; 3],
    accumulated_drag: [Field; 3],
    vorticity: [Field; 3],
    radius: f64,
    times: CoupledTimes,
}

impl Coupled {
    /// Couples an engine and a fluid solver. The fluid grid must cover the engine's domain
    /// (the column from the origin), and the particle step times `dt_ratio` must equal the
    /// fluid step.
    pub fn new(
        engine: Engine,
        fluid: FluidSolver,
        config: CoupledConfig,
    ) -> Result<Self, RunError> {
        let g = fluid.grid;
        let domain = engine.config().domain;
        for a in 0..3 {
            let extent = g.cells[a] as f64 * g.spacing[a];
            if domain.lo[a].abs() > 1e-12 || (domain.hi[a] - extent).abs() > 1e-9 * extent {
                return Err(RunError::Setup(format!(
                    "the fluid grid covers [0, {extent}] m along axis {a}, the particle domain [{}, {}] m",
                    domain.lo[a], domain.hi[a]
                )));
            }
        }
        if config.dt_ratio == 0 {
            return Err(RunError::Setup("DTRATIO must be at least 1".into()));
        }
        let dt_fluid = engine.config().dt * config.dt_ratio as f64;
        if (dt_fluid - fluid.config.dt).abs() > 1e-12 * dt_fluid {
            return Err(RunError::Setup(format!(
                "particle step × DTRATIO = {dt_fluid} s, but the fluid step is {} s",
                fluid.config.dt
            )));
        }
        let radius = engine.state().species().radius();
        let voidage = VoidageMap::new(&g, config.cell_ratio)?;
        let accumulated = [0, 1, 2].map(|d| Field::new(g.face_dims(d), 0.0));
        let accumulated_drag = accumulated.clone();
        let vorticity = [0, 1, 2].map(|_| Field::new(g.cell_dims(), 0.0));
        let mut run = Coupled {
            lattices: FluidLattices::new(&g),
            engine,
            fluid,
            config,
            voidage,
            accumulated,
            accumulated_drag,
            vorticity,
            radius,
            times: CoupledTimes::default(),
        };
        run.update_voidage()?;
        run.fluid.state.eps_old.clone_from(&run.fluid.state.eps);
        Ok(run)
    }

    /// The coupling settings.
    pub fn config(&self) -> &CoupledConfig {
        &self.config
    }

    /// Time spent per phase in all fluid steps so far.
    pub fn times(&self) -> CoupledTimes {
        self.times
    }

    /// Recomputes the voidage field from the particles; returns the solid volume, m³.
    fn update_voidage(&mut self) -> Result<f64, RunError> {
        let solid = self.voidage.compute(
            self.engine.state().positions(),
            self.radius,
            &mut self.fluid.state.eps,
        )?;
        crate::fluid::boundary::apply_voidage_bc(&self.fluid.grid, &mut self.fluid.state.eps);
        Ok(solid)
    }

    /// Advances the bed by one fluid step (`DTRATIO` particle steps), as the module doc says.
    pub fn fluid_step(&mut self) -> Result<CoupledReport, RunError> {
        let mut clock = Instant::now();
        let s = &mut self.fluid.state;
        s.eps_old.clone_from(&s.eps);
        for field in self
            .accumulated
            .iter_mut()
            .chain(self.accumulated_drag.iter_mut())
        {
            field.data.iter_mut().for_each(|x| *x = 0.0);
        }
        crate::coupling::fluid_fields::vorticity(
            &self.fluid.grid,
            &self.fluid.state.u,
            &mut self.vorticity,
        );
        let fluid = self.fluid.config.fluid;
        let d_p = 2.0 * self.radius;
        let mut lift_skipped = 0;
        let mut torque_extrapolated = 0;
        let mut solid = 0.0;
        let mut total = Vec3::zeros();
        for _ in 0..self.config.dt_ratio {
            self.times.coupling += lap(&mut clock);
            solid = self.update_voidage()?;
            self.times.voidage += lap(&mut clock);
            let n = self.engine.state().len();
            for i in 0..n {
                let st = self.engine.state();
                let (x, v, omega) = (st.positions()[i], st.velocities()[i], st.spins()[i]);
                let stencils = self.lattices.stencils(x);
                let u = stencils.velocity(&self.fluid.state.u);
                let eps = stencils
                    .centred(&self.fluid.state.eps)
                    .clamp(f64::MIN_POSITIVE, 1.0);
                let curl = Vec3::new(
                    stencils.centred(&self.vorticity[0]),
                    stencils.centred(&self.vorticity[1]),
                    stencils.centred(&self.vorticity[2]),
                );
                let f = fluid_force(&self.config.forces, &fluid, d_p, eps, u, curl, v, omega)?;
                lift_skipped += usize::from(f.lift_skipped);
                torque_extrapolated += usize::from(f.torque_extrapolated);
                let reaction = f.on_fluid();
                total += reaction;
                let slip = (u - v).norm();
                if self.config.implicit_drag && slip > 0.0 {
                    // −F_D = −K (u − v): K into a_P, K v (and the lift's reaction) into b.
                    let k = f.drag.norm() / slip;
                    stencils.give_force(k * v - f.lift, &mut self.accumulated);
                    stencils.give_force(Vec3::repeat(k), &mut self.accumulated_drag);
                } else {
                    stencils.give_force(reaction, &mut self.accumulated);
                }
                let (f_ext, t_ext) = self.engine.external_mut();
                f_ext[i] = f.drag + f.lift;
                t_ext[i] = f.torque;
            }
            self.times.coupling += lap(&mut clock);
            self.engine.step()?;
            self.times.particles += lap(&mut clock);
        }
        let k = 1.0 / self.config.dt_ratio as f64;
        for d in 0..3 {
            let s = &mut self.fluid.state;
            for (dst, src) in s.force[d].data.iter_mut().zip(&self.accumulated[d].data) {
                *dst = src * k;
            }
            for (dst, src) in s.drag[d]
                .data
                .iter_mut()
                .zip(&self.accumulated_drag[d].data)
            {
                *dst = src * k;
            }
        }
        self.times.coupling += lap(&mut clock);
        let report = self.fluid.step()?;
        self.times.fluid += lap(&mut clock);
        Ok(CoupledReport {
            fluid: report,
            lift_skipped,
            torque_extrapolated,
            solid_volume: solid,
            force_on_fluid: total * k,
        })
    }
}

/// The time since `clock`, which is reset to now.
fn lap(clock: &mut Instant) -> Duration {
    let now = Instant::now();
    let d = now - *clock;
    *clock = now;
    d
}
