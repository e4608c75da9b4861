//! A tiny deterministic random generator (xorshift64, Marsaglia 2003) for reproducible test
//! points: the same seed gives the same points on every machine, with no dependency.

pub struct XorShift64 {
    state: u64,
}

impl XorShift64 {
    /// Any seed works: it is spread by a multiplication and forced odd, never the fixed point 0.
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) | 1,
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        self.state ^= self.state << 13;
        self.state ^= self.state >> 7;
        self.state ^= self.state << 17;
        self.state
    }

    /// Uniform in [-1, 1), from the top 53 bits.
    pub fn symmetric_unit(&mut self) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        2.0 * unit - 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn deterministic_and_in_range() {
        let (mut a, mut b) = (XorShift64::new(7), XorShift64::new(7));
        let xs: Vec<f64> = (0..1000).map(|_| a.symmetric_unit()).collect();
        assert!(xs.iter().all(|x| (-1.0..1.0).contains(x)));
        assert!(xs.iter().any(|&x| x < -0.9) && xs.iter().any(|&x| x > 0.9));
        assert_eq!(
            xs[999],
            (0..1000).map(|_| b.symmetric_unit()).last().unwrap()
        );
        assert_ne!(XorShift64::new(0).next_u64(), 0);
    }
}
