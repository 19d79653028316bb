//! The exported files read back the way other tools read them: VTK XML PolyData by a reader
//! written against the format (quick-xml events and zlib, no gbm2d code), grain polygons as text and DXF
//! group-code pairs, histories as CSV and Parquet (polars, with the units in the file's and the
//! fields' metadata).

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// One parsed .vtp file: piece sizes, FieldData values, and every DataArray's tokens by
/// (section, name).
pub struct Vtp {
    pub points: usize,
    pub verts: usize,
    pub lines: usize,
    pub field: BTreeMap<String, f64>,
    pub arrays: BTreeMap<(String, String), (usize, Vec<String>)>,
}

impl Vtp {
    /// Read a .vtp file: FieldData as ASCII text, every other array from the appended raw data
    /// (zlib blocks behind UInt64 headers, as `header_type` and `compressor` declare).
    pub fn read(path: &Path) -> Vtp {
        use quick_xml::events::Event;
        let bytes = std::fs::read(path).unwrap();
        let marker = b"<AppendedData encoding=\"raw\">\n_";
        let at = bytes
            .windows(marker.len())
            .position(|w| w == marker)
            .unwrap_or_else(|| panic!("{}: no appended raw data", path.display()));
        let text = std::str::from_utf8(&bytes[..at]).unwrap();
        assert!(
            text.contains("header_type=\"UInt64\" compressor=\"vtkZLibDataCompressor\""),
            "{}",
            path.display()
        );
        let appended = &bytes[at + marker.len()..];
        let mut r = quick_xml::Reader::from_str(text);
        let mut section = String::new();
        let mut field: Option<String> = None;
        let mut v = Vtp {
            points: 0,
            verts: 0,
            lines: 0,
            field: BTreeMap::new(),
            arrays: BTreeMap::new(),
        };
        let attr = |e: &quick_xml::events::BytesStart, k: &str| {
            e.try_get_attribute(k)
                .unwrap()
                .map(|a| String::from_utf8(a.value.into_owned()).unwrap())
        };
        loop {
            match r.read_event().unwrap() {
                Event::Start(e) if e.name().as_ref() == b"DataArray" => {
                    assert_eq!(section, "FieldData", "only FieldData is ASCII");
                    field = attr(&e, "Name");
                }
                Event::Empty(e) if e.name().as_ref() == b"DataArray" => {
                    let name = attr(&e, "Name").unwrap_or_else(|| "coordinates".into());
                    let comps = attr(&e, "NumberOfComponents").map_or(1, |c| c.parse().unwrap());
                    assert_eq!(attr(&e, "format").as_deref(), Some("appended"));
                    let offset: usize = attr(&e, "offset").unwrap().parse().unwrap();
                    let raw = appended_block(&appended[offset..]);
                    let tokens: Vec<String> = match attr(&e, "type").unwrap().as_str() {
                        "Float64" => raw
                            .chunks_exact(8)
                            .map(|b| f64::from_le_bytes(b.try_into().unwrap()).to_string())
                            .collect(),
                        "Int32" => raw
                            .chunks_exact(4)
                            .map(|b| i32::from_le_bytes(b.try_into().unwrap()).to_string())
                            .collect(),
                        t => panic!("unexpected type {t}"),
                    };
                    v.arrays.insert((section.clone(), name), (comps, tokens));
                }
                Event::Start(e) => {
                    let tag = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
                    if tag == "Piece" {
                        let n = |k| attr(&e, k).unwrap().parse().unwrap();
                        (v.points, v.verts, v.lines) =
                            (n("NumberOfPoints"), n("NumberOfVerts"), n("NumberOfLines"));
                    } else {
                        section = tag;
                    }
                }
                Event::Text(t) => {
                    if let Some(name) = field.take() {
                        v.field
                            .insert(name, t.decode().unwrap().trim().parse().unwrap());
                    }
                }
                Event::Eof => break,
                _ => {}
            }
        }
        v
    }

    pub fn ints(&self, section: &str, name: &str) -> Vec<i64> {
        self.arrays[&(section.to_string(), name.to_string())]
            .1
            .iter()
            .map(|t| t.parse().unwrap())
            .collect()
    }

