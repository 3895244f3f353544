//! The inlet factor's schedule in time (App. B.5's timeline, as the fluid reads it).
//!
//! A schedule is a list of pieces, each a law of time on `start ≤ t ≤ end`; where several
//! cover the same time the last wins, and outside every piece the factor is 1. The case
//! reader builds a schedule from a case's `INLETFACTOR` events (`case::Timeline::inlet_schedule`);
//! the fluid knows no case file. With `p` the law's parameters and t the simulation time (s):
//!
//! | law | value |
//! |---|---|
//! | `Constant` | `p0` |
//! | `Linear` | `p0 + p1 t` |
//! | `LinearTwoPoint` | `p0 + (p1 − p0)(t − start)/(end − start)`, `p1` on a piece of zero length |
//! | `Quadratic` | `p0 + p1 t + p2 t²` (Horner) |
//! | `Cubic` | `p0 + p1 t + p2 t² + p3 t³` (Horner) |
//! | `Exponential` | `p0 + p1 exp(p2 t)` |
//! | `Power` | `p0 + p1 t^p2` |
//! | `Sine` | `p0 + p1 sin(p2 + p3 t)` |
//!
//! The thesis prints CONSTANT, CUBIC and LINEARTWOPOINT; the other forms are magbed's reading
//! (docs/DEVIATIONS.md, R-6).

use serde::Serialize;

/// One law of time of App. B.5 with its parameters (R-6 for the forms the thesis does not
/// print). Values are dimensionless factors; t in s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Law {
    /// `p0`.
    Constant(f64),
    /// `p0 + p1 t`.
    Linear([f64; 2]),
    /// From `p0` at the piece's start to `p1` at its end.
    LinearTwoPoint([f64; 2]),
    /// `p0 + p1 t + p2 t²`.
    Quadratic([f64; 3]),
    /// `p0 + p1 t + p2 t² + p3 t³` (the thesis's start-up ramp `300t² − 2000t³`).
    Cubic([f64; 4]),
    /// `p0 + p1 exp(p2 t)`.
    Exponential([f64; 3]),
    /// `p0 + p1 t^p2`.
    Power([f64; 3]),
    /// `p0 + p1 sin(p2 + p3 t)`.
    Sine([f64; 4]),
}

impl Law {
    /// The law's value at time `t` (s) on a piece from `start` to `end` (s; only
    /// `LinearTwoPoint` reads them).
    pub fn value(&self, t: f64, start: f64, end: f64) -> f64 {
        match *self {
            Law::Constant(p0) => p0,
            Law::Linear(p) => p[0] + p[1] * t,
            Law::LinearTwoPoint(p) => {
                let span = end - start;
                if span > 0.0 {
                    p[0] + (p[1] - p[0]) * (t - start) / span
                } else {
                    p[1]
                }
            }
            Law::Quadratic(p) => p[0] + t * (p[1] + t * p[2]),
            Law::Cubic(p) => p[0] + t * (p[1] + t * (p[2] + t * p[3])),
            Law::Exponential(p) => p[0] + p[1] * (p[2] * t).exp(),
            Law::Power(p) => p[0] + p[1] * t.powf(p[2]),
            Law::Sine(p) => p[0] + p[1] * (p[2] + p[3] * t).sin(),
        }
    }
}

/// A law on `start ≤ t ≤ end` (s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Piece {
    /// Start time, s.
    pub start: f64,
    /// End time, s (≥ start).
    pub end: f64,
    /// The law.
    pub law: Law,
}

/// The inlet factor's schedule: pieces in order, the last covering a time winning, 1
/// outside them all.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct InletSchedule {
    /// The pieces, in the order they were given.
    pub pieces: Vec<Piece>,
}

impl InletSchedule {
    /// The factor at time `t` (s).
    ///
    /// ```
    /// use magbed::fluid::schedule::{InletSchedule, Law, Piece};
    /// let ramp = InletSchedule {
    ///     pieces: vec![Piece { start: 0.0, end: 0.1, law: Law::Cubic([0.0, 0.0, 300.0, -2000.0]) }],
    /// };
    /// assert!((ramp.value(0.05) - 0.5).abs() < 1e-15); // 0.75 − 0.25
    /// assert_eq!(ramp.value(0.2), 1.0);
    /// ```
    pub fn value(&self, t: f64) -> f64 {
        self.pieces
            .iter()
            .rev()
            .find(|p| p.start <= t && t <= p.end)
            .map_or(1.0, |p| p.law.value(t, p.start, p.end))
    }
}
