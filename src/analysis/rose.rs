//! Orientation histograms of cracks (rose diagrams): crack-segment directions folded into
//! [0°, 180°) from the x axis, binned by hand (fixed bins, no hash maps: deterministic). Bins are
//! centred on multiples of the bin width, so the loading axis (90°) and the x axis (0°) are bin
//! centres rather than bin edges (with edges there, a population symmetric about 90° is reported
//! as dominant at 85° or 95° by whichever side wins by one crack).

use serde::{Deserialize, Serialize};

/// A rose histogram.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rose {
    /// Bin width [deg].
    pub bin_width_deg: f64,
    /// Counts per bin, bin k covering [(k − ½)·w, (k + ½)·w), folded (bin 0 holds both ends).
    pub counts: Vec<u32>,
}

impl Rose {
    /// Histogram of axial angles in degrees.
    pub fn of(angles_deg: impl IntoIterator<Item = f64>, bin_width_deg: f64) -> Rose {
        let n = (180.0 / bin_width_deg).round().max(1.0) as usize;
        let mut counts = vec![0u32; n];
        for a in angles_deg {
            let a = a.rem_euclid(180.0);
            let k = ((a / 180.0 * n as f64 + 0.5) as usize) % n;
            counts[k] += 1;
        }
        Rose {
            bin_width_deg: 180.0 / n as f64,
            counts,
        }
    }

    /// The histogram of several histograms' angles together (all binned alike); None for none.
    pub fn pooled<'a>(roses: impl IntoIterator<Item = &'a Rose>) -> Option<Rose> {
        let mut it = roses.into_iter();
        let mut r = it.next()?.clone();
        for o in it {
            assert_eq!(o.counts.len(), r.counts.len(), "pooled roses share bins");
            for (p, n) in r.counts.iter_mut().zip(&o.counts) {
                *p += n;
            }
        }
        Some(r)
    }

    /// Centre of the fullest bin (the lowest such bin on ties) [deg]; None when empty.
    pub fn dominant_deg(&self) -> Option<f64> {
        let max = *self.counts.iter().max()?;
        if max == 0 {
            return None;
        }
        let k = self.counts.iter().position(|&c| c == max)?;
        Some(k as f64 * self.bin_width_deg)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folds_and_bins_axial_angles() {
        let r = Rose::of([91.0, 86.0, 271.0, -89.0, 10.0, 176.0, 3.0], 10.0);
        assert_eq!(r.counts.len(), 18);
        assert_eq!(r.counts[9], 4);
        assert_eq!(r.counts[0], 2, "176° and 3° share the bin centred on 0°");
        assert_eq!(r.counts[1], 1);
        assert_eq!(r.dominant_deg(), Some(90.0));
        let both = Rose::pooled([&r, &Rose::of([4.0, 1.0, -2.0], 10.0)]).unwrap();
        assert_eq!(both.counts[0], 5);
        assert_eq!(both.dominant_deg(), Some(0.0), "5 near 0° beat 4 near 90°");
    }
}
