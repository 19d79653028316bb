//! The plan: every stage instance of a study (per case and replica) with its parameters and
//! upstream instances, in an order where upstream always comes first.

use super::instance::{Case, SpecimenKind, confining_label};
use super::stage::{Instance, StageKind};
use crate::config::Study;
use crate::protocol::rate::MAX_PAIRS;
use serde::Serialize;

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
    /// Expand a study into its instances; each instance's params are its stage's
    /// [`Stage::params`](super::stage::Stage::params) of the study.
    pub fn new(study: &Study) -> Plan {
        let mut b = Builder {
            study,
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
        let mut sp = Specimens::default();
        // Replicas past the study's own exist only for the rate check's pairs: their isotropic
        // UCS specimen and its chain.
        for r in 0..study.replicas.max(MAX_PAIRS as u32) {
            b.replica(r, &cases, &mut sp);
        }
        let calibrate = b.add(
            StageKind::Calibrate,
            "calibrate".into(),
            At::default(),
            sp.assembled_iso.clone(),
        );
        let rate = b.add(
            StageKind::RateCheck,
            "rate_check".into(),
            At::default(),
            [vec![calibrate], sp.rate_specimens].concat(),
        );
        let mut figure_deps = sp.figure_deps;
        figure_deps.extend([calibrate, rate]);
        let mut biaxials = Vec::new();
        for &s3 in &study.confining_stresses {
            biaxials.push(b.add(
                StageKind::Biaxial,
                format!("biaxial/{}", confining_label(s3)),
                At {
                    confining_stress: Some(s3),
                    ..At::default()
                },
                vec![sp.assembled_iso[0], calibrate],
            ));
        }
        figure_deps.extend(&biaxials);
        let mut fit_deps = biaxials;
        for (case, r, a) in sp.assembled_cases {
            let tested = b.test(case, r, a, calibrate);
            fit_deps.extend(tested);
            if r == 0 {
                figure_deps.extend(tested);
            }
        }
        let fit = b.add(StageKind::Fit, "fit".into(), At::default(), fit_deps);
        figure_deps.push(fit);
        let figures = b.add(
            StageKind::Figures,
            "figures".into(),
            At::default(),
            figure_deps,
        );
        b.add(
            StageKind::Report,
            "report".into(),
            At::default(),
            // Every instance: the provenance appendix lists each one's key.
            (0..figures + 1).collect(),
        );
        Plan {
            instances: b.instances,
        }
    }

    /// Index of the study's single instance of `stage` (calibrate, fit, figures, report, ...).
    pub fn single(&self, stage: StageKind) -> crate::Result<usize> {
        self.instances
            .iter()
            .position(|x| x.stage == stage)
            .ok_or_else(|| crate::Error::Usage {
                what: format!("the study has no {} instance", stage.name()),
            })
    }

    /// Index of the assembled specimen that the calibration tests of `kind` (replica 0's isotropic
    /// UCS specimen or Brazilian disc), found among the calibrate instance's inputs.
    pub fn calibration_specimen(&self, kind: SpecimenKind) -> crate::Result<usize> {
        let cal = self.single(StageKind::Calibrate)?;
        self.instances[cal]
            .deps
            .iter()
            .copied()
            .find(|&d| {
                let i = &self.instances[d];
                i.stage == StageKind::Assemble && i.specimen == Some(kind)
            })
            .ok_or_else(|| crate::Error::Usage {
                what: format!("the calibration has no {kind:?} specimen"),
            })
    }

    /// Index of an instance by id.
    pub fn find(&self, id: &str) -> Option<usize> {
        self.instances.iter().position(|i| i.id == id)
    }
}

/// Where an instance sits in the study's design.
#[derive(Debug, Clone, Copy, Default)]
struct At {
    replica: Option<u32>,
    case: Option<Case>,
    specimen: Option<SpecimenKind>,
    confining_stress: Option<f64>,
}

struct Builder<'a> {
    study: &'a Study,
    instances: Vec<Instance>,
}

/// The specimen instances later stages read, collected over the replicas.
#[derive(Default)]
struct Specimens {
    /// What the figures stage reads of the specimen chains (replica 0's).
    figure_deps: Vec<usize>,
    /// Replica 0's isotropic UCS specimen and Brazilian disc (the calibration's).
    assembled_iso: Vec<usize>,
    /// The isotropic UCS specimen of every replica the rate check pairs.
    rate_specimens: Vec<usize>,
    /// The sweep's UCS specimens: (case, replica, assemble instance).
    assembled_cases: Vec<(Case, u32, usize)>,
}

