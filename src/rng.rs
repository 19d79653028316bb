//! Random streams. One ChaCha8 stream per (study seed, stage, case, replica): the seed selects the
//! key, and the stream id is a hash of the stage name, case label and replica index, so adding a case
//! never shifts another case's numbers.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sha2::{Digest, Sha256};

/// Versions of the random-number crates, recorded in every cache key: a minor release may change the
/// numbers drawn from the same seed.
pub const RNG_CRATES: &str = "rand 0.10, rand_chacha 0.10";

/// The stream for one (seed, stage, case, replica).
pub fn stream(seed: u64, stage: &str, case: &str, replica: u32) -> ChaCha8Rng {
    let mut h = Sha256::new();
    h.update(stage.as_bytes());
    h.update([0]);
    h.update(case.as_bytes());
    h.update([0]);
    h.update(replica.to_le_bytes());
    let d = h.finalize();
    let mut id = [0u8; 8];
    id.copy_from_slice(&d[..8]);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(u64::from_le_bytes(id));
    rng
}

/// A uniform draw in [lo, hi).
pub fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    use rand::Rng;
    // 53 random bits -> [0, 1) exactly as f64, independent of rand's float sampling internals.
    let u = (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64);
    lo + (hi - lo) * u
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn streams_differ_by_stage_case_and_replica_and_repeat_for_equal_ids() {
        let a = stream(7, "pack", "ucs", 0).next_u64();
        assert_eq!(a, stream(7, "pack", "ucs", 0).next_u64());
        assert_ne!(a, stream(7, "pack", "ucs", 1).next_u64());
        assert_ne!(a, stream(7, "pack", "brazilian", 0).next_u64());
        assert_ne!(a, stream(7, "tessellate", "ucs", 0).next_u64());
        assert_ne!(a, stream(8, "pack", "ucs", 0).next_u64());
    }

    #[test]
    fn uniform_stays_in_range() {
        let mut r = stream(1, "t", "c", 0);
        for _ in 0..10_000 {
            let v = uniform(&mut r, 2.0, 3.0);
            assert!((2.0..3.0).contains(&v));
        }
    }
}
