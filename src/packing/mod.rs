//! Specimen genesis after the grain geometry: disc packing (independent of the grains, so one
//! packing serves every case of a replica), grain assignment and the bonded contact network.

pub mod assemble;
pub mod pack;

pub use assemble::{AssembledSpecimen, BondKind, BondSpec};
pub use pack::{PackStats, Packing};
