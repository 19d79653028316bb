//! Figures and tables of the calibration: its trace (Fig 8) and measured sensitivities (Fig 8b),
//! the macro properties (Table 2), the micro-parameters used (Table 3) and the rate check.

use super::{Files, Inputs};
use crate::calibration::Parameter;
use crate::config::boundary_pairs;
use crate::error::Result;
use crate::plot::curves::{Chart, Series, figure, palette};
use crate::plot::table::Table;
use crate::units::{to_gpa, to_mpa};

/// File stem of Table 3 (`.svg`, `.csv`, `.parquet`; the report prints the CSV as a table).
pub const TABLE3: &str = "table3_micro_parameters";

/// File stem of the rate-check table (as [`TABLE3`]).
pub const RATE_TABLE: &str = "table_rate_check";

fn fmt(v: f64, digits: usize) -> String {
    format!("{v:.digits$}")
}

/// Fig 8: the calibration trace against the Table 2 bands.
pub fn fig08_calibration(inp: &Inputs, out: &mut Files) -> Result<()> {
    let cal = &inp.calibrated;
    let mut charts = trace_charts(cal, &inp.params.calibration);
    mark_chosen(&mut charts, cal);
    out.insert(
        "fig08_calibration.svg".into(),
        figure(
            "Fig 8: automatic calibration of the isotropic model (R = 1)",
            &charts,
            3,
            420,
            // Tall enough that the level-1 legend (six rows) can sit above its traces.
            380,
        )?
        .into_bytes(),
    );
    Ok(())
}

/// Fig 8's panels: each Table 2 property's trace against its band, and the multipliers'.
fn trace_charts(
    cal: &crate::calibration::Calibrated,
    t: &crate::config::Calibration,
) -> Vec<Chart> {
    // Fig 8: calibration trace.
    let it = |f: &dyn Fn(&crate::calibration::Step) -> f64| -> Vec<(f64, f64)> {
        cal.trace
            .iter()
            .map(|s| (s.iteration as f64, f(s)))
            .collect()
    };
    let one = |label: &str, pts: Vec<(f64, f64)>, k: usize| Series::marked(label, pts, palette(k));
    let band = |v: f64, tol: f64, scale: f64| {
        Some((
            (v - tol) * scale,
            (v + tol) * scale,
            "Table 2 ± tolerance".to_string(),
        ))
    };
    vec![
        Chart {
            title: "Young's modulus".into(),
            x_label: "iteration".into(),
            y_label: "E (GPa)".into(),
            series: vec![one("model", it(&|s| to_gpa(s.measured.young_modulus)), 0)],
            band: band(t.young_modulus, t.young_modulus_tolerance, 1e-9),
            ..Chart::default()
        },
        Chart {
            title: "Poisson's ratio".into(),
            x_label: "iteration".into(),
            y_label: "ν (-)".into(),
            series: vec![one("model", it(&|s| s.measured.poisson_ratio), 1)],
            band: band(t.poisson_ratio, t.poisson_ratio_tolerance, 1.0),
            ..Chart::default()
        },
        Chart {
            title: "UCS".into(),
            x_label: "iteration".into(),
            y_label: "UCS (MPa)".into(),
            series: vec![one("model", it(&|s| to_mpa(s.measured.ucs)), 2)],
            band: band(t.ucs, t.ucs_tolerance, 1e-6),
            ..Chart::default()
        },
        Chart {
            title: "Brazilian tensile strength".into(),
            x_label: "iteration".into(),
            y_label: "σt (MPa)".into(),
            series: vec![one(
                "model",
                it(&|s| to_mpa(s.measured.tensile_strength)),
                3,
            )],
            band: band(t.tensile_strength, t.tensile_strength_tolerance, 1e-6),
            ..Chart::default()
        },
        // The multipliers, by calibration level, in the grid's last two slots: one panel of all
        // six had a legend taller than half its plot, which then covered the traces.
        multiplier_chart(cal, "level 1: grain micro-parameters", 1),
        multiplier_chart(cal, "level 2: grain-boundary strength", 2),
    ]
}

/// The trace of the multipliers of one calibration level (Table 3's values × them, or the slit
/// fraction's shift), each in its colour of [`Parameter::ALL`].
fn multiplier_chart(cal: &crate::calibration::Calibrated, title: &str, level: u8) -> Chart {
    Chart {
        title: title.into(),
        x_label: "iteration".into(),
        y_label: "multiplier of Table 3, or slit fraction (-)".into(),
        series: Parameter::ALL
            .iter()
            .enumerate()
            .filter(|(_, p)| p.level() == level)
            .map(|(k, p)| {
                let pts = cal
                    .trace
                    .iter()
                    .map(|s| (s.iteration as f64, p.value(&s.multipliers)))
                    .collect();
                Series::marked(p.name(), pts, palette(k))
            })
            .collect(),
        ..Chart::default()
    }
}

