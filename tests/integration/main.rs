//! The one integration-test binary: pipeline and cache behaviour through the CLI, bad input, and
//! physics checks of the engine.

mod common;
mod contract;
mod geometry;
mod lab;
mod physics;
mod pipeline;
