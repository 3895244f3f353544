//! Single-sphere drag correlations `C_D0(Re)`, Table 2.1 of the thesis.
//!
//! Each variant of [`SingleSphere`] is one row of the table, with the formula and the range
//! the table states. `Re` is the particle Reynolds number of Eq. 2.2-8. Outside a row's
//! range, [`SingleSphere::cd0`] returns [`crate::ModelError::OutOfRange`]; it never
//! extrapolates.
//!
//! ```
//! use magbed::fluid_forces::drag::SingleSphere;
//! // Dallavalle (Eq. 2.2-10) at Re = 100: (0.632 + 4.8/10)² = 1.112² = 1.236544.
//! let cd = SingleSphere::Dallavalle.cd0(100.0).unwrap();
//! assert!((cd - 1.236544).abs() < 1e-12);
//! assert!(SingleSphere::Stokes.cd0(1.0).is_err()); // Stokes is stated for Re < 1 only
//! ```

use crate::Result;
use crate::error::{finite, in_range};
use crate::real::Real;

/// A single-sphere drag correlation, one row of Table 2.1.
///
/// `Re` below is the particle Reynolds number `ρf d_p |u−v| / μf` (Eq. 2.2-8), dimensionless.
/// Every row needs `Re > 0` (each has a `24/Re` or `Re^-0.5` term).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SingleSphere {
    /// `Table 2.1 Stokes`: `C_D0 = 24/Re`, valid `Re < 1`.
    Stokes,
    /// `Table 2.1 Oseen` (printed "Onseen"): `C_D0 = 24/Re (1 + 3Re/16)`, valid `Re < 5`.
    Oseen,
    /// `Table 2.1 Schiller-Naumann`: `C_D0 = 24/Re (1 + 0.15 Re^0.687)`, valid `Re < 800`.
    SchillerNaumann,
    /// `Table 2.1 Dallavalle` (= Eq. 2.2-10, the correlation the thesis uses):
    /// `C_D0 = (0.632 + 4.8 Re^-0.5)²`, valid `Re < 2·10⁵`.
    Dallavalle,
    /// `Table 2.1 Putnam`: `C_D0 = 24/Re (1 + Re^(2/3)/6)` for `Re < 10³`, `C_D0 = 0.439`
    /// for `10³ ≤ Re < 3·10⁵`. The two branches do not meet at 10³ (0.424 vs 0.439).
    Putnam,
    /// `Table 2.1 Rowe-Henwood`: `C_D0 = 24/Re (1 + 0.15 Re^0.687)` for `Re < 1000`,
    /// `C_D0 = 0.44` for `Re ≥ 1000`. The table states no upper bound, so none is enforced
    /// (the thesis notes the drag crisis near `Re ~ 3·10⁵`, which this row does not model).
    RoweHenwood,
    /// `Table 2.1 Clift-Gauvin`:
    /// `C_D0 = 24/Re (1 + 0.15 Re^0.687 + 0.0175 Re / (1 + 4.25·10⁴ Re^-1.16))`,
    /// valid `Re < 3·10⁵`.
    CliftGauvin,
    /// `Table 2.1 White`: `C_D0 = 24/Re + 6/(1 + Re^0.5) + 0.4`, valid `Re ≤ 2·10⁵`.
    White,
}

impl SingleSphere {
    /// The eight rows, in the order of Table 2.1.
    pub const ALL: [SingleSphere; 8] = [
        SingleSphere::Stokes,
        SingleSphere::Oseen,
        SingleSphere::SchillerNaumann,
        SingleSphere::Dallavalle,
        SingleSphere::Putnam,
        SingleSphere::RoweHenwood,
        SingleSphere::CliftGauvin,
        SingleSphere::White,
    ];

