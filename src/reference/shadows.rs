//! Hard and soft shadows, mirroring glsl/shadows.glsl.

use super::random::{random01, RandomKey};
use super::scene_hit::Query;
use super::shapes::Ray;
use super::spawn::spawn_origin;
use super::textures::plane_axis;
use super::types::Surface;
use crate::flat::SceneData;
use crate::layout::real_constant;
use crate::real::{select_max, Real, Vector};
use crate::scene::ShadowPattern;

/// A scene's soft-shadow settings (glsl/shadows.glsl `LightSampling`): k x k samples (k = 0: hard
/// shadows) on a light of this radius, in this pattern.
#[derive(Debug, Clone, Copy)]
pub struct LightSampling<R: Real> {
    pub radius: R,
    pub pattern: ShadowPattern,
    pub k: u32,
}

/// Shadow sample s (of k x k) around a light centred at `center`, seen along `axis`; random
/// numbers drawn from `key` at indices 2s and 2s + 1.
pub fn light_sample_point<R: Real>(center: R::V, axis: R::V, soft: &LightSampling<R>, s: u32, key: RandomKey) -> R::V {
    let LightSampling { radius, pattern, k } = *soft;
    let (i, j) = (s % k, s / k);
    let kf = R::from_u32(k);
    let r1: R = random01(key.pixel, key.frame, key.stream, 2 * s);
    let r2: R = random01(key.pixel, key.frame, key.stream, 2 * s + 1);
    if matches!(pattern, ShadowPattern::Grid | ShadowPattern::Jittered) {
        let (a, b) = if pattern == ShadowPattern::Grid { (R::HALF, R::HALF) } else { (r1, r2) };
        let u = ((R::from_u32(i) + a) / kf * R::TWO - R::ONE) * radius;
        let v = ((R::from_u32(j) + b) / kf * R::TWO - R::ONE) * radius;
        let ax = plane_axis::<R>(axis);
        let ay = axis.cross(ax);
        return center + ax * u + ay * v;
    }
    let pi = R::from_f64(const { crate::layout::real_constant("PI") });
    let theta = R::TWO * pi * (R::from_u32(i) + r1) / kf;
    let (ct, st) = (theta.cos_f32(), theta.sin_f32());
    let offset = if pattern == ShadowPattern::SphereAngles {
        let phi = pi * (R::from_u32(j) + r2) / kf;
        let sp = phi.sin_f32();
        R::V::new(sp * ct, sp * st, phi.cos_f32())
    } else {
        let u = (R::from_u32(j) + r2) / kf * R::TWO - R::ONE;
        let rho = select_max(R::ONE - u * u, R::ZERO).sqrt();
        R::V::new(rho * ct, rho * st, u)
    };
    center + offset * radius
}

/// The scene's soft-shadow settings (k = 0: hard shadows).
pub fn scene_light_sampling<R: Real>(scene: &SceneData<R>) -> LightSampling<R> {
    LightSampling { radius: scene.shadow_radius, pattern: scene.shadow_pattern, k: scene.shadow_samples }
}

/// Shadow rays per light: one to its centre for hard shadows, k x k for soft ones.
pub fn shadow_samples<R: Real>(soft: &LightSampling<R>) -> u32 {
    if soft.k == 0 {
        1
    } else {
        soft.k * soft.k
    }
}

/// Where shadow rays from surface s towards a light at light_pos start: off the side that faces
/// the light.
pub fn shadow_origin<R: Real>(scene: &SceneData<R>, s: &Surface<R>, light_pos: R::V) -> R::V {
    let side = if s.normal.dot(light_pos - s.point) >= R::ZERO { s.normal } else { -s.normal };
    spawn_origin::<R>(s.point, side, s.err, scene.numerics.spawn_offset)
}

/// The point shadow ray s aims at: the light's centre for hard shadows, else light_sample_point.
pub fn shadow_target<R: Real>(light_pos: R::V, axis: R::V, soft: &LightSampling<R>, s: u32, key: RandomKey) -> R::V {
    if soft.k == 0 {
        return light_pos;
    }
    light_sample_point(light_pos, axis, soft, s, key)
}

/// The shadow query from origin towards target, ending (1 − SHADOW_EPSILON) of the way there;
/// None when the target is at the origin itself (unblocked, nothing to ask).
pub fn shadow_query<R: Real>(origin: R::V, target: R::V, t_min: R) -> Option<Query<R>> {
    let to_target = target - origin;
    let dist = to_target.length();
    if dist == R::ZERO {
        return None;
    }
    let reach = dist * (R::ONE - R::from_f64(const { real_constant("SHADOW_EPSILON") }));
    Some(Query { ray: Ray { origin, dir: to_target / dist }, t_min, t_max: reach, any: true })
}

/// The unblocked fraction of a light whose `unblocked` of `samples` shadow rays met nothing.
pub fn light_visibility<R: Real>(unblocked: u32, samples: u32) -> R {
    R::from_u32(unblocked) / R::from_u32(samples)
}
