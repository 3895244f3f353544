//! One fluid step of the Particle-X main loop (Fig. 4.1, App. B.2):
//!
//! 1. the present voidage becomes the old one (for the transient term of continuity,
//!    Eq. 4.2-19 with K-2);
//! 2. `DTRATIO` times: the voidage of every fluid cell from the particles
//!    ([`VoidageMap`]); the fluid velocity and voidage at each particle (trilinear on the
//!    staggered fields); the fluid's drag (with the run's Д), lift and torque on it
//!    ([`crate::coupling::fluid_force`], evaluated for blocks of beads at once by
//!    [`crate::coupling::particle_forces::fluid_forces`]), handed to the particle engine as
//!    external forces; the reaction `−(drag + lift)` distributed with the same weights to
//!    the momentum control volumes and accumulated; one particle step (collisions, magnetic forces, gravity and buoyancy,
//!    integration);
//! 3. the accumulated reaction divided by `DTRATIO` becomes the fluid's particle force
//!    `F` (App. B.2: "the final result needs to be divided by DTRATIO");
//! 4. one fluid step (x-, y-, z-momentum, pressure correction; Tables 4.1–4.4).
//!
//! Each sub-step runs as named stages in App. B.2's order — voidage, interpolation, fluid
//! forces, engine step, reaction — then the fluid step; the per-bead stages run either in
//! blocks of beads in vector instructions or bead by bead with the model functions
//! ([`CouplingPath`], `stages`), with the same operations in the same order.
//!
//! The fluid velocity seen by the particles during the sub-steps is the one of the previous
//! fluid step, as in Particle-X; so is its vorticity `∇×u` (cell-centre differences,
//! [`crate::coupling::fluid_fields::vorticity`], interpolated like ε), which the lift forces
//! and the relative spin `ω − ½∇×u` use.

use std::time::{Duration, Instant};

use crate::Vec3;
use crate::coupling::{
    CentredFields, CouplingPath, FluidForceModel, FluidLattices, Reactions, SharedStencils,
    VoidageMap,
};
use crate::fluid::{Field, FluidSolver, StepReport};
use crate::particles::Engine;

pub use super::error::RunError;
pub use super::snapshot::CoupledSnapshot;

