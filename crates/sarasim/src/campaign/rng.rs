//! One random-number stream per run, keyed by (campaign seed, run index) alone.
//!
//! Run i's parameters depend only on (seed, i), never on thread count, scheduling or how the
//! runs are split into shards: that is what makes sharded campaigns merge byte-identically.
//! The 128-bit state of a PCG-64 (MCG variant, O'Neill 2014) generator is made from the pair
//! with SplitMix64 (Steele, Lea & Flood 2014), whose outputs for nearby inputs are
//! uncorrelated.

use rand_pcg::Pcg64Mcg;

/// SplitMix64 finaliser: a bijective mix of 64 bits.
pub fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The generator of run `index` of the campaign with seed `seed`.
pub fn run_rng(seed: u64, index: u64) -> Pcg64Mcg {
    let a = splitmix64(seed ^ splitmix64(index));
    let b = splitmix64(a ^ 0xD1B5_4A32_D192_ED03);
    // An MCG state must be odd; Pcg64Mcg::new forces that itself.
    Pcg64Mcg::new((u128::from(a) << 64) | u128::from(b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::RngCore;

    #[test]
    fn run_streams_are_reproducible_and_distinct() {
        let mut r1 = run_rng(42, 7);
        let mut r2 = run_rng(42, 7);
        let mut r3 = run_rng(42, 8);
        let mut r4 = run_rng(43, 7);
        let x1 = r1.next_u64();
        assert_eq!(x1, r2.next_u64());
        assert_ne!(x1, r3.next_u64());
        assert_ne!(x1, r4.next_u64());
    }
}
