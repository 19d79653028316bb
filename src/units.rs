//! Units and conventions, in one place.
//!
//! * Everything inside the library is SI: m, kg, s, N, Pa, rad. Study files carry unit suffixes
//!   (`_mm`, `_mpa`, `_gpa`, `_deg`, `_m_s`, `_kg_m3`) and are converted once, in `config.rs`.
//! * 2D discs have thickness [`THICKNESS`] = 1 m, as in PFC2D: forces are N per metre of thickness,
//!   stresses N/m², a disc's mass is ρπR²·t.
//! * Contact normal forces are positive in **tension** (PFC 6/7 convention); reported rock stresses are
//!   positive in **compression**.
//! * Angles: the grain orientation θ is measured from the loading axis (y) to the grains' long axis;
//!   crack orientations are segment directions folded into [0°, 180°) from the x axis.

/// Out-of-plane thickness of every disc and specimen [m].
pub const THICKNESS: f64 = 1.0;

/// Millimetres to metres.
pub fn mm(v: f64) -> f64 {
    v * 1e-3
}

/// Megapascals to pascals.
pub fn mpa(v: f64) -> f64 {
    v * 1e6
}

/// Gigapascals to pascals.
pub fn gpa(v: f64) -> f64 {
    v * 1e9
}

/// Degrees to radians.
pub fn deg(v: f64) -> f64 {
    v.to_radians()
}

/// Pascals to megapascals (figures and report only).
pub fn to_mpa(v: f64) -> f64 {
    v * 1e-6
}

/// Pascals to gigapascals (figures and report only).
pub fn to_gpa(v: f64) -> f64 {
    v * 1e-9
}
