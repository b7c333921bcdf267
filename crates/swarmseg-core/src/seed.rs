//! Seeds for independent random streams, derived from one scene seed.
//!
//! Every derivation in swarmseg (a robot's offset stream, the topology's or the placement's
//! stream, a fault's draw) hashes its inputs with SplitMix64's finaliser, [`mix64`]: a
//! bijection of `u64` whose outputs look independent even for consecutive inputs.

/// The multiplier SplitMix64 steps its state by (⌊2⁶⁴/φ⌋, odd).
pub const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function (Steele, Lea & Flood, 2014).
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_values_and_spread() {
        // SplitMix64 with state 0 stepped once: its first output is 0xE220A8397B1DCDAF.
        assert_eq!(mix64(GOLDEN), 0xE220_A839_7B1D_CDAF);
        // Consecutive inputs differ in about half their bits.
        let bits = (mix64(1) ^ mix64(2)).count_ones();
        assert!((16..=48).contains(&bits), "{bits}");
    }
}
