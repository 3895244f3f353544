//! A single bead settling through still water in the coupled solver (Fig. 4.1), against the
//! 1-D force balance.
//!
//! Setup: the thesis's bead (d_p 2.63 mm, 1181 kg/m³) released from rest in a closed-bottom
//! water column 0.02 × 0.08 × 0.02 m on 5 mm cells, DTRATIO 50 (Δt 2·10⁻⁴ s, fluid step
//! 0.01 s), drag only (Д = 1), buoyancy hydrostatic.
//!
//! Exact expectation: at terminal state the drag balances the buoyant weight,
//! `C_D0(Re) ε^−β(Re) ½ ρf w² A = (ρp − ρf) g V_p` with w the slip speed and ε the voidage
//! the bead sees (Eqs. 2.2-10..12). The test solves this balance by bisection with the
//! formulas written out here, at the ε the run reports, and compares the run's slip.
//! Tolerance 2 %: the balance holds only once the bead's acceleration has died out (checked
//! below 1 % of g, which bounds the slip error by ~0.5 %, since F_D ∝ w^~1.6), and the
//! fluid velocity and voidage at the bead are trilinear interpolations across 5 mm cells that
//! vary on the scale of one cell as the bead crosses them (about 1 %).
//!
//! Also: the bead's velocity in the lab frame is close to the single-sphere terminal velocity
//! in unbounded fluid (ε = 1, 0.0852 m/s). It differs by the voidage function — the bead's
//! volume is spread over the cells it touches, so it sees ε ≈ 0.98–0.99 and `ε^−β` raises the
//! drag by up to 7 %, lowering the slip by up to 4 % — and by the water it drags along, which
//! raises its lab velocity by about 1 %: bound 5 % (measured 2.4 %). Two identical runs are
//! identical to the bit.

use magbed::Vec3;
use magbed::coupling::FluidForceModel;
use magbed::fluid::{FluidConfig, FluidSolver, FluidState, Grid, Inlet};
use magbed::particles::{Domain, Engine, EngineConfig, ParticleState};
use magbed::properties::{Fluid, Particle};
use magbed::run::{Coupled, CoupledConfig, RunError};

fn bed(implicit_drag: bool) -> Coupled {
    parts(Vec3::new(0.02, 0.08, 0.02), 50, implicit_drag).unwrap()
}

/// The bead of the test in a particle domain from the origin to `hi`, coupled to the 4 × 16
/// × 4 grid of 5 mm cells (0.02 × 0.08 × 0.02 m) with `dt_ratio` particle steps per 0.01 s.
fn parts(hi: Vec3, dt_ratio: usize, implicit_drag: bool) -> Result<Coupled, RunError> {
    let species = Particle::thesis();
    let domain = Domain::new(Vec3::zeros(), hi).unwrap();
    let mut config = EngineConfig::thesis(&species, domain).unwrap();
    config.fluid = Some(Fluid::water());
    let state = ParticleState::at_rest(species, vec![Vec3::new(0.0101, 0.0712, 0.0098)]).unwrap();
    let engine = Engine::new(state, config).unwrap();
    let grid = Grid::new([4, 16, 4], [0.005; 3]).unwrap();
    let fluid = FluidSolver::new(
        grid,
        FluidConfig::thesis(),
        Inlet::uniform(&grid, 0.0),
        FluidState::at_rest(&grid, 0.0, |_| 1.0),
    )
    .unwrap();
    let forces = FluidForceModel {
        drag_factor: 1.0,
        lift: false,
        torque: true,
    };
    Coupled::new(
        engine,
        fluid,
        CoupledConfig {
            dt_ratio,
            cell_ratio: 1,
            forces,
            implicit_drag,
            implicit_particle_drag: true,
            particle_boundary: Default::default(),
            path: Default::default(),
        },
    )
}

