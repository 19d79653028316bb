//! VTK XML PolyData (.vtp, for ParaView or any VTK 9 reader), binary: every array is appended
//! raw and zlib-compressed (`vtkZLibDataCompressor`, UInt64 block headers, one block per array;
//! floats as Float64 bit for bit), while the XML header — array names, types, FieldData, the
//! integer codes — stays readable text. ASCII made a UCS state 3–4× larger, too large to commit a
//! time series of one test.
//!
//! Points are the balls; cells are one vertex per ball, then one line per contact (the assembled
//! specimen: per installed bond). A test state's balls carry their average stress
//! (`stress_xx_pa`, `stress_yy_pa`, `stress_xy_pa`, tension positive) and its contacts their
//! forces, moments and gaps. Its cracks are a second file of their own (`<state>_cracks.vtp`:
//! points are the segments' ends, one line per crack) and its walls a third
//! (`<state>_platens.vtp`: one line per platen or jaw, with the balls' force on it and its
//! velocity). Every array name ends in its unit where it has one (`radius_m`, `displacement_m`,
//! `velocity_m_s`, `stress_xx_pa`, `orientation_deg`, `length_m`); integer arrays (`law`, `grain_boundary`, `mode`, …) hold the
//! codes of [`CODES_JSON`] (written beside the exported files as `vtk_codes.json`, and repeated in
//! an XML comment of each file), −1 where an array does not apply to a cell or point. FieldData
//! carries the case (the assembled specimen: `aspect_ratio`, `orientation_deg`, `replica`; test
//! states: `case_aspect_ratio`, `case_orientation_deg`, `case_replica`, so that no name is both a
//! case value and a per-cell array) and, for test states, `TimeValue` (model time [s], read by
//! ParaView as the state's time), `state_step`, `state_cracks` and `platen_force_n_m`.

use crate::contact::{LawKind, Mode};
use crate::geometry::Point;
use crate::packing::{AssembledSpecimen, BondKind, BondSpec};
use crate::protocol::platens::{ContactState, Snapshot};
use crate::record::BreakEvent;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

/// The integer codes of every .vtp file (a JSON object: array name → code → meaning).
pub const CODES_JSON: &str = r#"{
  "cell": {"0": "ball (vertex)", "1": "contact (line between ball centres)"},
  "law": {"0": "flat joint", "1": "smooth joint", "2": "linear (a contact formed during the test)"},
  "installed": {"0": "formed during the test", "1": "installed at assembly (a bond)"},
  "present": {"0": "installed joint whose balls separated beyond detection (deleted; forces 0)", "1": "present"},
  "grain_boundary": {"0": "inside a grain (intra-granular)", "1": "on a grain boundary (inter-granular): the two balls' grains differ"},
  "mode": {"0": "tension", "1": "shear"},
  "mineral": "index into the study's [[minerals]] list (names under minerals)",
  "grain": "grain id, as in the grains_<case>.txt and .dxf files",
  "bonded_elements": "bonded elements of the joint now (a smooth joint has one)",
  "broken_elements": "elements of the joint broken so far (crack catalog)",
  "force_n_m": "force on piece 2 (the higher ball id) [N/m]; normal_force_n_m (+ tension) and shear_force_n_m are its components along the line of centres",
  "stress_xx_pa": "the ball's average stress (1/area) sum over its contacts of (contact point - centre) x force on the ball, symmetrised, tension positive [Pa]; stress_yy_pa, stress_xy_pa likewise",
  "crack_step": "step at which the crack formed (<state>_cracks.vtp)",
  "platens": "<state>_platens.vtp: one line per wall (platen or jaw); force_n_m is the balls' force on it [N/m], velocity_m_s its velocity",
  "TimeValue": "model time of the state [s]"
}
"#;