/// Mark the evaluation every later stage uses (Table 2's row) in each panel, across the range of
/// its data and band: the best point of a trace is not always its last one.
fn mark_chosen(charts: &mut [Chart], cal: &crate::calibration::Calibrated) {
    if let Some(chosen) = cal.trace.get(cal.chosen as usize).map(|s| s.iteration) {
        for c in charts.iter_mut() {
            let (lo, hi) = c
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|p| p.1))
                .chain(c.band.iter().flat_map(|b| [b.0, b.1]))
                .filter(|y| y.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), y| {
                    (lo.min(y), hi.max(y))
                });
            if lo < hi {
                c.series.push(Series::dashed(
                    format!("used: iteration {chosen}"),
                    vec![(f64::from(chosen), lo), (f64::from(chosen), hi)],
                    palette(6),
                ));
            }
        }
    }
}

/// Fig 8b: the measured sensitivity matrix (SVG and CSV).
pub fn fig08b_sensitivity(inp: &Inputs, out: &mut Files) -> Result<()> {
    let cal = &inp.calibrated;
    // Fig 8b: the measured sensitivity matrix.
    let sensitivity = Table {
        title: "Fig 8b: measured sensitivity, one probe per parameter".into(),
        header: Table::header(&[
            "parameter",
            "level",
            "probe",
            "ΔE (%)",
            "Δν (-)",
            "ΔUCS (%)",
            "Δσt (%)",
            "Δ(UCS/σt) (%)",
            "frozen",
        ]),
        rows: cal
            .sensitivities
            .iter()
            .map(|x| {
                let pct = |v: f64| format!("{:+.1}", 100.0 * v.exp_m1());
                vec![
                    x.parameter.name().to_string(),
                    x.parameter.level().to_string(),
                    if x.parameter == Parameter::Slit {
                        format!("{:+.2}", x.probe)
                    } else {
                        format!("×{:.2}", x.probe.exp())
                    },
                    pct(x.effect[0]),
                    format!("{:+.3}", x.effect[1]),
                    pct(x.effect[2]),
                    pct(x.effect[3]),
                    pct(x.effect[2] - x.effect[3]),
                    if x.frozen { "yes" } else { "no" }.to_string(),
                ]
            })
            .collect(),
    };
    sensitivity.insert_into(out, "fig08b_sensitivity")?;
    Ok(())
}

/// Table 2: experiment vs calibrated model, with a verdict per property.
pub fn table2_macro_properties(inp: &Inputs, out: &mut Files) -> Result<()> {
    let cal = &inp.calibrated;
    let rows = crate::calibration::table2::rows(&cal.measured(), &inp.params.calibration);
    let table2 = Table {
        title: format!(
            "Table 2: macro properties, experiment vs calibrated model (iteration {})",
            cal.chosen
        ),
        // The experiment's value and its ± in columns of their own: a reader of the CSV gets
        // numbers, not "69.0 ± 5.8".
        header: Table::header(&[
            "property",
            "experiment (paper)",
            "± (paper)",
            "PFC model (paper)",
            "gbm2d",
            "verdict",
        ]),
        rows: rows
            .iter()
            .map(|r| {
                vec![
                    r.property.to_string(),
                    fmt(r.target, r.target_digits.0),
                    fmt(r.tolerance, r.target_digits.1),
                    r.paper.to_string(),
                    fmt(r.ours, r.our_digits),
                    r.verdict().to_string(),
                ]
            })
            .collect(),
    };
    table2.insert_into(out, "table2_macro_properties")?;
    Ok(())
}

