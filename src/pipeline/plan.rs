//! The plan: every stage instance of a study (per case and replica) with its parameters and
//! upstream instances, in an order where upstream always comes first.

use super::stage::StageKind;
use crate::config::Study;
use serde::{Deserialize, Serialize};
use serde_json::{Value, json};

/// Which specimen a case uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum SpecimenKind {
    /// 50 × 100 mm rectangle (by default).
    Ucs,
    /// Disc.
    Brazilian,
}

impl SpecimenKind {
    /// Label.
    pub fn label(self) -> &'static str {
        match self {
            SpecimenKind::Ucs => "ucs",
            SpecimenKind::Brazilian => "brazilian",
        }
    }
}

/// A grain-geometry case: aspect ratio and orientation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Case {
    /// Aspect ratio R [-].
    pub aspect_ratio: f64,
    /// Orientation θ as written [deg].
    pub orientation_deg: f64,
}

impl Case {
    /// The isotropic calibration case (R = 1, θ = 0).
    pub const ISOTROPIC: Case = Case {
        aspect_ratio: 1.0,
        orientation_deg: 0.0,
    };

    /// Label such as `R2.00-th030`.
    pub fn label(&self) -> String {
        let r = if (self.aspect_ratio * 100.0).fract() == 0.0 {
            format!("R{:.2}", self.aspect_ratio)
        } else {
            format!("R{}", self.aspect_ratio)
        };
        let t = if self.orientation_deg.fract() == 0.0 {
            format!("th{:03}", self.orientation_deg as i64)
        } else {
            format!("th{}", self.orientation_deg)
        };
        format!("{r}-{t}")
    }
}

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
    /// Canonical parameters (what the stage reads of the study).
    pub params: Value,
    /// Upstream instances (indices into the plan).
    pub deps: Vec<usize>,
}

/// All instances of a study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plan {
    /// Instances, upstream first.
    pub instances: Vec<Instance>,
}

/// Half-extents of the tessellation domain [m]: the MTM preimage of the disc circumscribing every
/// specimen is an ellipse with semi-axes ρ√R (x) and ρ/√R (y), so for R ≤ R_max the rectangle
/// ρ√R_max × ρ (plus the margin) covers every transformed case at any orientation.
pub fn tessellation_domain(study: &Study) -> (f64, f64) {
    let s = &study.specimen;
    let rho = (0.25 * (s.ucs_width * s.ucs_width + s.ucs_height * s.ucs_height))
        .sqrt()
        .max(0.5 * s.brazilian_diameter);
    let rmax = study.sweep.largest_aspect_ratio();
    (
        rho * rmax.sqrt() + study.domain_margin,
        rho + study.domain_margin,
    )
}

