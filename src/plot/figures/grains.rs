//! Figures of the specimen genesis: Voronoi grains (Fig 4), the MTM (Fig 5), packing and grain
//! assignment (Fig 6), minerals and contact types (Fig 7), every case's grain map (Fig 10) and the
//! geometry table.

use super::{Files, Inputs, MineralPolygons, polys};
use crate::error::Result;
use crate::geometry::Point;
use crate::packing::{AssembledSpecimen, BondKind};
use crate::plot::maps::{Legend, Panel, figure};

fn mineral_legend(names: &[String]) -> Legend<'_> {
    Legend {
        minerals: names,
        contacts: false,
        shading: None,
    }
}

/// Balls coloured by mineral.
fn coloured(s: &AssembledSpecimen) -> Vec<(Point, f64, Option<u8>)> {
    s.centres
        .iter()
        .zip(&s.radii)
        .zip(&s.mineral)
        .map(|((c, r), m)| (*c, *r, Some(*m)))
        .collect()
}

/// Fig 4: seeds → Delaunay → Voronoi, in the UCS window.
pub fn fig04_voronoi_generation(inp: &Inputs, out: &mut Files) -> Result<()> {
    let window = inp.window();
    let tess = &inp.tessellation;
    let inside =
        |p: Point| p[0] >= window.0 && p[0] <= window.1 && p[1] >= window.2 && p[1] <= window.3;
    let seeds: Vec<(Point, f64, Option<u8>)> = tess
        .seeds
        .iter()
        .filter(|s| inside(s.centre))
        .map(|s| (s.centre, s.radius, Some(s.mineral)))
        .collect();
    let mut delaunay = Vec::new();
    for (k, c) in tess.cells.iter().enumerate() {
        for nb in c.neighbours.iter().flatten() {
            let nb = *nb as usize;
            if nb > k && (inside(c.site) || inside(tess.cells[nb].site)) {
                delaunay.push((c.site, tess.cells[nb].site, false));
            }
        }
    }
    let iso = inp.clipped(&inp.isotropic_grains);
    let panels = [
        Panel {
            // Discs that cross the window's edge would be drawn over the axes (SVG has no clip
            // here): the panel shows the seeds wholly inside it.
            title: "(a) mineral seeds (wholly inside)".into(),
            window,
            discs: seeds
                .iter()
                .filter(|s| {
                    let (p, r) = (s.0, s.1);
                    inside([p[0] - r, p[1] - r]) && inside([p[0] + r, p[1] + r])
                })
                .copied()
                .collect(),
            ..Panel::default()
        },
        Panel {
            title: "(b) Delaunay triangulation".into(),
            window,
            discs: seeds.iter().map(|s| (s.0, 0.25e-3, s.2)).collect(),
            segments: delaunay,
            ..Panel::default()
        },
        Panel {
            title: "(c) Voronoi cells".into(),
            window,
            polygons: polys(&iso),
            ..Panel::default()
        },
    ];
    let names = inp.mineral_names();
    out.insert(
        "fig04_voronoi_generation.svg".into(),
        figure(
            "Fig 4: Voronoi (Tyson) grain generation",
            &panels,
            3,
            &mineral_legend(&names),
        )?
        .into_bytes(),
    );
    Ok(())
}

/// Fig 5: the MTM steps for the largest aspect ratio (stretch, then rotation to the first θ > 0).
pub fn fig05_mtm_transform(inp: &Inputs, out: &mut Files) -> Result<()> {
    let window = inp.window();
    let sweep = &inp.params.sweep;
    let rmax = sweep.largest_aspect_ratio();
    let theta = sweep
        .orientations_deg
        .iter()
        .copied()
        .find(|&t| t > 0.0)
        .unwrap_or(0.0);
    let iso = inp.clipped(&inp.isotropic_grains);
    let mut panels = vec![Panel {
        title: "(a) standard cells".into(),
        window,
        polygons: polys(&iso),
        ..Panel::default()
    }];
    let mut kept = Vec::new();
    for (t, label) in [
        (0.0, format!("(b) stretched, R = {rmax}")),
        (theta, format!("(c) rotated, θ = {theta}°")),
    ] {
        if let Some(c) = inp.case(rmax, t) {
            kept.push((label, inp.clipped(&c.grains)));
        }
    }
    for (label, c) in &kept {
        panels.push(Panel {
            title: label.clone(),
            window,
            polygons: polys(c),
            ..Panel::default()
        });
    }
    let names = inp.mineral_names();
    out.insert(
        "fig05_mtm_transform.svg".into(),
        figure(
            "Fig 5: microstructure transformation method (MTM)",
            &panels,
            3,
            &mineral_legend(&names),
        )?
        .into_bytes(),
    );
    Ok(())
}

/// Fig 6: packed discs, discs grouped by grain, the trimmed Brazilian disc (isotropic case).
pub fn fig06_gbm_generation(inp: &Inputs, out: &mut Files) -> Result<()> {
    let window = inp.window();
    let iso = inp.clipped(&inp.isotropic_grains);
    let bd = inp.params.specimen.brazilian_diameter;
    let panels = [
        Panel {
            title: "(a) packed discs".into(),
            window,
            discs: inp
                .packing
                .centres
                .iter()
                .zip(&inp.packing.radii)
                .map(|(c, r)| (*c, *r, None))
                .collect(),
            ..Panel::default()
        },
        Panel {
            title: "(b) discs grouped by grain".into(),
            window,
            discs: coloured(&inp.calibration_ucs),
            polygons: polys(&iso),
            outline_only: true,
            ..Panel::default()
        },
        Panel {
            title: "(c) Brazilian disc trimmed".into(),
            window: (-0.5 * bd, 0.5 * bd, -0.5 * bd, 0.5 * bd),
            discs: coloured(&inp.calibration_brazilian),
            ..Panel::default()
        },
    ];
    let names = inp.mineral_names();
    out.insert(
        "fig06_gbm_generation.svg".into(),
        figure("Fig 6: GBM generation", &panels, 3, &mineral_legend(&names))?.into_bytes(),
    );
    Ok(())
}