/// [`CODES_JSON`] with the study's minerals named: `minerals` maps each index of the `mineral`
/// arrays to its name and short name.
pub fn codes_json(minerals: &[(String, String)]) -> String {
    let mut codes: serde_json::Map<String, serde_json::Value> =
        serde_json::from_str(CODES_JSON).expect("CODES_JSON is JSON");
    let names: serde_json::Map<String, serde_json::Value> = minerals
        .iter()
        .enumerate()
        .map(|(k, (name, short))| (k.to_string(), format!("{name} ({short})").into()))
        .collect();
    codes.insert("minerals".into(), names.into());
    serde_json::to_string_pretty(&codes).expect("JSON") + "\n"
}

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

/// The appended-data section under construction: each array's compressed block, in order.
#[derive(Default)]
struct Appended {
    bytes: Vec<u8>,
}

impl Appended {
    /// Append one array's little-endian bytes as a compressed block and return the
    /// `format="appended" offset="…"` attributes that point at it.
    fn push(&mut self, raw: &[u8]) -> String {
        let offset = self.bytes.len();
        // Level 6 (zlib's default); miniz_oxide is pure Rust without CPU dispatch, so the bytes
        // are the same on every machine.
        let z = miniz_oxide::deflate::compress_to_vec_zlib(raw, 6);
        let header: [u64; 4] = if raw.is_empty() {
            [0; 4]
        } else {
            // One block: its uncompressed size, the last (= only) block's size, its compressed size.
            [1, raw.len() as u64, raw.len() as u64, z.len() as u64]
        };
        let blocks = if raw.is_empty() { 3 } else { 4 };
        for h in &header[..blocks] {
            self.bytes.extend_from_slice(&h.to_le_bytes());
        }
        if !raw.is_empty() {
            self.bytes.extend_from_slice(&z);
        }
        format!("format=\"appended\" offset=\"{offset}\"")
    }
}

fn f64_bytes(v: impl IntoIterator<Item = f64>) -> Vec<u8> {
    v.into_iter().flat_map(f64::to_le_bytes).collect()
}

fn i32_bytes(v: impl IntoIterator<Item = i64>) -> Vec<u8> {
    v.into_iter()
        .flat_map(|x| {
            i32::try_from(x)
                .expect("VTK integer arrays fit Int32")
                .to_le_bytes()
        })
        .collect()
}

/// Planar vectors as 3-component Float64 tuples (z = 0).
fn vector_bytes(v: &[Point]) -> Vec<u8> {
    f64_bytes(v.iter().flat_map(|p| [p[0], p[1], 0.0]))
}

fn array(o: &mut String, data: &mut Appended, name: &str, v: &Values) {
    let (ty, comps, raw) = match v {
        Values::Float(x) => ("Float64", 1, f64_bytes(x.iter().copied())),
        Values::Int(x) => ("Int32", 1, i32_bytes(x.iter().copied())),
        Values::Vector(x) => ("Float64", 3, vector_bytes(x)),
    };
    let at = data.push(&raw);
    let _ = writeln!(
        o,
        "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" {at}/>"
    );
}

impl PolyData {
    fn write(&self) -> Vec<u8> {
        let mut data = Appended::default();
        let mut o = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" \
             byte_order=\"LittleEndian\" header_type=\"UInt64\" \
             compressor=\"vtkZLibDataCompressor\">\n",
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
        let at = data.push(&vector_bytes(&self.points));
        let _ = writeln!(
            o,
            "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" {at}/></Points>"
        );
        o.push_str("<PointData>\n");
        for (name, v) in &self.point_data {
            array(&mut o, &mut data, name, v);
        }
        o.push_str("</PointData>\n<CellData>\n");
        for (name, v) in &self.cell_data {
            array(&mut o, &mut data, name, v);
        }
        o.push_str("</CellData>\n");
        let n = self.verts as i64;
        let lines = self.lines.len() as i64;
        let topology = [
            ("Verts", i32_bytes(0..n), i32_bytes(1..=n)),
            (
                "Lines",
                i32_bytes(self.lines.iter().flat_map(|&(a, b)| [a as i64, b as i64])),
                i32_bytes((1..=lines).map(|k| 2 * k)),
            ),
        ];
        for (cells, connectivity, offsets) in topology {
            let (c, f) = (data.push(&connectivity), data.push(&offsets));
            let _ = writeln!(
                o,
                "<{cells}><DataArray type=\"Int32\" Name=\"connectivity\" {c}/>\
                 <DataArray type=\"Int32\" Name=\"offsets\" {f}/></{cells}>"
            );
        }
        o.push_str("</Piece>\n</PolyData>\n<AppendedData encoding=\"raw\">\n_");
        let mut bytes = o.into_bytes();
        bytes.extend_from_slice(&data.bytes);
        bytes.extend_from_slice(b"\n</AppendedData>\n</VTKFile>\n");
        bytes
    }
}

