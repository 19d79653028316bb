//! The one integration-test binary: pipeline and cache behaviour through the CLI, bad input,
//! exported file formats read back, physics checks of the engine, and the reliability cases with
//! the study-file fuzzer.

mod common;
mod contract;
mod formats;
mod geometry;
mod golden;
mod lab;
mod physics;
mod pipeline;
mod reliability;
