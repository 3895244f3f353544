//! Oracle entries of the drag family: Table 2.1, Eq. 2.2-12, Eq. 2.2-11 and Eq. 5.2-4.

use super::{Args, Kind, OracleFn, Outputs, input};
use crate::fluid_forces::drag::{DragCorrection, SingleSphere, beta, drag_force};
use crate::properties::Fluid;

/// The functions of this family.
pub const FUNCTIONS: &[OracleFn] = &[
    OracleFn {
        name: "drag.cd0",
        ids: &[
            "Table 2.1 Stokes",
            "Table 2.1 Oseen",
            "Table 2.1 Schiller-Naumann",
            "Table 2.1 Dallavalle",
            "Table 2.1 Putnam",
            "Table 2.1 Rowe-Henwood",
            "Table 2.1 Clift-Gauvin",
            "Table 2.1 White",
            "2.2-10",
        ],
        inputs: &[
            input(
                "model",
                "stokes|oseen|schiller-naumann|dallavalle|putnam|rowe-henwood|clift-gauvin|white",
                Kind::Text,
            ),
            input("re", "1", Kind::Scalar),
        ],
        outputs: &[("cd0", "1")],
        eval: eval_cd0,
    },
    OracleFn {
        name: "drag.beta",
        ids: &["2.2-12"],
        inputs: &[input("re", "1", Kind::Scalar)],
        outputs: &[("beta", "1")],
        eval: eval_beta,
    },
    OracleFn {
        name: "drag.force",
        ids: &["2.2-8", "2.2-10", "2.2-11", "2.2-12", "5.2-4"],
        inputs: &[
            input("eps", "1", Kind::Scalar),
            input("rho_f", "kg/m^3", Kind::Scalar),
            input("mu_f", "Pa s", Kind::Scalar),
            input("d_p", "m", Kind::Scalar),
            input("u", "m/s (interstitial)", Kind::Vector),
            input("v", "m/s", Kind::Vector),
            input("correction", "1 (drag factor, 1 = none)", Kind::Scalar),
        ],
        // `cd` is omitted when u = v (zero force, C_D undefined); `re_p` is then 0.
        outputs: &[("force", "N"), ("re_p", "1"), ("cd", "1")],
        eval: eval_force,
    },
    OracleFn {
        name: "drag.correction",
        ids: &["5.2-3", "5.2-4"],
        inputs: &[input("chain_strength", "1", Kind::Scalar)],
        outputs: &[("drag_factor", "1")],
        eval: eval_correction,
    },
];

fn eval_cd0(a: &Args) -> Result<Outputs, String> {
    let name = a.text("model")?;
    let model = SingleSphere::from_name(name).ok_or_else(|| {
        let names: Vec<&str> = SingleSphere::ALL.iter().map(|m| m.name()).collect();
        format!("unknown model '{name}' (allowed: {})", names.join(", "))
    })?;
    let cd0 = model.cd0(a.scalar("re")?).map_err(|e| e.to_string())?;
    Ok(Outputs::new().scalar("cd0", cd0))
}

fn eval_beta(a: &Args) -> Result<Outputs, String> {
    let b = beta(a.scalar("re")?).map_err(|e| e.to_string())?;
    Ok(Outputs::new().scalar("beta", b))
}

/// `drag.force`: the Di Felice drag with drag factor `correction`; `cd` is left out of the
/// answer when the slip is zero (the force is then zero and `re_p` 0).
fn eval_force(a: &Args) -> Result<Outputs, String> {
    let fluid = Fluid {
        rho_f: a.scalar("rho_f")?,
        mu_f: a.scalar("mu_f")?,
    };
    let f = drag_force(
        &fluid,
        a.scalar("d_p")?,
        a.scalar("eps")?,
        a.vector("u")?,
        a.vector("v")?,
        a.scalar("correction")?,
    )
    .map_err(|e| e.to_string())?;
    let out = Outputs::new()
        .vector("force", f.force)
        .scalar("re_p", f.re_p);
    Ok(match f.cd {
        Some(cd) => out.scalar("cd", cd),
        None => out,
    })
}

fn eval_correction(a: &Args) -> Result<Outputs, String> {
    let d = DragCorrection::THESIS
        .factor(a.scalar("chain_strength")?)
        .map_err(|e| e.to_string())?;
    Ok(Outputs::new().scalar("drag_factor", d))
}
