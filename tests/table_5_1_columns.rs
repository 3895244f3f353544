//! The derived columns of Table 5.1 recomputed from u0, B0 and the measured ε
//! (VALIDATION.md items 1–3), row by row.
//!
//! - **Re_p** (Eq. 5.1-3, Eq. 2.3-10) with ρf 997, μf 0.000894, d_p 2.63 mm. Tolerance 0.05,
//!   half a unit of the printed 0.1: the thesis evidently computed Re_p from the printed
//!   (rounded) ε, since every row agrees to that precision.
//! - **Б** (Eq. 5.1-4, Eq. 5.1-5, Eq. 2.3-13) with χ_P 0.264 and the printed B0. Tolerance
//!   relative 0.5 % plus half a unit of the printed fourth decimal: Table 3.2's B0 are
//!   rounded to three significant figures from ≈ 0.2556 mT/A × current (VALIDATION.md
//!   item 2), and Б ∝ B0², so the table's own Б (from unrounded fields) differs from ours by
//!   up to twice B0's relative rounding — 2 × 0.5/128 ≈ 0.8 % at 5 A, 2 × 0.05/15.3 ≈ 0.65 %
//!   at 60 A; the measured worst is 0.42 % (0.5776 vs 0.5800 at 15.3 mT) once the printed
//!   rounding of Б itself is allowed for, inside the 0.5 % VALIDATION.md quotes.
//! - **Д** (VALIDATION.md item 3): `min(1, W/F_D)` for B0 > 0 with the uncorrected Di Felice
//!   drag at the measured ε and interstitial velocity u0/ε; 1 for B0 = 0, except the row
//!   `6LPM 0A`, which the thesis left at its computed 0.9644. Tolerance 0.002 on uncapped
//!   rows (VALIDATION.md): ε printed to 3 decimals moves Д by up to ~0.4 % through
//!   `Д ∝ ε^(β+2)`-like sensitivity if the thesis had used unrounded ε; it used the rounded
//!   ones (Re_p shows it) and the measured worst is 6e-4, so 0.002 is the stated bound, not slack
//!   we need.
//! - The χ_P reading: with the text value 0.261 the Б column is off by ≈ 2.2 %, outside the
//!   tolerance; 0.264 (App. B.4) is the one that reproduces it.

use magbed::bed::conditions::derived_columns;
use magbed::bed::experiment::table_5_1;
use magbed::bed::steady::BedProperties;
use magbed::properties::Particle;

#[test]
fn table_has_56_conditions() {
    assert_eq!(table_5_1().len(), 56);
}

#[test]
fn reynolds_column_reproduces_to_the_printed_precision() {
    let props = BedProperties::thesis();
    for c in table_5_1() {
        let d = derived_columns(&c, &props).unwrap();
        assert!(
            (d.re_p - c.re_p).abs() <= 0.05,
            "{}: Re_p {:.3} vs printed {}",
            c.case,
            d.re_p,
            c.re_p
        );
    }
}

/// |computed − printed| ≤ 0.5 % of printed + half a unit of the fourth decimal.
fn chain_strength_agrees(computed: f64, printed: f64) -> bool {
    (computed - printed).abs() <= 0.005 * printed + 0.00005
}

#[test]
fn chain_strength_column_reproduces_with_chi_0_264() {
    let props = BedProperties::thesis();
    assert_eq!(props.particle.chi_p, 0.264);
    for c in table_5_1() {
        let d = derived_columns(&c, &props).unwrap();
        if c.b0 == 0.0 {
            assert_eq!(d.chain_strength, 0.0, "{}", c.case);
            assert_eq!(c.chain_strength, 0.0, "{}", c.case);
            continue;
        }
        assert!(
            chain_strength_agrees(d.chain_strength, c.chain_strength),
            "{}: Б {:.5} vs printed {}",
            c.case,
            d.chain_strength,
            c.chain_strength
        );
    }
}

#[test]
fn the_text_susceptibility_0_261_does_not_reproduce_the_chain_strength() {
    let props = BedProperties {
        particle: Particle {
            chi_p: Particle::CHI_P_TEXT,
            ..Particle::thesis()
        },
        ..BedProperties::thesis()
    };
    let misses = table_5_1()
        .iter()
        .filter(|c| c.b0 > 0.0)
        .filter(|c| {
            let d = derived_columns(c, &props).unwrap();
            !chain_strength_agrees(d.chain_strength, c.chain_strength)
        })
        .count();
    // Б ∝ χ_e²: (0.261/1.087)² / (0.264/1.088)² = 0.978, a 2.2 % shortfall on every
    // row, beyond the tolerance wherever the printed Б has enough digits to show it.
    assert!(
        misses >= 30,
        "only {misses} of 48 field rows miss with χ_P = 0.261"
    );
}

#[test]
fn drag_factor_column_follows_the_capping_rule() {
    let props = BedProperties::thesis();
    let mut capped = Vec::new();
    for c in table_5_1() {
        let d = derived_columns(&c, &props).unwrap();
        if c.case == "6LPM 0A" {
            // The one exception: B0 = 0, yet the thesis prints its computed W/F_D.
            assert_eq!(c.drag_factor, 0.9644);
            assert!(
                (d.drag_factor_implied - c.drag_factor).abs() <= 0.002,
                "{d:?}"
            );
            assert_eq!(d.drag_factor, 1.0);
            continue;
        }
        if c.b0 == 0.0 {
            assert_eq!(c.drag_factor, 1.0, "{}", c.case);
            assert_eq!(d.drag_factor, 1.0, "{}", c.case);
            continue;
        }
        if d.drag_factor_implied >= 1.0 {
            capped.push(c.case.clone());
            assert_eq!(c.drag_factor, 1.0, "{}: capped rows print 1", c.case);
            assert_eq!(d.drag_factor, 1.0);
        } else {
            assert!(
                (d.drag_factor - c.drag_factor).abs() <= 0.002,
                "{}: Д {:.4} vs printed {}",
                c.case,
                d.drag_factor,
                c.drag_factor
            );
        }
    }
    // Five rows with a field have W/F_D ≥ 1 at their measured voidage and print 1.0000.
    assert_eq!(
        capped,
        ["5LPM 5A", "6LPM 5A", "6LPM 10A", "8LPM 10A", "10LPM 5A"],
        "capped rows"
    );
}