#[test]
fn parts_that_do_not_fit_are_refused_with_their_evidence() {
    // The particle domain 1 mm shorter than the grid along y: the axis and both extents.
    match parts(Vec3::new(0.02, 0.079, 0.02), 50, false).map(|_| ()) {
        Err(RunError::DomainMismatch {
            axis: 1,
            extent,
            lo,
            hi,
        }) => {
            // 16 cells of 5 mm, as the grid sums them (to round-off of the product).
            assert!((extent - 0.08).abs() < 1e-15, "{extent}");
            assert_eq!((lo, hi), (0.0, 0.079));
        }
        other => panic!("{other:?}"),
    }
    // The thesis's particle step 2·10⁻⁴ s × 49 is not the fluid's 0.01 s; 0 sub-steps never is.
    for dt_ratio in [49, 0] {
        let e = parts(Vec3::new(0.02, 0.08, 0.02), dt_ratio, false)
            .err()
            .expect("refused");
        assert!(
            matches!(e, RunError::StepMismatch { particle_dt, dt_ratio: given, fluid_dt }
                if (particle_dt, given, fluid_dt) == (2e-4, dt_ratio, 0.01)),
            "{e:?}"
        );
        assert!(e.to_string().contains("DTRATIO"), "{e}");
    }
}

/// Di Felice drag on a resting sphere at slip w and voidage ε, written out (Eqs. 2.2-10..12).
fn drag(w: f64, eps: f64) -> f64 {
    let (rho, mu, d) = (997.0, 0.000894, 2.63e-3);
    let re = rho * w * d / mu;
    let cd0 = (0.632 + 4.8 / re.sqrt()).powi(2);
    let beta = 3.7 - 0.65 * (-(1.5 - re.log10()).powi(2) / 2.0).exp();
    cd0 * eps.powf(-beta) * 0.5 * rho * w * w * std::f64::consts::PI * d * d / 4.0
}

