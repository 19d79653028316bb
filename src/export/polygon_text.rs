//! Plain polygon text: one grain per block, `grain <k> mineral <short> vertices <n>` followed by
//! `x y` lines in metres (counter-clockwise).

/// Write grains (mineral index, polygon [m]).
pub fn write(grains: &[(u8, Vec<[f64; 2]>)], shorts: &[&str]) -> String {
    let mut s = String::from("# gbm2d grain polygons; coordinates in m, counter-clockwise\n");
    for (k, (m, p)) in grains.iter().enumerate() {
        s.push_str(&format!(
            "grain {k} mineral {} vertices {}\n",
            shorts[*m as usize],
            p.len()
        ));
        for v in p {
            s.push_str(&format!("{:e} {:e}\n", v[0], v[1]));
        }
    }
    s
}