mod stages;
pub use stages::{FluidAtBead, ReactionInput};
use stages::{SubStep, Tally};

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
    /// `−K (u_old − v)` of App. B.2. With forward Euler the particles' drag is implicit too:
    /// `K (u_old − v_new)` (the engine solves for `v_new`, R-15). Off reproduces the thesis;
    /// on lifts the stability limits of the explicit coupling (docs/DEVIATIONS.md ).
    /// The two phases' momenta then agree to `K (u_new − u_old)` and `K (v_new − v_old)`, not
    /// to round-off.
    pub implicit_drag: bool,
    /// With `implicit_drag`: whether the particles' drag is implicit too (with forward
    /// Euler). Off keeps App. B.2's explicit particle drag `K (u_old − v_old)` and treats
    /// only the fluid's side of the exchange implicitly (its a_P): the smallest departure
    /// from App. B.2 that lifts the fluid-side limit of R-11 (`method.implicit_drag_particles`).
    pub implicit_particle_drag: bool,
    /// How the fluid is read beyond the column's faces at the beads, and where the reactions
    /// given there go (R-14; `method.particle_boundary`).
    pub particle_boundary: crate::coupling::ParticleBoundary,
    /// Which implementation of the per-bead stages runs (`method.coupling_path`): blocks of
    /// beads in vector instructions, or bead by bead with the model functions; the same
    /// state bit for bit.
    pub path: CouplingPath,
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
    /// Sub-steps whose neighbour lists were rebuilt (a bead moved more than half the Verlet
    /// skin since the last build).
    pub list_rebuilds: usize,
    /// Solid volume on the grid at the last sub-step, m³ (equals N V_p to round-off).
    pub solid_volume: f64,
    /// Total force the particles gave the fluid, averaged over the sub-steps, N: the sum of
    /// every particle's reaction `−(drag + lift)`.
    pub force_on_fluid: Vec3,
    /// The same force as the fluid's momentum equations receive it, N: the sum over every
    /// momentum CV of the particle-force field (explicit coupling), or of `b − K u_old`
    /// (implicit drag: the source minus the implicit coefficient times the velocity the
    /// particles saw). Equal to [`Self::force_on_fluid`] to round-off when the exchange
    /// conserves momentum (checked by [`crate::run::invariants`]).
    pub force_in_fluid: Vec3,
    /// `Σ |reaction|` over particles and components, averaged over the sub-steps, N: the
    /// scale of the round-off in the two sums above.
    pub force_scale: f64,
    /// Particle reactions summed (particles × sub-steps).
    pub force_terms: usize,
    /// The stiffest explicitly integrated particle drag of the step (None when the
    /// particles' drag is implicit, `method.implicit_drag` with forward Euler, R-15).
    pub explicit_drag: Option<DragStiffness>,
    /// With the explicit coupling of App. B.2 (no `method.implicit_drag`): the largest
    /// `Δt_f β / (ρf ε V)` over the fluid cells, β the sub-step mean of the particles'
    /// linearised drag coefficients `∂|F_D|/∂|u − v| = n K` given to the cell (kg/s; K the
    /// secant `|F_D|/|u − v|`, n from [`crate::fluid_forces::drag::di_felice::drag_exponent`], 1.5–1.7 at
    /// the bed's Re_p), Δt_f the fluid step (s), V the cell's volume (m³). An explicit
    /// update of the exchange changes a small change of the fluid's slip by
    /// `1 − Δt_f β/(ρf ε V)` per fluid step when nothing else acts — unstable beyond 2 for a
    /// cell whose beads are held by contacts; the fluid's implicit terms, the pressure
    /// correction and beads that follow the fluid damp it, so it is a measure of stiffness,
    /// not a stability limit (docs/DEVIATIONS.md R-11). None with the implicit coupling.
    pub explicit_exchange: Option<ExchangeStiffness>,
}

/// The stiffest fluid cell of the explicit drag exchange ([`CoupledReport::explicit_exchange`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExchangeStiffness {
    /// `Δt_f β / (ρf ε V)` with β the linearised coefficients (dimensionless).
    pub value: f64,
    /// The cell (1-based interior indices i, j, k of the fluid grid).
    pub cell: [usize; 3],
    /// The cell's voidage.
    pub voidage: f64,
}

/// How stiff a particle's explicitly integrated drag is: `Δt K / m`, with `K = |F_D|/|u − v|`
/// (kg/s) the drag's coefficient, `Δt` the particle step (s) and `m` the particle's mass (kg).
///
/// Integrated explicitly, the drag alone changes a bead's slip by the factor `1 − ΔtK/m` per
/// step under forward Euler (Eq. 4.2-22), so the slip grows, alternating in sign, once
/// `ΔtK/m > 2`; Adams–Bashforth 2 (Eq. 4.2-23) is stable for `ΔtK/m < 1` only (its stability
/// interval on the negative real axis). This is how the thesis's sample input diverges
/// (docs/DEVIATIONS.md R-15).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragStiffness {
    /// `Δt K / m` (dimensionless).
    pub value: f64,
    /// The particle's permanent id.
    pub particle: u32,
    /// Its position, m.
    pub position: Vec3,
}

impl DragStiffness {
    /// The largest `Δt K / m` for which `integrator` damps the drag's slip (2 for forward
    /// Euler, 1 for Adams–Bashforth 2).
    pub fn limit(integrator: crate::integrators::Integrator) -> f64 {
        match integrator {
            crate::integrators::Integrator::Euler => 2.0,
            crate::integrators::Integrator::AdamsBashforth2 => 1.0,
        }
    }
}