    /// Stable lower-case name: `"stokes"`, `"oseen"`, `"schiller-naumann"`, `"dallavalle"`,
    /// `"putnam"`, `"rowe-henwood"`, `"clift-gauvin"`, `"white"`.
    pub fn name(self) -> &'static str {
        match self {
            SingleSphere::Stokes => "stokes",
            SingleSphere::Oseen => "oseen",
            SingleSphere::SchillerNaumann => "schiller-naumann",
            SingleSphere::Dallavalle => "dallavalle",
            SingleSphere::Putnam => "putnam",
            SingleSphere::RoweHenwood => "rowe-henwood",
            SingleSphere::CliftGauvin => "clift-gauvin",
            SingleSphere::White => "white",
        }
    }

    /// The inverse of [`SingleSphere::name`] (exact match); `None` for an unknown name.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == s)
    }

    /// The catalogue id of the row, e.g. `"Table 2.1 Dallavalle"`.
    pub fn id(self) -> &'static str {
        match self {
            SingleSphere::Stokes => "Table 2.1 Stokes",
            SingleSphere::Oseen => "Table 2.1 Oseen",
            SingleSphere::SchillerNaumann => "Table 2.1 Schiller-Naumann",
            SingleSphere::Dallavalle => "Table 2.1 Dallavalle",
            SingleSphere::Putnam => "Table 2.1 Putnam",
            SingleSphere::RoweHenwood => "Table 2.1 Rowe-Henwood",
            SingleSphere::CliftGauvin => "Table 2.1 Clift-Gauvin",
            SingleSphere::White => "Table 2.1 White",
        }
    }

    /// The range of `Re` the table states for the row, as text.
    pub fn range(self) -> &'static str {
        match self {
            SingleSphere::Stokes => "0 < Re < 1",
            SingleSphere::Oseen => "0 < Re < 5",
            SingleSphere::SchillerNaumann => "0 < Re < 800",
            SingleSphere::Dallavalle => "0 < Re < 2e5",
            SingleSphere::Putnam => "0 < Re < 3e5",
            SingleSphere::RoweHenwood => "Re > 0",
            SingleSphere::CliftGauvin => "0 < Re < 3e5",
            SingleSphere::White => "0 < Re <= 2e5",
        }
    }

    /// Whether `re` lies in this row's stated range ([`SingleSphere::range`]).
    fn covers(self, re: f64) -> bool {
        re > 0.0
            && match self {
                SingleSphere::Stokes => re < 1.0,
                SingleSphere::Oseen => re < 5.0,
                SingleSphere::SchillerNaumann => re < 800.0,
                SingleSphere::Dallavalle => dallavalle_covers(re),
                SingleSphere::Putnam => re < 3.0e5,
                SingleSphere::RoweHenwood => true,
                SingleSphere::CliftGauvin => re < 3.0e5,
                SingleSphere::White => re <= 2.0e5,
            }
    }

    /// Single-sphere drag coefficient `C_D0(Re)` of this row of Table 2.1 (formulas on the
    /// variants; Dallavalle's is Eq. 2.2-10).
    ///
    /// `re`: particle Reynolds number `Re_p = ρf d_p |u−v| / μf` (Eq. 2.2-8), dimensionless.
    /// Returns the dimensionless `C_D0`.
    ///
    /// Errors: [`crate::ModelError::NonFinite`] for NaN/∞; [`crate::ModelError::OutOfRange`]
    /// for `Re ≤ 0` or outside the row's stated range ([`SingleSphere::range`]).
    pub fn cd0(self, re: f64) -> Result<f64> {
        let model = self.id();
        in_range(model, "Re", re, self.range(), |re| self.covers(re))?;
        let stokes = 24.0 / re;
        let cd = match self {
            SingleSphere::Stokes => stokes,
            SingleSphere::Oseen => stokes * (1.0 + 3.0 * re / 16.0),
            SingleSphere::SchillerNaumann => stokes * (1.0 + 0.15 * re.powf(0.687)),
            SingleSphere::Dallavalle => dallavalle(re),
            SingleSphere::Putnam if re < 1.0e3 => stokes * (1.0 + re.powf(2.0 / 3.0) / 6.0),
            SingleSphere::Putnam => 0.439,
            SingleSphere::RoweHenwood if re < 1.0e3 => stokes * (1.0 + 0.15 * re.powf(0.687)),
            SingleSphere::RoweHenwood => 0.44,
            SingleSphere::CliftGauvin => {
                stokes
                    * (1.0 + 0.15 * re.powf(0.687) + 0.0175 * re / (1.0 + 4.25e4 * re.powf(-1.16)))
            }
            SingleSphere::White => stokes + 6.0 / (1.0 + re.sqrt()) + 0.4,
        };
        finite(model, "C_D0", cd)
    }
}

/// Dallavalle's single-sphere coefficient, Eq. 2.2-10 (`Table 2.1 Dallavalle`), without its
/// check, over any [`Real`]: `C_D0 = (0.632 + 4.8 Re^-0.5)²` for the particle Reynolds number
/// `re` (dimensionless, valid for `0 < Re < 2·10⁵`, [`dallavalle_covers`]); the square as one
/// product. [`SingleSphere::cd0`] and the drag kernels evaluate it.
#[inline(always)]
pub fn dallavalle<R: Real>(re: R) -> R {
    let t = R::of(0.632) + R::of(4.8) / re.sqrt();
    t * t
}

/// Whether `re` lies in Dallavalle's range `0 < Re < 2·10⁵` (`Table 2.1 Dallavalle`; false
/// for NaN), over any [`Real`].
#[inline(always)]
pub fn dallavalle_covers<R: Real>(re: R) -> R::Mask {
    re.gt(R::of(0.0)) & re.lt(R::of(2.0e5))
}
