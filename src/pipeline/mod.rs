//! The pipeline: stages, the plan of stage instances, the content-addressed cache and the executor.
//!
//! # What is hashed, and why (the cache key)
//!
//! Every stage instance (a stage for one case and replica, e.g. `transform/R2.00-th030/r0`) has a
//! **key record**, a canonical JSON object holding exactly:
//!
//! * `format`: the version of the key-record layout itself;
//! * `stage` and `stage_version`: the stage's name and its `VERSION`, bumped by hand whenever the
//!   stage's output for the same inputs would change (a physics fix, a new output file);
//! * `instance`: the instance id (case and replica labels);
//! * `params`: the part of the study the stage reads — its `Stage::params`, which is also all
//!   that its `run` receives of the study (see [`stage`]) — with sorted keys, floats written in their
//!   shortest round-trip form (so the bits are exact), units in the names; an optional setting
//!   that only adds output files (`[export]`) is left out while it is off, so that turning it on
//!   changes the keys of exactly the instances that write the files and a study without it keeps
//!   the keys it had before the setting existed;
//! * `upstream`: for each upstream instance it reads, the **digest of that instance's outputs**,
//!   not its key — early cutoff: an upstream rerun that produces identical bytes does not
//!   invalidate anything downstream;
//! * `environment`: versions of the crates whose numbers enter the results (the random-number
//!   crates), because a minor release may change the stream drawn from a seed, and how cached JSON
//!   numbers are parsed (exact round trip), because a stage reads its inputs from those files.
//!
//! The key is the sha256 of that record's bytes. Never hashed: modification times, absolute paths,
//! host names, thread counts, the tool's own version (a stage's `VERSION` says when outputs
//! change; only the report, which prints it, has it in its params), wall times. The same study therefore gives the same keys in any directory and on any
//! machine, and the results do not depend on the thread count (tests compare bits).
//!
//! # Store
//!
//! `<cache>/<stage>/<key[..2]>/<key>/` holds the output files and `manifest.json` (the key record,
//! each output's sha256, the output digest, wall time, tool version and git revision when known).
//! An entry is only ever created by renaming a complete temporary directory from `<cache>/tmp/`
//! (same filesystem) into place, so a reader sees a whole entry or none; if the destination already
//! exists, another writer won and its entry is used. A per-key lock file (`<cache>/locks/`) only
//! avoids duplicate work. Every hit is verified against its manifest: an entry with a missing or
//! edited file or manifest is reported, moved aside and recomputed, never used.
//!
//! `<cache>/refs/<study>/<stage>/` keeps the last key record of each instance of a study, so that
//! `gbm2d status` can say *why* an instance misses by diffing the stored record with the new one.
//! `<cache>/rates/<host>.json` adds up what the runs on that host computed and what it cost
//! (CPU time, metered engine work per stage), so that `gbm2d status --cost` and `gbm2d sbatch`
//! can predict what the missing instances will take ([`cost`]); it is never read by a stage.
//! `gbm2d bench`'s specimens are no special case: a bench of N balls is the calibration case of a
//! study of its own (`quick-bench-N`, [`crate::bench::sized`]), whose pack, tessellate, transform
//! and assemble instances are cached like any study's; no kept study reads them, so
//! `gbm2d gc --keep` removes them.

pub mod artifact;
pub mod cache;
pub mod cost;
pub mod executor;
pub mod finite;
pub mod footprint;
pub mod instance;
pub mod key;
pub mod plan;
pub mod slurm;
pub mod stage;
pub mod stages;

pub use cache::Cache;
pub use executor::{Options, Resolved, RunReport, Runner, check_output_folders};
pub use instance::{Case, SpecimenKind};
pub use plan::Plan;
pub use stage::{Instance, StageKind, Status};
