//! One sweep of `fluid::sor::sor` is the lexicographic Gauss–Seidel update of successive
//! over-relaxation, as its module doc states: nodes in storage order (k fastest), each
//! updated by `u_P ← u_P + ω (Σ a_nb u_nb + b − a_P u_P)/a_P` from the newest neighbour
//! values, and the residual is `Σ |Σ a_nb u_nb + b − a_P u_P|` taken just before each update.
//!
//! The reference below is that formula written node by node, on random seven-point systems
//! (diagonally dominant, as Tables 4.1–4.4 give) in boxes that leave boundary nodes around
//! them. The solver sums the terms in another order (the just-updated back neighbour last,
//! carried in a register), so the two agree to round-off, not bit for bit.
//!
//! Tolerance: inputs and coefficients are O(1) and a_P exceeds the sum of the neighbour
//! coefficients, so each node's sum of eight terms rounds to within a few 1e-16 and the
//! sweep's contraction keeps earlier nodes' differences from growing (measured over the 128
//! cases: at most 2.0e-15 on a value, 2.7e-16 relative on a residual); 1e-14 on the values
//! (and relative on the residual) is five times that. Reading a neighbour's value from
//! before its update (Jacobi along k, the last test) changes values by more than 1e-3.

use magbed::fluid::momentum::Coefficients;
use magbed::fluid::sor::{SorSettings, sor};
use magbed::fluid::{Equation, Field};
use proptest::prelude::*;

/// The system: coefficients and the initial iterate on `dims` (ghost layers included),
/// unknowns in `lo..=hi`.
struct System {
    c: Coefficients,
    x: Field,
}

fn system(dims: [usize; 3], lo: [usize; 3], hi: [usize; 3], values: &[f64]) -> System {
    let mut next = values.iter().cycle().copied();
    let mut field = |scale: f64| Field::from_fn(dims, |_| scale * next.next().unwrap_or(0.5));
    let a_w = field(1.0);
    let a_e = field(1.0);
    let a_s = field(1.0);
    let a_n = field(1.0);
    let a_b = field(1.0);
    let a_f = field(1.0);
    let b = field(2.0);
    let x = Field::from_fn(dims, |_| 2.0 * next.next().unwrap_or(0.5) - 1.0);
    let mut a_p = Field::new(dims, 0.0);
    for l in 0..a_p.data.len() {
        let sum = a_w.data[l] + a_e.data[l] + a_s.data[l] + a_n.data[l] + a_b.data[l] + a_f.data[l];
        a_p.data[l] = 1.05 * sum + 0.01;
    }
    System {
        c: Coefficients {
            equation: Equation::PressureCorrection,
            lo,
            hi,
            a_p,
            a_w,
            a_e,
            a_s,
            a_n,
            a_b,
            a_f,
            b,
        },
        x,
    }
}

/// `sweeps` lexicographic SOR sweeps by the formula; returns the last sweep's residual.
fn reference_sweeps(c: &Coefficients, x: &mut Field, omega: f64, sweeps: usize) -> f64 {
    let mut r = 0.0;
    for _ in 0..sweeps {
        r = 0.0;
        for i in c.lo[0]..=c.hi[0] {
            for j in c.lo[1]..=c.hi[1] {
                for k in c.lo[2]..=c.hi[2] {
                    let n = [i, j, k];
                    let at = |x: &Field, d: [isize; 3]| {
                        x.at([
                            (i as isize + d[0]) as usize,
                            (j as isize + d[1]) as usize,
                            (k as isize + d[2]) as usize,
                        ])
                    };
                    let res = c.a_w.at(n) * at(x, [-1, 0, 0])
                        + c.a_e.at(n) * at(x, [1, 0, 0])
                        + c.a_s.at(n) * at(x, [0, -1, 0])
                        + c.a_n.at(n) * at(x, [0, 1, 0])
                        + c.a_b.at(n) * at(x, [0, 0, -1])
                        + c.a_f.at(n) * at(x, [0, 0, 1])
                        + c.b.at(n)
                        - c.a_p.at(n) * x.at(n);
                    r += res.abs();
                    let new = x.at(n) + omega * res / c.a_p.at(n);
                    x.set(n, new);
                }
            }
        }
    }
    r
}

