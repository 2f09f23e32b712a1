//! Local shading (surface colour and direct light), mirroring glsl/shading.glsl.

use super::optics::reflect_dir;
use super::random::RandomKey;
use super::scene_hit::ShapeKind;
use super::shadows::light_visibility;
use super::textures::{checker_factor, perlin_factor};
use super::trace::Surface;
use crate::flat::{Light, Material, SceneData};
use crate::real::{select_max, Real, Vector};
use crate::scene::{MaterialKind, ReflectType, Special};

/// The surface colour at p, with its texture; `n` is the geometric (unflipped) normal.
pub fn material_color<R: Real>(m: &Material<R>, p: R::V, n: R::V, shape: ShapeKind) -> R::V {
    match m.special {
        Special::Checkerboard => m.color * checker_factor(p, n, shape == ShapeKind::Plane, m.checker_size),
        Special::Perlin => m.color * perlin_factor::<R>(p, m.noise_frequency, m.noise_octaves),
        Special::None => m.color,
    }
}

/// One light's direct contribution at a point of normal n, the light at unit direction l and
/// distance dist. Mirror and glass surfaces only get the specular term.
pub fn light_contribution<R: Real>(
    m: &Material<R>,
    light: &Light<R>,
    base_color: R::V,
    n: R::V,
    l: R::V,
    dist: R,
    view: R::V,
) -> R::V {
    if m.kind == MaterialKind::Basic {
        return base_color;
    }
    let phong_only = m.reflect_type != ReflectType::None;
    let attenuation = light.attenuate * dist;
    let radiance = light.color * light.intensity / attenuation;
    let mut c = R::V::splat(R::ZERO);
    if !phong_only {
        c += base_color * select_max(n.dot(l), R::ZERO) * radiance;
    }
    if m.kind == MaterialKind::Phong {
        let r = reflect_dir::<R>(-l, n);
        let rv = select_max(r.dot(view), R::ZERO);
        // pow has no double overload in GLSL: the highlight is evaluated in f32 on both sides.
        let highlight = if (rv.to_f64() as f32) > 0.0 { rv.pow_f32(m.shininess) } else { R::ZERO };
        c += m.specular * highlight * radiance;
    }
    c
}

/// Sum over all lights at surface s seen along `view` by path segment `depth` of `pixel`'s path.
/// N·L and the attenuation use the light's centre; soft shadows change only its visibility.
pub fn shade_local<R: Real>(
    scene: &SceneData<R>,
    m: &Material<R>,
    s: &Surface<R>,
    view: R::V,
    pixel: u32,
    depth: u32,
) -> R::V {
    let base_color = material_color(m, s.point, s.geometric_normal, s.shape);
    let mut color = R::V::splat(R::ZERO);
    for (i, light) in scene.lights.iter().enumerate() {
        let to_light = light.pos - s.point;
        let dist = to_light.length();
        // A light exactly at p has no direction to shade with: it adds nothing (never NaN).
        if dist == R::ZERO {
            continue;
        }
        let l = to_light / dist;
        let key = RandomKey { pixel, frame: scene.frame, stream: i as u32 | (depth << 16) };
        let visibility = light_visibility(scene, s, light.pos, key);
        if visibility == R::ZERO {
            continue;
        }
        color += light_contribution(m, light, base_color, s.normal, l, dist, view) * visibility;
    }
    color
}
