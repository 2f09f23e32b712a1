//! Hard and soft shadows, mirroring glsl/shadows.glsl.

use super::random::{random01, RandomKey};
use super::scene_hit::occluded;
use super::shapes::{safe_normalize, Ray};
use super::spawn::{spawn_origin, spawn_t_min};
use super::textures::plane_axis;
use super::trace::Surface;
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
    let pi = R::from_f64(crate::layout::real_constant("PI"));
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

/// Whether nothing lies between origin and (1 − SHADOW_EPSILON) of the way to target.
pub fn sample_unblocked<R: Real>(scene: &SceneData<R>, origin: R::V, target: R::V, t_min: R) -> bool {
    let to_target = target - origin;
    let dist = to_target.length();
    if dist == R::ZERO {
        return true;
    }
    let reach = dist * (R::ONE - R::from_f64(real_constant("SHADOW_EPSILON")));
    !occluded(scene, &Ray { origin, dir: to_target / dist }, t_min, reach)
}

/// The unblocked fraction of the light seen from surface s (its normal facing the viewer): one
/// ray to its centre for hard shadows, k x k rays to its samples (drawn from `key`) for soft ones.
pub fn light_visibility<R: Real>(scene: &SceneData<R>, s: &Surface<R>, light_pos: R::V, key: RandomKey) -> R {
    let soft = LightSampling { radius: scene.shadow_radius, pattern: scene.shadow_pattern, k: scene.shadow_samples };
    let offset = scene.numerics.spawn_offset;
    let (p, n) = (s.point, s.normal);
    let side = if n.dot(light_pos - p) >= R::ZERO { n } else { -n };
    let origin = spawn_origin::<R>(p, side, s.err, offset);
    let t_min = spawn_t_min(scene.eps, offset);
    if soft.k == 0 {
        return if sample_unblocked(scene, origin, light_pos, t_min) { R::ONE } else { R::ZERO };
    }
    // A light at p itself has no direction: any axis serves, n is at hand.
    let axis = safe_normalize::<R>(light_pos - p, n);
    let mut unblocked = 0u32;
    for i in 0..soft.k * soft.k {
        if sample_unblocked(scene, origin, light_sample_point(light_pos, axis, &soft, i, key), t_min) {
            unblocked += 1;
        }
    }
    R::from_u32(unblocked) / R::from_u32(soft.k * soft.k)
}
