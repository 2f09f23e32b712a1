//! Ray-primitive intersectors, mirroring glsl/shapes.glsl function for function and operation for
//! operation. Each returns the nearest valid hit with t > t_min as (t, outward geometric normal).
//! `!(t > t_min)` is deliberate where it appears: it rejects NaN, as the GLSL does.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::real::{Real, Vector};

#[derive(Debug, Clone, Copy)]
pub struct Ray<R: Real> {
    pub origin: R::V,
    pub dir: R::V,
}

pub fn intersect_plane<R: Real>(
    ray: &Ray<R>,
    plane_normal: R::V,
    dist: R,
    t_min: R,
) -> Option<(R, R::V)> {
    let denom = plane_normal.dot(ray.dir);
    if denom == R::ZERO {
        return None;
    }
    let t = (dist - plane_normal.dot(ray.origin)) / denom;
    (t > t_min).then_some((t, plane_normal))
}

pub fn intersect_sphere<R: Real>(
    ray: &Ray<R>,
    center: R::V,
    radius: R,
    t_min: R,
) -> Option<(R, R::V)> {
    let f = ray.origin - center;
    let a = ray.dir.dot(ray.dir);
    let b = f.dot(ray.dir);
    let c = f.dot(f) - radius * radius;
    let disc = b * b - a * c;
    if disc < R::ZERO {
        return None;
    }
    let s = disc.sqrt();
    let t1 = (-b - s) / a;
    let t2 = (-b + s) / a;
    let t = if t1 > t_min {
        t1
    } else if t2 > t_min {
        t2
    } else {
        return None;
    };
    Some((t, (ray.origin + ray.dir * t - center) / radius))
}

/// Möller–Trumbore: t, u, v by Cramer's rule.
pub fn intersect_triangle_algebraic<R: Real>(
    ray: &Ray<R>,
    v0: R::V,
    v1: R::V,
    v2: R::V,
    t_min: R,
) -> Option<(R, R::V)> {
    let e1 = v1 - v0;
    let e2 = v2 - v0;
    let normal = e1.cross(e2).normalize();
    let p = ray.dir.cross(e2);
    let det = e1.dot(p);
    if det == R::ZERO {
        return None;
    }
    let inv_det = R::ONE / det;
    let s = ray.origin - v0;
    let u = s.dot(p) * inv_det;
    if u < R::ZERO || u > R::ONE {
        return None;
    }
    let q = s.cross(e1);
    let v = ray.dir.dot(q) * inv_det;
    if v < R::ZERO || u + v > R::ONE {
        return None;
    }
    let t = e2.dot(q) * inv_det;
    (t > t_min).then_some((t, normal))
}

/// Plane first, then the inside test by the signs of the three signed areas.
pub fn intersect_triangle_geometric<R: Real>(
    ray: &Ray<R>,
    v0: R::V,
    v1: R::V,
    v2: R::V,
    t_min: R,
) -> Option<(R, R::V)> {
    let n = (v1 - v0).cross(v2 - v0);
    let normal = n.normalize();
    let denom = n.dot(ray.dir);
    if denom == R::ZERO {
        return None;
    }
    let t = n.dot(v0 - ray.origin) / denom;
    if !(t > t_min) {
        return None;
    }
    let p = ray.origin + ray.dir * t;
    if (v1 - v0).cross(p - v0).dot(n) < R::ZERO {
        return None;
    }
    if (v2 - v1).cross(p - v1).dot(n) < R::ZERO {
        return None;
    }
    if (v0 - v2).cross(p - v2).dot(n) < R::ZERO {
        return None;
    }
    Some((t, normal))
}

/// Slabs, one axis at a time; an axis the ray runs parallel to only tests the origin.
pub fn intersect_box<R: Real>(ray: &Ray<R>, lo: R::V, hi: R::V, t_min: R) -> Option<(R, R::V)> {
    let mut t_near = -R::INF;
    let mut t_far = R::INF;
    let mut near_axis = 0;
    let mut far_axis = 0;
    for i in 0..3 {
        let (d, o) = (ray.dir.get(i), ray.origin.get(i));
        if d == R::ZERO {
            if o < lo.get(i) || o > hi.get(i) {
                return None;
            }
            continue;
        }
        let inv = R::ONE / d;
        let mut t0 = (lo.get(i) - o) * inv;
        let mut t1 = (hi.get(i) - o) * inv;
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        if t0 > t_near {
            t_near = t0;
            near_axis = i;
        }
        if t1 < t_far {
            t_far = t1;
            far_axis = i;
        }
    }
    if t_near > t_far {
        return None;
    }
    // Entering through the near face its normal opposes the ray; leaving, it follows the ray.
    let mut normal = R::V::splat(R::ZERO);
    let t = if t_near > t_min {
        normal.set(
            near_axis,
            if ray.dir.get(near_axis) > R::ZERO {
                -R::ONE
            } else {
                R::ONE
            },
        );
        t_near
    } else if t_far > t_min {
        normal.set(
            far_axis,
            if ray.dir.get(far_axis) > R::ZERO {
                R::ONE
            } else {
                -R::ONE
            },
        );
        t_far
    } else {
        return None;
    };
    Some((t, normal))
}

