//! calibrate: the isotropic model (R = 1, θ = 0, replica 0) adjusted to Table 2 (see
//! [`crate::calibration`]). Outputs the calibrated multipliers used by every later stage, the
//! evaluation trace, the measured sensitivity matrix, and the histories of the chosen evaluation's
//! UCS and Brazilian tests.

use crate::calibration::{self, Calibrated, Measured, Outcome, Role, unmet, within};
use crate::config::{Calibration, Loading, Study};
use crate::contact::assignment::{MaterialTable, Materials, Multipliers};
use crate::error::Result;
use crate::packing::AssembledSpecimen;
use crate::pipeline::artifact::{CALIBRATED, files};
use crate::pipeline::cache::Outputs;
use crate::pipeline::stage::{Context, Stage};
use crate::pipeline::{Instance, SpecimenKind};
use crate::protocol::brazilian::{self, BrazilianSummary};
use crate::protocol::uniaxial::{self, UcsSummary};
use crate::protocol::{History, PlatenRun, Rig};
use crate::solver::meter;
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Calibrate;

/// What one evaluation keeps besides its measurements: both tests' runs and summaries.
type Evaluation = (PlatenRun, UcsSummary, PlatenRun, BrazilianSummary);

/// What the stage reads of the study.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Table 2 targets and tolerances, iteration budget.
    pub targets: Calibration,
    /// Loading protocol.
    pub loading: Loading,
    /// Ball density [kg/m³].
    pub density_kg_m3: f64,
    /// Table 3 and the grain-boundary and default-contact rules.
    pub materials: Materials,
}

impl Stage for Calibrate {
    const NAME: &'static str = "calibrate";
    const VERSION: u32 = 5;

    type Params = Params;

    fn params(study: &Study, _: &Instance) -> Params {
        Params {
            targets: study.calibration,
            loading: study.loading,
            density_kg_m3: study.particles.density,
            materials: Materials::of(study),
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let ucs_spec = ctx.calibration_specimen(SpecimenKind::Ucs)?;
        let braz_spec = ctx.calibration_specimen(SpecimenKind::Brazilian)?;
        let targets = &p.targets;
        let (outcome, mut runs): (Outcome, Vec<Evaluation>) =
            calibration::calibrate(targets, Multipliers::default(), |m, role| {
                evaluate(p, ctx, [&ucs_spec, &braz_spec], m, role)
            })?;
        let c = outcome.chosen;
        let (ucs_run, ucs, braz_run, braz) = runs.swap_remove(c);
        let chosen = outcome.trace[c];
        let out = Calibrated {
            multipliers: chosen.multipliers,
            table: MaterialTable::new(&p.materials, &chosen.multipliers),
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
        let trace_csv = trace_table(&out.trace);
        let sens_csv = sensitivity_table(&out.sensitivities);
        let (ucs_csv, ucs_pq) = History::of(&ucs_run.samples, &ucs_run.cracks, width, None)
            .tables("calibration ucs history")?;
        let (braz_csv, braz_pq) = History::of(
            &braz_run.samples,
            &braz_run.cracks,
            uniaxial::spec_width(&braz_spec),
            None,
        )
        .tables("calibration brazilian history")?;
        Ok(Outputs::from([
            CALIBRATED.output(&out)?,
            (files::TRACE_CSV.to_string(), trace_csv.into_bytes()),
            (files::SENSITIVITY_CSV.to_string(), sens_csv.into_bytes()),
            (files::CALIBRATION_UCS_HISTORY_CSV.to_string(), ucs_csv),
            (files::CALIBRATION_UCS_HISTORY_PARQUET.to_string(), ucs_pq),
            (
                files::CALIBRATION_BRAZILIAN_HISTORY_CSV.to_string(),
                braz_csv,
            ),
            (
                files::CALIBRATION_BRAZILIAN_HISTORY_PARQUET.to_string(),
                braz_pq,
            ),
        ]))
    }
}

/// One calibration evaluation: the UCS and Brazilian tests of the specimens `[ucs, brazilian]`
/// with the multipliers `m`, side by side.
fn evaluate(
    p: &Params,
    ctx: &Context,
    [ucs_spec, braz_spec]: [&AssembledSpecimen; 2],
    m: &Multipliers,
    role: Role,
) -> Result<(Measured, Evaluation)> {
    let what = match role {
        Role::Start => "start".to_string(),
        Role::Probe(p) => format!("probe {}", p.name()),
        Role::Step(level) => format!("level-{level} step"),
    };
    let table = MaterialTable::new(&p.materials, m);
    let bars = ["UCS", "Brazilian"].map(|test| {
        let bar = ctx.progress.add(indicatif::ProgressBar::new_spinner());
        bar.set_prefix(format!("calibrate ({what}): {test}"));
        bar
    });
    // The two tests are independent and each is deterministic whatever the thread
    // count, so running them side by side changes no result.
    let account = meter::current();
    let rig = |progress| Rig {
        table: &table,
        loading: &p.loading,
        density: p.density_kg_m3,
        progress,
        approach: None,
    };
    let (ucs, braz) = rayon::join(
        || meter::charged(account, || uniaxial::run(ucs_spec, &rig(&bars[0]), 0)),
        || meter::charged(account, || brazilian::run(braz_spec, &rig(&bars[1]))),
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
}

/// The evaluation trace as CSV: one row per evaluation, its multipliers and what it measured (SI).
fn trace_table(trace: &[calibration::Step]) -> String {
    let mut trace_csv = String::from(
        "iteration,role,modulus,kratio,tensile,cohesion,slit,boundary_strength,young_modulus_pa,poisson_ratio,ucs_pa,tensile_strength_pa\n",
    );
    for s in trace {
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
    trace_csv
}

/// The measured sensitivity matrix as CSV: one row per probed parameter.
fn sensitivity_table(sensitivities: &[calibration::Sensitivity]) -> String {
    let mut sens_csv = String::from(
        "parameter,probe,d_ln_young_modulus,d_poisson_ratio,d_ln_ucs,d_ln_tensile_strength,frozen\n",
    );
    for s in sensitivities {
        sens_csv.push_str(&format!(
            "{:?},{},{},{},{},{},{}\n",
            s.parameter, s.probe, s.effect[0], s.effect[1], s.effect[2], s.effect[3], s.frozen
        ));
    }
    sens_csv
}
