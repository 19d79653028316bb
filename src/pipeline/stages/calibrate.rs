//! calibrate: the isotropic model (R = 1, θ = 0, replica 0) adjusted to Table 2 (see
//! [`crate::calibration`]). Outputs the calibrated multipliers used by every later stage, the
//! evaluation trace, the measured sensitivity matrix, and the histories of the chosen evaluation's
//! UCS and Brazilian tests.

use crate::calibration::{self, Measured, Outcome, Role, Sensitivity, Step, unmet, within};
use crate::contact::assignment::{MaterialTable, Multipliers};
use crate::error::Result;
use crate::packing::AssembledSpecimen;
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage, StageKind, json};
use crate::protocol::brazilian::{self, BrazilianSummary};
use crate::protocol::uniaxial::{self, UcsSummary};
use crate::protocol::{PlatenRun, Sample};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Calibrate;

/// The calibrate stage's result.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Calibrated {
    /// Multipliers every later stage uses.
    pub multipliers: Multipliers,
    /// The micro-parameters they give.
    pub table: MaterialTable,
    /// Evaluation chosen.
    pub chosen: u32,
    /// All targets inside their tolerance.
    pub converged: bool,
    /// Targets not reached, with how far off they are.
    pub unmet: Vec<String>,
    /// Per target: reached, or why not (from the sensitivities).
    pub explanation: Vec<String>,
    /// Measured sensitivity of every probed parameter.
    pub sensitivities: Vec<Sensitivity>,
    /// The chosen evaluation's UCS test.
    pub ucs: UcsSummary,
    /// The chosen evaluation's Brazilian test.
    pub brazilian: BrazilianSummary,
    /// Every evaluation.
    pub trace: Vec<Step>,
}

/// A test history as CSV (SI units).
pub fn history_csv(samples: &[Sample], area: f64) -> Vec<u8> {
    let mut s = String::from("step,time_s,axial_strain,lateral_strain,stress_pa,cracks\n");
    for x in samples {
        s.push_str(&format!(
            "{},{:e},{:e},{:e},{:e},{}\n",
            x.step,
            x.time,
            x.axial_strain,
            x.lateral_strain,
            x.force / area,
            x.cracks
        ));
    }
    s.into_bytes()
}

impl Stage for Calibrate {
    const NAME: &'static str = "calibrate";
    const VERSION: u32 = 3;

    fn run(ctx: &Context) -> Result<Outputs> {
        let study = ctx.study;
        let find = |kind: &str| {
            ctx.inputs_of(StageKind::Assemble)
                .find(|i| i.id.contains(kind))
                .ok_or_else(|| crate::Error::Upstream {
                    stage: Self::NAME,
                    file: kind.into(),
                    what: "missing".into(),
                })
        };
        let ucs_spec: AssembledSpecimen = ctx.read_json(find("assemble/ucs-")?, "specimen.json")?;
        let braz_spec: AssembledSpecimen =
            ctx.read_json(find("assemble/brazilian-")?, "specimen.json")?;
        let targets = &study.calibration;
        let (outcome, mut runs): (
            Outcome,
            Vec<(PlatenRun, UcsSummary, PlatenRun, BrazilianSummary)>,
        ) = calibration::calibrate(targets, Multipliers::default(), |m, role| {
            let what = match role {
                Role::Start => "start".to_string(),
                Role::Probe(p) => format!("probe {}", p.name()),
                Role::Step(level) => format!("level-{level} step"),
            };
            let table = MaterialTable::new(study, m);
            let bars = ["UCS", "Brazilian"].map(|test| {
                let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
                bar.set_prefix(format!("calibrate ({what}): {test}"));
                bar
            });
            // The two tests are independent and each is deterministic whatever the thread
            // count, so running them side by side changes no result.
            let (ucs, braz) = rayon::join(
                || {
                    uniaxial::run(
                        &ucs_spec,
                        &table,
                        &study.loading,
                        study.particles.density,
                        &bars[0],
                    )
                },
                || {
                    brazilian::run(
                        &braz_spec,
                        &table,
                        &study.loading,
                        study.particles.density,
                        &bars[1],
                    )
                },
            );
            bars.iter().for_each(|b| b.finish_and_clear());
            let ((ucs_run, ucs, _), (braz_run, braz)) = (ucs?, braz?);
            let measured = Measured {
                young_modulus: ucs.young_modulus,
                poisson_ratio: ucs.poisson_ratio,
                ucs: ucs.peak_stress,
                tensile_strength: braz.tensile_strength,
            };
            Ok((measured, (ucs_run, ucs, braz_run, braz)))
        })?;
        let c = outcome.chosen;
        let (ucs_run, ucs, braz_run, braz) = runs.swap_remove(c);
        let chosen = outcome.trace[c];
        let out = Calibrated {
            multipliers: chosen.multipliers,
            table: MaterialTable::new(study, &chosen.multipliers),
            chosen: chosen.iteration,
            converged: within(&chosen.measured, targets),
            unmet: unmet(&chosen.measured, targets),
            explanation: calibration::explain(&outcome, targets),
            sensitivities: outcome.sensitivities,
            ucs,
            brazilian: braz,
            trace: outcome.trace,
        };
        let width = uniaxial::spec_width(&ucs_spec);
        let mut trace_csv = String::from(
            "iteration,role,modulus,kratio,tensile,cohesion,slit,boundary_strength,young_modulus_pa,poisson_ratio,ucs_pa,tensile_strength_pa\n",
        );
        for s in &out.trace {
            let (p, v) = (s.multipliers, s.measured);
            let role = match s.role {
                Role::Start => "start".to_string(),
                Role::Probe(p) => format!("probe {:?}", p),
                Role::Step(level) => format!("step level {level}"),
            };
            trace_csv.push_str(&format!(
                "{},{},{},{},{},{},{},{},{:e},{},{:e},{:e}\n",
                s.iteration,
                role,
                p.modulus,
                p.kratio,
                p.tensile,
                p.cohesion,
                p.slit,
                p.boundary_strength,
                v.young_modulus,
                v.poisson_ratio,
                v.ucs,
                v.tensile_strength
            ));
        }
        let mut sens_csv = String::from(
            "parameter,probe,d_ln_young_modulus,d_poisson_ratio,d_ln_ucs,d_ln_tensile_strength,frozen\n",
        );
        for s in &out.sensitivities {
            sens_csv.push_str(&format!(
                "{:?},{},{},{},{},{},{}\n",
                s.parameter, s.probe, s.effect[0], s.effect[1], s.effect[2], s.effect[3], s.frozen
            ));
        }
        Ok(Outputs::from([
            ("calibrated.json".to_string(), json(&out)),
            ("trace.csv".to_string(), trace_csv.into_bytes()),
            ("sensitivity.csv".to_string(), sens_csv.into_bytes()),
            (
                "ucs_history.csv".to_string(),
                history_csv(&ucs_run.samples, width),
            ),
            (
                "brazilian_history.csv".to_string(),
                history_csv(&braz_run.samples, uniaxial::spec_width(&braz_spec)),
            ),
        ]))
    }
}
