//! Study files: TOML with unit suffixes in the key names → a validated [`Study`] in SI units.
//!
//! Parsing rejects unknown keys and names the dotted path of any field that fails to parse; validation
//! then checks every field and cross-field rule and names the field, its value and the rule in one line.

use crate::error::{Error, Result};
use crate::units::{deg, gpa, mm, mpa};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The quick study, embedded in the binary (`gbm2d run` with no argument).
pub const QUICK_STUDY: &str = include_str!("../pipeline/quick.toml");

/// Name shown for the embedded study in messages.
pub const EMBEDDED_NAME: &str = "<embedded quick.toml>";

// ------------------------------------------------------------------------------------------------
// Raw file schema (units as written).

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawStudy {
    name: String,
    seed: u64,
    replicas: u32,
    specimen: RawSpecimen,
    particles: RawParticles,
    tessellation: RawTessellation,
    minerals: Vec<RawMineral>,
    grain_boundary: RawGrainBoundary,
    default_contact: RawDefaultContact,
    sweep: RawSweep,
    loading: RawLoading,
    calibration: RawCalibration,
    analysis: RawAnalysis,
    verification: RawVerification,
    biaxial: RawBiaxial,
    #[serde(default)]
    export: RawExport,
}

/// Most intermediate UCS states a study may ask for: each is a full VTK state of the specimen
/// (~1 MB of XML at the quick resolution).
pub const MAX_SERIES_STATES: u32 = 50;

#[derive(Debug, Clone, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawExport {
    #[serde(default)]
    ucs_series_states: u32,
}

