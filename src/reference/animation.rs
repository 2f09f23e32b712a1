//! The bouncing sphere, mirroring glsl/animation.glsl.

use crate::real::Real;

/// Centre raised by k1 · |round(f/k2) − f/k2| (ties to even, as GLSL's roundEven).
pub fn animated_center<R: Real>(mut center: R::V, k1: R, k2: R, frame: u32) -> R::V {
    use crate::real::Vector;
    if k1 == R::ZERO {
        return center;
    }
    let phase = R::from_u32(frame) / k2;
    let y = center.get(1) + k1 * (phase.round_ties_even() - phase).abs();
    center.set(1, y);
    center
}