    /// Every array has one tuple per point or cell, and the topology indexes existing points.
    pub fn check_sizes(&self) {
        for ((section, name), (comps, tokens)) in &self.arrays {
            let tuples = match section.as_str() {
                "Points" | "PointData" => self.points,
                "CellData" => self.verts + self.lines,
                "Verts" => self.verts,
                "Lines" if name == "connectivity" => 2 * self.lines,
                "Lines" => self.lines,
                s => panic!("unexpected section {s}"),
            };
            let comps = if section == "Points" { 3 } else { *comps };
            assert_eq!(tokens.len(), tuples * comps, "{section}/{name}");
        }
        for p in self.ints("Lines", "connectivity") {
            assert!((0..self.points as i64).contains(&p));
        }
    }
}

/// One appended array: a UInt64 header (blocks, block size, last block's size, each block's
/// compressed size), then the zlib blocks; their inflated bytes, concatenated.
fn appended_block(data: &[u8]) -> Vec<u8> {
    let word = |k: usize| u64::from_le_bytes(data[8 * k..8 * k + 8].try_into().unwrap()) as usize;
    let blocks = word(0);
    let mut start = 8 * (3 + blocks);
    let mut raw = Vec::new();
    for b in 0..blocks {
        let size = word(3 + b);
        raw.extend(
            miniz_oxide::inflate::decompress_to_vec_zlib(&data[start..start + size]).unwrap(),
        );
        start += size;
    }
    let expected = match blocks {
        0 => 0,
        n => (n - 1) * word(1) + if word(2) == 0 { word(1) } else { word(2) },
    };
    assert_eq!(raw.len(), expected, "inflated size against the header");
    raw
}

/// Grain ids of a grains_<case>.txt file.
fn text_grain_ids(path: &Path) -> BTreeSet<i64> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| l.strip_prefix("grain "))
        .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
        .collect()
}

/// Grain ids of a DXF file's POLYLINE XDATA (group 1071), by tokenising group-code pairs.
fn dxf_grain_ids(path: &Path) -> (BTreeSet<i64>, usize) {
    let text = std::fs::read_to_string(path).unwrap();
    let l: Vec<&str> = text.lines().collect();
    let pairs: Vec<(i32, &str)> = l
        .chunks(2)
        .map(|c| (c[0].trim().parse().unwrap(), c[1]))
        .collect();
    let polylines = pairs.iter().filter(|p| **p == (0, "POLYLINE")).count();
    let ids = pairs
        .iter()
        .filter(|p| p.0 == 1071)
        .map(|p| p.1.parse().unwrap())
        .collect();
    (ids, polylines)
}

