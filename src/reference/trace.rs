//! Camera rays and the Whitted bounce loop, mirroring glsl/trace.glsl.

use super::optics::{reflect_dir, refract_dir};
use super::random::{random01, RandomKey};
use super::scene_hit::ShapeKind;
use super::scene_hit::{find_hit, with_spawn_error, Hit, Query, NO_OBJECT};
use super::shading::{light_contribution, material_color};
use super::shadows::{
    light_visibility, scene_light_sampling, shadow_origin, shadow_query, shadow_samples, shadow_target,
};
use super::shapes::{safe_normalize, Ray};
use super::spawn::{spawn_origin, spawn_t_min};
pub use super::types::{Camera, Primary, Surface};
use crate::flat::{Material, SceneData};
use crate::real::{Real, Vector};
use crate::scene::{ReflectType, TirMode};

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

/// The hit as the surface a path segment shades and continues from: its point (recomputed from
/// the surface; o + t·d without the spawn offset) and its normal turned towards the ray, `inside`
/// when it had to be turned.
pub fn surface_facing<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, hit: &Hit<R>) -> Surface<R> {
    let point = if scene.numerics.spawn_offset { hit.point } else { ray.origin + ray.dir * hit.t };
    let inside = hit.normal.dot(ray.dir) > R::ZERO;
    let normal = if inside { -hit.normal } else { hit.normal };
    Surface { point, normal, inside, geometric_normal: hit.normal, shape: hit.shape, err: hit.err }
}

/// A path between two queries of its one traversal (glsl/trace.glsl `PathState`): the segment
/// being traced, the colour gathered so far, and how far the shading of the surface the segment
/// met has got.
#[derive(Debug, Clone, Copy)]
pub struct PathState<R: Real> {
    pub ray: Ray<R>,
    pub depth: u32,
    pub weight: R,
    pub color: R::V,
    pub s: Surface<R>,
    pub material: u32,
    pub base_color: R::V,
    /// This surface's lights summed so far.
    pub local: R::V,
    /// The light being sampled, its next shadow sample, and how many of its samples were unblocked.
    pub light: u32,
    pub shadow_sample: u32,
    pub unblocked: u32,
}

/// A path that starts along `ray` (the camera's) with nothing gathered.
pub fn path_start<R: Real>(ray: Ray<R>) -> PathState<R> {
    let zero = R::V::splat(R::ZERO);
    let none = Surface {
        point: zero,
        normal: zero,
        inside: false,
        geometric_normal: zero,
        shape: ShapeKind::Plane,
        err: R::ZERO,
    };
    PathState {
        ray,
        depth: 0,
        weight: R::ONE,
        color: zero,
        s: none,
        material: 0,
        base_color: zero,
        local: zero,
        light: 0,
        shadow_sample: 0,
        unblocked: 0,
    }
}

/// The path's segment met `hit` (its closest): the surface to shade, whose lights start at 0.
pub fn path_meets<R: Real>(scene: &SceneData<R>, p: &mut PathState<R>, hit: &Hit<R>) {
    p.s = surface_facing(scene, &p.ray, &with_spawn_error(scene, *hit));
    p.material = hit.material;
    let m = &scene.materials[hit.material as usize];
    p.base_color = material_color(m, p.s.point, p.s.geometric_normal, p.s.shape);
    p.local = R::V::splat(R::ZERO);
    p.light = 0;
    p.shadow_sample = 0;
    p.unblocked = 0;
}