/// A disc (a cap) of the given centre, normal and radius.
pub fn intersect_disc<R: Real>(
    ray: &Ray<R>,
    center: R::V,
    disc_normal: R::V,
    radius: R,
    t_min: R,
) -> Option<R> {
    let denom = disc_normal.dot(ray.dir);
    if denom == R::ZERO {
        return None;
    }
    let t = disc_normal.dot(center - ray.origin) / denom;
    if !(t > t_min) {
        return None;
    }
    let r = ray.origin + ray.dir * t - center;
    (r.dot(r) <= radius * radius).then_some(t)
}

/// Capped cylinder: the open side between the two cap planes, plus both caps.
pub fn intersect_cylinder<R: Real>(
    ray: &Ray<R>,
    bottom: R::V,
    top: R::V,
    radius: R,
    t_min: R,
) -> Option<(R, R::V)> {
    let mut best: Option<(R, R::V)> = None;
    let mut t = R::INF;
    let axis_v = top - bottom;
    let height = axis_v.length();
    let axis = axis_v / height;
    let oc = ray.origin - bottom;
    let d_a = ray.dir.dot(axis);
    let o_a = oc.dot(axis);
    let d_p = ray.dir - axis * d_a;
    let o_p = oc - axis * o_a;
    let a = d_p.dot(d_p);
    let b = d_p.dot(o_p);
    let c = o_p.dot(o_p) - radius * radius;
    let disc = b * b - a * c;
    if a > R::ZERO && disc >= R::ZERO {
        let s = disc.sqrt();
        for tc in [(-b - s) / a, (-b + s) / a] {
            let h = o_a + tc * d_a;
            if tc > t_min && tc < t && h >= R::ZERO && h <= height {
                t = tc;
                best = Some((tc, (o_p + d_p * tc).normalize()));
            }
        }
    }
    if let Some(tc) = intersect_disc(ray, bottom, -axis, radius, t_min) {
        if tc < t {
            t = tc;
            best = Some((tc, -axis));
        }
    }
    if let Some(tc) = intersect_disc(ray, top, axis, radius, t_min) {
        if tc < t {
            best = Some((tc, axis));
        }
    }
    best
}

/// Outward normal of a cone side at E = P - apex: normalize(E - |E|/cos(alpha) * axis), with the
/// axis pointing from the apex to the base. At the apex itself it points away from the base.
pub fn cone_normal<R: Real>(e: R::V, axis: R::V, cos_alpha: R) -> R::V {
    let len = e.length();
    if len == R::ZERO {
        return -axis;
    }
    (e - axis * (len / cos_alpha)).normalize()
}

/// Capped cone: the open side from apex to base (one nappe), plus the base cap.
pub fn intersect_cone<R: Real>(
    ray: &Ray<R>,
    base: R::V,
    apex: R::V,
    radius: R,
    t_min: R,
) -> Option<(R, R::V)> {
    let mut best: Option<(R, R::V)> = None;
    let mut t = R::INF;
    let axis_v = base - apex;
    let height = axis_v.length();
    let axis = axis_v / height;
    let slant2 = height * height + radius * radius;
    let cos2 = height * height / slant2;
    let cos_alpha = height / slant2.sqrt();
    let co = ray.origin - apex;
    let d_a = ray.dir.dot(axis);
    let o_a = co.dot(axis);
    // a t^2 + 2 b t + c = 0 for points with (E.axis)^2 = |E|^2 cos^2(alpha).
    let a = d_a * d_a - cos2 * ray.dir.dot(ray.dir);
    let b = d_a * o_a - cos2 * ray.dir.dot(co);
    let c = o_a * o_a - cos2 * co.dot(co);
    let mut roots = [R::INF, R::INF];
    if a != R::ZERO {
        let disc = b * b - a * c;
        if disc >= R::ZERO {
            let s = disc.sqrt();
            roots = [(-b - s) / a, (-b + s) / a];
        }
    } else if b != R::ZERO {
        // The ray runs parallel to a generator: the quadratic is linear.
        roots[0] = -c / (R::TWO * b);
    }
    for tc in roots {
        let h = o_a + tc * d_a;
        if tc > t_min && tc < t && h >= R::ZERO && h <= height {
            t = tc;
            best = Some((tc, cone_normal(co + ray.dir * tc, axis, cos_alpha)));
        }
    }
    if let Some(tc) = intersect_disc(ray, base, axis, radius, t_min) {
        if tc < t {
            best = Some((tc, axis));
        }
    }
    best
}

#[cfg(test)]
#[path = "shapes_tests.rs"]
mod tests;
