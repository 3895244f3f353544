//! One particle time step over the bed: neighbour lists (rebuilt through a Verlet skin),
//! contact forces with history, wall contacts, magnetic forces, the integration of
//! Eqs. 2.2-1 .. 2.2-3 by forward Euler (Eq. 4.2-22) or Adams–Bashforth 2 (Eq. 4.2-23 with
//! K-9), and the checks.
//!
//! # One step ([`Engine::step`])
//! 1. **Neighbours**: when no list exists yet or some particle moved more than half the
//!    skin since the last build, the particles are re-sorted by cell (if
//!    [`EngineConfig::sort_on_rebuild`]), the contact list (cutoff `2 r_p + skin`) and the
//!    magnetic list (cutoff `r_c + skin`) are rebuilt and the contact histories carried over
//!    by the ids. With [`EngineConfig::skin_adapt`] the new lists' skin is first sized from
//!    how many steps the last lists served.
//! 2. **Forces**: `F_i = m_p g` (Eq. 2.2-4) `− V_p ρf g` (Eq. 2.2-5, if a fluid is given)
//!    `+` the caller's external force (the fluid coupling), torques the caller's; then the
//!    particle-particle contacts (2.2-22 .. 2.2-33), the six walls, and the magnetic forces
//!    (2.2-44/2.2-50, and 2.2-6 in a gradient).
//! 3. **Integration**: `a = F/m_p` (2.2-1), `α = T/I_p` (2.2-2), `dx/dt = v` (2.2-3), exactly as
//!    [`crate::integrators::Motion::advance`]: Euler `v' = v + aΔt`, `x' = x + v'Δt`; AB2
//!    `v' = v + (Δt/2)(3a − a₋)`, `x' = x + (Δt/2)(3v − v₋)`, started by one Euler step.
//! 4. **Checks**: a non-finite force, torque, position, velocity or spin is
//!    [`ParticleError::NonFinite`]; a centre outside the column is
//!    [`ParticleError::LeftDomain`]; both name the particle's id, its position and the step.
//!    After an error the state is partly advanced and should not be stepped further.
//!
//! The Δt_max check of Eq. 4.2-21 is made once, at [`Engine::new`]: a step above
//! `(1/10) 2π √(m_p/k_n)` only warns ([`Engine::warnings`]), as in Particle-X.

use std::time::{Duration, Instant};

use super::contacts::{ContactCounts, ContactList, HistoryRecord, apply_walls};
use super::magnetic::{
    BedMagnetics, DipoleModel, aligned_dipole_forces, alpha_of, dipole_pair_forces,
    external_forces, interacting_moments_listed, non_interacting_moments,
};
use super::neighbours::{AdaptiveSkin, CellGrid, NeighbourList, Verlet, pairs_cell_list};
use super::state::{Domain, ParticleState, check_species};
use super::{ParticleError, Result};
use crate::Vec3;
use crate::body_forces::{buoyancy, gravity};
use crate::collision::{ContactLaw, effective_mass};
use crate::constants::GRAVITY;
use crate::error::{ModelError, finite_vec, positive};
use crate::integrators::{Integrator, adams_bashforth2, euler};
use crate::properties::{Fluid, Particle};
use crate::timestep::timestep_warning;

const ENGINE: &str = "particle engine";

