//! Laboratory protocols (issue 5): UCS stress from the platens against an independent sum of
//! contact forces across a cut, the stop rule, the Brazilian formula's units, and the quick study's
//! calibration.

use gbm2d::config::Study;
use gbm2d::contact::assignment::{MaterialTable, Materials, Multipliers};
use gbm2d::geometry::mtm::{Mtm, transform_cells};
use gbm2d::geometry::{seeds, voronoi};
use gbm2d::packing::AssembledSpecimen;
use gbm2d::packing::assemble::{Outline, assemble};
use gbm2d::protocol::platens::{PlatenRun, StopReason};
use gbm2d::protocol::uniaxial::UcsSummary;

fn specimen(w: f64, h: f64, rmin: f64) -> (Study, AssembledSpecimen) {
    let mut s = Study::quick();
    s.particles.radius_min = rmin;
    let mut rng = gbm2d::rng::stream(3, "pack", "lab", 0);
    let packing = gbm2d::packing::pack::pack(w, h, &(&s.particles).into(), &mut rng).unwrap();
    let (hx, hy) = (0.5 * w + 4e-3, 0.5 * h + 4e-3);
    let shares = s.area_fractions();
    let sd = seeds::generate(&s.seed_diameters(), &shares, hx, hy, &mut rng).unwrap();
    let cells = voronoi::cells(&sd.iter().map(|x| x.centre).collect::<Vec<_>>(), hx, hy).unwrap();
    let grains = transform_cells(
        &cells,
        &sd.iter().map(|x| x.mineral).collect::<Vec<_>>(),
        &Mtm::new(1.0, 0.0),
    );
    let mut rng = gbm2d::rng::stream(3, "assemble", "lab", 0);
    let spec = assemble(
        &grains,
        &packing,
        Outline::Rectangle(w, h),
        s.particles.installation_gap_ratio,
        &mut rng,
    )
    .unwrap();
    (s, spec)
}

/// A UCS test (platens, lateral gauge) of `spec`; the run, its summary and the final state.
fn ucs(
    spec: &AssembledSpecimen,
    table: &MaterialTable,
    loading: &gbm2d::config::Loading,
) -> (PlatenRun, UcsSummary, gbm2d::solver::Solver) {
    let rig = gbm2d::protocol::Rig {
        table,
        loading,
        density: 2650.0,
        progress: &indicatif::ProgressBar::hidden(),
        approach: None,
    };
    gbm2d::protocol::uniaxial::run(spec, &rig, 0).unwrap()
}

#[test]
fn platen_stress_equals_the_stress_summed_across_a_horizontal_cut() {
    let (study, spec) = specimen(20e-3, 40e-3, 0.5e-3);
    let table = MaterialTable::new(
        &Materials::of(&study),
        &Multipliers {
            tensile: 5.0,
            ..Multipliers::default()
        },
    );
    let mut loading = study.loading;
    loading.platen_velocity = 0.02;
    // Load slowly to a moderate strain, then hold the platens and let the assembly settle.
    loading.max_axial_strain = 5e-4;
    let (run, _, mut s) = ucs(&spec, &table, &loading);
    assert_eq!(run.stop, StopReason::StrainLimit);
    for w in &mut s.walls {
        w.velocity = [0.0, 0.0];
    }
    s.run(20_000).unwrap();
    let platen = 0.5 * (s.walls[1].force[1] - s.walls[0].force[1]) / 20e-3;
    // Independent measure: the y-force transmitted by contacts whose balls lie on opposite sides
    // of y = 0 (force on the upper ball, compression +).
    let mut cut = 0.0;
    for (k, c) in s.contacts.iter().enumerate() {
        let (yi, yj) = (s.balls.y[c.i as usize], s.balls.y[c.j as usize]);
        if (yi < 0.0) != (yj < 0.0) {
            let f = s.contact_force(k);
            let on_upper_y = if yj > yi { f[1] } else { -f[1] };
            cut -= on_upper_y;
        }
    }
    let cut = -cut / 20e-3;
    assert!(platen > 1e6, "platen stress {platen}");
    assert!(
        (cut / platen - 1.0).abs() < 0.03,
        "platen {platen:.4e} Pa vs cut {cut:.4e} Pa"
    );
}

#[test]
fn the_test_stops_at_the_first_damaged_sample_below_70_percent_of_the_peak() {
    let (study, spec) = specimen(20e-3, 40e-3, 0.8e-3);
    let table = MaterialTable::new(&Materials::of(&study), &Multipliers::default());
    let (run, _, _) = ucs(&spec, &table, &study.loading);
    assert_eq!(run.stop, StopReason::PostPeak);
    let peak = run.samples[run.peak].force;
    let n = run.samples.len();
    assert!(run.samples[n - 1].force < 0.7 * peak);
    assert!(run.samples[n - 1].cracks > run.samples[run.peak].cracks);
    // Every earlier sample after the ramp with cracks formed since its running peak stays at or
    // above 70 % of that peak.
    let mut running = run.samples[0];
    for x in &run.samples[..n - 1] {
        if x.force > running.force {
            running = *x;
        }
        assert!(
            x.step <= study.loading.ramp_steps
                || x.force >= 0.7 * running.force
                || x.cracks == running.cracks,
            "{x:?} below 70 % of {running:?}"
        );
    }
    assert!(run.peak < n - 1);
}

#[test]
fn the_quick_study_calibration_meets_modulus_and_tensile_strength_and_names_what_it_misses() {
    use gbm2d::calibration::Calibrated;
    use gbm2d::calibration::{deviations, inside_tolerance};
    use gbm2d::pipeline::Runner;
    // The calibrate instance of the embedded quick study and everything it depends on (~2 min).
    let study = Study::quick();
    let crate::common::Scratch { opts, .. } = &crate::common::scratch();
    let dir = Runner::new(&study, opts)
        .run_with_upstream("calibrate")
        .unwrap();
    let c: Calibrated = serde_json::from_slice(
        &std::fs::read(dir.join(gbm2d::pipeline::artifact::CALIBRATED.file)).unwrap(),
    )
    .unwrap();
    let t = &study.calibration;
    let chosen = &c.trace[c.chosen as usize].measured;
    let d = deviations(chosen, t);
    // E follows E* exactly and σt the tensile strength closely, so both must land inside Table 2.
    assert!(
        inside_tolerance(d[0]),
        "E {:.3e} Pa ({:?})",
        chosen.young_modulus,
        c.trace
    );
    assert!(
        inside_tolerance(d[3]),
        "σt {:.3e} Pa ({:?})",
        chosen.tensile_strength,
        c.trace
    );
    // Every target outside its tolerance is named, and only those.
    let outside = d.iter().filter(|&&x| !inside_tolerance(x)).count();
    assert_eq!(c.unmet.len(), outside, "{:?}", c.unmet);
    assert_eq!(c.converged, outside == 0);
    // Each target is explained: "reached" exactly when it is inside its tolerance.
    assert_eq!(c.explanation.len(), 4);
    for (line, dev) in c.explanation.iter().zip(d) {
        assert_eq!(line.contains(": reached"), inside_tolerance(dev), "{line}");
    }
    // The budget is never exceeded, and every level-1 parameter was probed.
    assert!(c.trace.len() <= t.max_iterations as usize);
    assert!(c.sensitivities.len() >= 5, "{:?}", c.sensitivities);
}