/// The fluid at each particle ([`Coupled::particle_fluid`]), in the engine's order.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticleFluid {
    /// Voidage ε interpolated to the particle centre, in (0, 1].
    pub voidage: Vec<f64>,
    /// Interstitial fluid velocity u at the centre, m/s.
    pub velocity: Vec<Vec3>,
    /// Particle Reynolds number `Re_p` (Eq. 2.2-8), dimensionless.
    pub reynolds: Vec<f64>,
    /// Rotation Reynolds number `Re_ω` (Eq. 2.2-17), dimensionless.
    pub reynolds_rotation: Vec<f64>,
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
    engine: Engine,
    fluid: FluidSolver,
    config: CoupledConfig,
    lattices: SharedStencils,
    voidage: VoidageMap,
    /// ε and `∇×u` at the cell centres, packed for the interpolation to the particles.
    centred: CentredFields,
    /// The particles' reaction and (implicit drag) drag coefficients over the sub-steps.
    accumulated: Reactions,
    /// With the explicit coupling: the particles' linearised drag coefficients n K (kg/s)
    /// given to the cell centres over the sub-steps, for [`CoupledReport::explicit_exchange`].
    exchange: Field,
    vorticity: [Field; 3],
    /// With [`crate::coupling::ParticleBoundary::ZeroGradient`]: the velocities as the beads
    /// read them this fluid step.
    u_view: [Field; 3],
    /// On the direct path with [`crate::coupling::ParticleBoundary::ZeroGradient`]: ε as the
    /// beads read it this sub-step (the inlet ghost row as the first row).
    eps_view: Field,
    radius: f64,
    times: CoupledTimes,
}

impl Coupled {
    /// The particles.
    pub fn engine(&self) -> &Engine {
        &self.engine
    }

    /// The fluid.
    pub fn fluid(&self) -> &FluidSolver {
        &self.fluid
    }

    /// The particles, to set a state between fluid steps (a bed's velocities, a test's or an
    /// oracle stage's inputs). The next fluid step derives everything the coupling keeps
    /// (voidage, the fluid at the beads, the reactions) from the state anew.
    pub fn engine_mut(&mut self) -> &mut Engine {
        &mut self.engine
    }

    /// The fluid, to set its fields between fluid steps (an oracle stage's inputs); as
    /// [`Coupled::engine_mut`], the next fluid step derives the coupling's fields anew.
    pub fn fluid_mut(&mut self) -> &mut FluidSolver {
        &mut self.fluid
    }