/// Checks on a finished tiny-study run in `root` for the case `label`.
pub fn check_exports(root: &Path, label: &str) {
    let fig = root.join("figures/tiny");
    let stop = Vtp::read(&fig.join(format!("ucs_{label}_stop.vtp")));
    stop.check_sizes();
    let stop_cracks = Vtp::read(&fig.join(format!("ucs_{label}_stop_cracks.vtp")));
    stop_cracks.check_sizes();
    let cell = stop.ints("CellData", "cell");
    let cracks = stop_cracks.lines;
    assert_eq!(stop.field["state_cracks"], cracks as f64);
    assert_eq!(stop_cracks.field["state_cracks"], cracks as f64);
    assert_eq!(stop.field["TimeValue"], stop_cracks.field["TimeValue"]);
    assert_eq!(
        stop_cracks.points,
        2 * cracks,
        "crack points are the segments' ends only"
    );
    assert_eq!(cell.iter().filter(|&&c| c == 0).count(), stop.verts);
    assert_eq!(
        stop.points, stop.verts,
        "the state file's points are its balls"
    );
    // Every crack is counted on its joint, present or separated (`present` = 0).
    let broken: i64 = stop
        .ints("CellData", "broken_elements")
        .iter()
        .filter(|&&b| b > 0)
        .sum();
    assert_eq!(
        broken, cracks as i64,
        "broken elements over all joints = cracks"
    );
    // The crack count of the stop state is the classify stage's (the sweep table's row).
    let sweep = std::fs::read_to_string(fig.join("table_sweep.csv")).unwrap();
    let header: Vec<&str> = sweep.lines().next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let row: Vec<f64> = sweep
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|x| x.parse().unwrap())
                .collect::<Vec<f64>>()
        })
        .find(|r| {
            format!(
                "R{:.2}-th{:03}",
                r[col("aspect_ratio")],
                r[col("orientation_deg")]
            ) == label
        })
        .unwrap();
    let classified: f64 = [
        "intra_tension_at_stop",
        "intra_shear_at_stop",
        "inter_tension_at_stop",
        "inter_shear_at_stop",
    ]
    .iter()
    .map(|c| row[col(c)])
    .sum();
    assert_eq!(cracks as f64, classified);
    // Cracks flagged on a grain boundary are the inter-granular ones of the table, and every
    // contact's flag says whether its two balls' grains differ.
    let on_boundary = stop_cracks
        .ints("CellData", "grain_boundary")
        .iter()
        .filter(|&&b| b == 1)
        .count();
    assert_eq!(
        on_boundary as f64,
        row[col("inter_tension_at_stop")] + row[col("inter_shear_at_stop")]
    );
    let boundary = stop.ints("CellData", "grain_boundary");
    check_section_equilibrium(&fig.join(format!("ucs_{label}_peak.vtp")));
    check_ball_stresses(
        &fig.join(format!("ucs_{label}_peak.vtp")),
        &fig.join(format!("ucs_{label}_peak_platens.vtp")),
    );
    let grain = stop.ints("PointData", "grain");
    let ends = stop.ints("Lines", "connectivity");
    for (k, pair) in ends.chunks(2).enumerate() {
        let differ = grain[pair[0] as usize] != grain[pair[1] as usize];
        assert_eq!(boundary[stop.verts + k], i64::from(differ), "joint {k}");
    }
    // Ball grain ids, text ids and DXF ids are one set.
    let balls: BTreeSet<i64> = stop
        .ints("PointData", "grain")
        .into_iter()
        .filter(|&g| g >= 0)
        .collect();
    let text = text_grain_ids(&fig.join(format!("grains_{label}.txt")));
    let (dxf, polylines) = dxf_grain_ids(&fig.join(format!("grains_{label}.dxf")));
    assert_eq!(balls, text);
    assert_eq!(text, dxf);
    assert_eq!(polylines, text.len());
    // The Parquet history has the CSV's columns and rows, and a unit for every column.
    use polars::prelude::*;
    let pq = std::fs::read(fig.join(format!("history_ucs_{label}.parquet"))).unwrap();
    let units = parquet_units(&pq);
    let df = ParquetReader::new(std::io::Cursor::new(pq))
        .finish()
        .unwrap();
    let csv = std::fs::read_to_string(fig.join(format!("history_ucs_{label}.csv"))).unwrap();
    let csv_columns: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let names: Vec<&str> = df.get_column_names().iter().map(|n| n.as_str()).collect();
    assert_eq!(names, csv_columns);
    assert_eq!(df.height(), csv.lines().count() - 1);
    for n in &names {
        assert!(units.contains_key(*n), "no unit for {n}");
    }
    assert_eq!(df.column("cracks").unwrap().dtype(), &DataType::UInt64);
    check_series(&fig, label, &stop, 3);
    let sweep = parquet_units(&std::fs::read(fig.join("table_sweep.parquet")).unwrap());
    assert_eq!(sweep["ucs_mpa"], "MPa");
    check_table_copy(&fig, "table3_micro_parameters", "E* (GPa)", "GPa");
    check_table_copy(&fig, "table_geometry", "measured_orientation_deg", "deg");
}

/// The units of a Parquet file's columns: its `units` key–value metadata (column → unit), which
/// every column's Arrow field metadata (`unit`, what pyarrow and pandas show) must repeat.
fn parquet_units(pq: &[u8]) -> BTreeMap<String, String> {
    use polars::prelude::*;
    let mut reader = ParquetReader::new(std::io::Cursor::new(pq.to_vec()));
    let units = reader
        .get_metadata()
        .unwrap()
        .key_value_metadata()
        .clone()
        .unwrap()
        .into_iter()
        .find(|kv| kv.key == "units")
        .and_then(|kv| kv.value)
        .unwrap();
    let units: BTreeMap<String, String> = serde_json::from_str(&units).unwrap();
    let schema = reader.schema().unwrap();
    assert_eq!(schema.len(), units.len());
    for (name, field) in schema.iter() {
        let unit = field.metadata.as_ref().and_then(|m| m.get("unit"));
        assert_eq!(
            unit.map(|u| u.as_str()),
            units.get(name.as_str()).map(String::as_str),
            "the field metadata of {name}"
        );
    }
    units
}

