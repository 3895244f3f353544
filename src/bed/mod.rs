//! Dimensionless groups and the measured bed (Ch. 2.3, 3, 5).
//!
//! - [`dimensionless`]: Froude and particle Reynolds numbers, chain strength Б (2.3-7, 2.3-10,
//!   2.3-13, 2.3-14), and the unsteady-force criterion of Ch. 2.2.6.
//! - [`pressure`]: the probe calibration (3.3-1), dynamic pressure and the manometer formula
//!   (5.1-1), voidage from the pressure gradient (5.1-2).
//! - [`susceptibility`]: bead susceptibility from its ferrite content (3.4-4, 3.4-5).

pub mod conditions;
pub mod dimensionless;
pub mod experiment;
pub mod pressure;
pub mod steady;
pub mod susceptibility;

pub use dimensionless::{chain_strength, froude, max_magnetic_force, particle_reynolds};
pub use pressure::{dynamic_pressure, manometer_gradient, probe_pressure, voidage_from_gradient};
pub use susceptibility::{bead_susceptibility, ferrite_volume_fraction};
