//! Local shading and bounce directions, mirroring glsl/shading.glsl.

use super::scene_data::{Light, Material, SceneData};
use super::scene_hit::{intersect_scene, NO_OBJECT};
use super::shapes::Ray;
use crate::real::{Real, Vector};
use crate::scene::{MaterialKind, ReflectType};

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

/// The surface colour at p; textures (checkerboard, Perlin) hook in here.
pub fn material_color<R: Real>(m: &Material<R>, _p: R::V) -> R::V {
    m.color
}

/// 1 when nothing lies strictly between p (beyond eps) and the light, else 0.
pub fn light_visibility<R: Real>(scene: &SceneData<R>, p: R::V, l: R::V, dist: R, eps: R) -> R {
    let h = intersect_scene(scene, &Ray { origin: p, dir: l }, eps, dist);
    if h.object == NO_OBJECT {
        R::ONE
    } else {
        R::ZERO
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
        let highlight = if (rv.to_f64() as f32) > 0.0 {
            rv.pow_f32(m.shininess)
        } else {
            R::ZERO
        };
        c += m.specular * highlight * radiance;
    }
    c
}

/// Sum over all lights; mirror and glass surfaces only get the specular term.
pub fn shade_local<R: Real>(
    scene: &SceneData<R>,
    m: &Material<R>,
    p: R::V,
    n: R::V,
    view: R::V,
    eps: R,
) -> R::V {
    let base_color = material_color(m, p);
    let phong_only = m.reflect_type != ReflectType::None;
    let mut color = R::V::splat(R::ZERO);
    for light in &scene.lights {
        let to_light = light.pos - p;
        let dist = to_light.length();
        let l = to_light / dist;
        let visibility = light_visibility(scene, p, l, dist, eps);
        if visibility == R::ZERO {
            continue;
        }
        color +=
            light_contribution(m, light, base_color, n, l, dist, view, phong_only) * visibility;
    }
    color
}
