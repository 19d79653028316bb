//! Table 2 of the paper: each calibration target with its tolerance, the paper's PFC model value
//! and what the chosen evaluation measured. One definition, read by the figures stage (its CSV,
//! Parquet and SVG) and by the report, so the two cannot disagree.

use super::Measured;
use crate::config::Calibration as Targets;
use crate::units::{to_gpa, to_mpa};

/// One row of Table 2, in display units (GPa, MPa, -).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Property with its unit, e.g. "Young's modulus E (GPa)".
    pub property: &'static str,
    /// The experiment's value (the study's target).
    pub target: f64,
    /// Its ± (the study's tolerance).
    pub tolerance: f64,
    /// Decimals of the target and of the tolerance, as the paper prints them.
    pub target_digits: (usize, usize),
    /// The paper's PFC model value, as printed in its Table 2.
    pub paper: &'static str,
    /// What the chosen evaluation measured.
    pub ours: f64,
    /// Decimals of ours.
    pub our_digits: usize,
}

impl Row {
    /// Whether ours lies inside the target's ±.
    pub fn within(&self) -> bool {
        (self.ours - self.target).abs() <= self.tolerance
    }

    /// "within ±" or "outside ±".
    pub fn verdict(&self) -> &'static str {
        if self.within() {
            "within ±"
        } else {
            "outside ±"
        }
    }
}

/// Table 2's rows, in the paper's order (E, ν, UCS, σ_t).
pub fn rows(m: &Measured, t: &Targets) -> [Row; 4] {
    let row = |property, target, tolerance, target_digits, paper, ours, our_digits| Row {
        property,
        target,
        tolerance,
        target_digits,
        paper,
        ours,
        our_digits,
    };
    [
        row(
            "Young's modulus E (GPa)",
            to_gpa(t.young_modulus),
            to_gpa(t.young_modulus_tolerance),
            (1, 1),
            "69.84",
            to_gpa(m.young_modulus),
            2,
        ),
        row(
            "Poisson's ratio ν (-)",
            t.poisson_ratio,
            t.poisson_ratio_tolerance,
            (2, 2),
            "0.25",
            m.poisson_ratio,
            3,
        ),
        row(
            "UCS (MPa)",
            to_mpa(t.ucs),
            to_mpa(t.ucs_tolerance),
            (0, 0),
            "199.08",
            to_mpa(m.ucs),
            1,
        ),
        row(
            "tensile strength σt (MPa)",
            to_mpa(t.tensile_strength),
            to_mpa(t.tensile_strength_tolerance),
            (1, 2),
            "7.43",
            to_mpa(m.tensile_strength),
            2,
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_value_just_inside_the_tolerance_is_within_and_one_just_past_it_is_not() {
        let t = crate::config::Study::quick().calibration;
        // E just inside its ± (in Pa; the row converts to GPa), σt just past its ±.
        let m = Measured {
            young_modulus: t.young_modulus + 0.999 * t.young_modulus_tolerance,
            poisson_ratio: t.poisson_ratio,
            ucs: t.ucs - 2.0 * t.ucs_tolerance,
            tensile_strength: t.tensile_strength + 1.001 * t.tensile_strength_tolerance,
        };
        let r = rows(&m, &t);
        assert_eq!(r.each_ref().map(Row::within), [true, true, false, false]);
        assert!(
            (r[0].ours - (69.0 + 0.999 * 5.8)).abs() < 1e-9,
            "{}",
            r[0].ours
        );
        assert!((r[2].target - 200.0).abs() < 1e-9 && (r[3].tolerance - 1.04).abs() < 1e-9);
    }
}
