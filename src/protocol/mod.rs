//! Laboratory tests between rigid frictionless platens: uniaxial compression (UCS) and the
//! Brazilian disc test, with their stop rule and measurements.

pub mod biaxial;
pub mod brazilian;
pub mod platens;
pub mod uniaxial;

pub use platens::{PlatenRun, Sample, StopReason};
