//! Laboratory tests between rigid frictionless platens: uniaxial compression (UCS) and the
//! Brazilian disc test, with their stop rule and measurements.

pub mod biaxial;
pub mod brazilian;
pub mod platens;
pub mod uniaxial;

pub use platens::{PlatenRun, Sample, StopReason};

/// A test history as CSV (SI units).
pub fn history_csv(samples: &[Sample], area: f64) -> Vec<u8> {
    let mut s = String::from("step,time_s,axial_strain,lateral_strain,stress_pa,cracks\n");
    for x in samples {
        s.push_str(&format!(
            "{},{:e},{:e},{:e},{:e},{}\n",
            x.step,
            x.time,
            x.axial_strain,
            x.lateral_strain,
            x.force / area,
            x.cracks
        ));
    }
    s.into_bytes()
}

/// Parse a history CSV written by [`history_csv`]: (ε_a, ε_l, σ [Pa]) rows.
pub fn parse_history(bytes: &[u8]) -> Vec<(f64, f64, f64)> {
    String::from_utf8_lossy(bytes)
        .lines()
        .skip(1)
        .filter_map(|l| {
            let f: Vec<f64> = l.split(',').filter_map(|x| x.parse().ok()).collect();
            (f.len() >= 5).then(|| (f[2], f[3], f[4]))
        })
        .collect()
}
