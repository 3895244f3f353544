//! The fluid's time is counted, as Particle-X counts it (App. B.2: `ITER = ITER + 1`,
//! `CURRTIME = ITER·ENDTIME/ENDITER`), not summed.
//!
//! Exact expectations, compared bit for bit: after n steps of Δt_f from rest the time is the
//! one rounding `n · Δt_f` (a running sum of 0.01 s reads 0.09999999999999999 after 10 steps,
//! 0.30000000000000004 after 30 and 2.0000000000000013 after 200); a timeline event that starts
//! or ends at a whole number of steps therefore applies at exactly that step (the inlet faces
//! carry `factor · profile`, one multiplication). Setting the time or Δt_f from outside starts
//! the count afresh at the present time, so the time never jumps.

use magbed::case::{Event, EventKind, Timeline, Variable};
use magbed::fluid::{FluidConfig, FluidSolver, FluidState, Grid, Inlet, InletFactor};

const DT: f64 = 0.01;

fn solver(factor: InletFactor) -> FluidSolver {
    let g = Grid::new([3, 4, 2], [0.005; 3]).unwrap();
    let inlet = Inlet::from_profile(&g, factor, |x, z| 0.03 + 2.0 * x - z).unwrap();
    let mut cfg = FluidConfig::thesis();
    cfg.dt = DT;
    cfg.sor_pressure.accept_cap = true;
    FluidSolver::new(g, cfg, inlet, FluidState::at_rest(&g, 0.0, |_| 0.8)).unwrap()
}

fn constant(start: f64, end: f64, value: f64) -> Event {
    Event {
        var: Variable::InletFactor,
        start,
        end,
        kind: EventKind::Constant,
        active: true,
        parameters: vec![value],
    }
}

/// Whether every inlet face carries `factor · profile` bit for bit (the one product that
/// sets it; dividing `u_y` by the profile would round).
fn faces_carry(s: &FluidSolver, factor: f64) -> bool {
    (1..=3).all(|i| {
        (1..=2).all(|k| s.state.u[1].at([i, 0, k]) == factor * s.inlet.profile[(i - 1) * 2 + k - 1])
    })
}

#[test]
fn the_time_after_n_steps_is_n_times_the_step() {
    let mut s = solver(InletFactor::Constant(1.0));
    let mut summed = 0.0_f64;
    let mut differs = 0;
    for n in 1..=200_u64 {
        assert_eq!(s.next_time(), n as f64 * DT, "step {n}, before");
        s.step().unwrap();
        summed += DT;
        assert_eq!(s.state.time, n as f64 * DT, "step {n}");
        assert_eq!((s.state.step_origin, s.state.steps), (0.0, n));
        differs += usize::from(summed != s.state.time);
    }
    assert_eq!(s.state.time, 2.0);
    // The running sum the count replaces does drift: this test tells the two apart.
    assert_eq!(summed, 2.0000000000000013);
    assert!(
        differs > 100,
        "the sum differs from the count at only {differs} of 200 steps"
    );
}

#[test]
fn an_event_on_a_step_boundary_applies_at_that_step() {
    // 0.5 on [0, 0.1], 0.75 on [0.1, 0.3] (the later event wins where both cover t = 0.1),
    // 2 at t = 0.3 alone (an event of zero length), and the base factor 1 after it. Summed
    // times would give 0.5 at step 10 and 1 at step 30.
    let timeline = Timeline {
        events: vec![
            constant(0.0, 0.1, 0.5),
            constant(0.1, 0.3, 0.75),
            constant(0.3, 0.3, 2.0),
        ],
    };
    let mut s = solver(InletFactor::Schedule(
        timeline.inlet_schedule("the test's timeline").unwrap(),
    ));
    for n in 1..=31_u64 {
        s.step().unwrap();
        let want = match n {
            1..=9 => 0.5,
            10..=29 => 0.75,
            30 => 2.0,
            _ => 1.0,
        };
        assert!(
            faces_carry(&s, want),
            "step {n}, t = {}: the inlet faces do not carry factor {want}",
            s.state.time
        );
    }
}

#[test]
fn a_time_or_step_set_from_outside_starts_the_count_afresh() {
    let mut s = solver(InletFactor::Constant(1.0));
    for _ in 0..3 {
        s.step().unwrap();
    }
    // Δt_f changed: the next step goes from the present time by the new step.
    s.config.dt = 0.004;
    assert_eq!(s.next_time(), 0.03 + 0.004);
    s.step().unwrap();
    assert_eq!(s.state.time, 0.03 + 0.004);
    assert_eq!((s.state.step_origin, s.state.steps), (0.03, 1));
    s.step().unwrap();
    assert_eq!(s.state.time, 0.03 + 2.0 * 0.004);
    // The time set by hand: counted from there.
    s.state.time = 1.25;
    s.step().unwrap();
    assert_eq!(
        (s.state.time, s.state.step_origin, s.state.steps),
        (1.25 + 0.004, 1.25, 1)
    );
}
