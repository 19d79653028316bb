//! VTK XML PolyData (.vtp, ASCII, for ParaView or any VTK 9 reader).
//!
//! Points are the balls (then, in test states, the two ends of each crack segment); cells are one
//! vertex per ball, then one line per joint contact, then one line per crack. Every array name
//! ends in its unit where it has one (`radius_m`, `displacement_m`, `velocity_m_s`,
//! `orientation_deg`, `length_m`); integer arrays (`law`, `grain_boundary`, `mode`, …) hold the
//! codes of [`CODES_JSON`] (written beside the exported files as `vtk_codes.json`, and repeated in
//! an XML comment of each file), −1 where an array does not apply to a cell or point. FieldData carries the case (`aspect_ratio`,
//! `orientation_deg`, `replica`) and, for test states, `step`, `time_s` and `cracks`.

use crate::contact::{LawKind, Mode};
use crate::geometry::Point;
use crate::packing::{AssembledSpecimen, BondKind};
use crate::protocol::platens::Snapshot;
use crate::record::BreakEvent;
use std::collections::BTreeMap;
use std::fmt::Write;

/// The integer codes of every .vtp file (a JSON object: array name → code → meaning).
pub const CODES_JSON: &str = r#"{
  "cell": {"0": "ball (vertex)", "1": "joint contact (line between ball centres)", "2": "crack (line segment)"},
  "law": {"0": "flat joint", "1": "smooth joint"},
  "grain_boundary": {"0": "inside a grain (intra-granular)", "1": "on a grain boundary (inter-granular): the two balls' grains differ"},
  "mode": {"0": "tension", "1": "shear"},
  "mineral": "index into the study's [[minerals]] list",
  "grain": "grain id, as in the grains_<case>.txt and .dxf files",
  "bonded_elements": "bonded elements of the joint now (a smooth joint has one)",
  "broken_elements": "elements of the joint broken so far (crack catalog)",
  "step": "step at which the crack formed"
}
"#;

/// Where a file's specimen comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CaseMeta {
    /// Grain aspect ratio R [-].
    pub aspect_ratio: f64,
    /// Grain orientation θ [deg].
    pub orientation_deg: f64,
    /// Replica.
    pub replica: u32,
}

enum Values {
    Float(Vec<f64>),
    Int(Vec<i64>),
    /// Planar vectors, written with z = 0 and 7 significant digits.
    Vector(Vec<Point>),
}