/// Parameters of the particle engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineConfig {
    /// Particle time step Δt, s (> 0).
    pub dt: f64,
    /// Time integrator (Eq. 4.2-22 or 4.2-23).
    pub integrator: Integrator,
    /// Particle-particle contact law (dashpots from the effective mass `m_p/2`, K-6).
    pub law_pp: ContactLaw,
    /// Particle-wall contact law (effective mass `m_p`).
    pub law_pw: ContactLaw,
    /// Gravitational acceleration g, m/s² (Eq. 2.2-4).
    pub gravity: Vec3,
    /// A liquid for the hydrostatic buoyancy of Eq. 2.2-5, or `None`.
    pub fluid: Option<Fluid>,
    /// The column: particles must stay inside it, and its faces are walls if `walls`.
    pub domain: Domain,
    /// Whether the six faces of `domain` are contact walls.
    pub walls: bool,
    /// Magnetic model, or `None` for the field off.
    pub magnetics: Option<BedMagnetics>,
    /// Verlet skin of the first lists, m (≥ 0): the fixed skin, or the smallest one when
    /// `skin_adapt` sizes the later lists' skins.
    pub skin: f64,
    /// Sizes each new list's skin from the life of the last one (`neighbours` module doc,
    /// *Adaptive skin*), between `skin` and its `max`; `None` keeps `skin` fixed.
    pub skin_adapt: Option<AdaptiveSkin>,
    /// Whether to re-sort the particles by cell at every list rebuild (memory locality).
    pub sort_on_rebuild: bool,
}

impl EngineConfig {
    /// The sample run of App. B.4 without the fluid: k_n 80, k_t 8 N/m, e 0.9, γ 0.3 for
    /// both p-p and p-w contacts with the dashpots of Eq. 2.2-24 evaluated with the effective
    /// mass (K-6: `m_p/2` for a pair, `m_p` for a wall), Δt = 2·10⁻⁴ s, forward Euler,
    /// gravity `(0, −9.81, 0)`, walls on, field off, skin `0.1 d_p` adapted up to `0.5 d_p`
    /// for lists that serve 16 steps ([`AdaptiveSkin::thesis`]), re-sorting on.
    pub fn thesis(species: &Particle, domain: Domain) -> Result<Self> {
        check_species(species)?;
        let m = species.mass();
        Ok(EngineConfig {
            dt: 2.0e-4,
            integrator: Integrator::Euler,
            law_pp: ContactLaw::from_restitution(80.0, 8.0, 0.9, 0.3, effective_mass(m, m))?,
            law_pw: ContactLaw::from_restitution(
                80.0,
                8.0,
                0.9,
                0.3,
                effective_mass(m, f64::INFINITY),
            )?,
            gravity: Vec3::from(GRAVITY),
            fluid: None,
            domain,
            walls: true,
            magnetics: None,
            skin: 0.1 * species.d_p,
            skin_adapt: Some(AdaptiveSkin::thesis(species.d_p)),
            sort_on_rebuild: true,
        })
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StepReport {
    /// Steps completed after this one.
    pub step: u64,
    /// Contact counts of this step.
    pub counts: ContactCounts,
    /// Whether the neighbour lists were rebuilt in this step.
    pub rebuilt: bool,
    /// Magnetic pairs within the cutoff.
    pub magnetic_pairs: usize,
    /// Sweeps of the interacting-dipole iteration (0 otherwise).
    pub magnetic_sweeps: usize,
}

/// Wall-clock time spent in each phase, accumulated over the steps taken.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseTimes {
    /// List rebuilds (including re-sorting and history carry-over).
    pub neighbours: Duration,
    /// Body forces and particle-particle contacts.
    pub contacts: Duration,
    /// Wall contacts.
    pub walls: Duration,
    /// Moments and magnetic forces.
    pub magnetics: Duration,
    /// Integration and checks.
    pub integrate: Duration,
}

impl PhaseTimes {
    /// Sum of all phases.
    pub fn total(&self) -> Duration {
        self.neighbours + self.contacts + self.walls + self.magnetics + self.integrate
    }
}

/// The evolving part of an [`Engine`] ([`Engine::snapshot`], [`Engine::restore`]): what a
/// checkpoint stores of the particles. The parameters are not in it; they come from the case.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EngineSnapshot {
    state: ParticleState,
    contacts: ContactList,
    mag_list: NeighbourList,
    verlet: Verlet,
    built: bool,
    pending: Option<Vec<HistoryRecord>>,
    step: u64,
    last: StepReport,
}

impl EngineSnapshot {
    /// The particle state in the snapshot.
    pub fn state(&self) -> &ParticleState {
        &self.state
    }
    /// Steps completed when the snapshot was taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }
}

