//! Oracle entries of the lift family: Eq. 2.2-13, Eq. 2.2-14 and Eq. 2.2-18.

use super::{Args, Kind, OracleFn, Outputs, input};
use crate::fluid_forces::lift::magnus::magnus_with_density;
use crate::fluid_forces::lift::{mei_factor, saffman};
use crate::properties::Fluid;

/// The functions of this family.
pub const FUNCTIONS: &[OracleFn] = &[
    OracleFn {
        name: "lift.saffman",
        ids: &["2.2-13"],
        inputs: &[
            input("d_p", "m", Kind::Scalar),
            input("mu_f", "Pa s", Kind::Scalar),
            input("rho_f", "kg/m^3", Kind::Scalar),
            input("u", "m/s", Kind::Vector),
            input("v", "m/s", Kind::Vector),
            input("curl_u", "1/s", Kind::Vector),
        ],
        outputs: &[("force", "N")],
        eval: eval_saffman,
    },
    OracleFn {
        name: "lift.mei_factor",
        ids: &["2.2-14", "2.2-15", "K-4"],
        inputs: &[
            input("lambda", "1", Kind::Scalar),
            input("re_omega", "1", Kind::Scalar),
        ],
        outputs: &[("factor", "1")],
        eval: eval_mei,
    },
    OracleFn {
        name: "lift.magnus",
        ids: &["2.2-18", "2.2-19"],
        inputs: &[
            input("rho_f", "kg/m^3", Kind::Scalar),
            input("d_p", "m", Kind::Scalar),
            input("u", "m/s", Kind::Vector),
            input("v", "m/s", Kind::Vector),
            input("omega_r", "rad/s", Kind::Vector),
        ],
        outputs: &[("force", "N")],
        eval: eval_magnus,
    },
];

fn eval_saffman(a: &Args) -> Result<Outputs, String> {
    let fluid = Fluid {
        rho_f: a.scalar("rho_f")?,
        mu_f: a.scalar("mu_f")?,
    };
    let f = saffman(
        &fluid,
        a.scalar("d_p")?,
        a.vector("u")?,
        a.vector("v")?,
        a.vector("curl_u")?,
    )
    .map_err(|e| e.to_string())?;
    Ok(Outputs::new().vector("force", f))
}

fn eval_mei(a: &Args) -> Result<Outputs, String> {
    let f = mei_factor(a.scalar("lambda")?, a.scalar("re_omega")?).map_err(|e| e.to_string())?;
    Ok(Outputs::new().scalar("factor", f))
}

fn eval_magnus(a: &Args) -> Result<Outputs, String> {
    let f = magnus_with_density(
        a.scalar("rho_f")?,
        a.scalar("d_p")?,
        a.vector("u")?,
        a.vector("v")?,
        a.vector("omega_r")?,
    )
    .map_err(|e| e.to_string())?;
    Ok(Outputs::new().vector("force", f))
}
