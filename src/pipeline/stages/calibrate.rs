//! calibrate: the isotropic model (R = 1, θ = 0, replica 0) adjusted to Table 2 (see
//! [`crate::calibration`]). Outputs the calibrated multipliers used by every later stage, the
//! iteration trace, and the histories of the chosen iteration's UCS and Brazilian tests.

use crate::calibration::{Measured, Step, choose, next, unmet, within};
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
    /// Iteration chosen.
    pub chosen: u32,
    /// All targets inside their tolerance.
    pub converged: bool,
    /// Targets not reached, with how far off they are.
    pub unmet: Vec<String>,
    /// The chosen iteration's UCS test.
    pub ucs: UcsSummary,
    /// The chosen iteration's Brazilian test.
    pub brazilian: BrazilianSummary,
    /// Every iteration.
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
    const VERSION: u32 = 2;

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
        let mut trace = Vec::new();
        let mut runs: Vec<(PlatenRun, UcsSummary, PlatenRun, BrazilianSummary)> = Vec::new();
        let mut m = Multipliers::default();
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        for k in 0..targets.max_iterations {
            let table = MaterialTable::new(study, &m);
            bar.set_prefix(format!("calibrate {k}: UCS"));
            let (ucs_run, ucs, _) = uniaxial::run(
                &ucs_spec,
                &table,
                &study.loading,
                study.particles.density,
                &bar,
            )?;
            bar.set_prefix(format!("calibrate {k}: Brazilian"));
            let (braz_run, braz) = brazilian::run(
                &braz_spec,
                &table,
                &study.loading,
                study.particles.density,
                &bar,
            )?;
            let measured = Measured {
                young_modulus: ucs.young_modulus,
                poisson_ratio: ucs.poisson_ratio,
                ucs: ucs.peak_stress,
                tensile_strength: braz.tensile_strength,
            };
            trace.push(Step {
                iteration: k,
                multipliers: m,
                measured,
            });
            runs.push((ucs_run, ucs, braz_run, braz));
            if within(&measured, targets) {
                break;
            }
            m = next(&trace, targets);
        }
        bar.finish_and_clear();
        let c = choose(&trace, targets);
        let (ucs_run, ucs, braz_run, braz) = runs.swap_remove(c);
        let chosen = trace[c];
        let out = Calibrated {
            multipliers: chosen.multipliers,
            table: MaterialTable::new(study, &chosen.multipliers),
            chosen: chosen.iteration,
            converged: within(&chosen.measured, targets),
            unmet: unmet(&chosen.measured, targets),
            ucs,
            brazilian: braz,
            trace,
        };
        let width = uniaxial::spec_width(&ucs_spec);
        let mut trace_csv = String::from(
            "iteration,modulus,kratio,tensile,cohesion,young_modulus_pa,poisson_ratio,ucs_pa,tensile_strength_pa\n",
        );
        for s in &out.trace {
            let (p, v) = (s.multipliers, s.measured);
            trace_csv.push_str(&format!(
                "{},{},{},{},{},{:e},{},{:e},{:e}\n",
                s.iteration,
                p.modulus,
                p.kratio,
                p.tensile,
                p.cohesion,
                v.young_modulus,
                v.poisson_ratio,
                v.ucs,
                v.tensile_strength
            ));
        }
        Ok(Outputs::from([
            ("calibrated.json".to_string(), json(&out)),
            ("trace.csv".to_string(), trace_csv.into_bytes()),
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