/// The particle engine: a state, its parameters, the neighbour lists and contact histories.
#[derive(Debug, Clone)]
pub struct Engine {
    state: ParticleState,
    config: EngineConfig,
    contacts: ContactList,
    mag_list: NeighbourList,
    grid: CellGrid,
    verlet: Verlet,
    built: bool,
    /// Histories saved by id when the lists were invalidated between steps (state handed
    /// out mutably, positions replaced), restored at the next rebuild.
    pending: Option<Vec<HistoryRecord>>,
    step: u64,
    warnings: Vec<String>,
    times: PhaseTimes,
    alpha: f64,
    scratch: Vec<Vec3>,
    body_force: Vec3,
    last: StepReport,
}

impl Engine {
    /// An engine for `state` with `config`. Checks every parameter (Δt > 0, both laws, finite
    /// gravity, skin ≥ 0, the magnetic model, the fluid), that every particle starts inside
    /// the column ([`ParticleError::LeftDomain`] at step 0 otherwise), and the time step
    /// against Eq. 4.2-21 (a warning, see [`Engine::warnings`]).
    ///
    /// ```
    /// use magbed::Vec3;
    /// use magbed::particles::{Domain, Engine, EngineConfig, ParticleState};
    /// use magbed::properties::Particle;
    /// let bead = Particle::thesis();
    /// let cfg = EngineConfig::thesis(&bead, Domain::column()).unwrap();
    /// let state = ParticleState::at_rest(bead, vec![Vec3::new(0.05, 0.1, 0.025)]).unwrap();
    /// let mut engine = Engine::new(state, cfg).unwrap();
    /// engine.run(10).unwrap();
    /// // Free fall under semi-implicit Euler: v = −g·10 Δt exactly as the sum of ten steps.
    /// let v = engine.state().velocities()[0].y;
    /// assert!((v + 9.81 * 10.0 * 2e-4).abs() < 1e-15);
    /// ```
    pub fn new(state: ParticleState, config: EngineConfig) -> Result<Self> {
        let sp = *state.species();
        check_species(&sp)?;
        positive(ENGINE, "dt", config.dt)?;
        config.law_pp.validate()?;
        config.law_pw.validate()?;
        finite_vec(ENGINE, "g", config.gravity)?;
        if !(config.skin.is_finite() && config.skin >= 0.0) {
            return Err(ModelError::OutOfRange {
                model: ENGINE,
                quantity: "skin",
                value: config.skin,
                allowed: ">= 0",
            }
            .into());
        }
        if let Some(a) = config.skin_adapt {
            if !(a.max.is_finite() && a.max >= config.skin) {
                return Err(ModelError::OutOfRange {
                    model: ENGINE,
                    quantity: "skin_adapt.max",
                    value: a.max,
                    allowed: "finite and >= skin",
                }
                .into());
            }
            if a.target_steps == 0 {
                return Err(ModelError::OutOfRange {
                    model: ENGINE,
                    quantity: "skin_adapt.target_steps",
                    value: 0.0,
                    allowed: ">= 1",
                }
                .into());
            }
        }
        let domain = Domain::new(config.domain.lo, config.domain.hi)?;
        let mut body_force = gravity(sp.mass(), config.gravity);
        if let Some(f) = config.fluid {
            positive(ENGINE, "rho_f", f.rho_f)?;
            body_force += buoyancy(sp.volume(), f.rho_f, config.gravity);
        }
        let mut alpha = 0.0;
        if let Some(mag) = &config.magnetics {
            mag.validate()?;
            alpha = alpha_of(sp.chi_p, sp.d_p)?;
        }
        for (k, x) in state.x.iter().enumerate() {
            if !domain.contains(x) {
                return Err(ParticleError::LeftDomain {
                    id: state.id[k],
                    position: *x,
                    step: 0,
                });
            }
        }
        let mut warnings = Vec::new();
        for law in [&config.law_pp, &config.law_pw] {
            if let Some(w) = timestep_warning(config.dt, sp.mass(), law.k_n)?
                && !warnings.contains(&w)
            {
                warnings.push(w);
            }
        }
        let mut e = Engine {
            state,
            config,
            contacts: ContactList::default(),
            mag_list: NeighbourList::default(),
            grid: CellGrid::default(),
            verlet: Verlet::new(config.skin),
            built: false,
            pending: None,
            step: 0,
            warnings,
            times: PhaseTimes::default(),
            alpha,
            scratch: Vec::new(),
            body_force,
            last: StepReport::default(),
        };
        if let Some(mag) = &e.config.magnetics {
            non_interacting_moments(&e.state.x, &mag.field, e.alpha, &mut e.state.moment);
        }
        Ok(e)
    }