impl Plan {
    /// Expand a study into its instances.
    pub fn new(study: &Study) -> Plan {
        let mut b = Builder {
            instances: Vec::new(),
        };
        let cases: Vec<Case> = study
            .sweep
            .aspect_ratios
            .iter()
            .flat_map(|&r| {
                study.sweep.orientations_deg.iter().map(move |&t| Case {
                    aspect_ratio: r,
                    orientation_deg: t,
                })
            })
            .collect();
        let (hx, hy) = tessellation_domain(study);
        let minerals: Vec<Value> = study
            .minerals
            .iter()
            .map(|m| {
                json!({"short": m.short, "area_fraction": m.area_fraction,
                       "seed_diameter_min_m": m.seed_diameter_min, "seed_diameter_max_m": m.seed_diameter_max})
            })
            .collect();
        let p = &study.particles;
        let sp = &study.specimen;
        let mut figure_deps = Vec::new();
        let mut assembled_iso = Vec::new();
        let mut assembled_cases = Vec::new();
        for r in 0..study.replicas {
            let tess = b.add(
                StageKind::Tessellate,
                format!("tessellate/r{r}"),
                Some(r),
                None,
                None,
                json!({"seed": study.seed, "replica": r, "minerals": minerals,
                       "domain_half_width_m": hx, "domain_half_height_m": hy}),
                vec![],
            );
            let mut packs = Vec::new();
            for kind in [SpecimenKind::Ucs, SpecimenKind::Brazilian] {
                let (w, h) = match kind {
                    SpecimenKind::Ucs => (sp.ucs_width, sp.ucs_height),
                    SpecimenKind::Brazilian => (sp.brazilian_diameter, sp.brazilian_diameter),
                };
                packs.push(b.add(
                    StageKind::Pack,
                    format!("pack/{}/r{r}", kind.label()),
                    Some(r),
                    None,
                    Some(kind),
                    json!({"seed": study.seed, "replica": r, "vessel_width_m": w, "vessel_height_m": h,
                           "radius_min_m": p.radius_min, "radius_ratio": p.radius_ratio,
                           "porosity": p.porosity, "density_kg_m3": p.density}),
                    vec![],
                ));
            }
            let mut all_cases = vec![Case::ISOTROPIC];
            all_cases.extend(cases.iter().copied().filter(|c| *c != Case::ISOTROPIC));
            for case in all_cases {
                let tr = b.add(
                    StageKind::Transform,
                    format!("transform/{}/r{r}", case.label()),
                    Some(r),
                    Some(case),
                    None,
                    json!({"aspect_ratio": case.aspect_ratio, "orientation_deg": case.orientation_deg,
                           "ucs_width_m": sp.ucs_width, "ucs_height_m": sp.ucs_height,
                           "brazilian_diameter_m": sp.brazilian_diameter}),
                    vec![tess],
                );
                let kinds: &[SpecimenKind] = if case == Case::ISOTROPIC {
                    &[SpecimenKind::Ucs, SpecimenKind::Brazilian]
                } else {
                    &[SpecimenKind::Ucs]
                };
                for &kind in kinds {
                    let pack = packs[(kind == SpecimenKind::Brazilian) as usize];
                    let a = b.add(
                        StageKind::Assemble,
                        format!("assemble/{}-{}/r{r}", kind.label(), case.label()),
                        Some(r),
                        Some(case),
                        Some(kind),
                        json!({"specimen": kind.label(), "seed": study.seed, "installation_gap_ratio": p.installation_gap_ratio,
                               "ucs_width_m": sp.ucs_width, "ucs_height_m": sp.ucs_height,
                               "brazilian_diameter_m": sp.brazilian_diameter}),
                        vec![tr, pack],
                    );
                    if case == Case::ISOTROPIC && r == 0 {
                        assembled_iso.push(a);
                    }
                    if cases.contains(&case) && kind == SpecimenKind::Ucs {
                        assembled_cases.push((case, r, a));
                    }
                    if r == 0 {
                        figure_deps.push(a);
                    }
                }
                if r == 0 {
                    figure_deps.push(tr);
                }
            }
            if r == 0 {
                figure_deps.push(tess);
                figure_deps.extend(&packs);
            }
        }
        let calibration = json!({"targets": study.calibration, "loading": study.loading,
            "minerals": study.minerals, "grain_boundary": study.grain_boundary,
            "default_contact": study.default_contact, "density_kg_m3": p.density});
        let calibrate = b.add(
            StageKind::Calibrate,
            "calibrate".into(),
            None,
            None,
            None,
            calibration,
            assembled_iso.clone(),
        );
        let rate = b.add(
            StageKind::RateCheck,
            "rate_check".into(),
            None,
            None,
            None,
            json!({"loading": study.loading, "density_kg_m3": p.density}),
            vec![assembled_iso[0], calibrate],
        );
        figure_deps.extend([calibrate, rate]);
        let mut biaxials = Vec::new();
        for &s3 in &study.confining_stresses {
            biaxials.push(b.add(
                StageKind::Biaxial,
                format!("biaxial/s{:.1}MPa", s3 * 1e-6),
                None,
                None,
                None,
                json!({"confining_stress_pa": s3, "loading": study.loading, "density_kg_m3": p.density}),
                vec![assembled_iso[0], calibrate],
            ));
        }
        let mut fit_deps = biaxials;
        for (case, r, a) in assembled_cases {
            let ucs = b.add(
                StageKind::Ucs,
                format!("ucs/{}/r{r}", case.label()),
                Some(r),
                Some(case),
                Some(SpecimenKind::Ucs),
                json!({"loading": study.loading}),
                vec![a, calibrate],
            );
            let cl = b.add(
                StageKind::Classify,
                format!("classify/{}/r{r}", case.label()),
                Some(r),
                Some(case),
                None,
                json!({"rose_bin_width_deg": study.analysis.rose_bin_width_deg,
                       "ucs_width_m": sp.ucs_width, "ucs_height_m": sp.ucs_height}),
                vec![ucs],
            );
            fit_deps.extend([ucs, cl]);
            if r == 0 {
                figure_deps.extend([ucs, cl]);
            }
        }
        let fit = b.add(
            StageKind::Fit,
            "fit".into(),
            None,
            None,
            None,
            json!({"aspect_ratios": study.sweep.aspect_ratios, "orientations_deg": study.sweep.orientations_deg}),
            fit_deps,
        );
        figure_deps.push(fit);
        let figures = b.add(
            StageKind::Figures,
            "figures".into(),
            None,
            None,
            None,
            json!({"minerals": study.minerals.iter().map(|m| json!({"name": m.name, "short": m.short})).collect::<Vec<_>>(),
                   "aspect_ratios": study.sweep.aspect_ratios, "orientations_deg": study.sweep.orientations_deg}),
            figure_deps,
        );
        b.add(
            StageKind::Report,
            "report".into(),
            None,
            None,
            None,
            json!({"study": study.name, "template_sha256": crate::pipeline::key::hex_digest(crate::report::TEMPLATE.as_bytes())}),
            // Every instance: the provenance appendix lists each one's key.
            (0..figures + 1).collect(),
        );
        Plan {
            instances: b.instances,
        }
    }

    /// Index of an instance by id.
    pub fn find(&self, id: &str) -> Option<usize> {
        self.instances.iter().position(|i| i.id == id)
    }
}

struct Builder {
    instances: Vec<Instance>,
}

impl Builder {
    #[allow(clippy::too_many_arguments)]
    fn add(
        &mut self,
        stage: StageKind,
        id: String,
        replica: Option<u32>,
        case: Option<Case>,
        specimen: Option<SpecimenKind>,
        params: Value,
        deps: Vec<usize>,
    ) -> usize {
        self.instances.push(Instance {
            stage,
            id,
            replica,
            case,
            specimen,
            params,
            deps,
        });
        self.instances.len() - 1
    }
}
