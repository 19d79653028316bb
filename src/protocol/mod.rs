//! Laboratory tests between rigid frictionless platens: uniaxial compression (UCS) and the
//! Brazilian disc test, with their stop rule and measurements; and direct tension between grips.

pub mod biaxial;
pub mod brazilian;
pub mod direct_tension;
pub mod history;
pub mod platens;
pub mod rate;
pub mod rig;
pub mod uniaxial;

pub use history::History;
pub use platens::{PlatenRun, Sample, StopReason};
pub use rig::Rig;
