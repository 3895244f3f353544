//! Measurements on particle configurations: the radial distribution map of App. E and the
//! bed height of the coupled run's time series, and the packing figures of a settled bed
//! (voidage, coordination, overlaps).

pub mod bed_height;
pub mod packing;
pub mod radial_distribution;

pub use bed_height::bed_height;
pub use radial_distribution::RadialMap;