    /// The engine and the fluid solver, uncoupled.
    pub fn into_parts(self) -> (Engine, FluidSolver) {
        (self.engine, self.fluid)
    }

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
                return Err(RunError::DomainMismatch {
                    axis: a,
                    extent,
                    lo: domain.lo[a],
                    hi: domain.hi[a],
                });
            }
        }
        let dt_fluid = engine.config().dt * config.dt_ratio as f64;
        if config.dt_ratio == 0 || (dt_fluid - fluid.config.dt).abs() > 1e-12 * dt_fluid {
            return Err(RunError::StepMismatch {
                particle_dt: engine.config().dt,
                dt_ratio: config.dt_ratio,
                fluid_dt: fluid.config.dt,
            });
        }
        let radius = engine.state().species().radius();
        let voidage = VoidageMap::new(&g, config.cell_ratio)?;
        let accumulated = Reactions::new(&g);
        let vorticity = [0, 1, 2].map(|_| Field::new(g.cell_dims(), 0.0));
        let exchange = Field::new(g.cell_dims(), 0.0);
        let u_view = [0, 1, 2].map(|d| Field::new(g.face_dims(d), 0.0));
        let lattices =
            SharedStencils::new(&FluidLattices::new(&g)).ok_or(RunError::LatticeBases)?;
        let mut run = Coupled {
            lattices,
            centred: CentredFields::new(&g),
            engine,
            fluid,
            config,
            voidage,
            accumulated,
            exchange,
            vorticity,
            u_view,
            eps_view: Field::new(g.cell_dims(), 1.0),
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

    /// The state to checkpoint ([`CoupledSnapshot`]).
    pub fn snapshot(&self) -> CoupledSnapshot {
        CoupledSnapshot {
            engine: self.engine.snapshot(),
            fluid: self.fluid.state.clone(),
        }
    }

    /// The digest of the present state, [`CoupledSnapshot::sha256`] of [`Coupled::snapshot`].
    pub fn state_sha256(&self) -> Result<String, RunError> {
        self.snapshot().sha256().map_err(|e| RunError::Serialise {
            what: "the state",
            reason: e.to_string(),
        })
    }

    /// [`Coupled::snapshot`] into an existing snapshot, reusing its memory.
    pub fn snapshot_into(&self, snap: &mut CoupledSnapshot) {
        self.engine.snapshot_into(&mut snap.engine);
        snap.fluid.clone_from(&self.fluid.state);
    }

    /// Puts a snapshot back (checked first: the particles as [`Engine::restore`], every
    /// fluid field with this grid's dimensions, a finite time). On an error nothing changes.
    pub fn restore(&mut self, snap: &CoupledSnapshot) -> Result<(), RunError> {
        let now = &self.fluid.state;
        let f = &snap.fluid;
        let pairs = [
            ("p", &now.p, &f.p),
            ("eps", &now.eps, &f.eps),
            ("eps_old", &now.eps_old, &f.eps_old),
        ]
        .into_iter()
        .chain((0..3).map(|d| ("u", &now.u[d], &f.u[d])))
        .chain((0..3).map(|d| ("force", &now.force[d], &f.force[d])))
        .chain((0..3).map(|d| ("drag", &now.drag[d], &f.drag[d])));
        for (name, a, b) in pairs {
            if a.dims != b.dims || b.data.len() != b.dims.iter().product::<usize>() {
                return Err(RunError::FieldShape {
                    what: format!("the snapshot's fluid field {name}"),
                    found: b.dims,
                    values: b.data.len(),
                    expected: a.dims,
                });
            }
        }
        if !f.time.is_finite() || !f.step_origin.is_finite() {
            return Err(RunError::SnapshotClock {
                time: f.time,
                step_origin: f.step_origin,
                steps: f.steps,
            });
        }
        self.engine.restore(&snap.engine)?;
        self.fluid.state.clone_from(&snap.fluid);
        Ok(())
    }

    /// The fluid as each particle meets it now, for the particle frames (App. C.2's
    /// `FLUID.2.PARTICLE.VOIDAGE`, `FLUID.2.PARTICLE.U*`, `PARTICLE.REYNOLDS` and
    /// `PARTICLE.REYNOLDS.ROTATION`), interpolated from the present fields as a sub-step
    /// interpolates them (trilinear from each staggered lattice, the voidage clamped to
    /// (0, 1]); the vorticity is taken from the present velocities (Eq. 2.2-16).
    ///
    /// Per particle, in the engine's order: ε at the centre; the interstitial fluid velocity
    /// u (m/s); `Re_p = ρf d_p |u − v| / μf` (Eq. 2.2-8); `Re_ω = ρf d_p² |ω − ½∇×u| / (4 μf)`
    /// (Eqs. 2.2-16, 2.2-17). Errors: a non-finite interpolated value (the model functions'
    /// [`crate::ModelError`]).
    pub fn particle_fluid(&self) -> Result<ParticleFluid, RunError> {
        let g = &self.fluid.grid;
        let s = &self.fluid.state;
        let mut curl = [0, 1, 2].map(|_| Field::new(g.cell_dims(), 0.0));
        crate::coupling::fluid_fields::vorticity(g, &s.u, &mut curl);
        let fluid = self.fluid.config.fluid;
        let d_p = 2.0 * self.radius;
        let st = self.engine.state();
        let n = st.len();
        let mut out = ParticleFluid {
            voidage: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            reynolds: Vec::with_capacity(n),
            reynolds_rotation: Vec::with_capacity(n),
        };
        // The fields as the beads read them (R-14, `particle_boundary`).
        let zero_gradient =
            self.config.particle_boundary == crate::coupling::ParticleBoundary::ZeroGradient;
        let mut view = None;
        let mut eps_read = None;
        if zero_gradient {
            let mut u = [0, 1, 2].map(|d| Field::new(g.face_dims(d), 0.0));
            crate::coupling::fluid_fields::particle_view_velocity(g, &s.u, &s.eps, &mut u);
            view = Some(u);
            let mut e = s.eps.clone();
            for i in 0..e.dims[0] {
                for k in 0..e.dims[2] {
                    let v = e.at([i, 1, k]);
                    e.set([i, 0, k], v);
                }
            }
            eps_read = Some(e);
        }
        let (u_read, e_read) = (
            view.as_ref().unwrap_or(&s.u),
            eps_read.as_ref().unwrap_or(&s.eps),
        );
        for ((x, v), omega) in st.positions().iter().zip(st.velocities()).zip(st.spins()) {
            let at = self.lattices.stencils(*x);
            let u = at.velocity(u_read);
            let w = Vec3::new(
                at.centred(&curl[0]),
                at.centred(&curl[1]),
                at.centred(&curl[2]),
            );
            out.voidage
                .push(at.centred(e_read).clamp(f64::MIN_POSITIVE, 1.0));
            out.reynolds
                .push(crate::fluid_forces::drag::particle_reynolds(
                    &fluid,
                    d_p,
                    (u - v).norm(),
                )?);
            out.reynolds_rotation
                .push(crate::fluid_forces::lift::rotation_reynolds(
                    &fluid,
                    d_p,
                    crate::fluid_forces::lift::relative_spin(*omega, w),
                )?);
            out.velocity.push(u);
        }
        Ok(out)
    }

    /// Time spent per phase in all fluid steps so far.
    pub fn times(&self) -> CoupledTimes {
        self.times
    }

    /// Stage 1: recomputes the voidage field from the particles (in blocks of spheres or
    /// sphere by sphere, as the run's [`CouplingPath`] says); returns the solid volume, m³.
    ///
    /// Kept out of line (one call per sub-step) so that a profile separates the voidage
    /// phase from the coupling around it, as the phase timers do.
    #[inline(never)]
    fn update_voidage(&mut self) -> Result<f64, RunError> {
        let (x, eps) = (self.engine.state().positions(), &mut self.fluid.state.eps);
        let solid = match self.config.path {
            CouplingPath::Blocked => self.voidage.compute(x, self.radius, eps)?,
            CouplingPath::Direct => self.voidage.compute_direct(x, self.radius, eps)?,
        };
        crate::fluid::boundary::apply_voidage_bc(&self.fluid.grid, &mut self.fluid.state.eps);
        Ok(solid)
    }

    /// Advances the bed by one fluid step (`DTRATIO` particle steps), as the module doc says:
    /// the stages of App. B.2 in order, on the run's [`CouplingPath`] (the module `stages`).
    pub fn fluid_step(&mut self) -> Result<CoupledReport, RunError> {
        let mut clock = Instant::now();
        self.begin_fluid_step();
        // The implicit drag acts on the particles too when they are integrated by forward
        // Euler; Adams–Bashforth 2 keeps its explicit drag.
        let euler = self.engine.config().integrator == crate::integrators::Integrator::Euler;
        let sub = SubStep {
            implicit_drag: self.config.implicit_drag,
            implicit_particles: self.config.implicit_drag
                && self.config.implicit_particle_drag
                && euler,
            dt_over_m: self.engine.config().dt / self.engine.state().species().mass(),
        };
        let mut tally = Tally::default();
        for _ in 0..self.config.dt_ratio {
            self.times.coupling += lap(&mut clock);
            // 1. The voidage of the fluid cells from the beads.
            tally.solid = self.update_voidage()?;
            self.times.voidage += lap(&mut clock);
            match self.config.path {
                CouplingPath::Blocked => {
                    // 2. interpolation, 3. fluid forces and 5. reactions, block by block.
                    self.beads_blocked(&sub, &mut tally)?;
                    self.times.coupling += lap(&mut clock);
                    // 4. The engine's step.
                    tally.list_rebuilds += usize::from(self.engine.step()?.rebuilt);
                    self.times.particles += lap(&mut clock);
                }
                CouplingPath::Direct => {
                    // 2. The fluid interpolated to each bead.
                    let beads = self.interpolate_direct();
                    // 3. Each bead's fluid forces, handed to the engine.
                    let forces = self.fluid_forces_direct(&beads, &sub, &mut tally)?;
                    self.times.coupling += lap(&mut clock);
                    // 4. The engine's step.
                    tally.list_rebuilds += usize::from(self.engine.step()?.rebuilt);
                    self.times.particles += lap(&mut clock);
                    // 5. Each bead's reaction onto the fluid's nodes.
                    self.reactions_direct(&beads, &forces, &sub, &mut tally)?;
                }
            }
        }
        // 5. (cont.) The sub-steps' mean reaction becomes the fluid's particle force.
        let given = self.reaction_to_fluid();
        let explicit_exchange = if self.config.implicit_drag {
            None
        } else {
            self.exchange_stiffness()
        };
        self.times.coupling += lap(&mut clock);
        // 6. The fluid's step.
        let report = self.fluid.step()?;
        self.times.fluid += lap(&mut clock);
        let k = 1.0 / self.config.dt_ratio as f64;
        Ok(CoupledReport {
            fluid: report,
            lift_skipped: tally.lift_skipped,
            torque_extrapolated: tally.torque_extrapolated,
            list_rebuilds: tally.list_rebuilds,
            solid_volume: tally.solid,
            force_on_fluid: tally.total * k,
            force_in_fluid: given * k,
            force_scale: tally.scale * k,
            force_terms: self.config.dt_ratio * self.engine.state().len(),
            explicit_drag: tally.explicit_drag,
            explicit_exchange,
        })
    }

    /// What a fluid step starts from: the present voidage becomes the old one, the
    /// accumulated reactions are cleared, and the vorticity (and, with the zero-gradient
    /// boundary, the velocities as the beads read them) are taken from the previous fluid
    /// step's velocities.
    fn begin_fluid_step(&mut self) {
        let s = &mut self.fluid.state;
        s.eps_old.clone_from(&s.eps);
        self.accumulated.clear();
        if !self.config.implicit_drag {
            self.exchange.data.iter_mut().for_each(|x| *x = 0.0);
        }
        crate::coupling::fluid_fields::vorticity(
            &self.fluid.grid,
            &self.fluid.state.u,
            &mut self.vorticity,
        );
        if self.config.path == CouplingPath::Blocked {
            self.centred.set_vorticity(&self.vorticity);
        }
        if self.config.particle_boundary == crate::coupling::ParticleBoundary::ZeroGradient {
            crate::coupling::fluid_fields::particle_view_velocity(
                &self.fluid.grid,
                &self.fluid.state.u,
                &self.fluid.state.eps,
                &mut self.u_view,
            );
        }
    }

    /// The reactions accumulated over the sub-steps divided by `DTRATIO` into the fluid's
    /// particle force (and, with the implicit drag, its coefficients); with the zero-gradient
    /// boundary the inlet face's and the ghosts' shares folded onto the nodes they read.
    /// Returns what the fluid's equations receive summed over the sub-steps, N
    /// ([`CoupledReport::force_in_fluid`] times `DTRATIO`).
    fn reaction_to_fluid(&mut self) -> Vec3 {
        let zero_gradient =
            self.config.particle_boundary == crate::coupling::ParticleBoundary::ZeroGradient;
        let k = 1.0 / self.config.dt_ratio as f64;
        let mut given = Vec3::zeros();
        for d in 0..3 {
            let u = &self.fluid.state.u[d].data;
            let b: f64 = self.accumulated.force(d).sum();
            let ku: f64 = (self.accumulated.coefficient(d).zip(u))
                .map(|(kd, u)| kd * u)
                .sum();
            given[d] = b - ku;
        }
        for d in 0..3 {
            let s = &mut self.fluid.state;
            for (dst, src) in s.force[d].data.iter_mut().zip(self.accumulated.force(d)) {
                *dst = src * k;
            }
            for (dst, src) in s.drag[d]
                .data
                .iter_mut()
                .zip(self.accumulated.coefficient(d))
            {
                *dst = src * k;
            }
        }
        if zero_gradient {
            let g = self.fluid.grid;
            let s = &mut self.fluid.state;
            // The inlet face's velocity is prescribed: the implicit drag's `K u` there is
            // known, at the velocity the beads read (`u_view`: u_y/ε of the first row), so it
            // goes to the first row as a force, and the exchange stays equal and opposite.
            // (A tangential ghost reads as its interior node, so its coefficient folds as it
            // is.) The inlet row's side ghosts too: they read the inlet face beside them.
            let dims = s.drag[1].dims;
            for i in 0..dims[0] {
                for k in 0..dims[2] {
                    let kd = s.drag[1].at([i, 0, k]);
                    if kd != 0.0 {
                        let f = s.force[1].at([i, 0, k]) - kd * self.u_view[1].at([i, 0, k]);
                        s.force[1].set([i, 0, k], f);
                        s.drag[1].set([i, 0, k], 0.0);
                    }
                }
            }
            crate::coupling::fluid_fields::fold_particle_ghosts(&g, &mut s.force);
            crate::coupling::fluid_fields::fold_particle_ghosts(&g, &mut s.drag);
            // What the fluid's equations now receive, from the folded nodes.
            for d in 0..3 {
                let b: f64 = s.force[d].data.iter().sum();
                let ku: f64 = (s.drag[d].data.iter().zip(&s.u[d].data))
                    .map(|(kd, u)| kd * u)
                    .sum();
                given[d] = (b - ku) * self.config.dt_ratio as f64;
            }
        }
        given
    }

    /// The stiffest interior cell of the explicit exchange accumulated this fluid step
    /// ([`CoupledReport::explicit_exchange`]), from the voidage of the last sub-step.
    fn exchange_stiffness(&self) -> Option<ExchangeStiffness> {
        let g = self.fluid.grid;
        let dt_f = self.fluid.config.dt;
        let rho_f = self.fluid.config.fluid.rho_f;
        let volume = g.spacing[0] * g.spacing[1] * g.spacing[2];
        let per_substep = 1.0 / self.config.dt_ratio as f64;
        let mut out: Option<ExchangeStiffness> = None;
        for i in 1..=g.cells[0] {
            for j in 1..=g.cells[1] {
                for k in 1..=g.cells[2] {
                    let beta = self.exchange.at([i, j, k]) * per_substep;
                    if beta == 0.0 {
                        continue;
                    }
                    let eps = self.fluid.state.eps.at([i, j, k]);
                    let value = dt_f * beta / (rho_f * eps * volume);
                    if out.is_none_or(|s| value > s.value) {
                        out = Some(ExchangeStiffness {
                            value,
                            cell: [i, j, k],
                            voidage: eps,
                        });
                    }
                }
            }
        }
        out
    }
}

/// The time since `clock`, which is reset to now.
fn lap(clock: &mut Instant) -> Duration {
    let now = Instant::now();
    let d = now - *clock;
    *clock = now;
    d
}
