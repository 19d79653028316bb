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

use crate::contact::{Law, Linear};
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
}

/// How contacts created by detection are made.
#[derive(Debug, Clone, PartialEq)]
pub struct NewContacts {
    /// Effective modulus per mineral; a new ball–ball contact uses the mean of its two balls' [Pa].
    pub emod: Vec<f64>,
    /// Normal-to-shear stiffness ratio [-].
    pub kratio: f64,
    /// Friction coefficient [-].
    pub friction: f64,
    /// Ball–wall effective modulus [Pa].
    pub wall_emod: f64,
    /// Ball–wall friction [-].
    pub wall_friction: f64,
    /// Law of new ball–ball contacts.
    pub model: crate::config::NewContactModel,
    /// Flat-joint elements per mineral; a new flat joint takes the fewer of its two balls' [-].
    pub elements: Vec<u8>,
}

impl NewContacts {
    /// From a material table: default contacts and frictionless platens (physics.md §5).
    pub fn from_table(t: &crate::contact::assignment::MaterialTable) -> NewContacts {
        NewContacts {
            emod: t.minerals.iter().map(|m| m.emod).collect(),
            kratio: t.default_kratio,
            friction: t.default_friction,
            wall_emod: t.platen_emod,
            wall_friction: 0.0,
            model: t.new_contacts,
            elements: t.elements.clone(),
        }
    }

    /// Linear contacts of modulus `emod` [Pa] for one mineral, with frictionless walls of the same
    /// modulus (packing and engine tests).
    pub fn linear(emod: f64, kratio: f64, friction: f64) -> NewContacts {
        NewContacts {
            emod: vec![emod],
            kratio,
            friction,
            wall_emod: emod,
            wall_friction: 0.0,
            model: crate::config::NewContactModel::Linear,
            elements: vec![crate::contact::flat_joint::MAX_ELEMENTS as u8],
        }
    }

    /// A contact between balls i and j that detection has just found: linear, or an unbonded flat
    /// joint whose notional surfaces start at the pair's present surface gap (so it pushes only
    /// once they touch, as the linear law does).
    fn ball_ball(&self, balls: &Balls, i: usize, j: usize) -> Law {
        let (mi, mj) = (balls.mineral[i] as usize, balls.mineral[j] as usize);
        let e = 0.5 * (self.emod[mi] + self.emod[mj]);
        let (r1, r2) = (balls.radius[i], balls.radius[j]);
        match self.model {
            crate::config::NewContactModel::Linear => {
                Law::Linear(Linear::ball_ball(r1, r2, e, self.kratio, self.friction))
            }
            crate::config::NewContactModel::FlatJoint => {
                let kn = e / (r1 + r2);
                let params = crate::contact::flat_joint::FlatJointParams {
                    kn,
                    ks: kn / self.kratio,
                    tensile: 0.0,
                    cohesion: 0.0,
                    tan_friction_angle: 0.0,
                    friction: self.friction,
                };
                let gap = (balls.x[j] - balls.x[i]).hypot(balls.y[j] - balls.y[i]) - r1 - r2;
                Law::FlatJoint(crate::contact::FlatJoint::new(
                    params,
                    r1,
                    r2,
                    self.elements[mi].min(self.elements[mj]),
                    1.0,
                    crate::contact::flat_joint::Installation::Gapped(gap),
                ))
            }
        }
    }

    fn ball_wall(&self, balls: &Balls, i: usize) -> Linear {
        Linear::ball_wall(
            balls.radius[i],
            self.wall_emod,
            self.kratio,
            self.wall_friction,
        )
    }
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
