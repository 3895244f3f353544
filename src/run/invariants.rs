//! Invariants a coupled run checks while it runs, every
//! `checks.every` fluid steps:
//!
//! 1. **Solid volume**: the particle volume assigned to the voidage cells equals `N V_p`
//!    (each sphere's volume is split exactly among the cells it cuts, [`crate::voidage`]).
//!    Tolerance `16 N ε · N V_p`: one rounding per piece, at most eight pieces a sphere,
//!    summed over N spheres (a worst-case bound for the sums, ε the machine epsilon). A lost
//!    or double-counted particle is `V_p`, far above it for any N below 10¹³.
//! 2. **Momentum exchange**: the force the fluid's momentum CVs receive from the particles
//!    ([`CoupledReport::force_in_fluid`]) equals the sum of the particles' reactions
//!    ([`CoupledReport::force_on_fluid`]), component by component. Tolerance
//!    `16 M ε · Σ|reaction|` over the `M` particle sub-step terms (each reaction spread on
//!    eight weights, then summed twice): the worst case of the round-off.
//! 3. **Containment**: every particle centre inside the column (the engine stops on this
//!    too; here it is a separate check of the state that is about to be written).
//! 4. **Finite fields**: pressure, voidage (current and previous), the three velocity
//!    components and the particle-force fields finite at every node; positions, velocities
//!    and spins of every particle finite.
//!
//! The bounds are worst cases, so that no N gives a false alarm; on the small default case
//! the errors measured are below 10⁻³ of them (`tests/run_invariants.rs` prints them).
//!
//! A violated invariant is an [`InvariantViolation`] carrying the numbers.

use super::coupled::{Coupled, CoupledReport};
pub use super::error::InvariantViolation;
use crate::fluid::Field;

fn first_non_finite(f: &Field) -> Option<([usize; 3], f64)> {
    let n = f.data.iter().position(|x| !x.is_finite())?;
    let [_, nj, nk] = f.dims;
    Some(([n / (nj * nk), (n / nk) % nj, n % nk], f.data[n]))
}

/// Checks the four invariants of the module doc after the fluid step numbered `step` whose
/// report is `report`.
pub fn check(run: &Coupled, report: &CoupledReport, step: usize) -> Result<(), InvariantViolation> {
    let st = run.engine().state();
    let n = st.len();
    let eps = f64::EPSILON;

    let expected = n as f64 * st.species().volume();
    let tol = 16.0 * n.max(1) as f64 * eps * expected;
    let within = |diff: f64, tol: f64| diff.abs() <= tol; // false for a NaN
    if !within(report.solid_volume - expected, tol) {
        return Err(InvariantViolation::SolidVolume {
            step,
            grid: report.solid_volume,
            expected,
            tol,
        });
    }

    let tol = 16.0 * report.force_terms.max(1) as f64 * eps * report.force_scale;
    let (a, b) = (report.force_in_fluid, report.force_on_fluid);
    if !(0..3).all(|d| within(a[d] - b[d], tol)) {
        return Err(InvariantViolation::MomentumExchange {
            step,
            received: [a.x, a.y, a.z],
            given: [b.x, b.y, b.z],
            tol,
        });
    }

    let domain = run.engine().config().domain;
    let ids = st.ids();
    for (k, x) in st.positions().iter().enumerate() {
        if !x.iter().all(|c| c.is_finite()) {
            return Err(InvariantViolation::NonFiniteParticle {
                step,
                id: ids[k],
                quantity: "x",
            });
        }
        if !domain.contains(x) {
            return Err(InvariantViolation::Containment {
                step,
                id: ids[k],
                position: [x.x, x.y, x.z],
            });
        }
    }
    for (quantity, values) in [("v", st.velocities()), ("omega", st.spins())] {
        if let Some(k) = values.iter().position(|v| !v.iter().all(|c| c.is_finite())) {
            return Err(InvariantViolation::NonFiniteParticle {
                step,
                id: ids[k],
                quantity,
            });
        }
    }

    let s = &run.fluid().state;
    let fields: [(&'static str, &Field); 9] = [
        ("p", &s.p),
        ("eps", &s.eps),
        ("eps_old", &s.eps_old),
        ("u_x", &s.u[0]),
        ("u_y", &s.u[1]),
        ("u_z", &s.u[2]),
        ("force_x", &s.force[0]),
        ("force_y", &s.force[1]),
        ("force_z", &s.force[2]),
    ];
    for (field, f) in fields {
        if let Some((node, value)) = first_non_finite(f) {
            return Err(InvariantViolation::NonFiniteField {
                step,
                field,
                node,
                value,
            });
        }
    }
    Ok(())
}