    /// The state.
    pub fn state(&self) -> &ParticleState {
        &self.state
    }
    /// The state, to change velocities, spins or external forces (or to re-order it) between
    /// steps. The contact histories are saved by id first and the lists rebuilt at the next
    /// step, so any re-ordering done through it is safe. Positions change only through
    /// [`Engine::set_positions`].
    pub fn state_mut(&mut self) -> &mut ParticleState {
        self.invalidate();
        &mut self.state
    }

    /// The external forces (N) and torques (N·m) added to every particle at the next steps
    /// (the fluid's, in the coupled run). Unlike [`Engine::state_mut`] this cannot re-order
    /// the state, so the neighbour lists stay valid.
    #[inline]
    pub fn external_mut(&mut self) -> (&mut [Vec3], &mut [Vec3]) {
        self.state.external_mut()
    }

    /// Implicit drag coefficients (kg/s) of the next steps (see
    /// [`ParticleState::implicit_drag_mut`]); like [`Engine::external_mut`], it cannot re-order
    /// the state.
    #[inline]
    pub fn implicit_drag_mut(&mut self) -> &mut [f64] {
        self.state.implicit_drag_mut()
    }

    /// Saves the histories by id (once) and marks the lists stale.
    fn invalidate(&mut self) {
        if self.built {
            self.pending = Some(self.contacts.export(&self.state.id));
            self.built = false;
        }
    }
    /// Replaces the positions (m, same count, finite, inside the column); lists are rebuilt
    /// at the next step with the histories kept.
    pub fn set_positions(&mut self, x: &[Vec3]) -> Result<()> {
        if x.len() != self.state.len() {
            return Err(ModelError::Undefined {
                model: ENGINE,
                reason: format!("{} positions for {} particles", x.len(), self.state.len()),
            }
            .into());
        }
        for (k, p) in x.iter().enumerate() {
            finite_vec(ENGINE, "x", *p)?;
            if !self.config.domain.contains(p) {
                return Err(ParticleError::LeftDomain {
                    id: self.state.id[k],
                    position: *p,
                    step: self.step,
                });
            }
        }
        self.invalidate();
        self.state.x.copy_from_slice(x);
        Ok(())
    }
    /// The Verlet skin of the present lists, m (the configured skin until lists are rebuilt
    /// under [`EngineConfig::skin_adapt`]).
    pub fn skin(&self) -> f64 {
        self.verlet.skin
    }
    /// The parameters.
    pub fn config(&self) -> &EngineConfig {
        &self.config
    }
    /// Steps completed.
    pub fn step_count(&self) -> u64 {
        self.step
    }
    /// Warnings raised so far (the Eq. 4.2-21 check).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }
    /// Time spent per phase so far.
    pub fn phase_times(&self) -> PhaseTimes {
        self.times
    }
    /// The particle-particle contact list with its histories.
    pub fn contacts(&self) -> &ContactList {
        &self.contacts
    }
    /// The report of the last step.
    pub fn last_report(&self) -> StepReport {
        self.last
    }