/// Table 3: the micro-parameters actually used.
pub fn table3_micro_parameters(inp: &Inputs, out: &mut Files) -> Result<()> {
    let study = &inp.params;
    let cal = &inp.calibrated;
    // Table 3: micro-parameters actually used.
    let tab = &cal.table;
    let mut rows = Vec::new();
    for (k, mi) in study.minerals.iter().enumerate() {
        let v = &tab.minerals[k];
        rows.push(vec![
            format!("{} (FJM)", mi.name),
            fmt(to_gpa(v.emod), 1),
            fmt(v.kratio, 2),
            fmt(v.friction, 2),
            tab.elements[k].to_string(),
            fmt(to_mpa(v.cohesion), 1),
            fmt(v.friction_angle.to_degrees(), 1),
            fmt(to_mpa(v.tensile), 2),
            {
                let i = &tab.installation[k];
                format!(
                    "{:.2} / {:.2} / {:.2}",
                    1.0 - i.slit_fraction - i.gapped_fraction,
                    i.gapped_fraction,
                    i.slit_fraction
                )
            },
            fmt(tab.installation[k].radius_multiplier, 2),
        ]);
    }
    for (g, (a, bb)) in boundary_pairs(study.minerals.len()).into_iter().enumerate() {
        let v = &tab.boundaries[g];
        rows.push(vec![
            format!(
                "{}–{} (SJM)",
                study.minerals[a].short, study.minerals[bb].short
            ),
            fmt(to_gpa(v.emod), 1),
            fmt(v.kratio, 2),
            fmt(v.friction, 2),
            "–".into(),
            fmt(to_mpa(v.cohesion), 1),
            fmt(v.friction_angle.to_degrees(), 1),
            fmt(to_mpa(v.tensile), 2),
            "–".into(),
            "1".into(),
        ]);
    }
    let m = cal.multipliers;
    let table3 = Table {
        title: format!(
            "Table 3: micro-parameters used (Table 3 × modulus {:.3}, kratio {:.3}, tensile {:.3}, cohesion {:.3}; slit {:+.3}; boundary strength factors × {:.3})",
            m.modulus, m.kratio, m.tensile, m.cohesion, m.slit, m.boundary_strength
        ),
        header: Table::header(&[
            "group",
            "E* (GPa)",
            "kn/ks (-)",
            "μ (-)",
            "N",
            "c (MPa)",
            "φ (°)",
            "tensile strength (MPa)",
            "bonded / gapped / slit",
            "λ (-)",
        ]),
        rows,
    };
    table3.insert_into(out, TABLE3)?;
    Ok(())
}

/// The loading-rate check: each pair's peaks, moduli and change (a single pair decides nothing).
pub fn table_rate_check(inp: &Inputs, out: &mut Files) -> Result<()> {
    let rc = &inp.rate_check;
    let rate = Table {
        title: format!(
            "Loading-rate check, paired rule (calibrated R = 1 specimens at {} and {} m/s): {}",
            rc.velocity,
            0.5 * rc.velocity,
            rc
        ),
        header: Table::header(&[
            "replica",
            "UCS at v (MPa)",
            "UCS at v/2 (MPa)",
            "change (%)",
            "E at v (GPa)",
            "E at v/2 (GPa)",
            "ν at v (-)",
            "ν at v/2 (-)",
            "steps at v",
            "steps at v/2",
        ]),
        rows: rc
            .pairs
            .iter()
            .map(|p| {
                let (v, h) = (&p.at_velocity, &p.at_half);
                vec![
                    p.replica.to_string(),
                    fmt(to_mpa(v.peak_stress), 1),
                    fmt(to_mpa(h.peak_stress), 1),
                    format!("{:+.1}", 100.0 * p.relative_change()),
                    fmt(to_gpa(v.young_modulus), 2),
                    fmt(to_gpa(h.young_modulus), 2),
                    fmt(v.poisson_ratio, 3),
                    fmt(h.poisson_ratio, 3),
                    v.steps.to_string(),
                    h.steps.to_string(),
                ]
            })
            .collect(),
    };
    rate.insert_into(out, RATE_TABLE)?;
    Ok(())
}

/// The paired rate check as a figure: each specimen's change and their mean ± standard error
/// against the ±2 % limit.
pub fn fig_rate_check(inp: &Inputs, out: &mut Files) -> Result<()> {
    let rc = &inp.rate_check;
    // Markers without joining lines: a non-finite point between two ends a line's run.
    let singles: Vec<(f64, f64)> = rc
        .pairs
        .iter()
        .flat_map(|p| {
            [
                (f64::from(p.replica), 100.0 * p.relative_change()),
                (f64::NAN, f64::NAN),
            ]
        })
        .collect();
    let n = rc.pairs.len() as f64;
    let mut mean = Series::marked(
        "mean ± standard error (decides)",
        vec![(n, 100.0 * rc.mean_change)],
        palette(1),
    );
    mean.errors = Some(vec![100.0 * rc.standard_error]);
    let chart = Chart {
        title: rc.to_string(),
        x_label: format!("replica (mean at {n})"),
        y_label: "(UCS at v − UCS at v/2) / UCS at v/2 (%)".into(),
        series: vec![
            Series::marked("one specimen (decides nothing)", singles, palette(0)),
            mean,
        ],
        band: Some((-2.0, 2.0, "quasi-static: |mean| < 2 %".into())),
        x_ticks: Some((0..=rc.pairs.len()).map(|k| k as f64).collect()),
        ..Chart::default()
    };
    out.insert(
        "fig_rate_check.svg".into(),
        figure(
            &format!(
                "Loading-rate check: the same specimen at {} and {} m/s",
                rc.velocity,
                0.5 * rc.velocity
            ),
            &[chart],
            1,
            1000,
            420,
        )?
        .into_bytes(),
    );
    Ok(())
}
