//! What the benchmark binaries (`bench_dem`, `bench_coupled`) share: the `--field` choice,
//! the count parser and the median.

use clap::ValueEnum;

/// Which magnetic field settings to measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Fields {
    Off,
    On,
    Both,
}

impl Fields {
    /// The settings to run, field off first: `false` off, `true` on.
    pub fn settings(self) -> Vec<bool> {
        match self {
            Fields::Off => vec![false],
            Fields::On => vec![true],
            Fields::Both => vec![false, true],
        }
    }
}

/// A count of at least 1 (a clap value parser).
pub fn at_least_one(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!("{s:?} is not a whole number ≥ 1")),
    }
}

/// The median of `v` (sorted in place; the mean of the two middle values for an even count,
/// NaN for none).
pub fn median(v: &mut [f64]) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}