impl Builder<'_> {
    /// Replica `r`'s tessellation, packings, transforms and assembled specimens.
    fn replica(&mut self, r: u32, cases: &[Case], sp: &mut Specimens) {
        let rate_only = r >= self.study.replicas;
        let at = At {
            replica: Some(r),
            ..At::default()
        };
        let tess = self.add(
            StageKind::Tessellate,
            format!("tessellate/r{r}"),
            at,
            vec![],
        );
        let specimens: &[SpecimenKind] = if rate_only {
            &[SpecimenKind::Ucs]
        } else {
            &[SpecimenKind::Ucs, SpecimenKind::Brazilian]
        };
        let packs: Vec<usize> = specimens.iter().map(|&kind| self.pack(r, kind)).collect();
        let mut all_cases = vec![Case::ISOTROPIC];
        if !rate_only {
            all_cases.extend(cases.iter().copied().filter(|c| *c != Case::ISOTROPIC));
        }
        for case in all_cases {
            let at = At {
                case: Some(case),
                ..at
            };
            let tr = self.add(
                StageKind::Transform,
                format!("transform/{}/r{r}", case.label()),
                at,
                vec![tess],
            );
            let kinds = if case == Case::ISOTROPIC {
                specimens
            } else {
                &[SpecimenKind::Ucs]
            };
            for &kind in kinds {
                let pack = packs[(kind == SpecimenKind::Brazilian) as usize];
                let a = self.add(
                    StageKind::Assemble,
                    format!("assemble/{}-{}/r{r}", kind.label(), case.label()),
                    At {
                        specimen: Some(kind),
                        ..at
                    },
                    vec![tr, pack],
                );
                if case == Case::ISOTROPIC && r == 0 {
                    sp.assembled_iso.push(a);
                }
                if case == Case::ISOTROPIC && kind == SpecimenKind::Ucs {
                    sp.rate_specimens.push(a);
                }
                if cases.contains(&case) && kind == SpecimenKind::Ucs && !rate_only {
                    sp.assembled_cases.push((case, r, a));
                }
                if r == 0 {
                    sp.figure_deps.push(a);
                }
            }
            if r == 0 {
                sp.figure_deps.push(tr);
            }
        }
        if r == 0 {
            sp.figure_deps.push(tess);
            sp.figure_deps.extend(&packs);
        }
    }

    /// Replica `r`'s packing of one specimen's vessel.
    fn pack(&mut self, r: u32, kind: SpecimenKind) -> usize {
        let at = At {
            replica: Some(r),
            specimen: Some(kind),
            ..At::default()
        };
        self.add(
            StageKind::Pack,
            format!("pack/{}/r{r}", kind.label()),
            at,
            vec![],
        )
    }

    /// The UCS test of one sweep specimen and its crack classification: [ucs, classify].
    fn test(&mut self, case: Case, r: u32, assembled: usize, calibrate: usize) -> [usize; 2] {
        let at = At {
            replica: Some(r),
            case: Some(case),
            ..At::default()
        };
        let ucs = self.add(
            StageKind::Ucs,
            format!("ucs/{}/r{r}", case.label()),
            At {
                specimen: Some(SpecimenKind::Ucs),
                ..at
            },
            vec![assembled, calibrate],
        );
        let cl = self.add(
            StageKind::Classify,
            format!("classify/{}/r{r}", case.label()),
            at,
            vec![ucs],
        );
        [ucs, cl]
    }

    fn add(&mut self, stage: StageKind, id: String, at: At, deps: Vec<usize>) -> usize {
        let mut inst = Instance {
            stage,
            id,
            replica: at.replica,
            case: at.case,
            specimen: at.specimen,
            confining_stress: at.confining_stress,
            params: serde_json::Value::Null,
            deps,
        };
        inst.params = stage.params(self.study, &inst);
        self.instances.push(inst);
        self.instances.len() - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The calibration's specimens are replica 0's isotropic UCS specimen and Brazilian disc.
    #[test]
    fn the_calibration_specimens_are_replica_0s_isotropic_ones() {
        let plan = Plan::new(&Study::quick());
        for (kind, id) in [
            (SpecimenKind::Ucs, "assemble/ucs-R1.00-th000/r0"),
            (SpecimenKind::Brazilian, "assemble/brazilian-R1.00-th000/r0"),
        ] {
            let i = plan.calibration_specimen(kind).unwrap();
            assert_eq!(plan.instances[i].id, id);
        }
    }

    /// The rate check reads the calibrated run and the isotropic UCS specimens of replicas
    /// 0 … MAX_PAIRS − 1, also past the study's own replicas; those extra replicas get no
    /// Brazilian disc, no sweep case and no test of their own.
    #[test]
    fn the_rate_check_has_its_pairs_specimens_and_extra_replicas_nothing_else() {
        let study = Study::quick();
        assert!((study.replicas as usize) < MAX_PAIRS);
        let plan = Plan::new(&study);
        let rate = plan.single(StageKind::RateCheck).unwrap();
        let deps = &plan.instances[rate].deps;
        let replicas: Vec<Option<u32>> = deps
            .iter()
            .filter(|&&d| plan.instances[d].stage == StageKind::Assemble)
            .map(|&d| {
                let i = &plan.instances[d];
                assert_eq!(
                    (i.specimen, i.case),
                    (Some(SpecimenKind::Ucs), Some(Case::ISOTROPIC))
                );
                i.replica
            })
            .collect();
        assert_eq!(
            replicas,
            (0..MAX_PAIRS as u32).map(Some).collect::<Vec<_>>()
        );
        assert!(deps.contains(&plan.single(StageKind::Calibrate).unwrap()));
        for i in &plan.instances {
            if i.replica.is_some_and(|r| r >= study.replicas) {
                assert!(
                    matches!(
                        i.stage,
                        StageKind::Tessellate
                            | StageKind::Pack
                            | StageKind::Transform
                            | StageKind::Assemble
                    ) && i.specimen != Some(SpecimenKind::Brazilian)
                        && i.case.is_none_or(|c| c == Case::ISOTROPIC),
                    "{}",
                    i.id
                );
            }
        }
    }
}
