//! The paired rate rule (physics.md, Decisions): is a platen velocity v quasi-static?
//!
//! The same specimen is loaded at v and at v/2, for n ≥ [`MIN_PAIRS`] specimens (the study's
//! replica seeds). With d_i = peak_i(v) − peak_i(v/2), v is quasi-static when
//! |mean(d)| < [`QUASI_STATIC`] × mean(peak(v/2)). While the standard error of that relative mean
//! change, sd(d)/√n / mean(peak(v/2)), exceeds [`STANDARD_ERROR_LIMIT`], pairs are added, up to
//! [`MAX_PAIRS`]; a verdict whose standard error is still above the limit then is reported as
//! undecided. One specimen's change is reported but decides nothing: at low damping one
//! specimen's rerun scatter reached 6.4 %, more than the limit itself.

use super::uniaxial::UcsSummary;
use serde::{Deserialize, Serialize};

/// Largest |mean paired change| / mean peak at v/2 accepted as quasi-static [-].
pub const QUASI_STATIC: f64 = 0.02;
/// Standard error of the relative mean change above which pairs are added [-].
pub const STANDARD_ERROR_LIMIT: f64 = 0.015;
/// Pairs always run.
pub const MIN_PAIRS: usize = 3;
/// Pairs at most (the isotropic specimens of replicas 0 … MAX_PAIRS − 1 are in every plan).
pub const MAX_PAIRS: usize = 6;

/// One specimen loaded at both velocities.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RatePair {
    /// The specimen's replica.
    pub replica: u32,
    /// UCS test at the study's velocity (replica 0: the calibrated run itself).
    pub at_velocity: UcsSummary,
    /// UCS test of the same specimen at half of it.
    pub at_half: UcsSummary,
}

impl RatePair {
    /// This pair's peak change, (peak at v − peak at v/2) / peak at v/2 [-]: reported, decides
    /// nothing on its own.
    pub fn relative_change(&self) -> f64 {
        self.at_velocity.peak_stress / self.at_half.peak_stress - 1.0
    }
}

/// The rate check of a study: its pairs and the rule's verdict.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct RateCheckResult {
    /// The study's platen velocity [m/s].
    pub velocity: f64,
    /// The pairs, replica 0 first.
    pub pairs: Vec<RatePair>,
    /// Mean paired change of the peak / mean peak at v/2 [-].
    pub mean_change: f64,
    /// Its standard error, sd(d)/√n / mean peak at v/2 [-] (n − 1 in the sd).
    pub standard_error: f64,
    /// |mean change| < 2 %.
    pub quasi_static: bool,
    /// The standard error is at most 1.5 %: the verdict is decided.
    pub decided: bool,
}

/// (mean change, standard error) of pairs, both relative to the mean peak at v/2 [-]; the
/// standard error is infinite for fewer than two pairs.
fn statistics(pairs: &[RatePair]) -> (f64, f64) {
    let (a, b): (Vec<f64>, Vec<f64>) = pairs
        .iter()
        .map(|p| (p.at_velocity.peak_stress, p.at_half.peak_stress))
        .unzip();
    paired_change(&a, &b)
}

/// The paired rule's statistics of any measured quantity: with d_i = a_i − b_i, (mean(d),
/// sd(d)/√n) over mean(b) [-] (n − 1 in the sd; the standard error is infinite for fewer than
/// two pairs). Offsets common to both members of a pair cancel.
pub fn paired_change(a: &[f64], b: &[f64]) -> (f64, f64) {
    assert_eq!(a.len(), b.len(), "paired samples");
    let n = a.len() as f64;
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let reference = b.iter().sum::<f64>() / n;
    let mean = d.iter().sum::<f64>() / n;
    let se = if a.len() < 2 {
        f64::INFINITY
    } else {
        let var = d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (var / n).sqrt()
    };
    (mean / reference, se / reference)
}

