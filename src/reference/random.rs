//! Counter-based random numbers, mirroring glsl/random.glsl bit for bit.

use crate::real::Real;

pub fn pcg_hash(v: u32) -> u32 {
    let state = v.wrapping_mul(747796405).wrapping_add(2891336453);
    let word = ((state >> ((state >> 28) + 4)) ^ state).wrapping_mul(277803737);
    (word >> 22) ^ word
}

pub fn hash4(a: u32, b: u32, c: u32, d: u32) -> u32 {
    pcg_hash(a.wrapping_add(pcg_hash(b.wrapping_add(pcg_hash(c.wrapping_add(pcg_hash(d)))))))
}

/// The keys of a stream of random numbers (glsl/random.glsl `RandomKey`): pixel, animation frame
/// and the stream's purpose, the three keys random01 takes before a draw's index.
#[derive(Debug, Clone, Copy)]
pub struct RandomKey {
    pub pixel: u32,
    pub frame: u32,
    pub stream: u32,
}

/// Uniform in [0, 1) with 24 bits: exact in f32 and f64 alike.
pub fn random01<R: Real>(a: u32, b: u32, c: u32, d: u32) -> R {
    R::from_u32(hash4(a, b, c, d) >> 8) * R::from_f64(1.0 / 16777216.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_and_identical_in_both_precisions() {
        let mut sum = 0.0;
        for i in 0..10000 {
            let a: f32 = random01(i, 7, 3, 1);
            let b: f64 = random01(i, 7, 3, 1);
            assert_eq!(a as f64, b, "24-bit values are exact in f32");
            assert!((0.0..1.0).contains(&b));
            sum += b;
        }
        // Mean of 10^4 uniforms: standard error 0.0029; 0.01 is 3.5 sigma.
        assert!((sum / 10000.0 - 0.5).abs() < 0.01, "mean {}", sum / 10000.0);
        assert_ne!(hash4(1, 2, 3, 4), hash4(2, 1, 3, 4), "keys are not symmetric");
    }
}
