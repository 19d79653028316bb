//! figures: every figure and table the implemented stages can feed, as SVG (+ CSV), plus the
//! per-case grain polygons (text, DXF: the grains that hold balls, with the balls' grain ids) and
//! specimens (VTK) of replica 0.

use crate::config::{Calibration, Specimen, Study, Sweep};
use crate::error::Result;
use crate::export::grains::{ExportGrain, GrainExport};
use crate::export::{dxf, polygon_text};
use crate::geometry::Point;
use crate::geometry::mtm::{Grain, TransformStats, clip_all};
use crate::geometry::polygon::rectangle;
use crate::geometry::voronoi::Tessellation;
use crate::packing::{AssembledSpecimen, BondKind, Packing};
use crate::pipeline::cache::Outputs;
use crate::pipeline::instance::confining_label;
use crate::pipeline::stage::{Context, Stage, StageKind};
use crate::pipeline::{Case, Instance, SpecimenKind};
use crate::plot::maps::{Legend, Panel, figure};
use serde::{Deserialize, Serialize};

/// The stage.
pub struct Figures;

/// A mineral's names.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct MineralName {
    /// Full name.
    pub name: String,
    /// Short label.
    pub short: String,
}

/// What the figures read of the study (their titles, axes, windows and target bands).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Params {
    /// Specimen dimensions.
    pub specimen: Specimen,
    /// Mineral names, index = mineral id.
    pub minerals: Vec<MineralName>,
    /// The sweep.
    pub sweep: Sweep,
    /// Table 2 targets and tolerances.
    pub calibration: Calibration,
    /// Platen velocity [m/s].
    pub platen_velocity_m_s: f64,
}

fn polys(c: &[(u8, Vec<Point>)]) -> Vec<(u8, &[Point])> {
    c.iter().map(|(m, p)| (*m, p.as_slice())).collect()
}

fn ucs_window(s: &Specimen) -> (f64, f64, f64, f64) {
    (
        -0.5 * s.ucs_width,
        0.5 * s.ucs_width,
        -0.5 * s.ucs_height,
        0.5 * s.ucs_height,
    )
}

impl Stage for Figures {
    const NAME: &'static str = "figures";
    const VERSION: u32 = 12;

    type Params = Params;

    fn params(study: &Study, _: &Instance) -> Params {
        Params {
            specimen: study.specimen,
            minerals: study
                .minerals
                .iter()
                .map(|m| MineralName {
                    name: m.name.clone(),
                    short: m.short.clone(),
                })
                .collect(),
            sweep: study.sweep.clone(),
            calibration: study.calibration,
            platen_velocity_m_s: study.loading.platen_velocity,
        }
    }

