//! Camera rays and the Whitted bounce loop, mirroring glsl/trace.glsl.

use super::optics::{reflect_dir, refract_dir};
use super::random::random01;
use super::scene_hit::{intersect_scene, NO_OBJECT};
use super::shading::shade_local;
use super::shapes::Ray;
use super::spawn::{spawn_origin, spawn_t_min};
use crate::flat::{Material, SceneData};
use crate::real::{Real, Vector};
use crate::scene::{ReflectType, TirMode};

/// The point (px + ox, py + oy) through the camera basis; `right` and `up` carry fov and aspect.
#[allow(clippy::too_many_arguments)]
pub fn camera_ray<R: Real>(
    eye: R::V,
    forward: R::V,
    right: R::V,
    up: R::V,
    px: u32,
    py: u32,
    width: u32,
    height: u32,
    ox: R,
    oy: R,
) -> Ray<R> {
    let u = (R::from_u32(px) + ox) / R::from_u32(width) * R::TWO - R::ONE;
    let v = R::ONE - (R::from_u32(py) + oy) / R::from_u32(height) * R::TWO;
    Ray { origin: eye, dir: (forward + right * u + up * v).unit() }
}

/// Where camera sample s of spp falls in its pixel: the centre for one sample, else a random
/// point of cell s of a grid `columns` wide (stratified jitter).
pub fn pixel_sample<R: Real>(pixel: u32, frame: u32, s: u32, spp: u32, columns: u32) -> (R, R) {
    if spp <= 1 {
        return (R::HALF, R::HALF);
    }
    let rows = spp.div_ceil(columns);
    let key = crate::layout::code::PIXEL_SAMPLE_KEY;
    let ox = (R::from_u32(s % columns) + random01::<R>(pixel, frame, key, 2 * s)) / R::from_u32(columns);
    let oy = (R::from_u32(s / columns) + random01::<R>(pixel, frame, key, 2 * s + 1)) / R::from_u32(rows);
    (ox, oy)
}

/// The ray that continues from a mirror or glass surface at p (n facing the incoming ray,
/// `inside` when it had to be turned); None when the path ends.
#[allow(clippy::too_many_arguments)]
pub fn continue_ray<R: Real>(
    ray: &Ray<R>,
    p: R::V,
    n: R::V,
    err: R,
    inside: bool,
    m: &Material<R>,
    eps: R,
    tir_reflect: bool,
    offset: bool,
) -> Option<Ray<R>> {
    if m.reflect_type == ReflectType::None || m.reflectivity < eps {
        return None;
    }
    let (dir, side) = if m.reflect_type == ReflectType::Mirror {
        (reflect_dir::<R>(ray.dir, n), n)
    } else {
        let ratio = m.refraction_ratio;
        let eta = if inside { R::ONE / ratio } else { ratio };
        match refract_dir(ray.dir, n, eta) {
            Some(d) => (d, -n),
            None if !tir_reflect => return None,
            None => (reflect_dir::<R>(ray.dir, n), n),
        }
    };
    Some(Ray { origin: spawn_origin::<R>(p, side, err, offset), dir })
}

/// What the primary ray met, for the per-pixel outputs (glsl/types.glsl `Primary`): its object
/// (NO_OBJECT for none), the distance along the unit camera ray (INF for none) and the normal
/// turned towards the ray (zero for none).
#[derive(Debug, Clone, Copy)]
pub struct Primary<R: Real> {
    pub object: u32,
    pub t: R,
    pub normal: R::V,
}

impl<R: Real> Primary<R> {
    pub fn none() -> Self {
        Primary { object: NO_OBJECT, t: R::INF, normal: R::V::splat(R::ZERO) }
    }
}

/// Up to max_depth segments; returns the colour and what the first segment met. `pixel` keys the
/// random numbers of soft shadows.
pub fn trace_ray<R: Real>(scene: &SceneData<R>, mut ray: Ray<R>, pixel: u32) -> (R::V, Primary<R>) {
    let eps = scene.eps;
    let mut color = R::V::splat(R::ZERO);
    let mut weight = R::ONE;
    let mut primary = Primary::none();
    for depth in 0..scene.max_depth {
        let offset = scene.numerics.spawn_offset;
        // Primary rays reject t <= eps (the assignment's rule); spawned rays as spawn_origin says.
        let t_min = if depth == 0 { eps } else { spawn_t_min(eps, offset) };
        let hit = intersect_scene(scene, &ray, t_min, R::INF);
        if hit.object == NO_OBJECT {
            break;
        }
        let p = if offset { hit.point } else { ray.origin + ray.dir * hit.t };
        let mut n = hit.normal;
        // A normal that had to be turned towards the ray means the ray was inside.
        let inside = n.dot(ray.dir) > R::ZERO;
        if inside {
            n = -n;
        }
        if depth == 0 {
            primary = Primary { object: hit.object, t: hit.t, normal: n };
        }
        let m = &scene.materials[hit.material as usize];
        color += shade_local(scene, m, p, n, hit.err, hit.normal, hit.shape, -ray.dir, eps, pixel, depth) * weight;
        let Some(next) = continue_ray(&ray, p, n, hit.err, inside, m, eps, scene.tir == TirMode::Reflect, offset)
        else {
            break;
        };
        weight *= m.reflectivity;
        ray = next;
    }
    (color, primary)
}
