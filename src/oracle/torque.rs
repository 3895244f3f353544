//! Oracle entries of the torque family: Eq. 2.2-20 and Eq. 2.2-21 (K-5).

use super::{Args, Kind, OracleFn, Outputs, input};
use crate::fluid_forces::torque::ViscousTorque;
use crate::properties::Fluid;

/// The functions of this family.
pub const FUNCTIONS: &[OracleFn] = &[OracleFn {
    name: "torque.viscous",
    ids: &["2.2-17", "2.2-20", "2.2-21", "K-5"],
    inputs: &[
        input("model", "low-re|dennis", Kind::Text),
        input("mu_f", "Pa s", Kind::Scalar),
        input("rho_f", "kg/m^3", Kind::Scalar),
        input("d_p", "m", Kind::Scalar),
        input("omega_r", "rad/s", Kind::Vector),
    ],
    outputs: &[("torque", "N m")],
    eval: eval_viscous,
}];

fn eval_viscous(a: &Args) -> Result<Outputs, String> {
    let name = a.text("model")?;
    let model = ViscousTorque::from_name(name)
        .ok_or_else(|| format!("unknown model '{name}' (allowed: low-re, dennis)"))?;
    let fluid = Fluid {
        rho_f: a.scalar("rho_f")?,
        mu_f: a.scalar("mu_f")?,
    };
    let t = model
        .torque(&fluid, a.scalar("d_p")?, a.vector("omega_r")?)
        .map_err(|e| e.to_string())?;
    Ok(Outputs::new().vector("torque", t))
}
