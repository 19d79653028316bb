//! Figures of how the specimens failed at the largest aspect ratio (replica 0): every crack at
//! the stop (Fig 18), the crack density (Fig 19) and crystal-scale close-ups (Fig 20).

use super::{Files, Inputs, UcsData};
use crate::error::Result;
use crate::geometry::Point;
use crate::geometry::polygon::rectangle;
use crate::plot::maps::{self, Legend, Panel};

/// Crack segments as drawn (inter-granular ones along their joint), flagged inter-granular.
fn segments(u: &UcsData) -> Vec<(Point, Point, bool)> {
    u.cracks
        .iter()
        .map(|k| {
            let (a, b) = k.segment();
            (a, b, k.inter_granular())
        })
        .collect()
}

/// The tested orientations at the largest R that have a UCS test, with it.
fn tested(inp: &Inputs) -> Vec<(f64, &UcsData)> {
    let rmax = inp.params.sweep.largest_aspect_ratio();
    inp.params
        .sweep
        .orientations_deg
        .iter()
        .filter_map(|&t| inp.ucs(rmax, t).map(|u| (t, u)))
        .collect()
}

/// Fig 18: every crack at the stop, per orientation, in the specimen outline.
pub fn fig18_failure_patterns(inp: &Inputs, out: &mut Files) -> Result<()> {
    let rmax = inp.params.sweep.largest_aspect_ratio();
    let sp = &inp.params.specimen;
    let region = rectangle(sp.ucs_width, sp.ucs_height);
    let panels: Vec<Panel> = tested(inp)
        .into_iter()
        .map(|(t, u)| Panel {
            title: format!("θ = {t}°: {} cracks", u.cracks.len()),
            window: inp.window(),
            segments: segments(u),
            outline: region.clone(),
            ..Panel::default()
        })
        .collect();
    out.insert(
        "fig18_failure_patterns.svg".into(),
        maps::figure(
            &format!(
                "Fig 18: cracks at the stop (R = {rmax}{}; black intra-, red inter-granular)",
                inp.one_replica()
            ),
            &panels,
            panels.len().clamp(1, 3),
            &Legend {
                minerals: &[],
                contacts: true,
                shading: None,
            },
        )?
        .into_bytes(),
    );
    Ok(())
}

/// Fig 19: crack density at the stop on the classify stage's grid, one shading scale for all.
pub fn fig19_crack_density(inp: &Inputs, out: &mut Files) -> Result<()> {
    let rmax = inp.params.sweep.largest_aspect_ratio();
    let sp = &inp.params.specimen;
    let region = rectangle(sp.ucs_width, sp.ucs_height);
    let window = inp.window();
    let rows = inp.largest_r_classifications();
    // One shading scale for every panel: the densest cell of any case.
    let density_max = rows
        .iter()
        .flat_map(|(_, c)| c.density.2.iter().copied())
        .max()
        .unwrap_or(0)
        .max(1) as f64;
    // Every case uses the classify stage's one grid.
    let cell = rows.first().map_or(String::new(), |(_, c)| {
        format!(
            "; cells {:.1} × {:.1} mm",
            1e3 * sp.ucs_width / c.density.0 as f64,
            1e3 * sp.ucs_height / c.density.1 as f64
        )
    });
    let mut panels = Vec::new();
    for (t, _) in tested(inp) {
        let Some(cl) = rows.iter().find(|(x, _)| *x == t).map(|r| r.1) else {
            continue;
        };
        let (nx, ny, grid) = &cl.density;
        let (dx, dy) = (sp.ucs_width / *nx as f64, sp.ucs_height / *ny as f64);
        let shaded = (0..*ny)
            .flat_map(|j| (0..*nx).map(move |i| (i, j)))
            .map(|(i, j)| {
                let (x0, y0) = (window.0 + i as f64 * dx, window.2 + j as f64 * dy);
                (
                    vec![[x0, y0], [x0 + dx, y0], [x0 + dx, y0 + dy], [x0, y0 + dy]],
                    grid[j * nx + i] as f64 / density_max,
                )
            })
            .collect();
        let most = grid.iter().copied().max().unwrap_or(0);
        panels.push(Panel {
            title: format!("θ = {t}° (max {most} per cell)"),
            window,
            shaded,
            outline: region.clone(),
            ..Panel::default()
        });
    }
    out.insert(
        "fig19_crack_density.svg".into(),
        maps::figure(
            &format!(
                "Fig 19: crack density at the stop (R = {rmax}{}{cell})",
                inp.one_replica()
            ),
            &panels,
            panels.len().clamp(1, 3),
            &Legend {
                minerals: &[],
                contacts: false,
                shading: Some((density_max, "cracks per cell")),
            },
        )?
        .into_bytes(),
    );
    Ok(())
}

/// Fig 20: grains and cracks in the central 40 % of the width at θ = 30° and 60°.
pub fn fig20_crystal_scale_failure(inp: &Inputs, out: &mut Files) -> Result<()> {
    let rmax = inp.params.sweep.largest_aspect_ratio();
    let sp = &inp.params.specimen;
    let zoom = (
        -0.2 * sp.ucs_width,
        0.2 * sp.ucs_width,
        -0.2 * sp.ucs_width,
        0.2 * sp.ucs_width,
    );
    let mut panels = Vec::new();
    for (t, u) in tested(inp) {
        let Some(case) = inp.case(rmax, t).filter(|_| t == 30.0 || t == 60.0) else {
            continue;
        };
        let grains = inp.clipped(&case.grains);
        panels.push((t, grains, segments(u)));
    }
    if panels.is_empty() {
        return Ok(());
    }
    let panels: Vec<Panel> = panels
        .iter()
        .map(|(t, grains, segs)| Panel {
            title: format!("θ = {t}°, central {:.0} mm", 0.4 * sp.ucs_width * 1e3),
            window: zoom,
            polygons: super::polys(grains),
            segments: segs
                .iter()
                .filter(|s| s.0[0].abs() < zoom.1 && s.0[1].abs() < zoom.3)
                .copied()
                .collect(),
            ..Panel::default()
        })
        .collect();
    out.insert(
        "fig20_crystal_scale_failure.svg".into(),
        maps::figure(
            &format!(
                "Fig 20: crystal-scale failure (R = {rmax}{})",
                inp.one_replica()
            ),
            &panels,
            2,
            &Legend {
                minerals: &inp.mineral_names(),
                contacts: true,
                shading: None,
            },
        )?
        .into_bytes(),
    );
    Ok(())
}
