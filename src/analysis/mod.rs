//! Analysis of test results: crack classification, rose statistics, fits.

pub mod classify;
pub mod fit;
pub mod rose;
pub mod sweep;
pub mod trends;