/// Fig 7: the calibration specimen's mineral map and contact types.
pub fn fig07_ldb_granite_model(inp: &Inputs, out: &mut Files) -> Result<()> {
    let window = inp.window();
    let ucs = &inp.calibration_ucs;
    let segs: Vec<(Point, Point, bool)> = ucs
        .bonds
        .iter()
        .map(|b| {
            (
                ucs.centres[b.i as usize],
                ucs.centres[b.j as usize],
                matches!(b.kind, BondKind::SmoothJoint(_)),
            )
        })
        .collect();
    let panels = [
        Panel {
            title: "(a) mineral map".into(),
            window,
            discs: coloured(ucs),
            ..Panel::default()
        },
        Panel {
            title: "(b) contact types".into(),
            window,
            segments: segs,
            ..Panel::default()
        },
    ];
    let names = inp.mineral_names();
    out.insert(
        "fig07_ldb_granite_model.svg".into(),
        figure(
            "Fig 7: Lac du Bonnet granite GBM",
            &panels,
            2,
            &Legend {
                minerals: &names,
                contacts: true,
                shading: None,
            },
        )?
        .into_bytes(),
    );
    Ok(())
}

/// Fig 10: grain maps for every aspect ratio × orientation.
pub fn fig10_grain_maps(inp: &Inputs, out: &mut Files) -> Result<()> {
    let window = inp.window();
    let grids: Vec<(String, MineralPolygons)> = inp
        .cases
        .iter()
        .map(|c| {
            (
                format!("R = {}, θ = {}°", c.aspect_ratio, c.orientation_deg),
                inp.clipped(&c.grains),
            )
        })
        .collect();
    let panels: Vec<Panel> = grids
        .iter()
        .map(|(label, c)| Panel {
            title: label.clone(),
            window,
            polygons: polys(c),
            ..Panel::default()
        })
        .collect();
    // Three columns keep the text readable at report width; a large design gets five.
    let cols = if panels.len() <= 9 { 3 } else { 5 }.min(panels.len().max(1));
    let names = inp.mineral_names();
    out.insert(
        "fig10_grain_maps.svg".into(),
        figure(
            "Fig 10: grain maps, aspect ratio × orientation",
            &panels,
            cols,
            &mineral_legend(&names),
        )?
        .into_bytes(),
    );
    Ok(())
}

/// The geometry table: per case the target and measured shape, mineral fractions before and after
/// the balance, and the assembly's counts.
pub fn table_geometry(inp: &Inputs, out: &mut Files) -> Result<()> {
    let minerals = &inp.params.minerals;
    let mut rows = String::from(
        "aspect_ratio,orientation_deg,measured_aspect_ratio,measured_orientation_deg,mean_cell_aspect_ratio,cells_measured,max_area_change",
    );
    for m in minerals {
        rows.push_str(&format!(",fraction_{}", m.short));
    }
    for m in minerals {
        rows.push_str(&format!(",fraction_{}_before_balance", m.short));
    }
    rows.push_str(",relabelled_grains,balls,flat_joints,smooth_joints,mean_coordination,unassigned_balls,normal_crossed_edge,normal_nearest_shared_edge,normal_nearest_edge\n");
    for c in &inp.cases {
        let (st, a) = (&c.stats, &c.specimen.stats);
        rows.push_str(&format!(
            "{},{},{},{},{},{},{:e}",
            c.aspect_ratio,
            c.orientation_deg,
            st.shape.aspect_ratio,
            // [-90°, 90°), so that θ = 0 reads -0.06°, not 179.94°.
            crate::geometry::stats::axial_difference_deg(st.shape.orientation_deg, 0.0),
            st.shape.mean_cell_aspect_ratio,
            st.shape.cells,
            st.max_area_change
        ));
        for f in st.ucs_fractions.iter().chain(&st.unbalanced_fractions[0]) {
            rows.push_str(&format!(",{f}"));
        }
        rows.push_str(&format!(
            ",{},{},{},{},{},{},{},{},{}\n",
            st.relabelled_grains,
            a.balls,
            a.flat_joints,
            a.smooth_joints,
            a.mean_coordination,
            a.unassigned_balls,
            a.normal_from_crossed_edge,
            a.normal_from_nearest_shared_edge,
            a.normal_from_nearest_edge
        ));
    }
    let mut lines = rows
        .lines()
        .map(|l| l.split(',').map(String::from).collect::<Vec<_>>());
    let header = lines.next().unwrap_or_default();
    let body: Vec<Vec<String>> = lines.collect();
    let file = "table_geometry.parquet";
    out.insert(
        file.into(),
        crate::export::table::text_table(file, &header, &body)?,
    );
    out.insert("table_geometry.csv".into(), rows.into_bytes());
    Ok(())
}