/// The Parquet copy of a text table: the CSV's columns and rows, `column` numeric with `unit`.
fn check_table_copy(fig: &Path, stem: &str, column: &str, unit: &str) {
    use polars::prelude::*;
    let pq = std::fs::read(fig.join(format!("{stem}.parquet"))).unwrap();
    let units = parquet_units(&pq);
    let df = ParquetReader::new(std::io::Cursor::new(pq))
        .finish()
        .unwrap();
    let csv = std::fs::read_to_string(fig.join(format!("{stem}.csv"))).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let names: Vec<&str> = df.get_column_names().iter().map(|n| n.as_str()).collect();
    assert_eq!(names, header, "{stem}");
    assert_eq!(df.height(), csv.lines().count() - 1, "{stem}");
    assert_eq!(
        df.column(column).unwrap().dtype(),
        &DataType::Float64,
        "{stem}"
    );
    assert_eq!(units[column], unit, "{stem}");
}

/// The UCS time series of `label` (`wanted`: the states in between the study asks for; the test
/// keeps at least that many and at most twice as many): the .pvd lists valid states of one
/// specimen in time order, the peak among them, ending at the stop, with cracks that only
/// accumulate.
fn check_series(fig: &Path, label: &str, stop: &Vtp, wanted: usize) {
    use quick_xml::events::Event;
    let text = std::fs::read_to_string(fig.join(format!("ucs_{label}_series.pvd"))).unwrap();
    let mut r = quick_xml::Reader::from_str(&text);
    let mut frames: Vec<(f64, String)> = Vec::new();
    loop {
        match r.read_event().unwrap() {
            Event::Empty(e) if e.name().as_ref() == b"DataSet" => {
                let attr = |k: &str| {
                    String::from_utf8(e.try_get_attribute(k).unwrap().unwrap().value.to_vec())
                        .unwrap()
                };
                frames.push((attr("timestep").parse().unwrap(), attr("file")));
            }
            Event::Eof => break,
            _ => {}
        }
    }
    let between = frames.iter().filter(|f| f.1.contains("_series_")).count();
    assert!((wanted..=2 * wanted).contains(&between), "{frames:?}");
    assert!(
        frames
            .iter()
            .any(|f| f.1 == format!("ucs_{label}_peak.vtp"))
    );
    assert_eq!(frames.last().unwrap().1, format!("ucs_{label}_stop.vtp"));
    let mut last = (-1.0, -1.0, 0.0);
    for (time, file) in &frames {
        let v = Vtp::read(&fig.join(file));
        v.check_sizes();
        assert_eq!(v.verts, stop.verts, "{file}");
        assert_eq!(v.field["TimeValue"], *time, "{file}");
        let crack_file = file.replace(".vtp", "_cracks.vtp");
        let c = Vtp::read(&fig.join(&crack_file));
        c.check_sizes();
        let cracks = c.lines as f64;
        assert_eq!(v.field["state_cracks"], cracks, "{file}");
        assert_eq!(c.field["TimeValue"], *time, "{crack_file}");
        assert!(
            *time > last.0 && v.field["state_step"] > last.1 && cracks >= last.2,
            "{file}"
        );
        last = (*time, v.field["state_step"], cracks);
    }
    assert_eq!(last.2, stop.field["state_cracks"]);
}

/// The committed quick study's VTK time series reads back: binary arrays of the right sizes, the
/// frames in time order ending at the stop, cracks that only accumulate.
#[test]
fn the_committed_quick_series_reads_back() {
    let fig = Path::new(env!("CARGO_MANIFEST_DIR")).join("figures/quick");
    for label in ["R2.00-th000", "R2.00-th060"] {
        let stop = Vtp::read(&fig.join(format!("ucs_{label}_stop.vtp")));
        stop.check_sizes();
        let wanted = gbm2d::config::Study::quick().export.ucs_series_states as usize;
        check_series(&fig, label, &stop, wanted);
    }
}