/// Whether the rule asks for another pair after `pairs`.
pub fn needs_another(pairs: &[RatePair]) -> bool {
    pairs.len() < MIN_PAIRS
        || (pairs.len() < MAX_PAIRS && statistics(pairs).1 > STANDARD_ERROR_LIMIT)
}

impl RateCheckResult {
    /// The verdict on `pairs` (at least two).
    pub fn of(velocity: f64, pairs: Vec<RatePair>) -> RateCheckResult {
        let (mean_change, standard_error) = statistics(&pairs);
        RateCheckResult {
            velocity,
            pairs,
            mean_change,
            standard_error,
            quasi_static: mean_change.abs() < QUASI_STATIC,
            decided: standard_error <= STANDARD_ERROR_LIMIT,
        }
    }
}

impl std::fmt::Display for RateCheckResult {
    /// The verdict in words: mean ± standard error, n, and what the rule says.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "mean paired change {:+.1} % ± {:.1} % (SE, n = {}): {}{}",
            100.0 * self.mean_change,
            100.0 * self.standard_error,
            self.pairs.len(),
            if self.quasi_static {
                "quasi-static (|mean| < 2 %)"
            } else {
                "NOT quasi-static (|mean| ≥ 2 %)"
            },
            if self.decided {
                ""
            } else {
                ", undecided (SE > 1.5 %)"
            }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::protocol::StopReason;

    fn pair(at_v: f64, at_half: f64) -> RatePair {
        let s = |peak| UcsSummary {
            peak_stress: peak,
            peak_strain: 0.0,
            young_modulus: 0.0,
            poisson_ratio: 0.0,
            stop: StopReason::PostPeak,
            cracks_at_peak: 0,
            cracks_at_stop: 0,
            steps: 0,
            timestep: 0.0,
        };
        RatePair {
            replica: 0,
            at_velocity: s(at_v),
            at_half: s(at_half),
        }
    }

    /// Changes +1, +2, +3 MPa on peaks of 100 MPa: mean 2 % (not below the limit), sd 1 MPa,
    /// standard error 1/√3 % — decided, not quasi-static.
    #[test]
    fn the_mean_and_standard_error_are_those_of_the_paired_differences() {
        let r = RateCheckResult::of(
            0.1,
            vec![pair(101.0, 100.0), pair(102.0, 100.0), pair(103.0, 100.0)],
        );
        assert!((r.mean_change - 0.02).abs() < 1e-12);
        assert!((r.standard_error - 0.01 / 3f64.sqrt()).abs() < 1e-12);
        assert!(!r.quasi_static && r.decided);
        assert!(!needs_another(&r.pairs));
    }

    /// Specimen scatter common to both velocities cancels in the pairs: peaks of 50, 100 and
    /// 150 MPa at v/2, each 1 MPa higher at v, give a standard error of 0 although the peaks
    /// scatter by 50 MPa, and a mean change of 1 MPa / 100 MPa.
    #[test]
    fn specimen_scatter_cancels_in_the_pairs() {
        let pairs = vec![pair(51.0, 50.0), pair(101.0, 100.0), pair(151.0, 150.0)];
        let (mean, se) = statistics(&pairs);
        assert!((mean - 0.01).abs() < 1e-12 && se < 1e-12, "{mean} {se}");
    }

    /// Fewer than three pairs always ask for another; scattered pairs ask for more up to six.
    #[test]
    fn pairs_are_added_while_the_standard_error_is_large_up_to_six() {
        let mut pairs = vec![pair(110.0, 100.0), pair(90.0, 100.0)];
        assert!(needs_another(&pairs));
        pairs.push(pair(105.0, 100.0));
        // d = +10, −10, +5: se = sd/√3 ≈ 5.8 % > 1.5 %.
        assert!(needs_another(&pairs));
        pairs.extend([pair(95.0, 100.0), pair(108.0, 100.0), pair(93.0, 100.0)]);
        assert!(!needs_another(&pairs));
        let r = RateCheckResult::of(0.1, pairs);
        assert!(!r.decided && r.quasi_static);
    }
}
