//! One file per stage.

pub mod assemble;
pub mod biaxial;
pub mod calibrate;
pub mod classify;
pub mod figures;
pub mod fit;
pub mod pack;
pub mod rate_check;
pub mod report;
pub mod tessellate;
pub mod transform;
pub mod ucs;
