//! Grain geometry: polygons, the Voronoi ("Tyson") tessellation of mineral seeds, the paper's
//! microstructure transformation method (MTM) and grain shape statistics.

pub mod balance;
pub mod mtm;
pub mod polygon;
pub mod seeds;
pub mod stats;
pub mod voronoi;

/// A 2D point or vector [m].
pub type Point = [f64; 2];
