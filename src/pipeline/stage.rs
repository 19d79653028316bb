//! The stage interface and the router over the closed set of stages.

use super::cache::Outputs;
use super::plan::Instance;
use crate::config::Study;
use crate::error::{Error, Result};
use serde::de::DeserializeOwned;
use std::path::PathBuf;

/// What every stage provides.
pub trait Stage {
    /// Name (cache folder, instance-id prefix).
    const NAME: &'static str;
    /// Bumped by hand whenever the outputs for the same inputs would change.
    const VERSION: u32;
    /// Compute the outputs from the inputs.
    fn run(ctx: &Context) -> Result<Outputs>;
}

/// One upstream instance as seen by a running stage.
#[derive(Debug, Clone)]
pub struct Input {
    /// Upstream instance id.
    pub id: String,
    /// Its stage.
    pub stage: StageKind,
    /// Its verified cache entry directory.
    pub dir: PathBuf,
}

/// Everything a running stage may read.
pub struct Context<'a> {
    /// The study.
    pub study: &'a Study,
    /// The instance being computed.
    pub instance: &'a Instance,
    /// Its upstream instances, in plan order.
    pub inputs: Vec<Input>,
    /// Progress display.
    pub progress: &'a indicatif::MultiProgress,
}

impl Context<'_> {
    /// Upstream inputs of one stage.
    pub fn inputs_of(&self, stage: StageKind) -> impl Iterator<Item = &Input> {
        self.inputs.iter().filter(move |i| i.stage == stage)
    }

    /// The single upstream input of a stage.
    pub fn input(&self, stage: StageKind) -> Result<&Input> {
        self.inputs_of(stage).next().ok_or_else(|| Error::Upstream {
            stage: self.instance.stage.name(),
            file: stage.name().into(),
            what: "missing upstream instance".into(),
        })
    }

    /// The upstream instance of `stage` for one case (and specimen, where the stage has one).
    pub fn case_input(
        &self,
        stage: StageKind,
        case: super::plan::Case,
        kind: Option<super::plan::SpecimenKind>,
    ) -> Option<&Input> {
        self.inputs.iter().find(|i| {
            i.stage == stage
                && i.id.contains(&case.label())
                && kind.is_none_or(|k| i.id.contains(&format!("{}-", k.label())))
        })
    }

    /// Read raw bytes of an upstream output.
    pub fn read(&self, input: &Input, file: &str) -> Result<Vec<u8>> {
        std::fs::read(input.dir.join(file)).map_err(|e| Error::Upstream {
            stage: self.instance.stage.name(),
            file: format!("{}/{file}", input.id),
            what: e.to_string(),
        })
    }

    /// Read and parse a JSON upstream output.
    pub fn read_json<T: DeserializeOwned>(&self, input: &Input, file: &str) -> Result<T> {
        let bytes = self.read(input, file)?;
        serde_json::from_slice(&bytes).map_err(|e| Error::Upstream {
            stage: self.instance.stage.name(),
            file: format!("{}/{file}", input.id),
            what: e.to_string(),
        })
    }
}

/// Serialize a value as a JSON output (deterministic bytes).
pub fn json<T: serde::Serialize>(v: &T) -> Vec<u8> {
    let mut b = serde_json::to_vec(v).expect("outputs serialize");
    b.push(b'\n');
    b
}

macro_rules! stages {
    ($($kind:ident => $ty:path;)*) => {
        /// The closed set of stages, in pipeline order.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize)]
        pub enum StageKind { $(
            #[doc = concat!("The ", stringify!($kind), " stage.")]
            $kind,
        )* }

        impl StageKind {
            /// Every stage, in pipeline order.
            pub const ALL: &'static [StageKind] = &[$(StageKind::$kind),*];

            /// The stage's name.
            pub fn name(self) -> &'static str {
                match self { $(StageKind::$kind => <$ty as Stage>::NAME,)* }
            }

            /// The stage's VERSION.
            pub fn version(self) -> u32 {
                match self { $(StageKind::$kind => <$ty as Stage>::VERSION,)* }
            }

            /// Run the stage.
            pub fn run(self, ctx: &Context) -> Result<Outputs> {
                match self { $(StageKind::$kind => <$ty as Stage>::run(ctx),)* }
            }
        }
    };
}

use super::stages::*;
stages! {
    Tessellate => tessellate::Tessellate;
    Transform => transform::Transform;
    Pack => pack::Pack;
    Assemble => assemble::Assemble;
    Calibrate => calibrate::Calibrate;
    RateCheck => rate_check::RateCheck;
    Biaxial => biaxial::Biaxial;
    Ucs => ucs::Ucs;
    Classify => classify::Classify;
    Fit => fit::Fit;
    Figures => figures::Figures;
    Report => report::Report;
}

impl StageKind {
    /// Look a stage up by name (for `--force`).
    pub fn from_name(name: &str) -> Result<StageKind> {
        StageKind::ALL
            .iter()
            .copied()
            .find(|s| s.name() == name)
            .ok_or_else(|| Error::Usage {
                what: format!(
                    "unknown stage {name:?}; stages are {}",
                    StageKind::ALL
                        .iter()
                        .map(|s| s.name())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            })
    }
}

/// The state of one instance after planning or running.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "state", rename_all = "snake_case")]
pub enum Status {
    /// A verified cache entry exists.
    Hit {
        /// Its key.
        key: String,
    },
    /// It must be computed, and why.
    Miss {
        /// Its key.
        key: String,
        /// Field-level reasons.
        reasons: Vec<String>,
    },
    /// Its key is not known until an upstream instance runs.
    Pending {
        /// The upstream instance that must run first.
        upstream: String,
    },
    /// Computed in this run.
    Computed {
        /// Its key.
        key: String,
        /// Wall time [s].
        seconds: f64,
    },
}

#[cfg(test)]
mod tests {
    use crate::rng::uniform;

    #[test]
    fn floats_come_back_from_a_json_output_with_the_same_bits() {
        // Stages read their inputs from these files, so a lossy parse would make a cached run
        // differ from an in-memory one (serde_json's default parser is off by one ulp for ~10 %).
        let mut rng = crate::rng::stream(1, "test", "json", 0);
        let v: Vec<f64> = (0..10_000)
            .map(|_| {
                uniform(&mut rng, 0.0, 1.0) * 10f64.powf(uniform(&mut rng, -12.0, 12.0).floor())
            })
            .collect();
        let back: Vec<f64> = serde_json::from_slice(&super::json(&v)).unwrap();
        let same = v
            .iter()
            .zip(&back)
            .filter(|(a, b)| a.to_bits() == b.to_bits())
            .count();
        assert_eq!(same, v.len());
    }
}