fn balance_slip(eps: f64) -> f64 {
    let p = Particle::thesis();
    let weight = (p.rho_p - 997.0) * 9.81 * p.volume();
    let (mut lo, mut hi) = (1e-6, 1.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if drag(mid, eps) > weight {
            hi = mid
        } else {
            lo = mid
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn a_settling_bead_reaches_the_force_balance() {
    let mut run = bed(false);
    let mut v_prev = 0.0;
    for _ in 0..30 {
        v_prev = run.engine().state().velocities()[0].y;
        run.fluid_step().unwrap();
    }
    let st = run.engine().state();
    let (x, v) = (st.positions()[0], st.velocities()[0]);
    let accel = (v.y - v_prev) / 0.01;
    assert!(
        accel.abs() < 0.01 * 9.81,
        "still accelerating: {accel} m/s²"
    );
    // The fluid velocity and voidage at the bead, as the drag saw them.
    let lat = magbed::coupling::FluidLattices::new(&run.fluid().grid);
    let s = lat.stencils(x);
    let u = s.velocity(&run.fluid().state.u);
    let eps = s.centred(&run.fluid().state.eps);
    let slip = (u - v).norm();
    let expected = balance_slip(eps);
    assert!(
        (slip / expected - 1.0).abs() < 0.02,
        "slip {slip} vs balance {expected} at ε {eps}"
    );
    let free = balance_slip(1.0);
    eprintln!(
        "slip {slip:.5} m/s, balance {expected:.5} at ε {eps:.4}; lab {:.5} vs unbounded {free:.5}; accel {accel:.4}",
        -v.y
    );
    assert!(
        (-v.y / free - 1.0).abs() < 0.05,
        "lab velocity {} vs unbounded terminal {free}",
        -v.y
    );
    assert!(v.y < 0.0 && x.y < 0.0712);
}

#[test]
fn the_coupled_run_is_deterministic() {
    let (mut a, mut b) = (bed(false), bed(false));
    for _ in 0..5 {
        let ra = a.fluid_step().unwrap();
        let rb = b.fluid_step().unwrap();
        assert_eq!(ra.force_on_fluid, rb.force_on_fluid);
    }
    assert_eq!(
        a.engine().state().positions(),
        b.engine().state().positions()
    );
    assert_eq!(a.fluid().state.p.data, b.fluid().state.p.data);
    // The solid volume on the grid is the bead's volume.
    let vp = Particle::thesis().volume();
    let r = a.fluid_step().unwrap();
    assert!((r.solid_volume - vp).abs() <= 1e-15 * vp * 10.0);
}

fn packed_bed(implicit_drag: bool) -> magbed::case::Case {
    // The default case on 5 mm voidage cells (CELLRATIO 1) with fewer beads: a packed bed
    // whose cells reach 1 − ε ≈ 0.75 when the inlet ramps up.
    let mut case = magbed::case::Case::default_case();
    case.column.cell_ratio = 1;
    case.column.width = 0.02;
    case.column.depth = 0.02;
    case.particles.count = 400;
    case.column.height = 0.06;
    case.column.cells = [4, 12, 4];
    case.control.end_time = 0.1;
    case.method.implicit_drag = implicit_drag;
    case
}

/// a packed bed on 5 mm voidage cells (CELLRATIO 1) started with the inlet ramp stays
/// bounded with the drag treated implicitly in the fluid momentum: fluid speed below 1 m/s
/// against an inlet of 0.0287 m/s, over 0.1 s. (The explicit coupling of App. B.2 diverges
/// on the thesis's full sample after ≈ 0.04 s — `magbed run --particlex
/// fixtures/particlex/sample_input.txt` — but not on a bed this small within CI's budget, so
/// that half is a documented manual check, not a test.)
#[test]
fn implicit_drag_keeps_a_packed_start_stable() {
    let run_to_end = |implicit: bool| -> Result<f64, String> {
        // (a closure so that the explicit variant can be tried by hand)
        let mut run = magbed::run::build(&packed_bed(implicit), std::path::Path::new("."))
            .map_err(|e| e.to_string())?;
        let mut umax: f64 = 0.0;
        for _ in 0..10 {
            run.fluid_step().map_err(|e| e.to_string())?;
            for f in &run.fluid().state.u {
                umax = f.data.iter().fold(umax, |a, b| a.max(b.abs()));
            }
        }
        Ok(umax)
    };
    let implicit = run_to_end(true).expect("the implicit coupling runs");
    assert!(implicit < 1.0, "fluid speed {implicit} m/s");
}

#[test]
fn implicit_drag_settling_reaches_the_same_balance() {
    let mut run = bed(true);
    for _ in 0..30 {
        run.fluid_step().unwrap();
    }
    let st = run.engine().state();
    let (x, v) = (st.positions()[0], st.velocities()[0]);
    let s = magbed::coupling::FluidLattices::new(&run.fluid().grid).stencils(x);
    let slip = (s.velocity(&run.fluid().state.u) - v).norm();
    let expected = balance_slip(s.centred(&run.fluid().state.eps));
    // Same tolerance and reasons as the explicit case above.
    assert!(
        (slip / expected - 1.0).abs() < 0.02,
        "slip {slip} vs balance {expected}"
    );
}

/// `method.implicit_drag_particles = false` (magbed run --implicit-drag-fluid): the exchange
/// is implicit on the fluid's side only. The fluid then reports no explicit exchange (its
/// a_P carries the coefficient), while the particles keep App. B.2's explicit drag: the
/// stiffest bead's `Δt K/m` is measured and the engine's implicit coefficients stay 0. Each
/// side as the other option sets it: with both implicit the particles report nothing and the
/// engine holds the coefficients; with neither, the fluid reports its stiffness.
#[test]
fn the_drag_can_be_implicit_on_the_fluid_side_alone() {
    let step = |implicit: bool, particles: bool| {
        let mut case = packed_bed(implicit);
        case.method.implicit_drag_particles = particles;
        let mut run = magbed::run::build(&case, std::path::Path::new(".")).unwrap();
        let mut last = None;
        for _ in 0..2 {
            last = Some(run.fluid_step().unwrap());
        }
        let coefficients = run
            .engine_mut()
            .implicit_drag_mut()
            .iter()
            .any(|&k| k > 0.0);
        let r = last.unwrap();
        (
            r.explicit_exchange.is_some(),
            r.explicit_drag.is_some(),
            coefficients,
        )
    };
    assert_eq!(step(true, false), (false, true, false), "fluid side alone");
    assert_eq!(step(true, true), (false, false, true), "both sides");
    assert_eq!(
        step(false, true),
        (true, true, false),
        "the explicit coupling"
    );
    // The key is only read with implicit_drag on: off, the particles' choice changes nothing.
    assert_eq!(step(false, false), (true, true, false));
}