impl RawExport {
    /// The optional `[export]` section.
    fn validate(&self, c: &Checker) -> Result<Export> {
        if self.ucs_series_states > MAX_SERIES_STATES {
            return Err(c.fail(
                "export.ucs_series_states",
                self.ucs_series_states,
                &format!("must be in 0..={MAX_SERIES_STATES}"),
            ));
        }
        Ok(Export {
            ucs_series_states: self.ucs_series_states,
        })
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawBiaxial {
    confining_stresses_mpa: Vec<f64>,
}

impl RawBiaxial {
    /// The `[biaxial]` section, SI: two or more distinct confining stresses.
    fn validate(&self, c: &Checker) -> Result<Vec<f64>> {
        let mut confining_stresses = Vec::new();
        for (i, &v) in self.confining_stresses_mpa.iter().enumerate() {
            confining_stresses.push(mpa(
                c.positive(&format!("biaxial.confining_stresses_mpa[{i}]"), v)?
            ));
            if self.confining_stresses_mpa[..i].contains(&v) {
                return Err(c.fail(
                    &format!("biaxial.confining_stresses_mpa[{i}]"),
                    v,
                    "duplicate value",
                ));
            }
        }
        if confining_stresses.len() < 2 {
            return Err(c.fail(
                "biaxial.confining_stresses_mpa",
                confining_stresses.len(),
                "needs at least two confining stresses for an envelope",
            ));
        }
        Ok(confining_stresses)
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawVerification {
    required: Vec<String>,
}

impl RawVerification {
    /// The `[verification]` section: trend ids T1 … T14.
    fn validate(&self, c: &Checker) -> Result<Vec<String>> {
        for (i, t) in self.required.iter().enumerate() {
            let ok = t
                .strip_prefix('T')
                .and_then(|n| n.parse::<u32>().ok())
                .is_some_and(|n| (1..=14).contains(&n));
            if !ok {
                return Err(c.fail(
                    &format!("verification.required[{i}]"),
                    t,
                    "must name a trend T1 … T14",
                ));
            }
        }
        Ok(self.required.clone())
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawAnalysis {
    rose_bin_width_deg: f64,
}

impl RawAnalysis {
    /// The `[analysis]` section.
    fn validate(&self, c: &Checker) -> Result<Analysis> {
        let w = self.rose_bin_width_deg;
        if !(w.is_finite()
            && w > 0.0
            && w <= 90.0
            && ((180.0 / w) - (180.0 / w).round()).abs() < 1e-9)
        {
            return Err(c.fail(
                "analysis.rose_bin_width_deg",
                w,
                "must divide 180 into whole bins (0 < w <= 90)",
            ));
        }
        Ok(Analysis {
            rose_bin_width_deg: w,
        })
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawSpecimen {
    ucs_width_mm: f64,
    ucs_height_mm: f64,
    brazilian_diameter_mm: f64,
}

impl RawSpecimen {
    /// The `[specimen]` section, SI.
    fn validate(&self, c: &Checker) -> Result<Specimen> {
        let side = |field: &str, v: f64| c.within(field, v, SPECIMEN_RANGE_MM, "mm");
        Ok(Specimen {
            ucs_width: mm(side("specimen.ucs_width_mm", self.ucs_width_mm)?),
            ucs_height: mm(side("specimen.ucs_height_mm", self.ucs_height_mm)?),
            brazilian_diameter: mm(side(
                "specimen.brazilian_diameter_mm",
                self.brazilian_diameter_mm,
            )?),
        })
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawParticles {
    radius_min_mm: f64,
    radius_ratio: f64,
    porosity: f64,
    density_kg_m3: f64,
    installation_gap_ratio: f64,
    #[serde(default)]
    bonding_gap_ratio: Option<f64>,
    #[serde(default)]
    far_pairs: FarPairs,
    #[serde(default)]
    resolution_limited: bool,
}

impl RawParticles {
    /// The `[particles]` section, SI; the largest ball must be small against the specimen.
    fn validate(&self, c: &Checker, specimen: &Specimen) -> Result<Particles> {
        let p = self;
        if !(p.radius_min_mm.is_finite() && p.radius_min_mm >= 1e-3) {
            return Err(c.fail(
                "particles.radius_min_mm",
                p.radius_min_mm,
                "must be >= 0.001 mm (a micrometre)",
            ));
        }
        let radius_min = mm(p.radius_min_mm);
        if !(p.radius_ratio.is_finite() && p.radius_ratio >= 1.0) {
            return Err(c.fail(
                "particles.radius_ratio",
                p.radius_ratio,
                "must be >= 1 (R_max / R_min)",
            ));
        }
        let particles = Particles {
            radius_min,
            radius_ratio: p.radius_ratio,
            porosity: c.open_unit("particles.porosity", p.porosity)?,
            density: {
                let v = p.density_kg_m3;
                if !(v.is_finite() && (DENSITY_RANGE.0..=DENSITY_RANGE.1).contains(&v)) {
                    return Err(c.fail(
                        "particles.density_kg_m3",
                        v,
                        &format!(
                            "must be in [{}, {}] kg/m³ (a rock's grains)",
                            DENSITY_RANGE.0, DENSITY_RANGE.1
                        ),
                    ));
                }
                v
            },
            installation_gap_ratio: c
                .non_negative("particles.installation_gap_ratio", p.installation_gap_ratio)?,
            microstructure: p.microstructure(c)?,
            resolution_limited: p.resolution_limited,
        };
        let smallest_side = specimen
            .ucs_width
            .min(specimen.ucs_height)
            .min(specimen.brazilian_diameter);
        if particles.radius_max() * 10.0 > smallest_side {
            return Err(c.fail(
                "particles.radius_min_mm",
                p.radius_min_mm,
                "too coarse: the largest ball must be at most 1/10 of the smallest specimen dimension",
            ));
        }
        Ok(particles)
    }

    /// The flat-jointed microstructure by distance: `far_pairs` other than `bonded` needs a
    /// `bonding_gap_ratio` within the installation gap, and a bonding gap needs `far_pairs`.
    fn microstructure(&self, c: &Checker) -> Result<Microstructure> {
        match (self.far_pairs, self.bonding_gap_ratio) {
            (FarPairs::Bonded, None) => Ok(Microstructure::default()),
            (FarPairs::Bonded, Some(v)) => Err(c.fail(
                "particles.bonding_gap_ratio",
                v,
                "needs particles.far_pairs = \"slit\" or \"gapped\" (with \"bonded\" every installed pair is bonded)",
            )),
            (_, None) => Err(c.fail(
                "particles.far_pairs",
                format!("{:?}", self.far_pairs).to_lowercase(),
                "needs particles.bonding_gap_ratio (the gap below which a pair is bonded)",
            )),
            (far_pairs, Some(v)) => {
                let v = c.non_negative("particles.bonding_gap_ratio", v)?;
                if v > self.installation_gap_ratio {
                    return Err(c.fail(
                        "particles.bonding_gap_ratio",
                        v,
                        &format!(
                            "must be <= particles.installation_gap_ratio ({})",
                            self.installation_gap_ratio
                        ),
                    ));
                }
                Ok(Microstructure {
                    bonding_gap_ratio: v,
                    far_pairs,
                })
            }
        }
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawTessellation {
    domain_margin_mm: f64,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawMineral {
    name: String,
    short: String,
    area_fraction: f64,
    seed_diameter_min_mm: f64,
    seed_diameter_max_mm: f64,
    fj_emod_gpa: f64,
    fj_kratio: f64,
    fj_friction: f64,
    fj_elements: u32,
    fj_cohesion_mpa: f64,
    fj_friction_angle_deg: f64,
    fj_tensile_mpa: f64,
    #[serde(default)]
    fj_slit_fraction: f64,
    #[serde(default)]
    fj_gapped_fraction: f64,
    #[serde(default)]
    fj_initial_gap_ratio: f64,
    #[serde(default = "one")]
    fj_radius_multiplier: f64,
}

/// The `[[minerals]]` tables, SI, checked against one another (unique names, fractions summing to 1)
/// and against the specimen (a grain must fit inside it).
fn validate_minerals(c: &Checker, raw: &[RawMineral], smallest_side: f64) -> Result<Vec<Mineral>> {
    if raw.is_empty() || raw.len() > 16 {
        return Err(c.fail("minerals", raw.len(), "need 1 to 16 minerals"));
    }
    let mut minerals: Vec<Mineral> = Vec::with_capacity(raw.len());
    for (i, m) in raw.iter().enumerate() {
        check_labels(c, i, m, &minerals)?;
        minerals.push(validate_mineral(c, i, m, smallest_side)?);
    }
    let fraction_sum: f64 = minerals.iter().map(|m| m.area_fraction).sum();
    if (fraction_sum - 1.0).abs() > 1e-6 {
        return Err(c.fail(
            "minerals[*].area_fraction",
            format!("sum {fraction_sum}"),
            "area fractions must sum to 1 within 1e-6",
        ));
    }
    Ok(minerals)
}

/// Mineral `i`'s name and short label: non-empty, printable where they are used, and unlike
/// those of the minerals before it.
fn check_labels(c: &Checker, i: usize, m: &RawMineral, before: &[Mineral]) -> Result<()> {
    let f = |name: &str| format!("minerals[{i}].{name}");
    if m.short.is_empty() || m.name.is_empty() {
        return Err(c.fail(&f("short"), &m.short, "name and short must be non-empty"));
    }
    // The short label names a DXF layer and a table column; the name is printed in tables and
    // the report, so neither may carry a line break, a delimiter or a path separator.
    if m.short.len() > 8 || !m.short.chars().all(|ch| ch.is_ascii_alphanumeric()) {
        return Err(c.fail(
            &f("short"),
            format!("{:?}", m.short),
            "must be 1 to 8 ASCII letters or digits (it names a DXF layer and table columns)",
        ));
    }
    if m.name.chars().count() > 40
        || !m
            .name
            .chars()
            .all(|ch| ch.is_alphanumeric() || " -_().'".contains(ch))
    {
        return Err(c.fail(
            &f("name"),
            format!("{:?}", m.name),
            "must be at most 40 letters, digits, spaces and - _ ( ) . '",
        ));
    }
    if before.iter().any(|o| o.short == m.short) {
        return Err(c.fail(&f("short"), &m.short, "must be unique"));
    }
    if before.iter().any(|o| o.name == m.name) {
        return Err(c.fail(&f("name"), &m.name, "must be unique"));
    }
    Ok(())
}

/// Mineral `i`'s table in SI, each field in its range (a grain must fit in `smallest_side` [m]).
fn validate_mineral(c: &Checker, i: usize, m: &RawMineral, smallest_side: f64) -> Result<Mineral> {
    let f = |name: &str| format!("minerals[{i}].{name}");
    let area_fraction = c.unit_right(&f("area_fraction"), m.area_fraction)?;
    let dmin = c.positive(&f("seed_diameter_min_mm"), m.seed_diameter_min_mm)?;
    let dmax = c.positive(&f("seed_diameter_max_mm"), m.seed_diameter_max_mm)?;
    if dmax < dmin {
        return Err(c.fail(
            &f("seed_diameter_max_mm"),
            dmax,
            &format!("must be >= seed_diameter_min_mm ({dmin})"),
        ));
    }
    if mm(dmax) > smallest_side {
        return Err(c.fail(
            &f("seed_diameter_max_mm"),
            dmax,
            &format!(
                "larger than the specimen: a grain must fit inside its smallest dimension ({} mm)",
                smallest_side * 1e3
            ),
        ));
    }
    if !(1..=crate::contact::flat_joint::MAX_ELEMENTS as u32).contains(&m.fj_elements) {
        return Err(c.fail(&f("fj_elements"), m.fj_elements, "must be in 1..=4"));
    }
    let mineral = Mineral {
        name: m.name.clone(),
        short: m.short.clone(),
        area_fraction,
        seed_diameter_min: mm(dmin),
        seed_diameter_max: mm(dmax),
        fj_emod: gpa(c.modulus_gpa(&f("fj_emod_gpa"), m.fj_emod_gpa)?),
        fj_kratio: c.kratio(&f("fj_kratio"), m.fj_kratio)?,
        fj_friction: c.non_negative(&f("fj_friction"), m.fj_friction)?,
        fj_elements: m.fj_elements,
        fj_cohesion: mpa(c.non_negative(&f("fj_cohesion_mpa"), m.fj_cohesion_mpa)?),
        fj_friction_angle: c.angle_deg(
            &f("fj_friction_angle_deg"),
            m.fj_friction_angle_deg,
            90.0,
        )?,
        fj_tensile: mpa(c.non_negative(&f("fj_tensile_mpa"), m.fj_tensile_mpa)?),
        fj_slit_fraction: c.fraction(&f("fj_slit_fraction"), m.fj_slit_fraction)?,
        fj_gapped_fraction: c.fraction(&f("fj_gapped_fraction"), m.fj_gapped_fraction)?,
        fj_initial_gap_ratio: c.non_negative(&f("fj_initial_gap_ratio"), m.fj_initial_gap_ratio)?,
        fj_radius_multiplier: {
            let v = m.fj_radius_multiplier;
            if !(v.is_finite() && v > 0.0 && v <= 2.0) {
                return Err(c.fail(&f("fj_radius_multiplier"), v, "must be in (0, 2]"));
            }
            v
        },
    };
    if m.fj_slit_fraction + m.fj_gapped_fraction > 1.0 {
        return Err(c.fail(
            &f("fj_gapped_fraction"),
            m.fj_gapped_fraction,
            &format!(
                "slit + gapped fractions must be <= 1 (fj_slit_fraction = {})",
                m.fj_slit_fraction
            ),
        ));
    }
    if m.fj_gapped_fraction > 0.0 && m.fj_initial_gap_ratio <= 0.0 {
        return Err(c.fail(
            &f("fj_initial_gap_ratio"),
            m.fj_initial_gap_ratio,
            "must be > 0 when fj_gapped_fraction > 0 (a gapped joint starts open)",
        ));
    }
    Ok(mineral)
}

fn one() -> f64 {
    1.0
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawGrainBoundary {
    alpha_emod: f64,
    alpha_kratio: f64,
    alpha_cohesion: f64,
    alpha_tensile: f64,
    alpha_friction_angle: f64,
    sj_friction: f64,
    sj_dilation_angle_deg: f64,
    #[serde(default)]
    kinematics: BoundaryKinematics,
    #[serde(default)]
    kratio: Option<f64>,
}

impl RawGrainBoundary {
    /// The `[grain_boundary]` section; every boundary friction angle must stay below 90°.
    fn validate(&self, c: &Checker, minerals: &[Mineral]) -> Result<GrainBoundary> {
        let g = self;
        let grain_boundary = GrainBoundary {
            alpha_emod: c.within(
                "grain_boundary.alpha_emod",
                g.alpha_emod,
                ALPHA_STIFFNESS_RANGE,
                "a boundary's modulus as a multiple of its grains'",
            )?,
            alpha_kratio: c.within(
                "grain_boundary.alpha_kratio",
                g.alpha_kratio,
                ALPHA_STIFFNESS_RANGE,
                "a boundary's k_n/k_s as a multiple of its grains'",
            )?,
            alpha_cohesion: c.alpha_strength("grain_boundary.alpha_cohesion", g.alpha_cohesion)?,
            alpha_tensile: c.alpha_strength("grain_boundary.alpha_tensile", g.alpha_tensile)?,
            alpha_friction_angle: c.alpha_strength(
                "grain_boundary.alpha_friction_angle",
                g.alpha_friction_angle,
            )?,
            sj_friction: c.non_negative("grain_boundary.sj_friction", g.sj_friction)?,
            sj_dilation_angle: c.angle_deg(
                "grain_boundary.sj_dilation_angle_deg",
                g.sj_dilation_angle_deg,
                90.0,
            )?,
            kinematics: g.kinematics,
            kratio: g
                .kratio
                .map(|v| c.kratio("grain_boundary.kratio", v))
                .transpose()?,
        };
        for (i, m) in minerals.iter().enumerate() {
            for n in &minerals[i..] {
                let fa = 0.5 * (m.fj_friction_angle + n.fj_friction_angle) * g.alpha_friction_angle;
                if fa >= std::f64::consts::FRAC_PI_2 {
                    return Err(c.fail(
                        "grain_boundary.alpha_friction_angle",
                        g.alpha_friction_angle,
                        &format!(
                            "gives a {}-{} boundary friction angle >= 90°",
                            m.short, n.short
                        ),
                    ));
                }
            }
        }
        Ok(grain_boundary)
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawDefaultContact {
    kratio: f64,
    friction: f64,
    #[serde(default)]
    model: NewContactModel,
}

impl RawDefaultContact {
    /// The `[default_contact]` section.
    fn validate(&self, c: &Checker) -> Result<DefaultContact> {
        Ok(DefaultContact {
            kratio: c.kratio("default_contact.kratio", self.kratio)?,
            friction: c.non_negative("default_contact.friction", self.friction)?,
            model: self.model,
        })
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawSweep {
    aspect_ratios: Vec<f64>,
    orientations_deg: Vec<f64>,
}

impl RawSweep {
    /// The `[sweep]` section: non-empty, in range, no duplicates.
    fn validate(&self, c: &Checker) -> Result<Sweep> {
        let s = self;
        if s.aspect_ratios.is_empty() {
            return Err(c.fail(
                "sweep.aspect_ratios",
                "[]",
                "needs at least one aspect ratio",
            ));
        }
        if s.orientations_deg.is_empty() {
            return Err(c.fail(
                "sweep.orientations_deg",
                "[]",
                "needs at least one orientation",
            ));
        }
        for (i, &a) in s.aspect_ratios.iter().enumerate() {
            if !(a.is_finite() && (1.0..=10.0).contains(&a)) {
                return Err(c.fail(
                    &format!("sweep.aspect_ratios[{i}]"),
                    a,
                    "must be in [1, 10]",
                ));
            }
        }
        let mut orientations = Vec::new();
        for (i, &o) in s.orientations_deg.iter().enumerate() {
            orientations.push(c.angle_deg(&format!("sweep.orientations_deg[{i}]"), o, 180.0)?);
        }
        for (name, list) in [
            ("sweep.aspect_ratios", &s.aspect_ratios),
            ("sweep.orientations_deg", &s.orientations_deg),
        ] {
            for (i, v) in list.iter().enumerate() {
                if list[..i].contains(v) {
                    return Err(c.fail(&format!("{name}[{i}]"), *v, "duplicate value"));
                }
            }
        }
        Ok(Sweep {
            aspect_ratios: s.aspect_ratios.clone(),
            orientations,
            orientations_deg: s.orientations_deg.clone(),
        })
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawLoading {
    platen_velocity_m_s: f64,
    ramp_steps: u64,
    local_damping: f64,
    timestep_safety: f64,
    stop_fraction: f64,
    max_axial_strain: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    fast_phase: Option<RawFastPhase>,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawFastPhase {
    velocity_factor: f64,
    until_crack_fraction: f64,
}

/// Fast-phase velocity factors allowed: above 1 (1 is no fast phase), at most 16 (beyond, the
/// ramp down from it is itself a jolt).
const FAST_FACTOR_RANGE: (f64, f64) = (1.0, 16.0);

impl RawFastPhase {
    fn validate(&self, c: &Checker) -> Result<FastPhase> {
        let f = self.velocity_factor;
        if !(f.is_finite() && f > FAST_FACTOR_RANGE.0 && f <= FAST_FACTOR_RANGE.1) {
            return Err(c.fail(
                "loading.fast_phase.velocity_factor",
                f,
                "must be in (1, 16]",
            ));
        }
        Ok(FastPhase {
            velocity_factor: f,
            until_crack_fraction: c.fraction(
                "loading.fast_phase.until_crack_fraction",
                self.until_crack_fraction,
            )?,
        })
    }
}

impl RawLoading {
    /// The `[loading]` section, SI.
    fn validate(&self, c: &Checker) -> Result<Loading> {
        let l = self;
        let loading = Loading {
            platen_velocity: c.positive("loading.platen_velocity_m_s", l.platen_velocity_m_s)?,
            ramp_steps: if l.ramp_steps <= MAX_RAMP_STEPS {
                l.ramp_steps
            } else {
                return Err(c.fail(
                    "loading.ramp_steps",
                    l.ramp_steps,
                    &format!("must be <= {MAX_RAMP_STEPS} (the ramp alone would take days)"),
                ));
            },
            local_damping: {
                let v = l.local_damping;
                if !(v.is_finite() && (0.0..1.0).contains(&v)) {
                    return Err(c.fail("loading.local_damping", v, "must be in [0, 1)"));
                }
                v
            },
            timestep_safety: c.unit_right("loading.timestep_safety", l.timestep_safety)?,
            stop_fraction: c.open_unit("loading.stop_fraction", l.stop_fraction)?,
            max_axial_strain: c.open_unit("loading.max_axial_strain", l.max_axial_strain)?,
            fast_phase: l.fast_phase.as_ref().map(|f| f.validate(c)).transpose()?,
        };
        if loading.platen_velocity > VELOCITY_RANGE.1 {
            return Err(c.fail(
                "loading.platen_velocity_m_s",
                l.platen_velocity_m_s,
                "must be <= 1 m/s (quasi-static loading)",
            ));
        }
        if loading.platen_velocity < VELOCITY_RANGE.0 {
            return Err(c.fail(
                "loading.platen_velocity_m_s",
                l.platen_velocity_m_s,
                &format!(
                    "must be >= {} m/s (slower only multiplies the steps: 0.003 m/s is already quasi-static at R_min 0.15 mm)",
                    VELOCITY_RANGE.0
                ),
            ));
        }
        Ok(loading)
    }
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct RawCalibration {
    young_modulus_gpa: f64,
    young_modulus_tolerance_gpa: f64,
    poisson_ratio: f64,
    poisson_ratio_tolerance: f64,
    ucs_mpa: f64,
    ucs_tolerance_mpa: f64,
    tensile_strength_mpa: f64,
    tensile_strength_tolerance_mpa: f64,
    max_iterations: u32,
}

impl RawCalibration {
    /// The `[calibration]` section (Table 2 targets), SI.
    fn validate(&self, c: &Checker) -> Result<Calibration> {
        let k = self;
        Ok(Calibration {
            young_modulus: gpa(c.positive("calibration.young_modulus_gpa", k.young_modulus_gpa)?),
            young_modulus_tolerance: gpa(c.positive(
                "calibration.young_modulus_tolerance_gpa",
                k.young_modulus_tolerance_gpa,
            )?),
            poisson_ratio: c.open_unit("calibration.poisson_ratio", k.poisson_ratio)?,
            poisson_ratio_tolerance: c.positive(
                "calibration.poisson_ratio_tolerance",
                k.poisson_ratio_tolerance,
            )?,
            ucs: mpa(c.positive("calibration.ucs_mpa", k.ucs_mpa)?),
            ucs_tolerance: mpa(c.positive("calibration.ucs_tolerance_mpa", k.ucs_tolerance_mpa)?),
            tensile_strength: mpa(
                c.positive("calibration.tensile_strength_mpa", k.tensile_strength_mpa)?
            ),
            tensile_strength_tolerance: mpa(c.positive(
                "calibration.tensile_strength_tolerance_mpa",
                k.tensile_strength_tolerance_mpa,
            )?),
            max_iterations: {
                if !(1..=100).contains(&k.max_iterations) {
                    return Err(c.fail(
                        "calibration.max_iterations",
                        k.max_iterations,
                        "must be in 1..=100",
                    ));
                }
                k.max_iterations
            },
        })
    }
}

// ------------------------------------------------------------------------------------------------
// Validated study (SI).

/// Ball densities accepted [kg/m³]: from the lightest to the heaviest rock-forming minerals, with
/// room on both sides; outside it the time step (∝ √density) leaves the range the protocols are
/// tuned for.
pub const DENSITY_RANGE: (f64, f64) = (500.0, 25_000.0);

/// Specimen sides accepted [mm]: from a thin section to a block of 10 m.
pub const SPECIMEN_RANGE_MM: (f64, f64) = (0.1, 1e4);

/// Contact moduli accepted [GPa]: from a soft sediment's to above diamond's. A larger one only
/// shrinks the time step (∝ 1/√E) until a test takes years.
pub const EMOD_RANGE_GPA: (f64, f64) = (0.1, 2000.0);

/// Normal-to-shear stiffness ratios κ = k_n/k_s accepted [-]: rock models use 1–5. Below 0.1 the
/// shear spring dominates the time step (a κ of 1e-300 gave a NaN position at step 0).
pub const KRATIO_RANGE: (f64, f64) = (0.1, 20.0);

/// Grain-boundary stiffness multipliers α_emod, α_kratio accepted [-]: a boundary ten times
/// softer or stiffer than its grains is already far outside the GBM literature.
pub const ALPHA_STIFFNESS_RANGE: (f64, f64) = (0.01, 10.0);

/// Largest grain-boundary strength multiplier α_c, α_t, α_φ accepted [-] (0 means no strength).
pub const ALPHA_STRENGTH_MAX: f64 = 10.0;

/// Platen velocities accepted [m/s]: above 1 m/s a test is dynamic; below 1e-5 m/s it is no more
/// quasi-static, only up to 300 times longer than at the paper's 0.003 m/s.
pub const VELOCITY_RANGE: (f64, f64) = (1e-5, 1.0);

/// Largest study file read [B].
pub const MAX_STUDY_BYTES: u64 = 1 << 20;

/// Longest velocity ramp accepted [steps]: 10⁷ steps of a 10⁴-ball specimen already take hours.
pub const MAX_RAMP_STEPS: u64 = 10_000_000;

/// A validated study, all values SI.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Study {
    /// Study name: names `figures/<name>/` and `paper/<name>/`.
    pub name: String,
    /// Master seed of every random stream.
    pub seed: u64,
    /// Independent replicas (different packings and tessellations).
    pub replicas: u32,
    /// Specimen geometry.
    pub specimen: Specimen,
    /// Particle size law and packing.
    pub particles: Particles,
    /// Margin around the rotated specimen box that the mineral seeds cover [m].
    pub domain_margin: f64,
    /// Minerals, in file order (index = mineral id).
    pub minerals: Vec<Mineral>,
    /// Grain-boundary (smooth-joint) attenuation rule.
    pub grain_boundary: GrainBoundary,
    /// Linear model for contacts created during a test.
    pub default_contact: DefaultContact,
    /// The sweep of the orientation study.
    pub sweep: Sweep,
    /// Loading protocol.
    pub loading: Loading,
    /// Calibration targets (Table 2).
    pub calibration: Calibration,
    /// Analysis settings.
    pub analysis: Analysis,
    /// Trends (T1–T14) that `gbm2d verify` requires to be reproduced.
    pub required_trends: Vec<String>,
    /// Confining stresses of the biaxial tests that give the model's friction angle [Pa].
    pub confining_stresses: Vec<f64>,
    /// Optional extra outputs. Left out of the serialized study while off, so that a study
    /// without them keeps its digest and the report its key (see the cache doc, `pipeline`).
    #[serde(default, skip_serializing_if = "Export::is_off")]
    pub export: Export,
}

/// Optional extra outputs.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
pub struct Export {
    /// States of each UCS test written between its start and its stop, besides the peak and the
    /// stop, for a ParaView `.pvd` time series: at least this many, at most twice as many (the
    /// test's length is not known in advance; 0: none) [-].
    pub ucs_series_states: u32,
}

impl Export {
    /// Whether every extra output is off.
    pub fn is_off(&self) -> bool {
        *self == Export::default()
    }
}

/// Analysis settings.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Analysis {
    /// Rose-diagram bin width; divides 180° [deg].
    pub rose_bin_width_deg: f64,
}

/// Specimen dimensions.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Specimen {
    /// UCS specimen width [m].
    pub ucs_width: f64,
    /// UCS specimen height [m].
    pub ucs_height: f64,
    /// Brazilian disc diameter [m].
    pub brazilian_diameter: f64,
}

/// Particle size law and packing target.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Particles {
    /// Minimum ball radius [m].
    pub radius_min: f64,
    /// R_max / R_min [-].
    pub radius_ratio: f64,
    /// Target 2D porosity of the packing [-].
    pub porosity: f64,
    /// Ball density [kg/m³].
    pub density: f64,
    /// Installation gap g_i as a fraction of min(R1, R2) [-].
    pub installation_gap_ratio: f64,
    /// Which installed pairs are bonded, by their gap (off: all of them). Left out of the
    /// serialized study while off, so that a study without it keeps its digest.
    #[serde(default, skip_serializing_if = "Microstructure::is_off")]
    pub microstructure: Microstructure,
    /// The resolution ladder (README) found this R_min too coarse: the report labels the study's
    /// results resolution-limited.
    pub resolution_limited: bool,
}

impl Particles {
    /// Maximum ball radius [m].
    pub fn radius_max(&self) -> f64 {
        self.radius_min * self.radius_ratio
    }

    /// Mean ball area with radii uniform on [a, b] = [R_min, R_max]: π(a² + ab + b²)/3 [m²].
    pub fn mean_ball_area(&self) -> f64 {
        let (a, b) = (self.radius_min, self.radius_max());
        std::f64::consts::PI * (a * a + a * b + b * b) / 3.0
    }

    /// Expected balls in `area` [m²]: (1 − porosity) × area / mean ball area [-].
    pub fn balls_in(&self, area: f64) -> f64 {
        (1.0 - self.porosity) * area / self.mean_ball_area()
    }
}

/// One mineral: grain geometry and flat-joint micro-parameters.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Mineral {
    /// Full name.
    pub name: String,
    /// Short label (AF, Pl, Q, Bt).
    pub short: String,
    /// Target area fraction [-].
    pub area_fraction: f64,
    /// Smallest seed diameter [m].
    pub seed_diameter_min: f64,
    /// Largest seed diameter [m].
    pub seed_diameter_max: f64,
    /// Flat-joint effective modulus E* [Pa].
    pub fj_emod: f64,
    /// Flat-joint normal-to-shear stiffness ratio κ* [-].
    pub fj_kratio: f64,
    /// Flat-joint friction coefficient μ [-].
    pub fj_friction: f64,
    /// Elements per flat-joint interface N [-].
    pub fj_elements: u32,
    /// Flat-joint cohesion c [Pa].
    pub fj_cohesion: f64,
    /// Flat-joint friction angle φ [rad].
    pub fj_friction_angle: f64,
    /// Flat-joint tensile strength σ_c [Pa] (starting value; calibrated).
    pub fj_tensile: f64,
    /// Fraction of flat joints installed slit (unbonded, touching) φ_S [-].
    pub fj_slit_fraction: f64,
    /// Fraction installed gapped (unbonded, initial gap g_0) φ_G [-]; bonded φ_B = 1 − φ_S − φ_G.
    pub fj_gapped_fraction: f64,
    /// Initial gap of gapped joints as a fraction of min(R1, R2): g_0 = ratio · min(R1, R2) [-].
    pub fj_initial_gap_ratio: f64,
    /// Radius multiplier λ: interface half-length λ min(R1, R2) [-].
    pub fj_radius_multiplier: f64,
}

/// Smooth-joint values are α × the mean of the two minerals' values.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct GrainBoundary {
    /// α_E [-].
    pub alpha_emod: f64,
    /// α_k (multiplies the stiffness ratio) [-].
    pub alpha_kratio: f64,
    /// α_coh [-].
    pub alpha_cohesion: f64,
    /// α_ten [-].
    pub alpha_tensile: f64,
    /// α_fa [-].
    pub alpha_friction_angle: f64,
    /// Smooth-joint friction coefficient [-].
    pub sj_friction: f64,
    /// Smooth-joint dilation angle ψ [rad].
    pub sj_dilation_angle: f64,
    /// The law of the boundary contacts (left out of serialisations while `smooth`).
    #[serde(default, skip_serializing_if = "BoundaryKinematics::is_smooth")]
    pub kinematics: BoundaryKinematics,
    /// The boundary contacts' own normal-to-shear stiffness ratio κ, in place of α_k × the mean
    /// of the two minerals' (calibrated) κ*; `None`: the α_k rule [-].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kratio: Option<f64>,
}

/// Model of contacts created during a test.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct DefaultContact {
    /// Normal-to-shear stiffness ratio [-].
    pub kratio: f64,
    /// Friction coefficient [-].
    pub friction: f64,
    /// Their law (left out of serialisations while `linear`).
    #[serde(default, skip_serializing_if = "NewContactModel::is_linear")]
    pub model: NewContactModel,
}

/// Potyondy's flat-jointed microstructure by distance: of the pairs installed within the
/// installation gap, those whose surface gap exceeds `bonding_gap_ratio`·min(R1, R2) are
/// installed unbonded (`far_pairs`), so they add compression, friction and interlocking but no
/// tension; the nearer ones keep the random bonded/gapped/slit draw of their mineral.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq)]
pub struct Microstructure {
    /// Bonding gap over min(R1, R2) [-].
    pub bonding_gap_ratio: f64,
    /// How the farther pairs are installed (`bonded`: off, every pair by its draw).
    pub far_pairs: FarPairs,
}

impl Microstructure {
    /// Whether every installed pair is bonded by its draw (today's model).
    pub fn is_off(&self) -> bool {
        self.far_pairs == FarPairs::Bonded
    }

    /// Whether a pair of radii r1, r2 [m] with surface gap `gap` [m] at installation is far.
    pub fn is_far(&self, gap: f64, r1: f64, r2: f64) -> bool {
        !self.is_off() && gap > self.bonding_gap_ratio * r1.min(r2)
    }
}

/// Installation of the pairs beyond the bonding gap.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FarPairs {
    /// Bonded like the near ones (no distance rule).
    #[default]
    Bonded,
    /// Unbonded and touching (g_0 = 0): compression and friction at once, never tension.
    Slit,
    /// Unbonded with their real gap as g_0: nothing until the gap closes.
    Gapped,
}

/// The law of grain-boundary contacts.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BoundaryKinematics {
    /// Smooth joints (the paper): frictional planes along the boundary, no rolling resistance.
    #[default]
    Smooth,
    /// Flat joints with the attenuated boundary values (rolling resistance; a stated departure
    /// from the paper).
    Flat,
}

impl BoundaryKinematics {
    /// Whether boundaries are smooth joints (the default).
    pub fn is_smooth(&self) -> bool {
        *self == BoundaryKinematics::Smooth
    }
}

/// The law of contacts created during a test.
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum NewContactModel {
    /// Linear point contacts (physics.md §5).
    #[default]
    Linear,
    /// Unbonded flat joints (Itasca's 2D rock-testing example): compression, friction and the
    /// rolling resistance of their interface.
    FlatJoint,
}

impl NewContactModel {
    /// Whether new contacts are linear (the default).
    pub fn is_linear(&self) -> bool {
        *self == NewContactModel::Linear
    }
}

/// The orientation study's sweep.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Sweep {
    /// Grain aspect ratios R [-].
    pub aspect_ratios: Vec<f64>,
    /// Grain orientations θ from the loading axis [rad].
    pub orientations: Vec<f64>,
    /// The same orientations as written in the study file [deg] (labels and cache keys).
    pub orientations_deg: Vec<f64>,
}

/// Loading protocol.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Loading {
    /// Speed of each platen [m/s].
    pub platen_velocity: f64,
    /// Steps over which the platen velocity ramps up [-].
    pub ramp_steps: u64,
    /// Local damping coefficient α [-].
    pub local_damping: f64,
    /// Timestep safety factor f_s [-].
    pub timestep_safety: f64,
    /// Stop when the stress falls below this fraction of the peak [-].
    pub stop_fraction: f64,
    /// Hard axial-strain limit [-].
    pub max_axial_strain: f64,
    /// A faster first phase while the specimen is intact (`[loading.fast_phase]`); absent, left
    /// out of serialisations, so the cache keys of studies without it do not change.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fast_phase: Option<FastPhase>,
}

/// Loading controlled by the specimen's activity (issue 32): the platens move at
/// `velocity_factor` × the platen velocity while the specimen is intact and slow down to the
/// platen velocity over the loading's ramp steps as soon as its cracks (broken bond elements)
/// first reach `until_crack_fraction` × the bond elements it had when the test began (0: the first
/// crack). The modulus window and the peak then lie in the slow phase when cracking starts early
/// enough; the paired rule decides whether it does (`examples/fast_phase.rs`).
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct FastPhase {
    /// Speed of the fast phase over the platen velocity, in (1, 16] [-].
    pub velocity_factor: f64,
    /// Cracks over the initial bond elements that end the fast phase, in [0, 1] [-].
    pub until_crack_fraction: f64,
}

/// Calibration targets: Table 2 (experiment) with its ±.
#[derive(Debug, Clone, Copy, Serialize, Deserialize, PartialEq)]
pub struct Calibration {
    /// Young's modulus [Pa].
    pub young_modulus: f64,
    /// Its tolerance [Pa].
    pub young_modulus_tolerance: f64,
    /// Poisson's ratio [-].
    pub poisson_ratio: f64,
    /// Its tolerance [-].
    pub poisson_ratio_tolerance: f64,
    /// UCS [Pa].
    pub ucs: f64,
    /// Its tolerance [Pa].
    pub ucs_tolerance: f64,
    /// Brazilian tensile strength [Pa].
    pub tensile_strength: f64,
    /// Its tolerance [Pa].
    pub tensile_strength_tolerance: f64,
    /// Iteration limit [-].
    pub max_iterations: u32,
}

impl Sweep {
    /// The largest aspect ratio of the sweep, at least 1 (the isotropic calibration case) [-].
    pub fn largest_aspect_ratio(&self) -> f64 {
        self.aspect_ratios.iter().copied().fold(1.0, f64::max)
    }
}

impl Study {
    /// The embedded quick study.
    pub fn quick() -> Study {
        Study::parse(QUICK_STUDY, EMBEDDED_NAME).expect("the embedded quick study is valid")
    }

    /// Read and validate a study file.
    pub fn load(path: &Path) -> Result<Study> {
        use std::io::Read as _;
        let cannot = |e: String| Error::Usage {
            what: format!("cannot read study file {}: {e}", path.display()),
        };
        // Read at most one byte past the cap: `/dev/zero` or a mistyped huge file is refused at
        // once instead of growing in memory.
        let mut bytes = Vec::new();
        std::fs::File::open(path)
            .and_then(|f| f.take(MAX_STUDY_BYTES + 1).read_to_end(&mut bytes))
            .map_err(|e| cannot(e.to_string()))?;
        if bytes.len() as u64 > MAX_STUDY_BYTES {
            return Err(cannot(format!(
                "larger than {} KiB (a study file is a few KiB of TOML)",
                MAX_STUDY_BYTES / 1024
            )));
        }
        let text = String::from_utf8(bytes).map_err(|e| cannot(format!("not UTF-8 text ({e})")))?;
        Study::parse(&text, &path.display().to_string())
    }

    /// Parse and validate study text; `source_name` is used in messages.
    pub fn parse(text: &str, source_name: &str) -> Result<Study> {
        let de = toml::Deserializer::parse(text).map_err(|e| {
            Error::config(
                source_name,
                locate(text, e.span()),
                None,
                one_line(e.message()),
            )
        })?;
        let raw: RawStudy = serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let path = match e.inner().span() {
                Some(span) if path == "." => locate(text, Some(span)),
                Some(span) => format!("{path}, {}", locate(text, Some(span))),
                None => path,
            };
            Error::config(source_name, path, None, one_line(e.inner().message()))
        })?;
        validate(raw, source_name)
    }

    /// Indices of (mineral a, mineral b) for grain-boundary group `g` (a ≤ b), in the order
    /// AA, AB, AC, AD, BB, ... — n(n+1)/2 groups.
    pub fn boundary_pairs(&self) -> Vec<(usize, usize)> {
        boundary_pairs(self.minerals.len())
    }

    /// Per mineral: the seed-diameter range (min, max) [m].
    pub fn seed_diameters(&self) -> Vec<(f64, f64)> {
        self.minerals
            .iter()
            .map(|m| (m.seed_diameter_min, m.seed_diameter_max))
            .collect()
    }

    /// Per mineral: the target area fraction [-].
    pub fn area_fractions(&self) -> Vec<f64> {
        self.minerals.iter().map(|m| m.area_fraction).collect()
    }
}

/// Grain-boundary groups of `n` minerals: every unordered pair (a ≤ b) in index order.
pub fn boundary_pairs(n: usize) -> Vec<(usize, usize)> {
    let mut v = Vec::with_capacity(n * (n + 1) / 2);
    for a in 0..n {
        for b in a..n {
            v.push((a, b));
        }
    }
    v
}

/// "line L, column C" of a byte span's start, with the spanned text when it is a short one-line
/// snippet (the key of a "duplicate key"), or "(file)" without a span.
fn locate(text: &str, span: Option<std::ops::Range<usize>>) -> String {
    let Some(span) = span else {
        return "(file)".to_string();
    };
    let before = text.get(..span.start).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    match text.get(span).map(str::trim) {
        Some(s) if !s.is_empty() && s.len() <= 60 && !s.contains('\n') => {
            format!("line {line}, column {column} (`{s}`)")
        }
        _ => format!("line {line}, column {column}"),
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

struct Checker<'a> {
    source: &'a str,
}

/// A value as an error message shows it: floats far from 1 in exponent form (`1e-300`, not 300
/// digits), everything else as written.
trait Shown {
    fn shown(&self) -> String;
}

impl Shown for f64 {
    fn shown(&self) -> String {
        let a = self.abs();
        if a != 0.0 && a.is_finite() && !(1e-6..1e9).contains(&a) {
            format!("{self:e}")
        } else {
            self.to_string()
        }
    }
}

macro_rules! shown_as_written {
    ($($t:ty),*) => {$(impl Shown for $t {
        fn shown(&self) -> String {
            self.to_string()
        }
    })*};
}
shown_as_written!(u64, u32, usize, String, &String, &str);

impl Checker<'_> {
    fn fail(&self, field: &str, value: impl Shown, rule: &str) -> Error {
        Error::config(self.source, field, Some(value.shown()), rule)
    }
    fn positive(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.fail(field, v, "must be a finite number > 0"))
        }
    }
    fn non_negative(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.fail(field, v, "must be a finite number >= 0"))
        }
    }
    fn open_unit(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 && v < 1.0 {
            Ok(v)
        } else {
            Err(self.fail(field, v, "must be in (0, 1)"))
        }
    }
    fn fraction(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(self.fail(field, v, "must be in [0, 1]"))
        }
    }
    fn unit_right(&self, field: &str, v: f64) -> Result<f64> {
        if v.is_finite() && v > 0.0 && v <= 1.0 {
            Ok(v)
        } else {
            Err(self.fail(field, v, "must be in (0, 1]"))
        }
    }
    fn within(&self, field: &str, v: f64, (lo, hi): (f64, f64), what: &str) -> Result<f64> {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(self.fail(field, v, &format!("must be in [{lo}, {hi}] ({what})")))
        }
    }
    fn modulus_gpa(&self, field: &str, v: f64) -> Result<f64> {
        self.within(
            field,
            v,
            EMOD_RANGE_GPA,
            "GPa, a rock-forming mineral's contact modulus",
        )
    }
    fn kratio(&self, field: &str, v: f64) -> Result<f64> {
        self.within(field, v, KRATIO_RANGE, "k_n/k_s")
    }
    fn alpha_strength(&self, field: &str, v: f64) -> Result<f64> {
        self.within(
            field,
            v,
            (0.0, ALPHA_STRENGTH_MAX),
            "a boundary's strength as a multiple of its grains'",
        )
    }
    fn angle_deg(&self, field: &str, v: f64, hi: f64) -> Result<f64> {
        if v.is_finite() && (0.0..hi).contains(&v) {
            Ok(deg(v))
        } else {
            Err(self.fail(field, v, &format!("must be an angle in [0, {hi}) degrees")))
        }
    }
}

fn validate(r: RawStudy, source: &str) -> Result<Study> {
    let c = Checker { source };
    if r.name.is_empty()
        || !r
            .name
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_')
    {
        return Err(c.fail(
            "name",
            format!("{:?}", r.name),
            "must be non-empty and use only letters, digits, '-' and '_' (it names output folders)",
        ));
    }
    if r.replicas == 0 || r.replicas > 1000 {
        return Err(c.fail("replicas", r.replicas, "must be in 1..=1000"));
    }
    let specimen = r.specimen.validate(&c)?;
    let particles = r.particles.validate(&c, &specimen)?;
    let domain_margin = mm(c.within(
        "tessellation.domain_margin_mm",
        r.tessellation.domain_margin_mm,
        (0.0, SPECIMEN_RANGE_MM.1),
        "mm",
    )?);

    let smallest_side = specimen
        .ucs_width
        .min(specimen.ucs_height)
        .min(specimen.brazilian_diameter);
    let minerals = validate_minerals(&c, &r.minerals, smallest_side)?;
    // Sections in file order: the first broken rule is the one reported.
    Ok(Study {
        grain_boundary: r.grain_boundary.validate(&c, &minerals)?,
        default_contact: r.default_contact.validate(&c)?,
        sweep: r.sweep.validate(&c)?,
        loading: r.loading.validate(&c)?,
        calibration: r.calibration.validate(&c)?,
        analysis: r.analysis.validate(&c)?,
        required_trends: r.verification.validate(&c)?,
        confining_stresses: r.biaxial.validate(&c)?,
        export: r.export.validate(&c)?,
        name: r.name,
        seed: r.seed,
        replicas: r.replicas,
        specimen,
        particles,
        domain_margin,
        minerals,
    })
}

/// Every key a study file may hold, as dotted paths without array indices
/// (`minerals.fj_emod_gpa`, `sweep.aspect_ratios`), read from the file schema itself: the raw
/// types are deserialized from a tracer that records each field they ask for, so a field added to
/// the schema is listed without anyone listing it (the cache-key contract test edits each one).
pub fn study_keys() -> Vec<String> {
    let mut keys = Vec::new();
    // The tracer hands every field a placeholder; the values are thrown away.
    let _ = RawStudy::deserialize(KeyTracer {
        path: String::new(),
        keys: &mut keys,
    });
    keys.sort();
    keys.dedup();
    keys
}

/// A deserializer that records the path of every leaf its caller asks for and answers each with
/// a placeholder: a struct yields each of its fields, an option its content, a sequence one
/// element, an enum its first variant.
struct KeyTracer<'k> {
    path: String,
    keys: &'k mut Vec<String>,
}

impl KeyTracer<'_> {
    fn leaf(self) {
        self.keys.push(self.path);
    }
}

type TraceError = serde::de::value::Error;

macro_rules! trace_leaf {
    ($($method:ident => $visit:ident($($value:expr)?)),* $(,)?) => {
        $(fn $method<V: serde::de::Visitor<'de>>(self, v: V) -> std::result::Result<V::Value, TraceError> {
            self.leaf();
            v.$visit($($value)?)
        })*
    };
}