fn law_code(l: LawKind) -> i64 {
    match l {
        LawKind::FlatJoint => 0,
        LawKind::SmoothJoint => 1,
        LawKind::Linear => 2,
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
pub fn specimen(s: &AssembledSpecimen, case: &CaseMeta) -> Vec<u8> {
    let n = s.centres.len();
    let m = s.bonds.len();
    let law = |b: &BondSpec| match b.kind {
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

/// The FieldData of a test state: its case, `TimeValue` (the model time, which ParaView reads as
/// the state's time), step, crack count and platen reaction.
fn state_field(snap: &Snapshot, case: &CaseMeta) -> Vec<(&'static str, f64)> {
    vec![
        ("case_aspect_ratio", case.aspect_ratio),
        ("case_orientation_deg", case.orientation_deg),
        ("case_replica", case.replica as f64),
        ("TimeValue", snap.time),
        ("state_step", snap.step as f64),
        ("state_cracks", snap.cracks as f64),
        ("platen_force_n_m", snap.platen_force),
    ]
}

/// A test state's balls and contacts: balls with radius, grain, mineral, displacement from the
/// assembled position, velocity and average stress; every ball–ball contact present that is a
/// joint or touches, with its law, the force and moment it applies to piece 2 (`force_n_m`;
/// `normal_force_n_m`, positive in tension, and `shear_force_n_m` along the line of centres;
/// `moment_nm_m`), its gap, bonded and broken element counts and the mode of its first break;
/// then every installed joint no longer present (its balls separated beyond detection),
/// `present` = 0, forces 0. The cracks and the platens are in their own files ([`cracks`],
/// [`platens`]).
pub fn snapshot(
    spec: &AssembledSpecimen,
    snap: &Snapshot,
    catalog: &[BreakEvent],
    case: &CaseMeta,
) -> Vec<u8> {
    let gone: Vec<&BondSpec> = {
        let present: BTreeSet<(u32, u32)> = snap.contacts.iter().map(|c| (c.i, c.j)).collect();
        spec.bonds
            .iter()
            .filter(|b| !present.contains(&(b.i, b.j)))
            .collect()
    };
    PolyData {
        field: state_field(snap, case),
        points: snap.centres.clone(),
        point_data: ball_arrays(spec, snap),
        verts: snap.centres.len(),
        lines: snap
            .contacts
            .iter()
            .map(|c| (c.i as usize, c.j as usize))
            .chain(gone.iter().map(|b| (b.i as usize, b.j as usize)))
            .collect(),
        cell_data: contact_arrays(spec, snap, catalog, &gone),
    }
    .write()
}

/// Per ball of a state: radius, grain, mineral, displacement, velocity, average stress.
fn ball_arrays(spec: &AssembledSpecimen, snap: &Snapshot) -> Vec<(&'static str, Values)> {
    let displacement: Vec<Point> = snap
        .centres
        .iter()
        .zip(&spec.centres)
        .map(|(x, x0)| [x[0] - x0[0], x[1] - x0[1]])
        .collect();
    let stress = |k: usize| Values::Float(snap.ball_stresses.iter().map(|s| s[k]).collect());
    vec![
        ("radius_m", Values::Float(spec.radii.clone())),
        (
            "grain",
            Values::Int(spec.grain.iter().map(|&g| g as i64).collect()),
        ),
        (
            "mineral",
            Values::Int(spec.mineral.iter().map(|&g| g as i64).collect()),
        ),
        ("displacement_m", Values::Vector(displacement)),
        ("velocity_m_s", Values::Vector(snap.velocities.clone())),
        ("stress_xx_pa", stress(0)),
        ("stress_yy_pa", stress(1)),
        ("stress_xy_pa", stress(2)),
    ]
}

/// Per ball pair with cracks: (elements broken so far, mode code of the first break).
fn broken_joints(cracks: &[BreakEvent]) -> BTreeMap<(u32, u32), (i64, i64)> {
    let mut broken: BTreeMap<(u32, u32), (i64, i64)> = BTreeMap::new();
    for c in cracks {
        broken
            .entry((c.ball1, c.ball2))
            .or_insert((0, mode_code(c.mode)))
            .0 += 1;
    }
    broken
}

/// A contact's force on piece 2 along the line of centres (+ tension) and across it:
/// F = −F_n n̂ + F_s t̂, t̂ = ẑ×n̂ [N/m].
fn normal_and_shear(snap: &Snapshot, c: &ContactState) -> (f64, f64) {
    let (a, b) = (snap.centres[c.i as usize], snap.centres[c.j as usize]);
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let d = dx.hypot(dy).max(f64::MIN_POSITIVE);
    let normal = [dx / d, dy / d];
    let fnormal = -(c.force[0] * normal[0] + c.force[1] * normal[1]);
    let fshear = -c.force[0] * normal[1] + c.force[1] * normal[0];
    (fnormal, fshear)
}

/// Per cell of a state: the balls' vertices (−1 or 0 where a contact array does not apply), then
/// the contacts present, then the installed joints `gone`.
fn contact_arrays(
    spec: &AssembledSpecimen,
    snap: &Snapshot,
    catalog: &[BreakEvent],
    gone: &[&BondSpec],
) -> Vec<(&'static str, Values)> {
    let n = snap.centres.len();
    let broken = broken_joints(&catalog[..snap.cracks.min(catalog.len())]);
    let broken_of = |i: u32, j: u32| broken.get(&(i, j)).copied().unwrap_or((0, -1));
    let installed: BTreeSet<(u32, u32)> = spec.bonds.iter().map(|b| (b.i, b.j)).collect();
    let gone_law = |b: &BondSpec| match b.kind {
        BondKind::FlatJoint => 0,
        BondKind::SmoothJoint(_) => 1,
    };
    let frame = |c: &ContactState| normal_and_shear(snap, c);
    let ints = |ball: i64,
                contact: &dyn Fn(&ContactState) -> i64,
                gone_joint: &dyn Fn(&BondSpec) -> i64| {
        Values::Int(
            std::iter::repeat_n(ball, n)
                .chain(snap.contacts.iter().map(contact))
                .chain(gone.iter().map(|b| gone_joint(b)))
                .collect(),
        )
    };
    let floats = |contact: &dyn Fn(&ContactState) -> f64| {
        Values::Float(
            std::iter::repeat_n(0.0, n)
                .chain(snap.contacts.iter().map(contact))
                .chain(std::iter::repeat_n(0.0, gone.len()))
                .collect(),
        )
    };
    let forces = Values::Vector(
        std::iter::repeat_n([0.0; 2], n)
            .chain(snap.contacts.iter().map(|c| c.force))
            .chain(std::iter::repeat_n([0.0; 2], gone.len()))
            .collect(),
    );
    vec![
        ("cell", ints(0, &|_| 1, &|_| 1)),
        ("law", ints(-1, &|c| law_code(c.law), &gone_law)),
        (
            "installed",
            ints(-1, &|c| i64::from(installed.contains(&(c.i, c.j))), &|_| 1),
        ),
        ("present", ints(-1, &|_| 1, &|_| 0)),
        (
            "grain_boundary",
            ints(-1, &|c| boundary_code(spec, c.i, c.j), &|b| {
                boundary_code(spec, b.i, b.j)
            }),
        ),
        (
            "bonded_elements",
            ints(-1, &|c| c.bonded_elements as i64, &|_| 0),
        ),
        (
            "broken_elements",
            ints(-1, &|c| broken_of(c.i, c.j).0, &|b| broken_of(b.i, b.j).0),
        ),
        (
            "mode",
            ints(-1, &|c| broken_of(c.i, c.j).1, &|b| broken_of(b.i, b.j).1),
        ),
        ("force_n_m", forces),
        ("normal_force_n_m", floats(&|c| frame(c).0)),
        ("shear_force_n_m", floats(&|c| frame(c).1)),
        ("moment_nm_m", floats(&|c| c.moment)),
        ("gap_m", floats(&|c| c.gap)),
    ]
}

/// A test state's cracks: every crack so far as a line segment ([`BreakEvent::segment`]:
/// inter-granular cracks along their joint plane) with its law, grain-boundary flag, mode, the
/// step it formed (`crack_step`), orientation and length. Points are the segments' ends only.
pub fn cracks(snap: &Snapshot, catalog: &[BreakEvent], case: &CaseMeta) -> Vec<u8> {
    let cracks = &catalog[..snap.cracks.min(catalog.len())];
    let ints = |f: &dyn Fn(&BreakEvent) -> i64| Values::Int(cracks.iter().map(f).collect());
    let floats = |f: &dyn Fn(&BreakEvent) -> f64| Values::Float(cracks.iter().map(f).collect());
    PolyData {
        field: state_field(snap, case),
        points: cracks
            .iter()
            .flat_map(|c| {
                let (a, b) = c.segment();
                [a, b]
            })
            .collect(),
        point_data: vec![],
        verts: 0,
        lines: (0..cracks.len()).map(|k| (2 * k, 2 * k + 1)).collect(),
        cell_data: vec![
            ("law", ints(&|c| law_code(c.law))),
            ("grain_boundary", ints(&|c| i64::from(c.inter_granular()))),
            ("mode", ints(&|c| mode_code(c.mode))),
            ("crack_step", ints(&|c| c.step as i64)),
            ("orientation_deg", floats(&|c| c.segment_orientation_deg())),
            ("length_m", floats(&|c| c.length)),
        ],
    }
    .write()
}

/// A test state's walls (the platens, or the Brazilian test's jaws): one line per wall between
/// its ends, with the balls' force on it (`force_n_m`) and its velocity (`velocity_m_s`).
pub fn platens(snap: &Snapshot, case: &CaseMeta) -> Vec<u8> {
    let walls = &snap.walls;
    PolyData {
        field: state_field(snap, case),
        points: walls.iter().flat_map(|w| [w.a, w.b]).collect(),
        point_data: vec![],
        verts: 0,
        lines: (0..walls.len()).map(|k| (2 * k, 2 * k + 1)).collect(),
        cell_data: vec![
            (
                "force_n_m",
                Values::Vector(walls.iter().map(|w| w.force).collect()),
            ),
            (
                "velocity_m_s",
                Values::Vector(walls.iter().map(|w| w.velocity).collect()),
            ),
        ],
    }
    .write()
}

/// A state file and the files beside it: its cracks and its platens.
pub fn state_files(state: &str) -> [String; 3] {
    [state.to_string(), cracks_file(state), platens_file(state)]
}

/// The crack file beside a state file: `peak.vtp` → `peak_cracks.vtp`.
pub fn cracks_file(state_file: &str) -> String {
    beside(state_file, "cracks")
}

/// The platen file beside a state file: `peak.vtp` → `peak_platens.vtp`.
pub fn platens_file(state_file: &str) -> String {
    beside(state_file, "platens")
}

fn beside(state_file: &str, what: &str) -> String {
    let stem = state_file.strip_suffix(".vtp").unwrap_or(state_file);
    format!("{stem}_{what}.vtp")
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
