//! The one integration-test binary: pipeline and cache behaviour through the CLI, bad input,
//! exported file formats read back, and physics checks of the engine.

mod common;
mod contract;
mod formats;
mod geometry;
mod lab;
mod physics;
mod pipeline;
