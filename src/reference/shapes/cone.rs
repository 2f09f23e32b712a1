//! The cone (Cone): its intersector(s), its hit and its magnitude, mirroring
//! glsl/shapes/cone.glsl function for function.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::*;
use crate::reference::shape_hit::ShapeHit;
use crate::flat::{Cone, SceneData};
use crate::real::{abs3, Real, Vector};

/// The cone side's outward normal and its hit point re-projected onto the surface: at axial
/// coordinate h from the apex, exactly slope·h from the axis along the radial part `radial`.
/// At the apex itself the normal points away from the base. Returns (normal, point).
pub fn cone_surface<R: Real>(radial: R::V, h: R, apex: R::V, axis: R::V, slope: R) -> (R::V, R::V) {
    let out_dir = safe_normalize::<R>(radial, -axis);
    let normal = safe_normalize::<R>(out_dir - axis * slope, -axis);
    (normal, apex + axis * h + out_dir * (slope * h))
}

/// Capped cone: the open side from apex to base (one nappe), plus the base cap, solved in the
/// cone's frame with a and c as factored differences of squares (see glsl/shapes.glsl).
pub fn intersect_cone<R: Real>(ray: &Ray<R>, base: R::V, apex: R::V, radius: R, t_min: R) -> Option<SurfaceHit<R>> {
    let mut best: Option<SurfaceHit<R>> = None;
    let mut t = R::INF;
    let AxialRay { axis, height, o_a, d_a, o_p, d_p } = axial_ray(ray, apex, base);
    let slope = radius / height;
    let co = ray.origin - apex;
    let d_len = d_p.length();
    let o_len = o_p.length();
    let a = (d_len - slope * d_a) * (d_len + slope * d_a);
    let b = d_p.dot(o_p) - slope * slope * (d_a * o_a);
    let c = (o_len - slope * o_a) * (o_len + slope * o_a);
    let mut roots = [R::INF, R::INF];
    if a != R::ZERO {
        // The cone's perpendicular-distance discriminant from the moment w = d × co.
        let w = ray.dir.cross(co);
        let w_a = w.dot(axis).abs();
        let w_p = slope * (w - axis * w.dot(axis)).length();
        let disc = (w_p - w_a) * (w_p + w_a);
        if disc >= R::ZERO {
            roots = q_roots(a, b, disc, c);
        }
    } else if b != R::ZERO {
        // The ray runs parallel to a generator: the quadratic is linear.
        roots[0] = -c / (R::TWO * b);
    }
    for tc in roots {
        let h = o_a + tc * d_a;
        if tc > t_min && tc < t && h >= R::ZERO && h <= height {
            t = tc;
            let (normal, point) = cone_surface(o_p + d_p * tc, h, apex, axis, slope);
            best = Some(SurfaceHit { t: tc, normal, point });
        }
    }
    if let Some(cap) = intersect_disc(ray, base, axis, radius, t_min) {
        if cap.t < t {
            best = Some(cap);
        }
    }
    best
}

/// Where a far ray is restarted for the cone solve: the point of its line closest to the axis,
/// moved into the cone's axial range (see glsl/shapes.glsl).
pub fn cone_shift<R: Real>(ray: &Ray<R>, base: R::V, apex: R::V) -> R {
    let AxialRay { height, o_a, d_a, o_p, d_p, .. } = axial_ray(ray, apex, base);
    let dd = d_p.dot(d_p);
    if d_a == R::ZERO {
        return if dd > R::ZERO { -o_p.dot(d_p) / dd } else { R::ZERO };
    }
    let t_apex = -o_a / d_a;
    let t_base = (height - o_a) / d_a;
    let t_axis = if dd > R::ZERO { -o_p.dot(d_p) / dd } else { t_apex };
    select_min(select_max(t_axis, select_min(t_apex, t_base)), select_max(t_apex, t_base))
}

pub fn intersect_cone_shifted<R: Real>(
    ray: &Ray<R>,
    base: R::V,
    apex: R::V,
    radius: R,
    t_min: R,
) -> Option<SurfaceHit<R>> {
    // A far ray from cone_shift's point, a near one where it is (see glsl/shapes.glsl).
    let f = (base + apex) * R::HALF - ray.origin;
    let t_shift = if f.dot(f) > capped_reach2(apex - base, radius) { cone_shift(ray, base, apex) } else { R::ZERO };
    let solve_ray = Ray { origin: ray.origin + ray.dir * t_shift, dir: ray.dir };
    intersect_cone(&solve_ray, base, apex, radius, t_min - t_shift).map(|h| SurfaceHit { t: h.t + t_shift, ..h })
}

impl<R: Real> ShapeHit<R> for Cone<R> {
    fn hit(&self, scene: &SceneData<R>, ray: &Ray<R>, t_min: R) -> Option<SurfaceHit<R>> {
        if scene.numerics.quadric_shift {
            intersect_cone_shifted(ray, self.bottom, self.top, self.radius, t_min)
        } else {
            intersect_cone(ray, self.bottom, self.top, self.radius, t_min)
        }
    }

    fn magnitude(&self, _: &SceneData<R>, m: R::V) -> R::V {
        m + abs3::<R>(self.bottom) + abs3::<R>(self.top) + R::V::splat(self.radius)
    }
}
