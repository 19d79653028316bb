//! Plain polygon text: `#` header lines (units, which grains were dropped), then one grain per
//! block, `grain <id> mineral <short> vertices <n>` followed by `x y` lines in metres.

use super::grains::GrainExport;

/// Write the exported grains.
pub fn write(grains: &GrainExport, shorts: &[&str]) -> String {
    let mut s = String::new();
    for line in grains.header() {
        s.push_str(&format!("# {line}\n"));
    }
    for g in &grains.kept {
        s.push_str(&format!(
            "grain {} mineral {} vertices {}\n",
            g.id,
            shorts[g.mineral as usize],
            g.polygon.len()
        ));
        for v in &g.polygon {
            s.push_str(&format!("{:e} {:e}\n", v[0], v[1]));
        }
    }
    s
}