    /// Everything of the engine that changes as it steps, for a checkpoint: the
    /// whole state (positions, velocities, spins, forces, moments, integrator history, wall
    /// histories), the contact list with every pair's tangential history, the magnetic list,
    /// the Verlet reference positions, the step counter and the last report. With the same
    /// [`EngineConfig`], [`Engine::restore`] of a snapshot continues bit-identically.
    pub fn snapshot(&self) -> EngineSnapshot {
        EngineSnapshot {
            state: self.state.clone(),
            contacts: self.contacts.clone(),
            mag_list: self.mag_list.clone(),
            verlet: self.verlet.clone(),
            built: self.built,
            pending: self.pending.clone(),
            step: self.step,
            last: self.last,
        }
    }

    /// [`Engine::snapshot`] into an existing snapshot, reusing its memory (the run loop keeps
    /// the last good state this way every fluid step).
    pub fn snapshot_into(&self, snap: &mut EngineSnapshot) {
        snap.state.clone_from(&self.state);
        snap.contacts.clone_from(&self.contacts);
        snap.mag_list.clone_from(&self.mag_list);
        snap.verlet.clone_from(&self.verlet);
        snap.built = self.built;
        snap.pending.clone_from(&self.pending);
        snap.step = self.step;
        snap.last = self.last;
    }

    /// Puts a snapshot back. The snapshot is checked first, so that one read from a file
    /// cannot make a later step index out of bounds: the same species as this engine's, every
    /// per-particle array of one length N, unique ids, every centre finite and inside the
    /// column, neighbour lists of N particles with partners below N, one history per listed
    /// pair, Verlet positions for N particles (or none). On an error nothing is changed.
    pub fn restore(&mut self, snap: &EngineSnapshot) -> Result<()> {
        let bad = |reason: String| -> ParticleError {
            ModelError::Undefined {
                model: ENGINE,
                reason: format!("snapshot: {reason}"),
            }
            .into()
        };
        if snap.state.species != self.state.species {
            return Err(bad("another particle species".into()));
        }
        snap.state.check_layout().map_err(bad)?;
        let n = snap.state.len();
        snap.contacts
            .check(n)
            .map_err(|e| bad(format!("contact list: {e}")))?;
        snap.mag_list
            .check(n)
            .map_err(|e| bad(format!("magnetic list: {e}")))?;
        if !snap.verlet.reference_len_ok(n) {
            return Err(bad("Verlet positions of another particle count".into()));
        }
        let (s_min, s_max) = (
            self.config.skin,
            self.config.skin_adapt.map_or(self.config.skin, |a| a.max),
        );
        // Checked built or not: the skin in force carries over to the next lists.
        let s = snap.verlet.skin;
        if !(s >= s_min && s <= s_max) {
            return Err(bad(format!(
                "a Verlet skin of {s} m, outside this engine's {s_min}..={s_max} m"
            )));
        }
        for (k, x) in snap.state.x.iter().enumerate() {
            if !self.config.domain.contains(x) {
                return Err(ParticleError::LeftDomain {
                    id: snap.state.id[k],
                    position: *x,
                    step: snap.step,
                });
            }
        }
        self.state.clone_from(&snap.state);
        self.contacts.clone_from(&snap.contacts);
        self.mag_list.clone_from(&snap.mag_list);
        self.verlet.clone_from(&snap.verlet);
        self.built = snap.built;
        self.pending.clone_from(&snap.pending);
        self.step = snap.step;
        self.last = snap.last;
        Ok(())
    }

    /// Re-sorts the particles: new entry k is old entry `order[k]` (a permutation of `0..N`).
    /// The contact histories are carried over by the ids and the lists rebuilt at once.
    pub fn permute(&mut self, order: &[u32]) -> Result<()> {
        let was_built = self.built;
        self.invalidate();
        self.state.permute(order)?;
        if was_built {
            let records = self.pending.take().unwrap_or_default();
            self.build_lists(&records);
        }
        Ok(())
    }

    fn build_lists(&mut self, records: &[HistoryRecord]) {
        let r = self.state.species.radius();
        self.contacts.rebuild(
            &self.state.x,
            &self.state.id,
            2.0 * r + self.verlet.skin,
            &mut self.grid,
            records,
        );
        if let Some(mag) = &self.config.magnetics {
            pairs_cell_list(
                &self.state.x,
                mag.cutoff + self.verlet.skin,
                &mut self.grid,
                &mut self.mag_list,
            );
        }
        self.verlet.built(&self.state.x);
        self.built = true;
    }

