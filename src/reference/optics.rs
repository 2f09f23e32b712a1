//! Reflection and refraction directions, mirroring glsl/optics.glsl.

use crate::real::{Real, Vector};

pub fn reflect_dir<R: Real>(d: R::V, n: R::V) -> R::V {
    d - n * (R::TWO * n.dot(d))
}

/// Snell's law in vector form with eta = n_i / n_t and n facing the incoming ray;
/// None past the critical angle (total internal reflection).
pub fn refract_dir<R: Real>(d: R::V, n: R::V, eta: R) -> Option<R::V> {
    let cos_i = -n.dot(d);
    let k = R::ONE - eta * eta * (R::ONE - cos_i * cos_i);
    if k < R::ZERO {
        return None;
    }
    Some((d * eta + n * (eta * cos_i - k.sqrt())).unit())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec3, Vec3A as Vec3};

    /// Sweep incidence angles across the critical angle for eta = 1.5 (leaving glass): never NaN,
    /// refracted rays are unit length, and f32 and f64 agree on TIR except within a band of
    /// 1e-6 in sin(theta) around the critical value 1/1.5 (f32's rounding of sin is ~6e-8).
    #[test]
    fn refraction_near_the_critical_angle() {
        let eta = 1.5f64;
        let critical = 1.0 / eta;
        let n = DVec3::Z;
        for i in -2000..=2000 {
            let s = critical + i as f64 * 1e-7;
            let d = DVec3::new(s, 0.0, -(1.0 - s * s).sqrt());
            let r64 = refract_dir::<f64>(d, n, eta);
            let r32 = refract_dir::<f32>(d.as_vec3a(), Vec3::Z, eta as f32);
            for r in [r64.map(|v| v.as_vec3a()), r32].into_iter().flatten() {
                assert!(r.is_finite() && (r.length() - 1.0).abs() < 1e-5, "sin {s}: {r}");
            }
            assert_eq!(r64.is_none(), s > critical, "f64 decides TIR exactly at sin {s}");
            if (s - critical).abs() > 1e-6 {
                assert_eq!(r32.is_none(), r64.is_none(), "f32 and f64 disagree on TIR at sin {s}");
            }
        }
        // Exactly grazing and exactly normal incidence.
        assert!(refract_dir::<f64>(DVec3::new(1.0, 0.0, 0.0), n, 0.8).is_some_and(|r| r.is_finite()));
        assert_eq!(refract_dir::<f64>(-n, n, 0.8), Some(-n));
    }
}
