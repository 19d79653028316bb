//! Command-line interface (clap derive): the raw arguments. [`super::execute`] validates and runs them.

use clap::{Parser, Subcommand};
use std::path::PathBuf;

/// gbm2d: grain-based DEM study of grain-preferred orientation in crystalline rock.
#[derive(Debug, Parser)]
#[command(version, about)]
pub struct Cli {
    /// Cache directory (default: pipeline/.cache).
    #[arg(long, global = true, env = "GBM2D_CACHE")]
    pub cache_dir: Option<PathBuf>,
    /// Worker threads (default: all cores). Results do not depend on it.
    #[arg(long, global = true)]
    pub jobs: Option<usize>,
    /// No progress bars.
    #[arg(long, global = true)]
    pub quiet: bool,
    /// Run a study even when its missing instances are predicted to take more than the cost
    /// limit (2000 core-hours at the reference engine rate; `gbm2d status --cost` predicts it).
    #[arg(long, global = true, env = "GBM2D_ALLOW_COST")]
    pub allow_cost: bool,
    /// The command.
    #[command(subcommand)]
    pub command: Command,
}

/// Commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a study (default: the embedded quick study) and export figures/ and paper/.
    Run {
        /// Study file.
        study: Option<PathBuf>,
        /// Recompute this stage's instances even when cached (repeatable).
        #[arg(long)]
        force: Vec<String>,
        /// Folder holding figures/ and paper/ (default: current directory).
        #[arg(long, default_value = ".")]
        out_dir: PathBuf,
    },
    /// Hit or miss, with the reason, for every stage instance.
    Status {
        /// Study file.
        study: Option<PathBuf>,
        /// Machine-readable output.
        #[arg(long)]
        json: bool,
        /// The predicted wall time and core-hours of every missing instance on --jobs threads,
        /// from the rates that earlier runs recorded on this host.
        #[arg(long)]
        cost: bool,
    },
    /// Remove what interrupted writers left (temporaries, stale locks); with --keep, every entry the
    /// given studies do not use.
    Gc {
        /// Studies whose entries to keep (the rest is removed).
        #[arg(long)]
        keep: Vec<PathBuf>,
        /// Keep the embedded quick study's entries too.
        #[arg(long)]
        keep_quick: bool,
        /// Folder holding figures/ and paper/, whose temporaries of dead writers go too.
        #[arg(long, default_value = ".")]
        out_dir: PathBuf,
    },
    /// Print the verification table of the published trends; exit 1 if a required one fails.
    Verify {
        /// Study file.
        study: Option<PathBuf>,
    },
    /// Render the report in memory; with --check, fail if the files on disk differ (stale report).
    Report {
        /// Study file.
        study: Option<PathBuf>,
        /// Compare with paper/<study>/ instead of writing.
        #[arg(long)]
        check: bool,
        /// Folder holding paper/ (default: current directory).
        #[arg(long, default_value = ".")]
        out_dir: PathBuf,
    },
    /// Write Slurm array jobs for the cache misses (and a gather job); --submit submits them.
    Sbatch {
        /// Study file.
        study: Option<PathBuf>,
        /// Slurm partition (letters, digits, `-`, `_`, `.`; a comma separates several).
        #[arg(long, value_parser = partition)]
        partition: Option<String>,
        /// CPUs per array task.
        #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(1..=1024))]
        cpus_per_task: u32,
        /// At most this many tasks of an array at once.
        #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
        throttle: Option<u32>,
        /// Submit with sbatch --parsable, chained with afterok.
        #[arg(long)]
        submit: bool,
        /// Folder holding figures/ and paper/ for the gather job.
        #[arg(long, default_value = ".")]
        out_dir: PathBuf,
    },
    /// Compute one planned instance (what a Slurm array task runs).
    RunOne {
        /// Study file.
        study: PathBuf,
        /// Instance id, e.g. ucs/R2.00-th030/r0.
        #[arg(long)]
        instance: String,
    },
    /// Benchmark the engine on a bonded GBM specimen in uniaxial compression.
    Bench(BenchArgs),
}

/// `gbm2d bench` arguments.
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// Approximate number of balls of the synthetic specimen: the quick study's calibration
    /// specimen resized to hold them, built and cached by the stages under the study name
    /// `quick-bench-N` (packing 40k balls takes minutes, so later runs skip it).
    #[arg(long, default_value_t = 10_000, value_parser = clap::value_parser!(u64).range(100..=1_000_000))]
    pub balls: u64,
    /// Timed steps.
    #[arg(long, default_value_t = 20_000, value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    pub steps: u64,
    /// Untimed warm-up steps (the platen velocity ramps up over them).
    #[arg(long, default_value_t = 2_000)]
    pub warmup: u64,
    /// Axial strain at the end of the timed steps, in (0, 0.5]; sets the platen velocity [-].
    #[arg(long, default_value_t = 0.015, value_parser = final_strain)]
    pub final_strain: f64,
    /// Print one JSON object instead of the one-line summary.
    #[arg(long)]
    pub json: bool,
    /// Also measure the machine's memory bandwidth (a STREAM triad on the same threads) and
    /// print the force phase's bytes per second as a share of it.
    #[arg(long)]
    pub bandwidth: bool,
    /// Bench the assembled specimen of this study's calibration case (computed through the
    /// cache if missing) instead of a synthetic one of --balls balls.
    #[arg(long)]
    pub study: Option<PathBuf>,
    /// Time one whole UCS test of the --study specimen at the study's own loading (platen
    /// velocity, ramp, damping, stop rule; uncalibrated materials) instead of the timed
    /// window: what a UCS instance of that study costs. --steps, --warmup and
    /// --final-strain do not apply.
    #[arg(long)]
    pub ucs: bool,
    /// With --ucs: a faster first phase, the platens moving at this speed [m/s] until the
    /// axial stress reaches --approach-until-mpa, then slowing to the study's platen velocity
    /// over its ramp steps (an experiment on where the loading rate matters).
    #[arg(long, requires = "approach_until_mpa")]
    pub approach_velocity: Option<f64>,
    /// With --approach-velocity: the axial stress that ends the fast phase [MPa].
    #[arg(long, requires = "approach_velocity")]
    pub approach_until_mpa: Option<f64>,
}

/// A Slurm partition list: a newline or a `#` would write a line of its own into the job script.
fn partition(s: &str) -> Result<String, String> {
    if !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.,".contains(c))
    {
        Ok(s.to_string())
    } else {
        Err("use letters, digits, '-', '_', '.' and ',' only".into())
    }
}

/// An axial strain in (0, 0.5].
fn final_strain(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v <= 0.5 => Ok(v),
        Ok(_) => Err("must be in (0, 0.5]".into()),
        Err(e) => Err(e.to_string()),
    }
}
