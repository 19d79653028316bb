//! Grain geometry and packing properties (issue 3), on the tiny study.

use gbm2d::config::Study;
use gbm2d::geometry::mtm::{Mtm, transform_cells};
use gbm2d::geometry::polygon::area;
use gbm2d::geometry::stats::{axial_difference_deg, summarize};
use gbm2d::geometry::{seeds, voronoi};

fn tiny() -> Study {
    Study::parse(super::common::TINY, "tiny.toml").unwrap()
}

#[test]
fn cells_tile_the_domain_and_the_mtm_recovers_r_and_theta() {
    let s = tiny();
    let (hx, hy) = (40e-3, 30e-3);
    let shares = s.area_fractions();
    let mut rng = gbm2d::rng::stream(1, "tessellate", "", 0);
    let sd = seeds::generate(&s.seed_diameters(), &shares, hx, hy, &mut rng).unwrap();
    // Relaxed seeds do not overlap (to 1e-4 of the smallest radius).
    for (i, a) in sd.iter().enumerate() {
        for b in &sd[i + 1..] {
            let d =
                ((a.centre[0] - b.centre[0]).powi(2) + (a.centre[1] - b.centre[1]).powi(2)).sqrt();
            assert!(d > a.radius + b.radius - 1e-4 * 1e-3, "overlapping seeds");
        }
    }
    let cells = voronoi::cells(&sd.iter().map(|x| x.centre).collect::<Vec<_>>(), hx, hy).unwrap();
    let total: f64 = cells.iter().map(|c| area(&c.vertices)).sum();
    assert!((total / (4.0 * hx * hy) - 1.0).abs() < 1e-9);
    let minerals: Vec<u8> = sd.iter().map(|x| x.mineral).collect();
    for (r, theta) in [(1.25, 0.0), (2.0, 30.0), (1.5, 60.0), (2.0, 90.0)] {
        let map = Mtm::new(r, f64::to_radians(theta));
        let g = transform_cells(&cells, &minerals, &map);
        for (c, gr) in cells.iter().zip(&g) {
            assert!((area(&gr.polygon) / area(&c.vertices) - 1.0).abs() < 1e-12);
        }
        let sum = summarize(g.iter().map(|x| x.polygon.as_slice()));
        // Statistical isotropy of ~700 cells: the mean shape tensor's own anisotropy is a few %.
        assert!((sum.aspect_ratio / r - 1.0).abs() < 0.10, "R {r}: {sum:?}");
        assert!(
            axial_difference_deg(sum.orientation_deg, theta).abs() < 3.0,
            "θ {theta}: {sum:?}"
        );
    }
}

#[test]
fn packing_reaches_porosity_and_equilibrium_and_is_deterministic() {
    let s = tiny();
    let pack = |replica| {
        let mut rng = gbm2d::rng::stream(s.seed, "pack", "ucs", replica);
        gbm2d::packing::pack::pack(20e-3, 40e-3, &(&s.particles).into(), &mut rng).unwrap()
    };
    let a = pack(0);
    assert!(
        (a.stats.porosity - s.particles.porosity).abs() < 0.01,
        "{:?}",
        a.stats
    );
    assert!(a.stats.unbalanced_ratio <= 1e-3, "{:?}", a.stats);
    // Porosity 0.14 is denser than 2D random close packing (≈ 0.16), so balls must overlap; the
    // worst pair stays below a fifth of the smaller radius (bonds are installed stress-free).
    assert!(a.stats.max_overlap_ratio < 0.2, "{:?}", a.stats);
    let b = pack(0);
    assert_eq!(
        serde_json::to_vec(&a).unwrap(),
        serde_json::to_vec(&b).unwrap()
    );
    let c = pack(1);
    assert_ne!(a.centres, c.centres);
}

#[test]
fn mineral_fractions_inside_every_specimen_of_the_quick_study_are_within_3_percent() {
    use gbm2d::geometry::mtm::TransformStats;
    use gbm2d::pipeline::Runner;
    let study = Study::quick();
    let crate::common::Scratch { opts, .. } = &crate::common::scratch();
    let runner = Runner::new(&study, opts);
    let plan = runner.plan();
    let ids = |stage: &str| -> Vec<String> {
        plan.instances
            .iter()
            .filter(|i| i.stage.name() == stage)
            .map(|i| i.id.clone())
            .collect()
    };
    for id in ids("tessellate").iter().chain(&ids("transform")) {
        runner.run_instance(id).unwrap();
    }
    let dirs = runner.resolve().unwrap().dirs;
    let targets: Vec<f64> = study.minerals.iter().map(|m| m.area_fraction).collect();
    let mut cases = 0;
    for (inst, dir) in plan.instances.iter().zip(&dirs) {
        if inst.stage.name() != "transform" {
            continue;
        }
        let st: TransformStats = serde_json::from_slice(
            &std::fs::read(dir.as_ref().unwrap().join("stats.json")).unwrap(),
        )
        .unwrap();
        for (outline, f) in [
            ("UCS", &st.ucs_fractions),
            ("Brazilian", &st.brazilian_fractions),
        ] {
            for (k, (&x, &t)) in f.iter().zip(&targets).enumerate() {
                assert!(
                    (x / t - 1.0).abs() <= 0.03,
                    "{}: {outline} mineral {k}: {x} vs {t} ({st:?})",
                    inst.id
                );
            }
        }
        // Phase-fraction matching relabels a few grains, not a large share of the specimen's.
        assert!(st.relabelled_grains * 10 < st.ucs_grains, "{st:?}");
        cases += 1;
    }
    // The sweep plus the isotropic calibration case of every replica, and the isotropic case of
    // each further replica the rate check's pairs need.
    let sw = &study.sweep;
    let replicas = study.replicas as usize;
    assert_eq!(
        cases,
        (sw.aspect_ratios.len() * sw.orientations.len() + 1) * replicas
            + gbm2d::protocol::rate::MAX_PAIRS.saturating_sub(replicas)
    );
}
