//! Local shading and bounce directions, mirroring glsl/shading.glsl.

use super::scene_data::{Light, Material, SceneData};
use super::scene_hit::Shape;
use super::shadows::light_visibility;
use super::textures::{checker_factor, perlin_factor};
use crate::real::{Real, Vector};
use crate::scene::{MaterialKind, ReflectType, Special};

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
    Some((d * eta + n * (eta * cos_i - k.sqrt())).normalize())
}

/// The surface colour at p, with its texture; `n` is the geometric (unflipped) normal.
pub fn material_color<R: Real>(m: &Material<R>, p: R::V, n: R::V, shape: Shape) -> R::V {
    match m.special {
        Special::Checkerboard => m.color * checker_factor(p, n, shape == Shape::Plane, m.checker_size),
        Special::Perlin => m.color * perlin_factor::<R>(p, m.noise_frequency, m.noise_octaves),
        Special::None => m.color,
    }
}

#[allow(clippy::too_many_arguments)]
pub fn light_contribution<R: Real>(
    m: &Material<R>,
    light: &Light<R>,
    base_color: R::V,
    n: R::V,
    l: R::V,
    dist: R,
    view: R::V,
    phong_only: bool,
) -> R::V {
    if m.kind == MaterialKind::Basic {
        return base_color;
    }
    let attenuation = light.attenuate * dist;
    let radiance = light.color * light.intensity / attenuation;
    let mut c = R::V::splat(R::ZERO);
    if !phong_only {
        c += base_color * n.dot(l).max(R::ZERO) * radiance;
    }
    if m.kind == MaterialKind::Phong {
        let r = reflect_dir::<R>(-l, n);
        let rv = r.dot(view).max(R::ZERO);
        // pow has no double overload in GLSL: the highlight is evaluated in f32 on both sides.
        let highlight = if (rv.to_f64() as f32) > 0.0 { rv.pow_f32(m.shininess) } else { R::ZERO };
        c += m.specular * highlight * radiance;
    }
    c
}

/// Sum over all lights; mirror and glass surfaces only get the specular term. N·L and the
/// attenuation use the light's centre; soft shadows change only its visibility.
#[allow(clippy::too_many_arguments)]
pub fn shade_local<R: Real>(
    scene: &SceneData<R>,
    m: &Material<R>,
    p: R::V,
    n: R::V,
    geometric_n: R::V,
    shape: Shape,
    view: R::V,
    eps: R,
    pixel: u32,
    depth: u32,
) -> R::V {
    let base_color = material_color(m, p, geometric_n, shape);
    let phong_only = m.reflect_type != ReflectType::None;
    let mut color = R::V::splat(R::ZERO);
    for (i, light) in scene.lights.iter().enumerate() {
        let to_light = light.pos - p;
        let dist = to_light.length();
        let l = to_light / dist;
        let visibility = light_visibility(scene, p, n, light.pos, eps, pixel, i as u32 | (depth << 16));
        if visibility == R::ZERO {
            continue;
        }
        color += light_contribution(m, light, base_color, n, l, dist, view, phong_only) * visibility;
    }
    color
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec3, Vec3};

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
            let r32 = refract_dir::<f32>(d.as_vec3(), Vec3::Z, eta as f32);
            for r in [r64.map(|v| v.as_vec3()), r32].into_iter().flatten() {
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