/// Equilibrium at the peak, read from the file alone: the forces of the contacts that cross the
/// specimen's mid-height, as they act on their upper ball, add up to the platen reaction of the
/// same state (FieldData `platen_force_n_m`). Not to rounding: the test is dynamic, and the
/// balls' inertia and local damping carry the rest — in the tiny study (189 balls, 0.1 m/s) the
/// section force runs smoothly from the bottom platen's reaction to the top one's with a 7 % dip
/// at mid-height, so 10 % is the bound here (the smooth joints crossing mid-height carry 96 % of
/// it, the flat joints 4 %).
fn check_section_equilibrium(path: &Path) {
    let v = Vtp::read(path);
    v.check_sizes();
    let coords: Vec<f64> = v.arrays[&("Points".to_string(), "coordinates".to_string())]
        .1
        .iter()
        .map(|t| t.parse().unwrap())
        .collect();
    let y = |p: usize| coords[3 * p + 1];
    let (lo, hi) = (0..v.points)
        .map(y)
        .fold((f64::MAX, f64::MIN), |(a, b), x| (a.min(x), b.max(x)));
    let mid = 0.5 * (lo + hi);
    let force: Vec<f64> = v.arrays[&("CellData".to_string(), "force_n_m".to_string())]
        .1
        .iter()
        .map(|t| t.parse().unwrap())
        .collect();
    let ends = v.ints("Lines", "connectivity");
    let mut section = 0.0;
    let mut crossing = 0;
    for (k, pair) in ends.chunks(2).enumerate() {
        let (p1, p2) = (pair[0] as usize, pair[1] as usize);
        if (y(p1) < mid) == (y(p2) < mid) {
            continue;
        }
        crossing += 1;
        // force_n_m acts on piece 2 (the second end); on the upper ball it is ± that.
        let fy = force[3 * (v.verts + k) + 1];
        section += if y(p2) > y(p1) { fy } else { -fy };
    }
    let platen = v.field["platen_force_n_m"];
    assert!(crossing > 10, "{crossing} contacts cross mid-height");
    assert!(
        (section / platen - 1.0).abs() < 0.10,
        "section force {section} N/m against the platen reaction {platen} N/m ({crossing} contacts)"
    );
}

/// The balls' average stresses and the platens at the peak, read from the files alone. The
/// platen file holds the two platens as lines whose y forces give the state's platen reaction
/// (mean of the two, to rounding: the arrays hold the f64 bits). The balls' πR²·σ_yy add up to
/// the boundary's Σ y·t_y = −(platen reaction)·(platen separation) in equilibrium (the internal
/// contact forces cancel pairwise); the balls' inertia and damping carry the rest, as for the
/// section force, so 10 % again. σ_xx is small against σ_yy (no lateral confinement).
fn check_ball_stresses(state: &Path, platens: &Path) {
    let v = Vtp::read(state);
    let p = Vtp::read(platens);
    p.check_sizes();
    assert_eq!((p.points, p.lines, p.verts), (4, 2, 0));
    let floats = |v: &Vtp, section: &str, name: &str| -> Vec<f64> {
        v.arrays[&(section.to_string(), name.to_string())]
            .1
            .iter()
            .map(|t| t.parse().unwrap())
            .collect()
    };
    let wall_force = floats(&p, "CellData", "force_n_m");
    let wall_y = floats(&p, "Points", "coordinates");
    let platen = v.field["platen_force_n_m"];
    // Bottom platen first, then the top one; each force is the balls' force on it.
    let reaction = 0.5 * (wall_force[4] - wall_force[1]);
    assert!(
        (reaction / platen - 1.0).abs() < 1e-12,
        "{reaction} against {platen}"
    );
    let height = wall_y[7] - wall_y[1];
    assert!(height > 0.0, "{wall_y:?}");
    let r = floats(&v, "PointData", "radius_m");
    let (sxx, syy) = (
        floats(&v, "PointData", "stress_xx_pa"),
        floats(&v, "PointData", "stress_yy_pa"),
    );
    let weighted = |s: &[f64]| -> f64 {
        s.iter()
            .zip(&r)
            .map(|(s, r)| std::f64::consts::PI * r * r * s)
            .sum()
    };
    let axial = -weighted(&syy) / height;
    assert!(
        (axial / platen - 1.0).abs() < 0.10,
        "balls' mean axial stress × width {axial} N/m against the platen reaction {platen} N/m"
    );
    assert!(weighted(&sxx).abs() < 0.2 * weighted(&syy).abs());
}

