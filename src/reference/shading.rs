//! Local shading (surface colour and direct light), mirroring glsl/shading.glsl.

use super::optics::reflect_dir;
use super::scene_hit::ShapeKind;
use super::textures::{checker_factor, perlin_factor};
use crate::flat::{Light, Material};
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
