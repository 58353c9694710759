//! Noise draws that are the same bits on every platform and thread count.
//!
//! Hand-written on purpose (no `rand`): SplitMix64 (Steele, Lea and Flood
//! 2014) is a 64-bit generator of a few lines with good statistical quality
//! for this use, and a draw here must never change under a dependency
//! upgrade, or the manifest hash of every existing sweep would change. Each
//! (replicate, factor) pair gets its own stream derived from the seed, so a
//! draw does not depend on the order in which draws are made.
//!
//! Normal draws use Marsaglia's polar method. Its logarithm is computed here
//! from `+ − × ÷` only ([`ln`]), and `sqrt` is correctly rounded by IEEE 754,
//! so unlike the platform's `libm` the result is bit-identical everywhere.

use crate::input::noise::Distribution;

/// SplitMix64.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator at `seed`.
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The stream of replicate `replicate`, noise factor `factor`.
    pub fn stream(seed: u64, replicate: usize, factor: usize) -> Self {
        let mut g = Self(seed);
        let a = g.next_u64();
        let mut h = Self(a ^ (replicate as u64).wrapping_mul(0xD1B5_4A32_D192_ED03));
        let b = h.next_u64();
        Self(b ^ (factor as u64).wrapping_mul(0x8CB9_2BA7_2F3D_8DD7))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1), 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A standard normal draw (polar method).
    pub fn next_normal(&mut self) -> f64 {
        loop {
            let u = 2.0 * self.next_f64() - 1.0;
            let v = 2.0 * self.next_f64() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                return u * (-2.0 * ln(s) / s).sqrt();
            }
        }
    }

    /// A draw from `d`.
    pub fn draw(&mut self, d: &Distribution) -> f64 {
        match *d {
            Distribution::Normal { mean, sd } => mean + sd * self.next_normal(),
            Distribution::Uniform { low, high } => low + (high - low) * self.next_f64(),
        }
    }
}

/// Natural logarithm of a finite `x > 0` from basic arithmetic only:
/// `x = m·2^e` with `m` in [√½, √2), `ln m = 2·atanh((m−1)/(m+1))` by its
/// series. Accurate to about 1 ulp.
pub fn ln(x: f64) -> f64 {
    if !(x > 0.0 && x.is_finite()) {
        return f64::NAN;
    }
    let (mut x, mut e) = (x, 0i64);
    if x < f64::MIN_POSITIVE {
        // Subnormal: scale into the normal range first.
        x *= (1u64 << 54) as f64;
        e -= 54;
    }
    let bits = x.to_bits();
    e += ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    let t = (m - 1.0) / (m + 1.0);
    let t2 = t * t;
    // t·(1 + t²/3 + t⁴/5 + …); |t| ≤ 0.1716, so 14 terms reach 1e-22.
    let mut sum = 0.0;
    let mut k = 27.0;
    while k >= 1.0 {
        sum = sum * t2 + 1.0 / k;
        k -= 2.0;
    }
    2.0 * t * sum + e as f64 * std::f64::consts::LN_2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ln_matches_the_platform_to_an_ulp_or_two() {
        for &x in &[
            1e-300, 1e-10, 0.3, 0.5, 0.999, 1.0, 1.5, 2.0, 10.0, 1e10, 1e300, 5e-324,
        ] {
            let (a, b) = (ln(x), x.ln());
            assert!(
                (a - b).abs() <= 4.0 * f64::EPSILON * b.abs().max(1.0),
                "ln({x}) = {a}, libm {b}"
            );
        }
        assert!(ln(0.0).is_nan() && ln(-1.0).is_nan());
    }

    #[test]
    fn streams_are_fixed_and_distinct() {
        // Golden values: these bits are part of every manifest hash.
        assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
        let a = SplitMix64::stream(7, 0, 0).next_u64();
        let b = SplitMix64::stream(7, 1, 0).next_u64();
        let c = SplitMix64::stream(7, 0, 1).next_u64();
        assert!(a != b && a != c && b != c);
    }

    #[test]
    fn normal_draws_have_mean_0_and_sd_1() {
        let mut g = SplitMix64::new(42);
        let n = 20_000;
        let xs: Vec<f64> = (0..n).map(|_| g.next_normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.03, "mean {mean}");
        assert!((var - 1.0).abs() < 0.05, "variance {var}");
    }
}
