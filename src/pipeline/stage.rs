//! The stage interface and the router over the closed set of stages.
//!
//! A stage never sees the study: [`Stage::params`] takes from it what the stage reads, the plan
//! hashes exactly that into the instance's key, and [`Stage::run`] gets those params back (from the
//! same JSON value) together with its upstream inputs. A stage therefore cannot read a field its
//! key does not hold.

use super::artifact::{self, Artifact};
use super::cache::Outputs;
use super::instance::{Case, SpecimenKind};
use crate::calibration::Calibrated;
use crate::config::Study;
use crate::error::{Error, Result};
use crate::packing::AssembledSpecimen;
use serde::Serialize;
use serde::de::DeserializeOwned;
use std::path::PathBuf;

/// What every stage provides.
pub trait Stage {
    /// Name (cache folder, instance-id prefix).
    const NAME: &'static str;
    /// Bumped by hand whenever the outputs for the same inputs would change.
    const VERSION: u32;
    /// Everything the stage reads of the study (hashed into the key).
    type Params: Serialize + DeserializeOwned;
    /// The params of one instance.
    fn params(study: &Study, at: &Instance) -> Self::Params;
    /// Compute the outputs from the params and the upstream inputs.
    fn run(p: &Self::Params, ctx: &Context) -> Result<Outputs>;
}

/// One upstream instance as seen by a running stage.
#[derive(Debug, Clone)]
pub struct Input<'a> {
    /// The upstream instance (its case, specimen, replica, ...).
    pub instance: &'a Instance,
    /// Its verified cache entry directory.
    pub dir: PathBuf,
}

/// Everything a running stage may read besides its params.
pub struct Context<'a> {
    /// The instance being computed.
    pub instance: &'a Instance,
    /// Its upstream instances, in plan order.
    pub inputs: Vec<Input<'a>>,
    /// Progress display.
    pub progress: &'a indicatif::MultiProgress,
}

impl Context<'_> {
    /// The case and replica of the instance, for file metadata (both are in its key as its id).
    pub fn case_meta(&self) -> crate::export::vtk::CaseMeta {
        let case = self.instance.case.unwrap_or(Case::ISOTROPIC);
        crate::export::vtk::CaseMeta {
            aspect_ratio: case.aspect_ratio,
            orientation_deg: case.orientation_deg,
            replica: self.instance.replica.unwrap_or(0),
        }
    }

    /// Upstream inputs of one stage.
    pub fn inputs_of(&self, stage: StageKind) -> impl Iterator<Item = &Input<'_>> {
        self.inputs
            .iter()
            .filter(move |i| i.instance.stage == stage)
    }

    fn missing(&self, what: String) -> Error {
        Error::Upstream {
            stage: self.instance.stage.name(),
            file: what,
            what: "missing upstream instance".into(),
        }
    }

    /// The single upstream input of a stage.
    pub fn input(&self, stage: StageKind) -> Result<&Input<'_>> {
        self.inputs_of(stage)
            .next()
            .ok_or_else(|| self.missing(stage.name().into()))
    }

    /// The upstream instance of `stage` for exactly this case, specimen and replica (`None` where
    /// the upstream instance has none).
    pub fn select(
        &self,
        stage: StageKind,
        case: Option<Case>,
        specimen: Option<SpecimenKind>,
        replica: Option<u32>,
    ) -> Option<&Input<'_>> {
        self.inputs_of(stage).find(|i| {
            let u = i.instance;
            u.case == case && u.specimen == specimen && u.replica == replica
        })
    }

    /// [`Context::select`], failing with the upstream stage and case named when it is missing.
    pub fn require(
        &self,
        stage: StageKind,
        case: Option<Case>,
        specimen: Option<SpecimenKind>,
        replica: Option<u32>,
    ) -> Result<&Input<'_>> {
        self.select(stage, case, specimen, replica).ok_or_else(|| {
            self.missing(format!(
                "{} {} {} r{}",
                stage.name(),
                case.map(|c| c.label()).unwrap_or_default(),
                specimen.map_or("", |k| k.label()),
                replica.map(|r| r.to_string()).unwrap_or_default()
            ))
        })
    }

    /// The assembled calibration specimen (isotropic case, replica 0) of one kind.
    pub fn calibration_specimen(&self, kind: SpecimenKind) -> Result<AssembledSpecimen> {
        self.load(
            self.require(
                StageKind::Assemble,
                Some(Case::ISOTROPIC),
                Some(kind),
                Some(0),
            )?,
            &artifact::SPECIMEN,
        )
    }

    /// The specimen a platen test loads (its single upstream assembly) and the calibration it uses.
    pub fn tested_specimen(&self) -> Result<(AssembledSpecimen, Calibrated)> {
        Ok((
            self.load(self.input(StageKind::Assemble)?, &artifact::SPECIMEN)?,
            self.load(self.input(StageKind::Calibrate)?, &artifact::CALIBRATED)?,
        ))
    }

    /// Read raw bytes of an upstream output.
    pub fn read(&self, input: &Input, file: &str) -> Result<Vec<u8>> {
        std::fs::read(input.dir.join(file)).map_err(|e| Error::Upstream {
            stage: self.instance.stage.name(),
            file: format!("{}/{file}", input.instance.id),
            what: e.to_string(),
        })
    }

    /// Read and parse an upstream artifact.
    pub fn load<T: DeserializeOwned>(&self, input: &Input, artifact: &Artifact<T>) -> Result<T> {
        let file = artifact.file;
        let bytes = self.read(input, file)?;
        serde_json::from_slice(&bytes).map_err(|e| Error::Upstream {
            stage: self.instance.stage.name(),
            file: format!("{}/{file}", input.instance.id),
            what: e.to_string(),
        })
    }
}