fn box_strategy() -> impl Strategy<Value = ([usize; 3], [usize; 3], [usize; 3])> {
    // Unknown boxes of 1..=5 nodes per axis, offset by 1..=2 boundary nodes below and at
    // least one above.
    (
        proptest::array::uniform3(1usize..=5),
        proptest::array::uniform3(1usize..=2),
    )
        .prop_map(|(len, lo)| {
            let hi = [lo[0] + len[0] - 1, lo[1] + len[1] - 1, lo[2] + len[2] - 1];
            let dims = [hi[0] + 2, hi[1] + 2, hi[2] + 2];
            (dims, lo, hi)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    /// Up to three sweeps at ω in (0, 2): every node and the last residual match the
    /// formula within round-off (the module doc's tolerance).
    #[test]
    fn sweeps_are_lexicographic_gauss_seidel(
        (dims, lo, hi) in box_strategy(),
        values in proptest::collection::vec(0.0f64..1.0, 37),
        omega in 0.2f64..1.95,
        sweeps in 1usize..=3,
    ) {
        let System { c, x } = system(dims, lo, hi, &values);
        let mut x_ref = x.clone();
        let r_ref = reference_sweeps(&c, &mut x_ref, omega, sweeps);
        let mut x_sor = x.clone();
        let settings = SorSettings {
            omega,
            max_iter: sweeps,
            tol_abs: 0.0,
            tol_norm: 0.0,
            accept_cap: true,
        };
        let report = sor(&c, &mut x_sor, &settings).unwrap();
        prop_assert_eq!(report.iter, sweeps);
        for (l, (a, b)) in x_sor.data.iter().zip(&x_ref.data).enumerate() {
            prop_assert!((a - b).abs() <= 1e-14, "node {:?}: sor {a}, formula {b}", x.node(l));
        }
        prop_assert!(
            (report.residual - r_ref).abs() <= 1e-14 * r_ref.max(1.0),
            "residual: sor {}, formula {r_ref}", report.residual
        );
    }
}

/// The mutation the tolerance must catch: a sweep that reads the back neighbour (k − 1)
/// from before its update differs from the formula by far more than round-off.
#[test]
fn a_stale_back_neighbour_would_be_seen() {
    let values: Vec<f64> = (0..37).map(|q| ((q * 7919) % 101) as f64 / 101.0).collect();
    let System { c, x } = system([4, 4, 7], [1, 1, 1], [2, 2, 5], &values);
    let mut x_ref = x.clone();
    reference_sweeps(&c, &mut x_ref, 1.5, 1);
    // The same sweep with the back neighbour's old value (Jacobi along k).
    let mut stale = x.clone();
    for i in 1..=2 {
        for j in 1..=2 {
            let old: Vec<f64> = (0..7).map(|k| x.at([i, j, k])).collect();
            for k in 1..=5 {
                let n = [i, j, k];
                let res = c.a_w.at(n) * stale.at([i - 1, j, k])
                    + c.a_e.at(n) * stale.at([i + 1, j, k])
                    + c.a_s.at(n) * stale.at([i, j - 1, k])
                    + c.a_n.at(n) * stale.at([i, j + 1, k])
                    + c.a_b.at(n) * old[k - 1]
                    + c.a_f.at(n) * stale.at([i, j, k + 1])
                    + c.b.at(n)
                    - c.a_p.at(n) * stale.at(n);
                let new = stale.at(n) + 1.5 * res / c.a_p.at(n);
                stale.set(n, new);
            }
        }
    }
    let worst = stale
        .data
        .iter()
        .zip(&x_ref.data)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        worst > 1e-3,
        "a stale back neighbour moved values by only {worst}"
    );
}