    fn run(p: &Params, ctx: &Context) -> Result<Outputs> {
        let names: Vec<String> = p.minerals.iter().map(|m| m.name.clone()).collect();
        let legend = Legend {
            minerals: &names,
            contacts: false,
            shading: None,
        };
        let mut out = Outputs::new();
        let window = ucs_window(&p.specimen);
        let tess: Tessellation =
            ctx.read_json(ctx.input(StageKind::Tessellate)?, "tessellation.json")?;
        let region = rectangle(window.1 - window.0, window.3 - window.2);

        // Fig 4: seeds → Delaunay → Voronoi, in the UCS window.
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
        let iso_grains: Vec<Grain> = ctx.read_json(
            ctx.require(StageKind::Transform, Some(Case::ISOTROPIC), None, Some(0))?,
            "grains.json",
        )?;
        let clip = |g: &[Grain]| {
            clip_all(g, &region)
                .into_iter()
                .map(|(k, p)| (g[k].mineral, p))
                .collect::<Vec<_>>()
        };
        let iso_clipped = clip(&iso_grains);
        let fig4 = [
            Panel {
                title: "(a) mineral seeds".into(),
                window,
                discs: seeds.clone(),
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
                polygons: polys(&iso_clipped),
                ..Panel::default()
            },
        ];
        out.insert(
            "fig04_voronoi_generation.svg".into(),
            figure("Fig 4: Voronoi (Tyson) grain generation", &fig4, 3, &legend)?.into_bytes(),
        );

        // Fig 5: MTM steps for the largest aspect ratio.
        let rmax = p.sweep.largest_aspect_ratio();
        let theta = p
            .sweep
            .orientations_deg
            .iter()
            .copied()
            .find(|&t| t > 0.0)
            .unwrap_or(0.0);
        let stretched = Case {
            aspect_ratio: rmax,
            orientation_deg: 0.0,
        };
        let rotated = Case {
            aspect_ratio: rmax,
            orientation_deg: theta,
        };
        let mut fig5 = vec![Panel {
            title: "(a) standard cells".into(),
            window,
            polygons: polys(&iso_clipped),
            ..Panel::default()
        }];
        let mut kept = Vec::new();
        for (c, label) in [
            (stretched, format!("(b) stretched, R = {rmax}")),
            (rotated, format!("(c) rotated, θ = {theta}°")),
        ] {
            if let Some(i) = ctx.select(StageKind::Transform, Some(c), None, Some(0)) {
                let g: Vec<Grain> = ctx.read_json(i, "grains.json")?;
                kept.push((label, clip(&g)));
            }
        }
        for (label, c) in &kept {
            fig5.push(Panel {
                title: label.clone(),
                window,
                polygons: polys(c),
                ..Panel::default()
            });
        }
        out.insert(
            "fig05_mtm_transform.svg".into(),
            figure(
                "Fig 5: microstructure transformation method (MTM)",
                &fig5,
                3,
                &legend,
            )?
            .into_bytes(),
        );

        // Fig 6 and 7: packing, grain assignment, specimen and contact types (isotropic case).
        let pack: Packing = ctx.read_json(
            ctx.require(StageKind::Pack, None, Some(SpecimenKind::Ucs), Some(0))?,
            "packing.json",
        )?;
        let ucs = ctx.calibration_specimen(SpecimenKind::Ucs)?;
        let braz = ctx.calibration_specimen(SpecimenKind::Brazilian)?;
        let coloured = |s: &AssembledSpecimen| -> Vec<(Point, f64, Option<u8>)> {
            s.centres
                .iter()
                .zip(&s.radii)
                .zip(&s.mineral)
                .map(|((c, r), m)| (*c, *r, Some(*m)))
                .collect()
        };
        let bd = p.specimen.brazilian_diameter;
        let fig6 = [
            Panel {
                title: "(a) packed discs".into(),
                window,
                discs: pack
                    .centres
                    .iter()
                    .zip(&pack.radii)
                    .map(|(c, r)| (*c, *r, None))
                    .collect(),
                ..Panel::default()
            },
            Panel {
                title: "(b) discs grouped by grain".into(),
                window,
                discs: coloured(&ucs),
                polygons: polys(&iso_clipped),
                outline_only: true,
                ..Panel::default()
            },
            Panel {
                title: "(c) Brazilian disc trimmed".into(),
                window: (-0.5 * bd, 0.5 * bd, -0.5 * bd, 0.5 * bd),
                discs: coloured(&braz),
                ..Panel::default()
            },
        ];
        out.insert(
            "fig06_gbm_generation.svg".into(),
            figure("Fig 6: GBM generation", &fig6, 3, &legend)?.into_bytes(),
        );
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
        let fig7 = [
            Panel {
                title: "(a) mineral map".into(),
                window,
                discs: coloured(&ucs),
                ..Panel::default()
            },
            Panel {
                title: "(b) contact types".into(),
                window,
                segments: segs,
                ..Panel::default()
            },
        ];
        let legend7 = Legend {
            minerals: &names,
            contacts: true,
            shading: None,
        };
        out.insert(
            "fig07_ldb_granite_model.svg".into(),
            figure("Fig 7: Lac du Bonnet granite GBM", &fig7, 2, &legend7)?.into_bytes(),
        );

        // Fig 10: grain maps for every aspect ratio × orientation, and the geometry table.
        let shorts: Vec<&str> = p.minerals.iter().map(|m| m.short.as_str()).collect();
        let mut fig10 = Vec::new();
        let mut grids = Vec::new();
        let mut rows = String::from(
            "aspect_ratio,orientation_deg,measured_aspect_ratio,measured_orientation_deg,mean_cell_aspect_ratio,cells_measured,max_area_change",
        );
        for m in &p.minerals {
            rows.push_str(&format!(",fraction_{}", m.short));
        }
        for m in &p.minerals {
            rows.push_str(&format!(",fraction_{}_before_balance", m.short));
        }
        rows.push_str(",relabelled_grains,balls,flat_joints,smooth_joints,mean_coordination,unassigned_balls,normal_crossed_edge,normal_nearest_shared_edge,normal_nearest_edge\n");
        for &r in &p.sweep.aspect_ratios {
            for &t in &p.sweep.orientations_deg {
                let c = Case {
                    aspect_ratio: r,
                    orientation_deg: t,
                };
                let tr = ctx.require(StageKind::Transform, Some(c), None, Some(0))?;
                let g: Vec<Grain> = ctx.read_json(tr, "grains.json")?;
                let st: TransformStats = ctx.read_json(tr, "stats.json")?;
                let asm = ctx.require(
                    StageKind::Assemble,
                    Some(c),
                    Some(SpecimenKind::Ucs),
                    Some(0),
                )?;
                let spec: AssembledSpecimen = ctx.read_json(asm, "specimen.json")?;
                let a = spec.stats;
                rows.push_str(&format!(
                    "{r},{t},{},{},{},{},{:e}",
                    st.shape.aspect_ratio,
                    st.shape.orientation_deg,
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
                grids.push((format!("R = {r}, θ = {t}°"), clip(&g)));
                let label = c.label();
                let export = GrainExport::new(
                    clip_all(&g, &region)
                        .into_iter()
                        .map(|(k, polygon)| ExportGrain {
                            id: k,
                            mineral: g[k].mineral,
                            polygon,
                        })
                        .collect(),
                    &spec.grain,
                );
                out.insert(
                    format!("grains_{label}.txt"),
                    polygon_text::write(&export, &shorts).into_bytes(),
                );
                out.insert(
                    format!("grains_{label}.dxf"),
                    dxf::write(&export, &shorts).into_bytes(),
                );
                out.insert(
                    format!("specimen_{label}.vtp"),
                    ctx.read(asm, "specimen.vtp")?,
                );
                // The test itself: balls and cracks at the peak and at the stop, and the load
                // history, so that any curve can be replotted and thresholds computed.
                if let Some(u) =
                    ctx.select(StageKind::Ucs, Some(c), Some(SpecimenKind::Ucs), Some(0))
                {
                    for (file, name) in [
                        ("peak.vtp", format!("ucs_{label}_peak.vtp")),
                        ("stop.vtp", format!("ucs_{label}_stop.vtp")),
                        ("history.csv", format!("history_ucs_{label}.csv")),
                        ("history.parquet", format!("history_ucs_{label}.parquet")),
                    ] {
                        out.insert(name, ctx.read(u, file)?);
                    }
                }
            }
        }
        let cal = ctx.input(StageKind::Calibrate)?;
        for test in ["ucs", "brazilian"] {
            for ext in ["csv", "parquet"] {
                out.insert(
                    format!("history_calibration_{test}.{ext}"),
                    ctx.read(cal, &format!("{test}_history.{ext}"))?,
                );
            }
        }
        for b in ctx.inputs_of(StageKind::Biaxial) {
            let s3 = b
                .instance
                .confining_stress
                .expect("biaxial instances have one");
            for ext in ["csv", "parquet"] {
                out.insert(
                    format!("history_biaxial_{}.{ext}", confining_label(s3)),
                    ctx.read(b, &format!("history.{ext}"))?,
                );
            }
        }
        for (label, c) in &grids {
            fig10.push(Panel {
                title: label.clone(),
                window,
                polygons: polys(c),
                ..Panel::default()
            });
        }
        // Three columns keep the text readable at report width; a large design gets five.
        let cols = if fig10.len() <= 9 { 3 } else { 5 }.min(fig10.len().max(1));
        out.insert(
            "fig10_grain_maps.svg".into(),
            figure(
                "Fig 10: grain maps, aspect ratio × orientation",
                &fig10,
                cols,
                &legend,
            )?
            .into_bytes(),
        );
        out.insert("table_geometry.csv".into(), rows.into_bytes());
        out.insert(
            "vtk_codes.json".into(),
            crate::export::vtk::CODES_JSON.as_bytes().to_vec(),
        );
        super::lab_figures::add(p, ctx, &mut out)?;
        super::study_figures::add(p, ctx, &mut out)?;
        Ok(out)
    }
}
