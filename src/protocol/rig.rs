//! The test rig: what every laboratory test of an assembled specimen shares — the material table
//! its contacts take their values from, the loading, the ball density — and where its progress
//! goes. Each protocol (`uniaxial`, `brazilian`, `biaxial`, `direct_tension`) adds only its own
//! boundary conditions to the rig's solver.

use crate::config::{Loading, Study};
use crate::contact::assignment::{MaterialTable, NewContacts};
use crate::packing::AssembledSpecimen;
use crate::solver::{Settings, Solver};

/// The shared conditions of a test and its progress observer.
#[derive(Clone, Copy)]
pub struct Rig<'a> {
    /// Contact values per mineral and grain-boundary pair.
    pub table: &'a MaterialTable,
    /// Platen velocity, damping, timestep safety and stop rule.
    pub loading: &'a Loading,
    /// Ball density [kg/m³].
    pub density: f64,
    /// Advanced once per sample; hidden when nobody watches.
    pub progress: &'a indicatif::ProgressBar,
    /// A bench experiment's faster first phase of the platens (`gbm2d bench --ucs
    /// --approach-*`); never set by a study, so it is in no cache key.
    pub approach: Option<Approach>,
}

/// The platens' first phase: they move at `velocity` until the window-mean platen force first
/// reaches `until_force`, then slow down to the loading's platen velocity over its ramp steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Approach {
    /// Speed of each platen during the first phase [m/s].
    pub velocity: f64,
    /// Mean platen reaction that ends the first phase [N/m].
    pub until_force: f64,
}

impl<'a> Rig<'a> {
    /// A study's loading and density with `table`.
    pub fn of(
        study: &'a Study,
        table: &'a MaterialTable,
        progress: &'a indicatif::ProgressBar,
    ) -> Self {
        Rig {
            table,
            loading: &study.loading,
            density: study.particles.density,
            progress,
            approach: None,
        }
    }

    /// The same rig with another loading (a rate check's slower twin).
    pub fn with_loading(self, loading: &'a Loading) -> Self {
        Rig { loading, ..self }
    }

    /// A solver holding the bonded specimen, without walls.
    pub fn solver(&self, spec: &AssembledSpecimen) -> Solver {
        let rmin = spec.radii.iter().copied().fold(f64::INFINITY, f64::min);
        let mut settings = settings(self.loading, rmin);
        // Far pairs are installed unbonded, and an unbonded contact lives only while detection
        // finds it: the skin must reach the widest installed gap (PFC's detection range covers
        // its installation gap), or those pairs vanish at the first rebuild.
        if !self.table.microstructure.is_off() {
            let widest = (0..spec.bonds.len())
                .map(|k| spec.bond_gap(k))
                .fold(0.0, f64::max);
            settings.skin = settings.skin.max(1.01 * widest);
        }
        Solver::new(
            spec.balls(self.density),
            Vec::new(),
            spec.contacts(self.table),
            NewContacts::from_table(self.table),
            settings,
        )
    }
}

/// Engine settings for a test of a packing whose smallest radius is `radius_min` [m].
pub fn settings(loading: &Loading, radius_min: f64) -> Settings {
    Settings {
        damping: loading.local_damping,
        timestep_safety: loading.timestep_safety,
        skin: 0.2 * radius_min,
        max_speed: 200.0,
        fixed_timestep: None,
    }
}
