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

use super::contacts::{
    ContactBeads, ContactCounts, ContactList, ContactStep, ForceSums, HistoryRecord, apply_walls,
    history_key,
};
use super::magnetic::{
    BedMagnetics, DipoleModel, InteractingDipoles, aligned_dipole_forces, alpha_of,
    dipole_pair_forces, external_forces, interacting_moments_listed, non_interacting_moments,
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
    /// The body force on every particle, N: its weight `m_p g` (Eq. 2.2-4) plus, with a
    /// fluid, the hydrostatic buoyancy `−V_p ρf g` (Eq. 2.2-5), summed in that order — what a
    /// step starts each particle's force from before the external force is added.
    pub fn body_force(&self) -> Vec3 {
        self.body_force
    }
    /// The polarizability `α = χ_e V_p` of the species (m³, Eqs. 2.2-48/2.2-49) with the
    /// field on, 0 with it off: each non-interacting moment is `α B0/μ0` (Eq. 2.2-50).
    pub fn polarizability(&self) -> f64 {
        self.alpha
    }
    /// The particle-particle contact list with its histories.
    pub fn contacts(&self) -> &ContactList {
        &self.contacts
    }
    /// The report of the last step.
    pub fn last_report(&self) -> StepReport {
        self.last
    }

    /// Keeps the particles in their array order at every later list rebuild
    /// ([`EngineConfig::sort_on_rebuild`] off). Every sum over contacts and dipole pairs is
    /// formed in array order (rows `i` ascending, partners `j > i` ascending), so with the order
    /// kept a step's result depends only on the state, not on when the lists were last sorted:
    /// what the oracle's DEM stages need (docs/ORACLE.md). The model is unchanged.
    pub fn keep_order(&mut self) {
        self.config.sort_on_rebuild = false;
    }

    /// Sets the contact histories, replacing all of them: `pairs` the tangential springs δ_t
    /// of particle-particle contacts (Eq. 2.2-33, m), each `(a, b, δ_t)` with `a`, `b` array
    /// indices and δ_t as seen from `a` (so `(b, a, −δ_t)` is the same history, Eq. 2.2-27,
    /// 2.2-30); `walls` one row per particle of the springs of its contacts with the six walls
    /// (m, order of [`Domain::walls`]: x-low, x-high, y-low, y-high, z-low, z-high). Pairs not
    /// listed have no history. The lists are rebuilt at the next step (or
    /// [`Engine::contact_forces`]) and the histories carried into them by the particles' ids;
    /// a history of a pair or wall that does not overlap then is dropped, as in a step.
    ///
    /// Errors ([`ModelError::Undefined`], nothing changed): an index out of `0..N`, a pair of a
    /// particle with itself, a pair given twice (in either order), a non-finite δ_t, or not
    /// one row of walls per particle.
    pub fn set_contact_histories(
        &mut self,
        pairs: &[(usize, usize, Vec3)],
        walls: &[[Vec3; 6]],
    ) -> Result<()> {
        let n = self.state.len();
        let bad = |reason: String| -> ParticleError {
            ModelError::Undefined {
                model: "contact histories",
                reason,
            }
            .into()
        };
        if walls.len() != n {
            return Err(bad(format!(
                "{} rows of wall histories for {n} particles",
                walls.len()
            )));
        }
        let mut records = Vec::with_capacity(pairs.len());
        for (k, &(a, b, d)) in pairs.iter().enumerate() {
            if a >= n || b >= n {
                return Err(bad(format!(
                    "pair {k}: ({a}, {b}) names a particle beyond the {n} there are"
                )));
            }
            if a == b {
                return Err(bad(format!("pair {k}: particle {a} with itself")));
            }
            if !d.iter().all(|c| c.is_finite()) {
                return Err(bad(format!("pair {k}: a non-finite history {d:?}")));
            }
            let (id_a, id_b) = (self.state.id[a], self.state.id[b]);
            let (key, flip) = history_key(id_a, id_b);
            records.push((key, if flip { -d } else { d }, k));
        }
        records.sort_unstable_by_key(|r| r.0);
        if let Some(w) = records.windows(2).find(|w| w[0].0 == w[1].0) {
            let (p, q) = (pairs[w[0].2], pairs[w[1].2]);
            return Err(bad(format!(
                "pairs {} and {} are the same pair ({}, {}) and ({}, {})",
                w[0].2.min(w[1].2),
                w[0].2.max(w[1].2),
                p.0,
                p.1,
                q.0,
                q.1
            )));
        }
        for (i, row) in walls.iter().enumerate() {
            if let Some(h) = row.iter().find(|h| !h.iter().all(|c| c.is_finite())) {
                return Err(bad(format!(
                    "particle {i}: a non-finite wall history {h:?}"
                )));
            }
        }
        self.invalidate();
        self.pending = Some(records.into_iter().map(|(key, d, _)| (key, d)).collect());
        for (i, row) in walls.iter().enumerate() {
            self.state.wall_delta_t[i] = *row;
            let mut touch = 0u8;
            for (w, h) in row.iter().enumerate() {
                if *h != Vec3::zeros() {
                    touch |= 1 << w;
                }
            }
            self.state.wall_touch[i] = touch;
        }
        Ok(())
    }

    /// The particle-particle contacts with their tangential springs δ_t (Eq. 2.2-33, m) as
    /// the contact list holds them after a step or [`Engine::contact_forces`]: every listed
    /// pair `(i, j)`, `i < j` array indices, whose centres at `x` (m; the positions the
    /// contacts were evaluated at) overlap, `|x_j − x_i|² < (2 r_p)²` (the engine's own test,
    /// Eq. 2.2-26), with δ_t as seen from `i`, ordered by `i` then `j`. Empty before the first
    /// lists are built.
    pub fn overlapping_contacts(&self, x: &[Vec3]) -> Vec<(usize, usize, Vec3)> {
        if !self.built || x.len() != self.state.len() {
            return Vec::new();
        }
        let r = self.state.species.radius();
        self.contacts.overlapping(x, r)
    }

    /// The contact forces and torques alone (Eqs. 2.2-22 .. 2.2-33), each particle's sum from
    /// zero (N, N·m), as phase 2 of [`Engine::step`] adds them: the particle-particle
    /// contacts pair by pair in list order (the reference loop of
    /// [`ContactList::apply_isa`], `isa = None`, whose bits every blocked version gives), then
    /// the six walls (if [`EngineConfig::walls`]). The lists are brought up to date first
    /// as a step does and every contact's history is advanced by Δt as a step advances it;
    /// the particles do not move and the step count is kept. Returns the forces, the
    /// torques and the counts. Errors: coincident centres.
    pub fn contact_forces(&mut self) -> Result<(Vec<Vec3>, Vec<Vec3>, ContactCounts)> {
        self.refresh_lists();
        let cfg = self.config;
        let r = self.state.species.radius();
        let st = &mut self.state;
        let n = st.x.len();
        let (mut force, mut torque) = (vec![Vec3::zeros(); n], vec![Vec3::zeros(); n]);
        // The phases add onto the zeroed `force` and `torque`, not the state's sums.
        let ContactParts {
            beads,
            wall_delta_t,
            wall_touch,
            ..
        } = contact_parts(st);
        let pairs = ContactStep {
            law: &cfg.law_pp,
            r,
            dt: cfg.dt,
        };
        let sums = ForceSums {
            force: &mut force,
            torque: &mut torque,
        };
        let (pp, pp_slide) = self.contacts.apply_isa(None, &pairs, &beads, sums)?;
        let sums = ForceSums {
            force: &mut force,
            torque: &mut torque,
        };
        let (pw, pw_slide) = wall_phase(&cfg, r, &beads, wall_delta_t, wall_touch, sums);
        let counts = ContactCounts {
            particle_particle: pp,
            particle_wall: pw,
            sliding: pp_slide + pw_slide,
        };
        Ok((force, torque, counts))
    }

    /// The magnetic forces alone (Ch. 2.2.9), each particle's sum from zero (N), as phase 2
    /// of [`Engine::step`] adds them: the moments (A·m², left in the state,
    /// [`ParticleState::moments`]) from Eq. 2.2-50 or, with interacting dipoles, Eqs. 2.2-43
    /// and 2.2-49 solved from the present moments; the pair forces of Eq. 2.2-44 over the
    /// pairs closer than the cutoff; in a non-uniform field Eq. 2.2-6. The lists are brought
    /// up to date first, as a step does; the particles do not move. With the field off the
    /// forces are zero. Errors: the interacting solve not converging.
    pub fn magnetic_forces(&mut self) -> Result<Vec<Vec3>> {
        self.refresh_lists();
        let mut force = vec![Vec3::zeros(); self.state.len()];
        if let Some(mag) = &self.config.magnetics {
            magnetic_phase(
                mag,
                self.alpha,
                &self.mag_list,
                &mut self.scratch,
                &self.state.x,
                &mut self.state.moment,
                &mut force,
            )?;
        }
        Ok(force)
    }

    /// Sets the dipole moments (A·m², one per particle, finite): the starting guess of the
    /// interacting solve of Eqs. 2.2-43/2.2-49 at the next step (the previous step's moments
    /// in a run). The non-interacting model (Eq. 2.2-50) recomputes them from the field and
    /// does not read them. Errors ([`ModelError::Undefined`]): another count, a non-finite
    /// moment.
    pub fn set_moments(&mut self, moments: &[Vec3]) -> Result<()> {
        self.check_rows("moments", moments)?;
        self.state.moment.copy_from_slice(moments);
        Ok(())
    }

    /// Sets the previous step of Adams–Bashforth 2 (Eq. 4.2-23): the accelerations `a`
    /// (m/s², Eq. 2.2-1), angular accelerations `alpha` (rad/s², Eq. 2.2-2) and velocities
    /// `v` (m/s) of the step before, one per particle, finite; the next step is then an AB2
    /// step, not the Euler start. Forward Euler does not read them. Errors
    /// ([`ModelError::Undefined`], nothing changed): another count, a non-finite value.
    pub fn set_previous_step(&mut self, a: &[Vec3], alpha: &[Vec3], v: &[Vec3]) -> Result<()> {
        self.check_rows("previous accelerations", a)?;
        self.check_rows("previous angular accelerations", alpha)?;
        self.check_rows("previous velocities", v)?;
        let st = &mut self.state;
        st.a_prev.copy_from_slice(a);
        st.alpha_prev.copy_from_slice(alpha);
        st.v_prev.copy_from_slice(v);
        st.has_history = true;
        Ok(())
    }

    fn check_rows(&self, what: &str, rows: &[Vec3]) -> Result<()> {
        let n = self.state.len();
        let reason = if rows.len() != n {
            format!("{} {what} for {n} particles", rows.len())
        } else if let Some(k) = rows.iter().position(|m| !m.iter().all(|c| c.is_finite())) {
            format!("particle {k}: non-finite {what} {:?}", rows[k])
        } else {
            return Ok(());
        };
        Err(ModelError::Undefined {
            model: ENGINE,
            reason,
        }
        .into())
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

    /// Phase 1 of a step: rebuilds the lists (and re-sorts, if configured) when none exist or
    /// a bead moved more than half the skin since the last build; returns whether it did.
    fn refresh_lists(&mut self) -> bool {
        if self.built && !self.verlet.needs_rebuild(&self.state.x) {
            return false;
        }
        // A list that lasted until a bead moved s/2 sizes the next one's skin; lists
        // dropped for other reasons (new positions, a re-sort) keep the skin.
        if self.built
            && let Some(a) = self.config.skin_adapt
        {
            self.verlet.skin = a.next(self.verlet.skin, self.verlet.served(), self.config.skin);
        }
        self.rebuild();
        true
    }

    /// Advances the bed by one step Δt (see the module doc for the order of operations).
    /// Errors: [`ParticleError::NonFinite`], [`ParticleError::LeftDomain`], coincident
    /// centres, or a [`ModelError::NotConverged`] of the interacting-dipole solve.
    pub fn step(&mut self) -> Result<StepReport> {
        let t0 = Instant::now();
        let mut report = StepReport {
            rebuilt: self.refresh_lists(),
            ..StepReport::default()
        };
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
        let ContactParts {
            beads,
            force,
            torque,
            wall_delta_t,
            wall_touch,
        } = contact_parts(st);
        let pairs = ContactStep {
            law: &cfg.law_pp,
            r,
            dt: cfg.dt,
        };
        let sums = ForceSums {
            force: &mut *force,
            torque: &mut *torque,
        };
        let (pp, pp_slide) = self.contacts.apply(&pairs, &beads, sums)?;
        let t2 = Instant::now();
        let sums = ForceSums { force, torque };
        let (pw, pw_slide) = wall_phase(&cfg, r, &beads, wall_delta_t, wall_touch, sums);
        report.counts = ContactCounts {
            particle_particle: pp,
            particle_wall: pw,
            sliding: pp_slide + pw_slide,
        };
        let t3 = Instant::now();
        if let Some(mag) = &cfg.magnetics {
            (report.magnetic_pairs, report.magnetic_sweeps) = magnetic_phase(
                mag,
                self.alpha,
                &self.mag_list,
                &mut self.scratch,
                &st.x,
                &mut st.moment,
                &mut st.force,
            )?;
        }
        let t4 = Instant::now();
        let step_no = self.step + 1;
        integrate(st, &cfg, &sp, step_no)?;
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

/// The magnetic phase of a step (Ch. 2.2.9), added to `force` (N): the moments `moment`
/// (A·m²) of the beads at `x` (m) — Eq. 2.2-50 from the applied field at each centre, or
/// Eqs. 2.2-43/2.2-49 self-consistently from the present moments as the starting guess —
/// then the pair forces of Eq. 2.2-44 over the listed pairs within `mag.cutoff` (with all
/// moments equal and aligned, a uniform field and non-interacting dipoles, the kernel of
/// [`aligned_dipole_forces`]; else [`dipole_pair_forces`]), then in a non-uniform field the
/// force of Eq. 2.2-6. `alpha` = χ_e V_p (m³). Returns `(pairs within the cutoff, sweeps of
/// the interacting solve)`.
fn magnetic_phase(
    mag: &BedMagnetics,
    alpha: f64,
    mag_list: &NeighbourList,
    scratch: &mut Vec<Vec3>,
    x: &[Vec3],
    moment: &mut [Vec3],
    force: &mut [Vec3],
) -> Result<(usize, usize)> {
    let uniform = mag.field.is_uniform();
    let mut sweeps = 0;
    let pairs = match mag.model {
        DipoleModel::NonInteracting if uniform => {
            let m0 = (alpha / crate::constants::MU0) * mag.field.b0;
            moment.iter_mut().for_each(|m| *m = m0);
            aligned_dipole_forces(x, mag_list, m0, mag.cutoff, force)?
        }
        model => {
            // Moments first (from the local applied field, or self-consistently), then the
            // general pair kernel of Eq. 2.2-44.
            if let DipoleModel::Interacting { tol, max_iter } = model {
                let dipoles = InteractingDipoles {
                    field: mag.field,
                    alpha,
                    cutoff: mag.cutoff,
                    tol,
                    max_iter,
                };
                (sweeps, _) = interacting_moments_listed(x, mag_list, &dipoles, moment, scratch)?;
            } else {
                non_interacting_moments(x, &mag.field, alpha, moment);
            }
            dipole_pair_forces(x, moment, mag_list, mag.cutoff, force)?
        }
    };
    if !uniform {
        external_forces(moment, &mag.field.gradient, force);
    }
    Ok((pairs, sweeps))
}

/// A particle state borrowed apart for the contact phases: the beads they read (ids,
/// positions, velocities, spins) beside the sums and the wall springs they write.
struct ContactParts<'a> {
    beads: ContactBeads<'a>,
    force: &'a mut [Vec3],
    torque: &'a mut [Vec3],
    wall_delta_t: &'a mut [[Vec3; 6]],
    wall_touch: &'a mut [u8],
}

/// The [`ContactParts`] of `st`: its own arrays, nothing copied.
fn contact_parts(st: &mut ParticleState) -> ContactParts<'_> {
    ContactParts {
        beads: ContactBeads {
            ids: &st.id,
            x: &st.x,
            v: &st.v,
            omega: &st.omega,
        },
        force: &mut st.force,
        torque: &mut st.torque,
        wall_delta_t: &mut st.wall_delta_t,
        wall_touch: &mut st.wall_touch,
    }
}

/// The bead–wall phase of a step: the six walls' contacts of `beads` (radius r, m) with the
/// wall law and Δt of `cfg` added onto `sums` ([`apply_walls`], histories `hist` and their
/// marks `touch`), or nothing when the column has no walls. Returns `(contacts, sliding)`.
fn wall_phase(
    cfg: &EngineConfig,
    r: f64,
    beads: &ContactBeads,
    hist: &mut [[Vec3; 6]],
    touch: &mut [u8],
    sums: ForceSums,
) -> (usize, usize) {
    if !cfg.walls {
        return (0, 0);
    }
    let walls = ContactStep {
        law: &cfg.law_pw,
        r,
        dt: cfg.dt,
    };
    apply_walls(
        &walls,
        (cfg.domain.lo, cfg.domain.hi),
        beads,
        hist,
        touch,
        sums,
    )
}

/// Phase 5 of a step: each particle's acceleration from its force and torque sums and its
/// integration over Δt (Eq. 4.2-22 forward Euler, with the implicit drag `K` when given,
/// or Eq. 4.2-23 Adams–Bashforth 2 after the first step), then the checks of the new state.
/// Errors: a non-finite force, torque or new state ([`ParticleError::NonFinite`]) or a
/// centre outside the column ([`ParticleError::LeftDomain`]), naming the particle and
/// `step_no`.
fn integrate(
    st: &mut ParticleState,
    cfg: &EngineConfig,
    sp: &Particle,
    step_no: u64,
) -> Result<()> {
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
        if !(x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y && x.z >= lo.z && x.z <= hi.z)
        {
            return Err(ParticleError::LeftDomain {
                id: st.id[k],
                position: x,
                step: step_no,
            });
        }
    }
    st.has_history = true;
    Ok(())
}
