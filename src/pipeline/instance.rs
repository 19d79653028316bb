//! What identifies a stage instance besides its stage: its case, specimen, replica and confining
//! stress, and their labels in instance ids. The plan creates instances
//! ([`Instance`](super::stage::Instance)); stages see them (their own and their upstream's) and
//! select upstream inputs by these typed fields, never by parsing an id.

use serde::{Deserialize, Serialize};

/// Which specimen a case uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpecimenKind {
    /// 50 × 100 mm rectangle (by default).
    Ucs,
    /// Disc.
    Brazilian,
}

impl SpecimenKind {
    /// Label.
    pub fn label(self) -> &'static str {
        match self {
            SpecimenKind::Ucs => "ucs",
            SpecimenKind::Brazilian => "brazilian",
        }
    }
}

/// A grain-geometry case: aspect ratio and orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// Aspect ratio R [-].
    pub aspect_ratio: f64,
    /// Orientation θ as written [deg].
    pub orientation_deg: f64,
}

/// `v` in its shortest round-trip form, padded with zeros to at least `decimals` decimals: distinct
/// values always give distinct labels (the shortest form never ends in a zero decimal).
pub fn exact_label(v: f64, decimals: usize) -> String {
    let s = format!("{v}");
    let have = s.split_once('.').map_or(0, |(_, d)| d.len());
    match (have, decimals) {
        (0, 0) => s,
        (0, _) => format!("{s}.{}", "0".repeat(decimals)),
        _ => format!("{s}{}", "0".repeat(decimals.saturating_sub(have))),
    }
}

impl Case {
    /// The isotropic calibration case (R = 1, θ = 0).
    pub const ISOTROPIC: Case = Case {
        aspect_ratio: 1.0,
        orientation_deg: 0.0,
    };

    /// Label such as `R2.00-th030` (`R1.55-th1.5` for values with more decimals): distinct cases
    /// have distinct labels.
    pub fn label(&self) -> String {
        let t = if self.orientation_deg.fract() == 0.0 && self.orientation_deg >= 0.0 {
            format!("th{:03}", self.orientation_deg as i64)
        } else {
            format!("th{}", exact_label(self.orientation_deg, 1))
        };
        format!("R{}-{t}", exact_label(self.aspect_ratio, 2))
    }
}

/// Label of a biaxial test's confining stress [Pa], e.g. `s5.0MPa`: distinct stresses have
/// distinct labels.
pub fn confining_label(sigma3: f64) -> String {
    format!("s{}MPa", exact_label(sigma3 / 1e6, 1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_keep_their_familiar_form_and_tell_close_values_apart() {
        let c = |r, t| {
            Case {
                aspect_ratio: r,
                orientation_deg: t,
            }
            .label()
        };
        assert_eq!(c(2.0, 30.0), "R2.00-th030");
        assert_eq!(c(1.25, 0.0), "R1.25-th000");
        assert_eq!(c(1.55, 1.5), "R1.55-th1.5");
        assert_ne!(c(1.0, 1.5), c(1.0, 1.55));
        assert_ne!(c(1.5, 0.0), c(1.5000000000000002, 0.0));
        assert_eq!(confining_label(5e6), "s5.0MPa");
        assert_ne!(confining_label(5.04e6), confining_label(5.0e6));
        assert_ne!(confining_label(5.04e6), confining_label(5.01e6));
    }
}
