//! # gbm2d
//!
//! A reproducible replacement for the PFC2D + FISH workflow of Hu et al. (2024), *Discrete element
//! simulation study on effects of grain preferred orientation on micro-cracking and macro-mechanical
//! behavior of crystalline rocks*: a grain-based model (GBM) of Lac du Bonnet granite with
//! flat-joint contacts inside grains and smooth-joint contacts on grain boundaries, grains made by
//! the paper's microstructure transformation method (MTM).
//!
//! ## Stage order
//!
//! tessellate, pack → transform → assemble → calibrate (UCS + Brazilian) → rate_check, biaxial,
//! ucs → classify → fit → figures → report. Each stage instance (per case and replica) is a content-addressed cache entry;
//! see [`pipeline`].
//!
//! ## Conventions
//!
//! SI inside, unit suffixes in study files, forces per metre of thickness, normal forces + in
//! tension, reported rock stresses + in compression: see [`units`].
//!
//! ## Layout
//!
//! * [`config`]: study file → validated [`config::Study`].
//! * [`geometry`]: polygons, Voronoi cells, MTM, shape statistics.
//! * [`packing`]: disc packing, grain assignment, bonded specimen assembly.
//! * [`model`], [`contact`], [`solver`]: the DEM engine.
//! * [`record`]: break events.
//! * [`protocol`]: UCS, Brazilian and biaxial tests; [`calibration`]: automatic calibration.
//! * [`analysis`]: crack classification, rose histograms, fits, verification of the paper's trends.
//! * [`pipeline`]: stages, cache, executor, Slurm job arrays.
//! * [`plot`], [`export`], [`report`]: figures (SVG), VTK, DXF and polygon files, the report.

pub mod analysis;
pub mod app;
pub mod bench;
pub mod calibration;
pub mod config;
pub mod contact;
pub mod error;
pub mod export;
pub mod geometry;
pub mod model;
pub mod packing;
pub mod pipeline;
pub mod plot;
pub mod protocol;
pub mod record;
pub mod report;
pub mod rng;
pub mod solver;
pub mod units;

pub use error::{Error, Result};