/// A stage's params as the key's JSON value, and back.
fn to_params<P: Serialize>(p: P) -> serde_json::Value {
    serde_json::to_value(p).expect("stage params serialize")
}

fn from_params<P: DeserializeOwned>(ctx: &Context) -> Result<P> {
    serde_json::from_value(ctx.instance.params.clone()).map_err(|e| Error::Upstream {
        stage: ctx.instance.stage.name(),
        file: format!("{} params", ctx.instance.id),
        what: e.to_string(),
    })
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

            /// The stage's params of one instance, as hashed into its key.
            pub fn params(self, study: &Study, at: &Instance) -> serde_json::Value {
                match self { $(StageKind::$kind => to_params(<$ty as Stage>::params(study, at)),)* }
            }

            /// Run the stage on its instance's params.
            pub fn run(self, ctx: &Context) -> Result<Outputs> {
                match self { $(StageKind::$kind => <$ty as Stage>::run(&from_params(ctx)?, ctx),)* }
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
/// One stage instance.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Instance {
    /// Stage.
    pub stage: StageKind,
    /// Id, e.g. `transform/R2.00-th030/r0`.
    pub id: String,
    /// Replica, where the stage has one.
    pub replica: Option<u32>,
    /// Case, where the stage has one.
    pub case: Option<Case>,
    /// Specimen, where the stage has one.
    pub specimen: Option<SpecimenKind>,
    /// Confining stress of a biaxial test [Pa].
    pub confining_stress: Option<f64>,
    /// The stage's parameters, as hashed into the key: everything the stage reads of the study.
    pub params: serde_json::Value,
    /// Upstream instances (indices into the plan).
    pub deps: Vec<usize>,
}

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

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Status::Hit { .. } => f.write_str("hit"),
            Status::Miss { reasons, .. } => write!(f, "miss: {}", reasons.join("; ")),
            Status::Pending { upstream } => {
                write!(
                    f,
                    "pending: {upstream} runs first (may still hit after early cutoff)"
                )
            }
            Status::Computed { seconds, .. } => write!(f, "computed in {seconds:.2} s"),
        }
    }
}