impl<'de> serde::Deserializer<'de> for KeyTracer<'_> {
    type Error = TraceError;

    trace_leaf! {
        deserialize_any => visit_unit(),
        deserialize_bool => visit_bool(false),
        deserialize_i8 => visit_i64(1),
        deserialize_i16 => visit_i64(1),
        deserialize_i32 => visit_i64(1),
        deserialize_i64 => visit_i64(1),
        deserialize_u8 => visit_u64(1),
        deserialize_u16 => visit_u64(1),
        deserialize_u32 => visit_u64(1),
        deserialize_u64 => visit_u64(1),
        deserialize_f32 => visit_f64(1.0),
        deserialize_f64 => visit_f64(1.0),
        deserialize_char => visit_char('x'),
        deserialize_str => visit_str("x"),
        deserialize_string => visit_str("x"),
        deserialize_bytes => visit_bytes(b"x"),
        deserialize_byte_buf => visit_bytes(b"x"),
        deserialize_unit => visit_unit(),
        deserialize_identifier => visit_str("x"),
        deserialize_ignored_any => visit_unit(),
    }

    fn deserialize_option<V: serde::de::Visitor<'de>>(
        self,
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        v.visit_some(self)
    }

    fn deserialize_unit_struct<V: serde::de::Visitor<'de>>(
        self,
        _: &'static str,
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        self.deserialize_unit(v)
    }

    fn deserialize_newtype_struct<V: serde::de::Visitor<'de>>(
        self,
        _: &'static str,
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        v.visit_newtype_struct(self)
    }

    fn deserialize_seq<V: serde::de::Visitor<'de>>(
        self,
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        v.visit_seq(OneElement { tracer: Some(self) })
    }

    fn deserialize_tuple<V: serde::de::Visitor<'de>>(
        self,
        _: usize,
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        self.deserialize_seq(v)
    }

    fn deserialize_tuple_struct<V: serde::de::Visitor<'de>>(
        self,
        _: &'static str,
        _: usize,
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        self.deserialize_seq(v)
    }

    fn deserialize_map<V: serde::de::Visitor<'de>>(
        self,
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        self.leaf();
        v.visit_map(serde::de::value::MapDeserializer::new(std::iter::empty::<(
            (),
            (),
        )>()))
    }

    fn deserialize_struct<V: serde::de::Visitor<'de>>(
        self,
        _: &'static str,
        fields: &'static [&'static str],
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        v.visit_map(Fields {
            fields: fields.iter(),
            tracer: self,
        })
    }

    fn deserialize_enum<V: serde::de::Visitor<'de>>(
        self,
        _: &'static str,
        variants: &'static [&'static str],
        v: V,
    ) -> std::result::Result<V::Value, TraceError> {
        self.leaf();
        let first = variants.first().copied().unwrap_or_default();
        v.visit_enum(serde::de::IntoDeserializer::<TraceError>::into_deserializer(first))
    }
}

