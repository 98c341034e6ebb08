//! Seeded random-number streams and the normal distribution.
//!
//! Every stochastic routine in the workspace takes `rng: &mut R` with `R: Rng + ?Sized`, so any
//! generator works; the workspace's own choice is [`Xoshiro256PlusPlus`], whose `jump()`
//! advances by 2¹²⁸ draws and so yields non-overlapping independent streams. Stream `k` of a
//! seed is the same whatever the thread count, which keeps parallel ensembles bit-identical.

use rand::{Rng, RngExt, SeedableRng};
pub use rand_xoshiro::Xoshiro256PlusPlus;

/// Stream `index` of `seed`: the seeded generator advanced by `index` jumps of 2¹²⁸ draws.
///
/// ```
/// use granular_core::rng::stream;
/// use rand::Rng;
/// let mut a = stream(7, 3);
/// let mut b = stream(7, 3);
/// assert_eq!(a.next_u64(), b.next_u64());
/// assert_ne!(stream(7, 3).next_u64(), stream(7, 4).next_u64());
/// ```
#[must_use]
pub fn stream(seed: u64, index: u64) -> Xoshiro256PlusPlus {
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    // jump_ce(c, 128) jumps c·2¹²⁸ draws at the cost of one jump.
    if index > 0 {
        rng.jump_ce(index, 128);
    }
    rng
}

/// An iterator over the independent streams `0, 1, 2, …` of one seed.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Streams {
    next: Xoshiro256PlusPlus,
}

impl Streams {
    /// Streams of `seed`, starting with stream 0.
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self {
            next: Xoshiro256PlusPlus::seed_from_u64(seed),
        }
    }
}

impl Iterator for Streams {
    type Item = Xoshiro256PlusPlus;
    fn next(&mut self) -> Option<Xoshiro256PlusPlus> {
        let out = self.next.clone();
        self.next.jump();
        Some(out)
    }
}

/// Two independent standard normal deviates by the Box–Muller transform.
///
/// rand 0.10 ships no normal distribution; this is the one place the workspace draws one.
#[inline]
#[must_use]
pub fn standard_normal_pair<R: Rng + ?Sized>(rng: &mut R) -> (f64, f64) {
    // 1 − U lies in (0, 1], so the logarithm is finite.
    let u1 = 1.0 - rng.random::<f64>();
    let u2 = rng.random::<f64>();
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = (core::f64::consts::TAU * u2).sin_cos();
    (r * c, r * s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stream_matches_repeated_jumps() {
        let mut by_jumps = Xoshiro256PlusPlus::seed_from_u64(11);
        by_jumps.jump();
        by_jumps.jump();
        let mut direct = stream(11, 2);
        let mut iter = Streams::new(11).nth(2).unwrap();
        for _ in 0..8 {
            let x = by_jumps.next_u64();
            assert_eq!(x, direct.next_u64());
            assert_eq!(x, iter.next_u64());
        }
    }

    #[test]
    fn box_muller_moments() {
        // Mean 0, variance 1, fourth moment 3: with n = 400 000 the standard errors are
        // 1/√n ≈ 0.0016, √(2/n) ≈ 0.0022 and √(96/n) ≈ 0.015; tolerances are 5σ.
        let mut rng = stream(1, 0);
        let n = 200_000;
        let (mut m1, mut m2, mut m4) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let (a, b) = standard_normal_pair(&mut rng);
            for x in [a, b] {
                m1 += x;
                m2 += x * x;
                m4 += x.powi(4);
            }
        }
        let n = 2.0 * n as f64;
        assert!((m1 / n).abs() < 0.008);
        assert!((m2 / n - 1.0).abs() < 0.011);
        assert!((m4 / n - 3.0).abs() < 0.075);
    }
}
