//! SplitMix64: a tiny, fast, fully specified pseudo-random generator, so that every
//! sphere fill, direct shear sample and benchmark scene is reproducible from its seed
//! on any platform and any number of threads.
//!
//! The generator is Steele, Lea & Flood (2014), "Fast splittable pseudorandom number
//! generators", as used to seed xoshiro: the state advances by the golden-ratio
//! increment 0x9E3779B97F4A7C15 and each output is the state passed through the
//! variant-13 finaliser of MurmurHash3. It passes BigCrush; it is not cryptographic.
//! It is written out here rather than taken from a crate so that a seed's sequence
//! never changes with a dependency's version.

/// SplitMix64 state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator started from `seed` (any value, 0 included).
    #[inline]
    pub fn new(seed: u64) -> Self {
        SplitMix64 { state: seed }
    }

    /// The next 64 random bits.
    #[inline]
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in [0, 1) with 53 random bits.
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform number in [lo, hi).
    #[inline]
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_the_reference_sequence_for_seed_zero() {
        // First outputs of the reference C implementation for seed 0.
        let mut r = SplitMix64::new(0);
        assert_eq!(r.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(r.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(r.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn a_unit_float_is_the_top_53_bits_over_two_to_the_53() {
        let mut r = SplitMix64::new(1);
        for _ in 0..1000 {
            let bits = r.clone().next_u64() >> 11;
            assert_eq!(r.next_f64(), bits as f64 / 9_007_199_254_740_992.0);
        }
        let mut r = SplitMix64::new(2);
        let bits = r.clone().next_u64() >> 11;
        let u = bits as f64 / 9_007_199_254_740_992.0;
        assert_eq!(r.uniform(-0.01, 0.01), -0.01 + 0.02 * u);
    }

    #[test]
    fn unit_floats_stay_in_range() {
        let mut r = SplitMix64::new(7);
        for _ in 0..10_000 {
            let x = r.next_f64();
            assert!((0.0..1.0).contains(&x));
        }
    }
}