/// The path's next query: the next shadow ray of the light being sampled, or once every light
/// is summed, the ray that continues the path; None when the path ends (see glsl/trace.glsl).
pub fn next_query<R: Real>(scene: &SceneData<R>, p: &mut PathState<R>, pixel: u32) -> Option<Query<R>> {
    let soft = scene_light_sampling(scene);
    let samples = shadow_samples(&soft);
    let eps = scene.eps;
    let offset = scene.numerics.spawn_offset;
    while (p.light as usize) < scene.lights.len() {
        let light = &scene.lights[p.light as usize];
        let to_light = light.pos - p.s.point;
        let dist = to_light.length();
        if dist != R::ZERO {
            if p.shadow_sample < samples {
                // Recomputed for each sample, as the kernel does (see glsl/trace.glsl).
                let origin = shadow_origin(scene, &p.s, light.pos);
                // A light at p itself has no direction: any axis serves, n is at hand.
                let axis = if soft.k != 0 { safe_normalize::<R>(to_light, p.s.normal) } else { R::V::splat(R::ZERO) };
                let key = RandomKey { pixel, frame: scene.frame, stream: p.light | (p.depth << 16) };
                let target = shadow_target(light.pos, axis, &soft, p.shadow_sample, key);
                p.shadow_sample += 1;
                if let Some(q) = shadow_query(origin, target, spawn_t_min(eps, offset)) {
                    return Some(q);
                }
                p.unblocked += 1;
                continue;
            }
            let visibility = light_visibility::<R>(p.unblocked, samples);
            if visibility != R::ZERO {
                let m = &scene.materials[p.material as usize];
                let l = to_light / dist;
                p.local += light_contribution(m, light, p.base_color, p.s.normal, l, dist, -p.ray.dir) * visibility;
            }
        }
        p.light += 1;
        p.shadow_sample = 0;
        p.unblocked = 0;
    }
    p.color += p.local * p.weight;
    let m = &scene.materials[p.material as usize];
    let next = continue_ray(scene, &p.ray, &p.s, m)?;
    p.weight *= m.reflectivity;
    p.ray = next;
    p.depth += 1;
    if p.depth >= scene.max_depth {
        return None;
    }
    // Spawned rays accept t as spawn_origin says.
    Some(Query { ray: next, t_min: spawn_t_min(eps, offset), t_max: R::INF, any: false })
}

/// One turn of a path: the closest hit of its query (any hit, for a shadow ray) from the one
/// find_hit, what the path makes of it, and its next query; None when the path ends. `primary`
/// becomes what the path's first segment met (see glsl/trace.glsl).
pub fn path_step<R: Real>(
    scene: &SceneData<R>,
    p: &mut PathState<R>,
    q: &Query<R>,
    pixel: u32,
    primary: &mut Primary<R>,
) -> Option<Query<R>> {
    let hit = find_hit(scene, &q.ray, q.t_min, q.t_max, q.any);
    path_takes_hit(scene, p, q, &hit, pixel, primary)
}

/// What path_step makes of its query's hit, and its next query: the half of path_step after
/// find_hit, so that the CPU backend's packets (src/reference/packet.rs) find the hits of eight
/// paths at once and each path goes on exactly as path_step goes on.
pub fn path_takes_hit<R: Real>(
    scene: &SceneData<R>,
    p: &mut PathState<R>,
    q: &Query<R>,
    hit: &Hit<R>,
    pixel: u32,
    primary: &mut Primary<R>,
) -> Option<Query<R>> {
    if q.any {
        if hit.object == NO_OBJECT {
            p.unblocked += 1;
        }
    } else {
        if hit.object == NO_OBJECT {
            return None;
        }
        path_meets(scene, p, hit);
        if p.depth == 0 {
            *primary = Primary { object: hit.object, t: hit.t, normal: p.s.normal };
        }
    }
    next_query(scene, p, pixel)
}

/// A whole path along camera ray `ray`: up to max_depth segments, turn by turn; returns the
/// colour and what the first segment met. The kernel runs the same turns from its lane loop
/// (glsl/render.comp), where a lane whose path ends starts its next sample or pixel at once.
/// `pixel` keys the random numbers of soft shadows.
pub fn trace_ray<R: Real>(scene: &SceneData<R>, ray: Ray<R>, pixel: u32) -> (R::V, Primary<R>) {
    let mut primary = Primary::none();
    let mut p = path_start(ray);
    // Primary rays reject t <= eps (the assignment's rule).
    let mut q = Query { ray, t_min: scene.eps, t_max: R::INF, any: false };
    if scene.max_depth > 0 {
        while let Some(next) = path_step(scene, &mut p, &q, pixel, &mut primary) {
            q = next;
        }
    }
    (p.color, primary)
}
