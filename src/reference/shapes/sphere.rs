//! The sphere (Sphere): its intersector(s), its hit and its magnitude, mirroring
//! glsl/shapes/sphere.glsl function for function.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::*;
use crate::reference::shape_hit::ShapeHit;
use crate::flat::{SceneData, Sphere};
use crate::real::{abs3, select_max, select_min, Real, Vector};
use crate::reference::animation::animated_center;

/// "Nearest valid" (scene-format.md §2): t_near if it is past t_min, else t_far if it is.
pub fn pick_root<R: Real>(t_near: R, t_far: R, t_min: R) -> Option<R> {
    let t = if t_near > t_min { t_near } else { t_far };
    (t > t_min).then_some(t)
}

/// The sphere's hit normal and point from t: re-projected onto the sphere.
pub fn sphere_surface<R: Real>(ray: &Ray<R>, center: R::V, radius: R, t: R) -> SurfaceHit<R> {
    let normal = safe_normalize::<R>(ray.origin + ray.dir * t - center, -ray.dir);
    SurfaceHit { t, normal, point: center + normal * radius }
}

/// Textbook quadratic: t = -b ± sqrt(b² - ac) with b = f·d.
pub fn intersect_sphere_naive<R: Real>(ray: &Ray<R>, center: R::V, radius: R, t_min: R) -> Option<SurfaceHit<R>> {
    let f = ray.origin - center;
    let a = ray.dir.dot(ray.dir);
    let b = f.dot(ray.dir);
    let c = f.dot(f) - radius * radius;
    let disc = b * b - a * c;
    if disc < R::ZERO {
        return None;
    }
    let s = disc.sqrt();
    let t = pick_root((-b - s) / a, (-b + s) / a, t_min)?;
    Some(sphere_surface(ray, center, radius, t))
}

/// Haines et al., Ray Tracing Gems ch. 7: perpendicular-distance discriminant, q-form roots.
pub fn intersect_sphere_stable<R: Real>(ray: &Ray<R>, center: R::V, radius: R, t_min: R) -> Option<SurfaceHit<R>> {
    let f = ray.origin - center;
    let a = ray.dir.dot(ray.dir);
    let b = -f.dot(ray.dir);
    let perp = f + ray.dir * (b / a);
    let delta = radius * radius - perp.dot(perp);
    if delta < R::ZERO {
        return None;
    }
    let c = f.dot(f) - radius * radius;
    let q = b + sign_of(b) * (a * delta).sqrt();
    let (t0, t1) = if q == R::ZERO { (R::ZERO, R::ZERO) } else { (c / q, q / a) };
    let t = pick_root(select_min(t0, t1), select_max(t0, t1), t_min)?;
    Some(sphere_surface(ray, center, radius, t))
}

impl<R: Real> ShapeHit<R> for Sphere<R> {
    fn hit(&self, scene: &SceneData<R>, ray: &Ray<R>, t_min: R) -> Option<SurfaceHit<R>> {
        let center = animated_center(self.center, self.bounce_k1, self.bounce_k2, scene.frame);
        if scene.numerics.sphere_stable {
            intersect_sphere_stable(ray, center, self.radius, t_min)
        } else {
            intersect_sphere_naive(ray, center, self.radius, t_min)
        }
    }

    fn magnitude(&self, scene: &SceneData<R>, m: R::V) -> R::V {
        let center = animated_center(self.center, self.bounce_k1, self.bounce_k2, scene.frame);
        m + abs3::<R>(center) + R::V::splat(self.radius)
    }
}
