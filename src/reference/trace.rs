//! Camera rays and the Whitted bounce loop, mirroring glsl/trace.glsl.

use super::optics::{reflect_dir, refract_dir};
use super::random::random01;
use super::scene_hit::ShapeKind;
use super::scene_hit::{intersect_scene, Hit, NO_OBJECT};
use super::shading::shade_local;
use super::shapes::Ray;
use super::spawn::{spawn_origin, spawn_t_min};
use crate::flat::{Material, SceneData};
use crate::real::{Real, Vector};
use crate::scene::{ReflectType, TirMode};

/// The camera basis in the reference's precision (glsl/types.glsl `Camera`): `right` and `up`
/// carry the field-of-view and aspect scale (src/scene/camera.rs).
#[derive(Debug, Clone, Copy)]
pub struct Camera<R: Real> {
    pub eye: R::V,
    pub forward: R::V,
    pub right: R::V,
    pub up: R::V,
}

/// Where a path segment shades and continues from (glsl/types.glsl `Surface`).
#[derive(Debug, Clone, Copy)]
pub struct Surface<R: Real> {
    pub point: R::V,
    /// Turned towards the incoming ray.
    pub normal: R::V,
    /// Whether the normal had to be turned: the ray was inside.
    pub inside: bool,
    /// As the intersector gave it (textures use it, so both sides of a plane match).
    pub geometric_normal: R::V,
    pub shape: ShapeKind,
    /// spawn_error of the point.
    pub err: R,
}

/// The point (pixel + (ox, oy)) of an image of `size` pixels through the camera.
pub fn camera_ray<R: Real>(cam: &Camera<R>, pixel: [u32; 2], size: [u32; 2], ox: R, oy: R) -> Ray<R> {
    let u = (R::from_u32(pixel[0]) + ox) / R::from_u32(size[0]) * R::TWO - R::ONE;
    let v = R::ONE - (R::from_u32(pixel[1]) + oy) / R::from_u32(size[1]) * R::TWO;
    Ray { origin: cam.eye, dir: (cam.forward + cam.right * u + cam.up * v).unit() }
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

/// The ray that continues from a mirror or glass surface s (reflected, or refracted with eta =
/// ratio entering and 1/ratio leaving), started on the side it leaves to; None when the path ends.
pub fn continue_ray<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, s: &Surface<R>, m: &Material<R>) -> Option<Ray<R>> {
    if m.reflect_type == ReflectType::None || m.reflectivity < scene.eps {
        return None;
    }
    let n = s.normal;
    let (dir, side) = if m.reflect_type == ReflectType::Mirror {
        (reflect_dir::<R>(ray.dir, n), n)
    } else {
        let ratio = m.refraction_ratio;
        let eta = if s.inside { R::ONE / ratio } else { ratio };
        match refract_dir(ray.dir, n, eta) {
            Some(d) => (d, -n),
            None if scene.tir != TirMode::Reflect => return None,
            None => (reflect_dir::<R>(ray.dir, n), n),
        }
    };
    Some(Ray { origin: spawn_origin::<R>(s.point, side, s.err, scene.numerics.spawn_offset), dir })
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

/// The hit as the surface a path segment shades and continues from: its point (recomputed from
/// the surface; o + t·d without the spawn offset) and its normal turned towards the ray, `inside`
/// when it had to be turned.
pub fn surface_facing<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, hit: &Hit<R>) -> Surface<R> {
    let point = if scene.numerics.spawn_offset { hit.point } else { ray.origin + ray.dir * hit.t };
    let inside = hit.normal.dot(ray.dir) > R::ZERO;
    let normal = if inside { -hit.normal } else { hit.normal };
    Surface { point, normal, inside, geometric_normal: hit.normal, shape: hit.shape, err: hit.err }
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
        let s = surface_facing(scene, &ray, &hit);
        if depth == 0 {
            primary = Primary { object: hit.object, t: hit.t, normal: s.normal };
        }
        let m = &scene.materials[hit.material as usize];
        color += shade_local(scene, m, &s, -ray.dir, pixel, depth) * weight;
        let Some(next) = continue_ray(scene, &ray, &s, m) else {
            break;
        };
        weight *= m.reflectivity;
        ray = next;
    }
    (color, primary)
}