/// The system fonts, with "sans-serif" resolved as a browser on this machine would, through
/// fontconfig (fontdb's own default is Arial).
fn svg_fonts() -> usvg::FontdbResolver {
    let sans = std::process::Command::new("fc-match")
        .args(["-f", "%{family[0]}", "sans-serif"])
        .output()
        .ok()
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .filter(|f| !f.is_empty())
        .unwrap_or_else(|| "DejaVu Sans".into());
    usvg::FontdbResolver::new(move || {
        let mut db = usvg::fontdb::Database::new();
        db.load_system_fonts();
        db.set_sans_serif_family(sans);
        db
    })
}

/// What is wrong with one SVG as laid out by usvg (the renderer of resvg): elements outside the
/// canvas (1 px slack for anti-aliasing) and legend swatches printed over text (a filled shape at
/// most 20 px across with more than 30 % of its box on a text's box, as Fig 14's swatches once
/// covered their labels). Also the number of texts laid out with glyphs, so that missing fonts
/// cannot make the check vacuous.
fn svg_defects(text: &str, fonts: &usvg::FontdbResolver) -> (Vec<String>, usize) {
    let resolvers = usvg::Resolvers {
        font: fonts,
        ..Default::default()
    };
    let tree = usvg::Tree::from_str(text, &usvg::Options::default(), &resolvers).unwrap();
    let (w, h) = (tree.size().width(), tree.size().height());
    let mut defects = Vec::new();
    let mut glyphs = 0;
    let (mut texts, mut swatches) = (Vec::new(), Vec::new());
    let mut stack = vec![tree.root()];
    while let Some(g) = stack.pop() {
        for n in g.children() {
            let (what, bbox) = match n {
                usvg::Node::Group(c) => {
                    stack.push(c);
                    continue;
                }
                usvg::Node::Text(t) => {
                    glyphs += usize::from(!t.flattened().children().is_empty());
                    let s: String = t.chunks().iter().map(|c| c.text()).collect();
                    let b = t.abs_bounding_box();
                    texts.push((s.clone(), b));
                    (format!("text {s:?}"), Some(b))
                }
                usvg::Node::Path(p) => {
                    let b = p.abs_bounding_box();
                    if let Some(b) =
                        b.filter(|b| p.fill().is_some() && b.width() <= 20.0 && b.height() <= 20.0)
                    {
                        swatches.push(b);
                    }
                    ("shape".to_string(), b)
                }
                usvg::Node::Image(_) => continue,
            };
            let out_of_canvas = |b: &usvg::Rect| {
                b.left() < -1.0 || b.top() < -1.0 || b.right() > w + 1.0 || b.bottom() > h + 1.0
            };
            if let Some(b) = bbox.filter(out_of_canvas) {
                defects.push(format!(
                    "{what} outside the {w} × {h} px canvas at x {:.0}..{:.0}, y {:.0}..{:.0}",
                    b.left(),
                    b.right(),
                    b.top(),
                    b.bottom()
                ));
            }
        }
    }
    for (s, t) in &texts {
        let covered = swatches.iter().any(|b| {
            let dx = t.right().min(b.right()) - t.left().max(b.left());
            let dy = t.bottom().min(b.bottom()) - t.top().max(b.top());
            dx > 0.0 && dy > 0.0 && dx * dy > 0.3 * b.width() * b.height()
        });
        if covered && !s.trim().is_empty() {
            defects.push(format!("a swatch over the text {s:?}"));
        }
    }
    (defects, glyphs)
}

