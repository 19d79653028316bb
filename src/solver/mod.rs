//! The DEM engine: contact set, neighbour search, deterministic parallel stepping.
//!
//! Step order (PFC's cycle): motion (leapfrog with local damping) → walls move → contact detection
//! when some ball or wall moved more than half the Verlet skin → force–displacement for every
//! contact (parallel over contacts, each writes its own slot) → accumulation onto balls (parallel
//! over balls through a fixed per-ball contact list, fixed order) → ball–wall contacts (serial, few)
//! → break events (serial, in contact order). A rebuild's parts (candidate search, merge into the
//! persistent list, per-ball lists, wall candidates, timestep) run in parallel too, each producing
//! exactly what a serial pass in contact order would. No reduction depends on scheduling, so
//! results are bit-identical for any thread count.

mod contact_set;
mod grid;
pub use grid::{Candidates, candidate_pairs};
pub mod meter;
mod step;
mod timestep;

use crate::contact::assignment::NewContacts;
use crate::contact::{Law, Linear};
use crate::geometry::Point;
use crate::model::{Balls, Wall};
use crate::record::BreakEvent;

pub use step::{FORCE_BYTES_PER_CONTACT, PhaseTimes};

/// Smallest number of items a rayon task handles: large enough that task overhead is small, and
/// irrelevant to the results (every item writes only its own slot).
const MIN_LEN: usize = 1024;

/// A ball–ball contact: pieces i < j and the law with its state.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Piece 1 (lower id).
    pub i: u32,
    /// Piece 2.
    pub j: u32,
    /// Law and state.
    pub law: Law,
}

/// A ball–wall contact (ball is piece 1).
#[derive(Debug, Clone, PartialEq)]
pub struct WallContact {
    /// Ball index.
    pub ball: u32,
    /// Wall index.
    pub wall: u32,
    /// Linear law and state.
    pub law: Linear,
    /// Force on the wall from the last force update [N/m].
    pub force: Point,
    /// Contact point of the last force update [m].
    pub point: Point,
}

/// Engine settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// Local damping α [-].
    pub damping: f64,
    /// Timestep safety factor f_s [-].
    pub timestep_safety: f64,
    /// Verlet skin: pairs closer than this (surface to surface) are candidates [m].
    pub skin: f64,
    /// A ball faster than this is a runaway: the run stops with an error [m/s].
    pub max_speed: f64,
    /// Use this timestep instead of the automatic one [s] (tests of stability only).
    pub fixed_timestep: Option<f64>,
}

/// The engine state.
#[derive(Debug, Clone)]
pub struct Solver {
    /// Balls.
    pub balls: Balls,
    /// Rigid walls.
    pub walls: Vec<Wall>,
    /// Ball–ball contacts, sorted by (i, j).
    pub contacts: Vec<Contact>,
    /// Ball–wall contacts, sorted by (wall, ball).
    pub wall_contacts: Vec<WallContact>,
    /// Contacts made by detection.
    pub new_contacts: NewContacts,
    /// Settings.
    pub settings: Settings,
    /// Current timestep [s].
    pub dt: f64,
    /// Steps taken.
    pub step: u64,
    /// Model time [s].
    pub time: f64,
    /// Break events not yet drained by a recorder.
    pub breaks: Vec<BreakEvent>,
    /// Wall time spent per phase.
    pub times: PhaseTimes,
    /// Number of contact-detection rebuilds.
    pub rebuilds: u64,
    state: step::Workspace,
}

impl Solver {
    /// A solver over `balls` and `walls` with the given bonded contacts (any order; sorted here).
    pub fn new(
        balls: Balls,
        walls: Vec<Wall>,
        mut contacts: Vec<Contact>,
        new_contacts: NewContacts,
        settings: Settings,
    ) -> Solver {
        contacts.sort_by_key(|c| (c.i, c.j));
        let mut s = Solver {
            balls,
            walls,
            contacts,
            wall_contacts: Vec::new(),
            new_contacts,
            settings,
            dt: 0.0,
            step: 0,
            time: 0.0,
            breaks: Vec::new(),
            times: PhaseTimes::default(),
            rebuilds: 0,
            state: step::Workspace::default(),
        };
        s.rebuild();
        s.compute_forces(0.0);
        s
    }
}
