//! One file per stage.

pub mod assemble;
pub mod figures;
pub mod pack;
pub mod pending;
pub mod tessellate;
pub mod transform;