/// Every SVG in `dir` is free of [`svg_defects`] and has laid-out text.
pub fn check_svgs_inside_canvas(dir: &Path) {
    let fonts = svg_fonts();
    let mut figures = 0;
    let mut found = Vec::new();
    let mut names: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    names.sort();
    for path in names {
        figures += 1;
        let (defects, glyphs) = svg_defects(&std::fs::read_to_string(&path).unwrap(), &fonts);
        assert!(
            glyphs > 0,
            "{}: no text laid out (no system fonts?)",
            path.display()
        );
        let file = path.file_name().unwrap().to_str().unwrap().to_string();
        found.extend(defects.into_iter().map(|d| format!("{file}: {d}")));
    }
    assert!(
        found.is_empty(),
        "{}: {} defect(s): {found:#?}",
        dir.display(),
        found.len()
    );
    assert!(figures >= 20, "{figures} figures in {}", dir.display());
}

/// The check sees what it is for: a swatch laid over its label (the old Fig 14 legend) and a
/// label past the canvas's edge are reported, the same swatch beside its label is not.
#[test]
fn the_svg_check_catches_a_swatch_over_its_label_and_text_off_the_canvas() {
    let fonts = svg_fonts();
    let svg = |swatch_x: f64, text_x: f64| {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"300\" height=\"100\">\
             <rect x=\"{swatch_x}\" y=\"40\" width=\"14\" height=\"14\" fill=\"#0072b2\"/>\
             <text x=\"{text_x}\" y=\"52\" font-family=\"sans-serif\" font-size=\"14\">θ = 15°</text></svg>"
        )
    };
    let (beside, glyphs) = svg_defects(&svg(10.0, 30.0), &fonts);
    assert!(glyphs > 0, "no fonts");
    assert!(beside.is_empty(), "{beside:?}");
    let (over, _) = svg_defects(&svg(34.0, 30.0), &fonts);
    assert!(
        over.iter().any(|d| d.contains("swatch over the text")),
        "{over:?}"
    );
    let (off, _) = svg_defects(&svg(10.0, 280.0), &fonts);
    assert!(off.iter().any(|d| d.contains("outside")), "{off:?}");
}

/// Every committed study in `paper/` lists the sha256 of each figure it shows and one verification
/// row per published trend. CI regenerates the quick study byte for byte; the replicated design
/// study takes too long to rerun there, so this is what keeps its committed files consistent: each
/// listed file exists in `figures/<study>/` with exactly that hash, and the verification table has
/// T1–T14 once each with a known verdict.
#[test]
fn committed_reports_match_their_figures_and_their_verification_tables_parse() {
    use sha2::{Digest, Sha256};
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut studies = 0;
    for entry in std::fs::read_dir(root.join("paper")).unwrap() {
        let dir = entry.unwrap().path();
        let report = dir.join("report.md");
        if !report.exists() {
            continue;
        }
        studies += 1;
        let study = dir.file_name().unwrap().to_str().unwrap().to_string();
        let text = std::fs::read_to_string(&report).unwrap();
        let figures = text
            .split("| figure | sha256 |")
            .nth(1)
            .unwrap_or_else(|| panic!("{study}: no figure hash table"));
        let mut listed = 0;
        for line in figures.lines().skip(2).take_while(|l| l.starts_with('|')) {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            let (file, hash) = (cells[1], cells[2].trim_matches('`'));
            let bytes = std::fs::read(root.join("figures").join(&study).join(file))
                .unwrap_or_else(|e| panic!("{study}: {file} listed in the report: {e}"));
            let actual: String = Sha256::digest(&bytes)
                .iter()
                .map(|b| format!("{b:02x}"))
                .collect();
            assert_eq!(actual, hash, "{study}: {file} differs from its report");
            listed += 1;
        }
        assert!(listed >= 20, "{study}: only {listed} figures listed");
        let mut ids = Vec::new();
        for line in text.lines().filter(|l| l.starts_with("| T")) {
            let cells: Vec<&str> = line.split('|').map(str::trim).collect();
            assert_eq!(cells.len(), 8, "{study}: {line}");
            let verdict = cells[6].trim_matches('*');
            assert!(
                ["reproduced", "partly", "not reproduced", "not tested"].contains(&verdict),
                "{study}: verdict {verdict:?} in {line}"
            );
            ids.push(cells[1].to_string());
        }
        let expected: Vec<String> = (1..=14).map(|k| format!("T{k}")).collect();
        assert_eq!(ids, expected, "{study}: verification rows");
    }
    assert!(studies >= 1);
}