struct PolyData {
    field: Vec<(&'static str, f64)>,
    points: Vec<Point>,
    point_data: Vec<(&'static str, Values)>,
    /// The first `verts` points are vertex cells.
    verts: usize,
    lines: Vec<(usize, usize)>,
    cell_data: Vec<(&'static str, Values)>,
}

fn array(o: &mut String, name: &str, v: &Values) {
    let (ty, comps) = match v {
        Values::Float(_) => ("Float64", 1),
        Values::Int(_) => ("Int32", 1),
        Values::Vector(_) => ("Float64", 3),
    };
    let _ = writeln!(
        o,
        "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" format=\"ascii\">"
    );
    // Writing into a String cannot fail.
    let _ = match v {
        Values::Float(x) => x.iter().try_for_each(|x| writeln!(o, "{x:e}")),
        Values::Int(x) => x.iter().try_for_each(|x| writeln!(o, "{x}")),
        Values::Vector(x) => x
            .iter()
            .try_for_each(|x| writeln!(o, "{:.6e} {:.6e} 0", x[0], x[1])),
    };
    o.push_str("</DataArray>\n");
}

impl PolyData {
    fn write(&self) -> String {
        let mut o = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n",
        );
        let _ = writeln!(o, "<!-- gbm2d; integer codes: {} -->", CODES_JSON.trim());
        o.push_str("<PolyData>\n<FieldData>\n");
        for (name, v) in &self.field {
            let _ = writeln!(
                o,
                "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfTuples=\"1\" format=\"ascii\">{v:e}</DataArray>"
            );
        }
        o.push_str("</FieldData>\n");
        let _ = writeln!(
            o,
            "<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\" NumberOfLines=\"{}\">",
            self.points.len(),
            self.verts,
            self.lines.len()
        );
        o.push_str(
            "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n",
        );
        for c in &self.points {
            let _ = writeln!(o, "{:e} {:e} 0", c[0], c[1]);
        }
        o.push_str("</DataArray></Points>\n<PointData>\n");
        for (name, v) in &self.point_data {
            array(&mut o, name, v);
        }
        o.push_str("</PointData>\n<CellData>\n");
        for (name, v) in &self.cell_data {
            array(&mut o, name, v);
        }
        o.push_str("</CellData>\n<Verts><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
        let _ = (0..self.verts).try_for_each(|k| writeln!(o, "{k}"));
        o.push_str("</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
        let _ = (1..=self.verts).try_for_each(|k| writeln!(o, "{k}"));
        o.push_str("</DataArray></Verts>\n<Lines><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
        for (a, b) in &self.lines {
            let _ = writeln!(o, "{a} {b}");
        }
        o.push_str("</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
        let _ = (1..=self.lines.len()).try_for_each(|k| writeln!(o, "{}", 2 * k));
        o.push_str("</DataArray></Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n");
        o
    }
}

fn law_code(l: LawKind) -> i64 {
    match l {
        LawKind::SmoothJoint => 1,
        LawKind::FlatJoint | LawKind::Linear => 0,
    }
}

/// 1 where balls `i` and `j` lie in different grains (a grain-boundary contact, whatever its
/// law: boundaries may be flat joints), 0 inside a grain.
fn boundary_code(s: &AssembledSpecimen, i: u32, j: u32) -> i64 {
    i64::from(s.grain[i as usize] != s.grain[j as usize])
}

fn mode_code(m: Mode) -> i64 {
    match m {
        Mode::Tension => 0,
        Mode::Shear => 1,
    }
}

fn case_field(c: &CaseMeta) -> Vec<(&'static str, f64)> {
    vec![
        ("aspect_ratio", c.aspect_ratio),
        ("orientation_deg", c.orientation_deg),
        ("replica", c.replica as f64),
    ]
}

/// The items of `head` followed by `n` copies of `fill`.
fn padded<T: Clone>(head: impl IntoIterator<Item = T>, fill: T, n: usize) -> Vec<T> {
    let mut v: Vec<T> = head.into_iter().collect();
    v.extend(std::iter::repeat_n(fill, n));
    v
}

/// The assembled, unloaded specimen: balls with radius, grain and mineral; every installed bond
/// as a joint line with its law.
pub fn specimen(s: &AssembledSpecimen, case: &CaseMeta) -> String {
    let n = s.centres.len();
    let m = s.bonds.len();
    let law = |b: &crate::packing::BondSpec| match b.kind {
        BondKind::FlatJoint => 0,
        BondKind::SmoothJoint(_) => 1,
    };
    PolyData {
        field: case_field(case),
        points: s.centres.clone(),
        point_data: vec![
            ("radius_m", Values::Float(s.radii.clone())),
            (
                "grain",
                Values::Int(s.grain.iter().map(|&g| g as i64).collect()),
            ),
            (
                "mineral",
                Values::Int(s.mineral.iter().map(|&g| g as i64).collect()),
            ),
        ],
        verts: n,
        lines: s
            .bonds
            .iter()
            .map(|b| (b.i as usize, b.j as usize))
            .collect(),
        cell_data: vec![
            ("cell", Values::Int(padded(vec![0; n], 1, m))),
            (
                "law",
                Values::Int(
                    std::iter::repeat_n(-1, n)
                        .chain(s.bonds.iter().map(law))
                        .collect(),
                ),
            ),
            (
                "grain_boundary",
                Values::Int(
                    std::iter::repeat_n(-1, n)
                        .chain(s.bonds.iter().map(|b| boundary_code(s, b.i, b.j)))
                        .collect(),
                ),
            ),
        ],
    }
    .write()
}

/// A test state: balls with radius, grain, mineral, displacement from the assembled position and
/// velocity; every joint contact present with its law, bonded and broken element counts and the
/// mode of its first break; every crack so far as a segment with law, mode, step, orientation and
/// length, drawn as [`BreakEvent::segment`] (inter-granular cracks along their joint plane).
pub fn snapshot(
    spec: &AssembledSpecimen,
    snap: &Snapshot,
    catalog: &[BreakEvent],
    case: &CaseMeta,
) -> String {
    let n = snap.centres.len();
    let cracks = &catalog[..snap.cracks.min(catalog.len())];
    let (b, m) = (snap.joints.len(), cracks.len());
    // (ball pair) → (elements broken so far, mode of the first break).
    let mut broken: BTreeMap<(u32, u32), (i64, i64)> = BTreeMap::new();
    for c in cracks {
        broken
            .entry((c.ball1, c.ball2))
            .or_insert((0, mode_code(c.mode)))
            .0 += 1;
    }
    let joint_broken = |j: &crate::protocol::platens::JointState| {
        broken.get(&(j.i, j.j)).copied().unwrap_or((0, -1))
    };
    let mut points = snap.centres.clone();
    for c in cracks {
        let (a, b) = c.segment();
        points.extend([a, b]);
    }
    let ends = 2 * m;
    let displacement: Vec<Point> = snap
        .centres
        .iter()
        .zip(&spec.centres)
        .map(|(x, x0)| [x[0] - x0[0], x[1] - x0[1]])
        .collect();
    let ints = |balls: i64,
                joints: &dyn Fn(&crate::protocol::platens::JointState) -> i64,
                crack: &dyn Fn(&BreakEvent) -> i64| {
        Values::Int(
            std::iter::repeat_n(balls, n)
                .chain(snap.joints.iter().map(joints))
                .chain(cracks.iter().map(crack))
                .collect(),
        )
    };
    let floats = |crack: &dyn Fn(&BreakEvent) -> f64| {
        Values::Float(
            std::iter::repeat_n(-1.0, n + b)
                .chain(cracks.iter().map(crack))
                .collect(),
        )
    };
    let mut field = case_field(case);
    field.extend([
        ("step", snap.step as f64),
        ("time_s", snap.time),
        ("cracks", m as f64),
    ]);
    PolyData {
        field,
        points,
        point_data: vec![
            (
                "radius_m",
                Values::Float(padded(spec.radii.clone(), 0.0, ends)),
            ),
            (
                "grain",
                Values::Int(padded(spec.grain.iter().map(|&g| g as i64), -1, ends)),
            ),
            (
                "mineral",
                Values::Int(padded(spec.mineral.iter().map(|&g| g as i64), -1, ends)),
            ),
            (
                "displacement_m",
                Values::Vector(padded(displacement, [0.0; 2], ends)),
            ),
            (
                "velocity_m_s",
                Values::Vector(padded(snap.velocities.clone(), [0.0; 2], ends)),
            ),
        ],
        verts: n,
        lines: snap
            .joints
            .iter()
            .map(|j| (j.i as usize, j.j as usize))
            .chain((0..m).map(|k| (n + 2 * k, n + 2 * k + 1)))
            .collect(),
        cell_data: vec![
            ("cell", ints(0, &|_| 1, &|_| 2)),
            ("law", ints(-1, &|j| law_code(j.law), &|c| law_code(c.law))),
            (
                "grain_boundary",
                ints(-1, &|j| boundary_code(spec, j.i, j.j), &|c| {
                    i64::from(c.inter_granular())
                }),
            ),
            (
                "bonded_elements",
                ints(-1, &|j| j.bonded_elements as i64, &|_| -1),
            ),
            ("broken_elements", ints(-1, &|j| joint_broken(j).0, &|_| -1)),
            (
                "mode",
                ints(-1, &|j| joint_broken(j).1, &|c| mode_code(c.mode)),
            ),
            ("step", ints(-1, &|_| -1, &|c| c.step as i64)),
            ("orientation_deg", floats(&|c| c.segment_orientation_deg())),
            ("length_m", floats(&|c| c.length)),
        ],
    }
    .write()
}

/// A ParaView data-set collection (.pvd): the given (model time [s], file name) frames as one
/// time series, in the order given.
pub fn pvd(frames: &[(f64, String)]) -> String {
    let mut o = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" \
         byte_order=\"LittleEndian\">\n<Collection>\n",
    );
    for (time, file) in frames {
        writeln!(
            o,
            "<DataSet timestep=\"{time:e}\" part=\"0\" file=\"{file}\"/>"
        )
        .expect("writing to a String");
    }
    o.push_str("</Collection>\n</VTKFile>\n");
    o
}