/// A struct's fields, each value traced at `path.field`.
struct Fields<'k> {
    fields: std::slice::Iter<'static, &'static str>,
    tracer: KeyTracer<'k>,
}

impl<'de> serde::de::MapAccess<'de> for Fields<'_> {
    type Error = TraceError;

    fn next_key_seed<K: serde::de::DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> std::result::Result<Option<K::Value>, TraceError> {
        match self.fields.clone().next() {
            Some(f) => seed
                .deserialize(serde::de::IntoDeserializer::<TraceError>::into_deserializer(*f))
                .map(Some),
            None => Ok(None),
        }
    }

    fn next_value_seed<S: serde::de::DeserializeSeed<'de>>(
        &mut self,
        seed: S,
    ) -> std::result::Result<S::Value, TraceError> {
        let field = self.fields.next().copied().unwrap_or_default();
        let path = if self.tracer.path.is_empty() {
            field.to_string()
        } else {
            format!("{}.{field}", self.tracer.path)
        };
        seed.deserialize(KeyTracer {
            path,
            keys: self.tracer.keys,
        })
    }
}

/// A sequence of one element, traced at the sequence's own path.
struct OneElement<'k> {
    tracer: Option<KeyTracer<'k>>,
}

impl<'de> serde::de::SeqAccess<'de> for OneElement<'_> {
    type Error = TraceError;

    fn next_element_seed<S: serde::de::DeserializeSeed<'de>>(
        &mut self,
        seed: S,
    ) -> std::result::Result<Option<S::Value>, TraceError> {
        self.tracer.take().map(|t| seed.deserialize(t)).transpose()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The traced keys hold every key the quick study sets, and the defaulted keys it leaves out.
    #[test]
    fn study_keys_hold_every_key_of_the_quick_study_and_the_defaulted_ones() {
        let keys = study_keys();
        fn walk(v: &toml::Value, path: &str, out: &mut Vec<String>) {
            match v {
                toml::Value::Table(t) => t.iter().for_each(|(k, x)| {
                    walk(
                        x,
                        &if path.is_empty() {
                            k.clone()
                        } else {
                            format!("{path}.{k}")
                        },
                        out,
                    )
                }),
                toml::Value::Array(a) if a.iter().all(toml::Value::is_table) && !a.is_empty() => {
                    a.iter().for_each(|x| walk(x, path, out))
                }
                _ => out.push(path.to_string()),
            }
        }
        let mut quick = Vec::new();
        walk(&toml::from_str(QUICK_STUDY).unwrap(), "", &mut quick);
        quick.sort();
        quick.dedup();
        for k in &quick {
            assert!(keys.contains(k), "{k} is not traced");
        }
        for k in [
            "export.ucs_series_states",
            "particles.bonding_gap_ratio",
            "name",
        ] {
            assert!(keys.contains(&k.to_string()), "{k} missing from {keys:?}");
        }
        assert!(
            keys.len() > quick.len(),
            "{} keys, the quick study has {}",
            keys.len(),
            quick.len()
        );
    }

    #[test]
    fn shipped_studies_validate() {
        let q = Study::quick();
        assert_eq!(q.minerals.len(), 4);
        assert_eq!(q.boundary_pairs().len(), 10);
        let paper = Study::parse(include_str!("../pipeline/paper.toml"), "paper.toml").unwrap();
        assert_eq!(paper.sweep.aspect_ratios.len(), 4);
        assert!((paper.particles.radius_min - 0.15e-3).abs() < 1e-18);
    }

    fn bad(edit: impl Fn(&str) -> String) -> String {
        Study::parse(&edit(QUICK_STUDY), "x.toml")
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn each_rule_names_its_field() {
        let e = bad(|s| s.replace("ucs_series_states = 4 ", "ucs_series_states = 51 "));
        assert!(e.contains("export.ucs_series_states = 51"), "{e}");
        let e = bad(|s| s.replace("area_fraction = 0.48", "area_fraction = -0.1"));
        assert!(e.contains("minerals[0].area_fraction = -0.1"), "{e}");
        let e = bad(|s| s.replace("area_fraction = 0.48", "area_fraction = 0.5"));
        assert!(e.contains("sum to 1"), "{e}");
        let e = bad(|s| s.replace("seed_diameter_max_mm = 4.0", "seed_diameter_max_mm = 1.0"));
        assert!(e.contains("minerals[0].seed_diameter_max_mm"), "{e}");
        let e = bad(|s| s.replace("[0.0, 15.0,", "[180.0, 15.0,"));
        assert!(e.contains("sweep.orientations_deg[0] = 180"), "{e}");
        let e = bad(|s| s.replace("aspect_ratios = [2.0]", "aspect_ratios = [0.5]"));
        assert!(e.contains("sweep.aspect_ratios[0] = 0.5"), "{e}");
        let e = bad(|s| s.replace("porosity = 0.14", "porosity = 0.14\ncolour = 3"));
        assert!(
            e.contains("particles.colour") || e.contains("colour"),
            "{e}"
        );
        let e = bad(|s| s.replace("porosity = 0.14", "porosity = \"high\""));
        assert!(e.contains("particles.porosity"), "{e}");
        let e = bad(|s| {
            s.replacen("fj_slit_fraction = 0.0", "fj_slit_fraction = 0.7", 1)
                .replacen("fj_gapped_fraction = 0.0", "fj_gapped_fraction = 0.5", 1)
        });
        assert!(e.contains("minerals[0].fj_gapped_fraction = 0.5"), "{e}");
        let e = bad(|s| s.replacen("fj_gapped_fraction = 0.0", "fj_gapped_fraction = 0.2", 1));
        assert!(e.contains("minerals[0].fj_initial_gap_ratio = 0"), "{e}");
        let e = bad(|s| {
            s.replacen(
                "fj_radius_multiplier = 1.0",
                "fj_radius_multiplier = 0.0",
                1,
            )
        });
        assert!(e.contains("minerals[0].fj_radius_multiplier = 0"), "{e}");
        let gap = "installation_gap_ratio = 0.1";
        let e = bad(|s| s.replace(gap, &format!("{gap}\nfar_pairs = \"slit\"")));
        assert!(e.contains("particles.far_pairs = slit"), "{e}");
        let e = bad(|s| s.replace(gap, &format!("{gap}\nbonding_gap_ratio = 0.0")));
        assert!(e.contains("particles.bonding_gap_ratio = 0"), "{e}");
        let e = bad(|s| {
            s.replace(
                gap,
                &format!("{gap}\nbonding_gap_ratio = 0.2\nfar_pairs = \"gapped\""),
            )
        });
        assert!(
            e.contains("must be <= particles.installation_gap_ratio"),
            "{e}"
        );
        let e = bad(|s| s.replace(gap, &format!("{gap}\nfar_pairs = \"glued\"")));
        assert!(e.contains("particles.far_pairs"), "{e}");
        let e = bad(|s| s.replace("sj_friction = 0.5", "sj_friction = 0.5\nkratio = 0.0"));
        assert!(e.contains("grain_boundary.kratio = 0"), "{e}");
        let e = bad(|s| {
            s.replace(
                "kratio = 1.5\nfriction",
                "kratio = 1.5\nmodel = \"bonded\"\nfriction",
            )
        });
        assert!(e.contains("default_contact.model"), "{e}");
    }

    #[test]
    fn model_options_are_off_by_default_and_absent_from_the_serialized_study() {
        let q = Study::quick();
        assert!(q.particles.microstructure.is_off());
        assert_eq!(q.grain_boundary.kinematics, BoundaryKinematics::Smooth);
        assert_eq!(
            (q.grain_boundary.kratio, q.default_contact.model),
            (None, NewContactModel::Linear)
        );
        let text = serde_json::to_string(&q).unwrap();
        for key in ["microstructure", "kinematics", "\"kratio\":1.0", "model"] {
            assert!(!text.contains(key), "{key} in {text}");
        }
        let on = Study::parse(
            &QUICK_STUDY
                .replace(
                    "installation_gap_ratio = 0.1",
                    "installation_gap_ratio = 0.3\nbonding_gap_ratio = 0.0\nfar_pairs = \"slit\"",
                )
                .replace(
                    "sj_friction = 0.5",
                    "sj_friction = 0.5\nkinematics = \"flat\"\nkratio = 1.0",
                )
                .replace(
                    "kratio = 1.5\nfriction",
                    "kratio = 1.5\nmodel = \"flat_joint\"\nfriction",
                ),
            "on.toml",
        )
        .unwrap();
        assert_eq!(
            on.particles.microstructure,
            Microstructure {
                bonding_gap_ratio: 0.0,
                far_pairs: FarPairs::Slit
            }
        );
        assert_eq!(on.grain_boundary.kinematics, BoundaryKinematics::Flat);
        assert_eq!(on.grain_boundary.kratio, Some(1.0));
        assert_eq!(on.default_contact.model, NewContactModel::FlatJoint);
        let text = serde_json::to_string(&on).unwrap();
        assert!(text.contains("\"far_pairs\":\"slit\""), "{text}");
    }
}