    fn rebuild(&mut self) {
        let records = if self.built {
            self.contacts.export(&self.state.id)
        } else {
            self.pending.take().unwrap_or_default()
        };
        if self.config.sort_on_rebuild {
            let r = self.state.species.radius();
            self.grid.rebuild(&self.state.x, 2.0 * r + self.verlet.skin);
            let order = self.grid.order().to_vec();
            // `order` comes from the grid's counting sort: always a permutation.
            let _ = self.state.permute(&order);
        }
        self.build_lists(&records);
    }

    /// Advances the bed by one step Δt (see the module doc for the order of operations).
    /// Errors: [`ParticleError::NonFinite`], [`ParticleError::LeftDomain`], coincident
    /// centres, or a [`ModelError::NotConverged`] of the interacting-dipole solve.
    pub fn step(&mut self) -> Result<StepReport> {
        let t0 = Instant::now();
        let mut report = StepReport::default();
        if !self.built || self.verlet.needs_rebuild(&self.state.x) {
            // A list that lasted until a bead moved s/2 sizes the next one's skin; lists
            // dropped for other reasons (new positions, a re-sort) keep the skin.
            if self.built
                && let Some(a) = self.config.skin_adapt
            {
                self.verlet.skin = a.next(self.verlet.skin, self.verlet.served(), self.config.skin);
            }
            self.rebuild();
            report.rebuilt = true;
        }
        self.verlet.serve();
        let t1 = Instant::now();
        let cfg = self.config;
        let sp = self.state.species;
        let r = sp.radius();
        let st = &mut self.state;
        if st.f_ext.len() == st.x.len() {
            for k in 0..st.x.len() {
                st.force[k] = self.body_force + st.f_ext[k];
                st.torque[k] = st.t_ext[k];
            }
        } else {
            st.force.iter_mut().for_each(|f| *f = self.body_force);
            st.torque.iter_mut().for_each(|t| *t = Vec3::zeros());
        }
        let (pp, pp_slide) = self.contacts.apply(
            &cfg.law_pp,
            r,
            cfg.dt,
            &st.id,
            &st.x,
            &st.v,
            &st.omega,
            &mut st.force,
            &mut st.torque,
        )?;
        let t2 = Instant::now();
        let (pw, pw_slide) = if cfg.walls {
            apply_walls(
                &cfg.law_pw,
                r,
                cfg.dt,
                cfg.domain.lo,
                cfg.domain.hi,
                &st.x,
                &st.v,
                &st.omega,
                &mut st.wall_delta_t,
                &mut st.wall_touch,
                &mut st.force,
                &mut st.torque,
            )
        } else {
            (0, 0)
        };
        report.counts = ContactCounts {
            particle_particle: pp,
            particle_wall: pw,
            sliding: pp_slide + pw_slide,
        };
        let t3 = Instant::now();
        if let Some(mag) = &cfg.magnetics {
            let uniform = mag.field.is_uniform();
            match mag.model {
                DipoleModel::NonInteracting if uniform => {
                    let m0 = (self.alpha / crate::constants::MU0) * mag.field.b0;
                    st.moment.iter_mut().for_each(|m| *m = m0);
                    report.magnetic_pairs = aligned_dipole_forces(
                        &st.x,
                        &self.mag_list,
                        m0,
                        mag.cutoff,
                        &mut st.force,
                    )?;
                }
                model => {
                    // Moments first (from the local applied field, or self-consistently),
                    // then the general pair kernel of Eq. 2.2-44.
                    if let DipoleModel::Interacting { tol, max_iter } = model {
                        let (sweeps, _) = interacting_moments_listed(
                            &st.x,
                            &self.mag_list,
                            mag.cutoff,
                            &mag.field,
                            self.alpha,
                            tol,
                            max_iter,
                            &mut st.moment,
                            &mut self.scratch,
                        )?;
                        report.magnetic_sweeps = sweeps;
                    } else {
                        non_interacting_moments(&st.x, &mag.field, self.alpha, &mut st.moment);
                    }
                    report.magnetic_pairs = dipole_pair_forces(
                        &st.x,
                        &st.moment,
                        &self.mag_list,
                        mag.cutoff,
                        &mut st.force,
                    )?;
                }
            }
            if !uniform {
                external_forces(&st.moment, &mag.field.gradient, &mut st.force);
            }
        }
        let t4 = Instant::now();
        let step_no = self.step + 1;
        let inv_m = 1.0 / sp.mass();
        let inv_i = 1.0 / sp.inertia();
        let dt = cfg.dt;
        // Only Adams–Bashforth needs the previous step (Euler skips the three writes).
        let keep_history = cfg.integrator == Integrator::AdamsBashforth2;
        let ab2 = keep_history && st.has_history;
        let (lo, hi) = (cfg.domain.lo, cfg.domain.hi);
        let implicit = st.k_ext.len() == st.x.len();
        for k in 0..st.x.len() {
            let bad = |quantity: &'static str, position: Vec3| ParticleError::NonFinite {
                id: st.id[k],
                quantity,
                position,
                step: step_no,
            };
            let (f, t) = (st.force[k], st.torque[k]);
            if !(f.iter().all(|c| c.is_finite())) {
                return Err(bad("F", st.x[k]));
            }
            if !(t.iter().all(|c| c.is_finite())) {
                return Err(bad("T", st.x[k]));
            }
            let a = f * inv_m;
            let alpha = t * inv_i;
            let v_old = st.v[k];
            if ab2 {
                st.v[k] = adams_bashforth2(v_old, a, st.a_prev[k], dt);
                st.omega[k] = adams_bashforth2(st.omega[k], alpha, st.alpha_prev[k], dt);
                st.x[k] = adams_bashforth2(st.x[k], v_old, st.v_prev[k], dt);
            } else {
                let drag_k = if implicit { st.k_ext[k] } else { 0.0 };
                if drag_k > 0.0 {
                    // m v' = m v + Δt (F − K v'): the implicit drag (the caller put K u in F).
                    let v_new = euler(v_old, a, dt) / (1.0 + dt * drag_k * inv_m);
                    st.v[k] = v_new;
                    st.force[k] -= drag_k * v_new;
                } else {
                    st.v[k] = euler(v_old, a, dt);
                }
                st.omega[k] = euler(st.omega[k], alpha, dt);
                st.x[k] = euler(st.x[k], st.v[k], dt);
            }
            if keep_history {
                st.a_prev[k] = a;
                st.alpha_prev[k] = alpha;
                st.v_prev[k] = v_old;
            }
            let x = st.x[k];
            if !(x.iter().all(|c| c.is_finite())) {
                return Err(bad("x", x));
            }
            if !(st.v[k].iter().all(|c| c.is_finite())) {
                return Err(bad("v", x));
            }
            if !(st.omega[k].iter().all(|c| c.is_finite())) {
                return Err(bad("omega", x));
            }
            if !(x.x >= lo.x
                && x.x <= hi.x
                && x.y >= lo.y
                && x.y <= hi.y
                && x.z >= lo.z
                && x.z <= hi.z)
            {
                return Err(ParticleError::LeftDomain {
                    id: st.id[k],
                    position: x,
                    step: step_no,
                });
            }
        }
        st.has_history = true;
        let t5 = Instant::now();
        self.times.neighbours += t1 - t0;
        self.times.contacts += t2 - t1;
        self.times.walls += t3 - t2;
        self.times.magnetics += t4 - t3;
        self.times.integrate += t5 - t4;
        self.step = step_no;
        report.step = step_no;
        self.last = report;
        Ok(report)
    }

    /// Takes `n` steps; returns the last step's report (the current one for `n = 0`).
    pub fn run(&mut self, n: u64) -> Result<StepReport> {
        for _ in 0..n {
            self.step()?;
        }
        Ok(self.last)
    }
}
