//! Ray-primitive intersectors, mirroring glsl/shapes.glsl function for function and operation for
//! operation. Each returns the nearest valid hit with t > t_min: its t, the outward geometric
//! normal and the hit point recomputed from the surface.
//! `!(t > t_min)` is deliberate where it appears: it rejects NaN, as the GLSL does.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub use super::types::{Ray, SurfaceHit};
use crate::real::{abs3, select_max, select_min, Real, Vector};

/// +1 for x >= 0 (zero included), else -1 (GLSL's sign() gives 0 at 0).
pub fn sign_of<R: Real>(x: R) -> R {
    if x >= R::ZERO {
        R::ONE
    } else {
        -R::ONE
    }
}

/// normalize(v), or `fallback` where v is zero (or too small to square): never NaN.
pub fn safe_normalize<R: Real>(v: R::V, fallback: R::V) -> R::V {
    let len2 = v.dot(v);
    if len2 > R::ZERO {
        v / len2.sqrt()
    } else {
        fallback
    }
}

/// p moved onto the plane through `anchor` with unit normal n.
pub fn project_to_plane<R: Real>(p: R::V, anchor: R::V, n: R::V) -> R::V {
    let off = (p - anchor).dot(n);
    p - n * off
}

/// The one t formula of every planar face (see glsl/shapes.glsl).
pub fn plane_t<R: Real>(n: R::V, anchor: R::V, ray: &Ray<R>) -> R {
    n.dot(anchor - ray.origin) / n.dot(ray.dir)
}

pub fn intersect_plane<R: Real>(ray: &Ray<R>, plane_normal: R::V, dist: R, t_min: R) -> Option<SurfaceHit<R>> {
    let denom = plane_normal.dot(ray.dir);
    if denom == R::ZERO {
        return None;
    }
    let t = plane_t(plane_normal, plane_normal * dist, ray);
    if !(t > t_min) {
        return None;
    }
    let point = project_to_plane::<R>(ray.origin + ray.dir * t, plane_normal * dist, plane_normal);
    Some(SurfaceHit { t, normal: plane_normal, point })
}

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

/// Möller–Trumbore: t, u, v by Cramer's rule.
pub fn intersect_triangle_algebraic<R: Real>(
    ray: &Ray<R>,
    v0: R::V,
    v1: R::V,
    v2: R::V,
    t_min: R,
) -> Option<SurfaceHit<R>> {
    let e1 = v1 - v0;
    let e2 = v2 - v0;
    let normal = safe_normalize::<R>(e1.cross(e2), -ray.dir);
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
    let t = plane_t(normal, v0, ray);
    if !(t > t_min) {
        return None;
    }
    Some(SurfaceHit { t, normal, point: project_to_plane::<R>(ray.origin + ray.dir * t, v0, normal) })
}

/// Plane first, then the inside test by the signs of the three signed areas.
pub fn intersect_triangle_geometric<R: Real>(
    ray: &Ray<R>,
    v0: R::V,
    v1: R::V,
    v2: R::V,
    t_min: R,
) -> Option<SurfaceHit<R>> {
    let n = (v1 - v0).cross(v2 - v0);
    let normal = safe_normalize::<R>(n, -ray.dir);
    let denom = n.dot(ray.dir);
    if denom == R::ZERO {
        return None;
    }
    let t = plane_t(normal, v0, ray);
    if !(t > t_min) {
        return None;
    }
    let p = ray.origin + ray.dir * t;
    if (v1 - v0).cross(p - v0).dot(n) < R::ZERO
        || (v2 - v1).cross(p - v1).dot(n) < R::ZERO
        || (v0 - v2).cross(p - v2).dot(n) < R::ZERO
    {
        return None;
    }
    Some(SurfaceHit { t, normal, point: project_to_plane::<R>(p, v0, normal) })
}

/// Woop, Benthin and Wald's watertight test (see glsl/shapes.glsl).
pub fn intersect_triangle_watertight<R: Real>(
    ray: &Ray<R>,
    v0: R::V,
    v1: R::V,
    v2: R::V,
    t_min: R,
) -> Option<SurfaceHit<R>> {
    let normal = safe_normalize::<R>((v1 - v0).cross(v2 - v0), -ray.dir);
    let ad = R::V::new(ray.dir.get(0).abs(), ray.dir.get(1).abs(), ray.dir.get(2).abs());
    let kz = if ad.get(0) > ad.get(1) {
        if ad.get(0) > ad.get(2) {
            0
        } else {
            2
        }
    } else if ad.get(1) > ad.get(2) {
        1
    } else {
        2
    };
    let kx = if kz == 2 { 0 } else { kz + 1 };
    let ky = if kx == 2 { 0 } else { kx + 1 };
    let permute = |v: R::V| R::V::new(v.get(kx), v.get(ky), v.get(kz));
    let d = permute(ray.dir);
    let (mut p0, mut p1, mut p2) = (permute(v0 - ray.origin), permute(v1 - ray.origin), permute(v2 - ray.origin));
    let sx = -d.get(0) / d.get(2);
    let sy = -d.get(1) / d.get(2);
    for p in [&mut p0, &mut p1, &mut p2] {
        p.set(0, p.get(0) + sx * p.get(2));
        p.set(1, p.get(1) + sy * p.get(2));
    }
    let e0 = p1.get(0) * p2.get(1) - p1.get(1) * p2.get(0);
    let e1 = p2.get(0) * p0.get(1) - p2.get(1) * p0.get(0);
    let e2 = p0.get(0) * p1.get(1) - p0.get(1) * p1.get(0);
    let z = R::ZERO;
    if (e0 < z || e1 < z || e2 < z) && (e0 > z || e1 > z || e2 > z) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == z {
        return None;
    }
    let t = plane_t(normal, v0, ray);
    if !(t > t_min) {
        return None;
    }
    let point = (v0 * e0 + v1 * e1 + v2 * e2) / det;
    Some(SurfaceHit { t, normal, point })
}

/// Slabs, one axis at a time; an axis the ray runs parallel to only tests the origin.
pub fn intersect_cuboid<R: Real>(ray: &Ray<R>, lo: R::V, hi: R::V, t_min: R) -> Option<SurfaceHit<R>> {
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
        // plane_t on the face's axis normal (the zero terms are exact): same t as a plane.
        let mut t0 = (lo.get(i) - o) / d;
        let mut t1 = (hi.get(i) - o) / d;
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
    let (t, axis) = if t_near > t_min {
        normal.set(near_axis, if ray.dir.get(near_axis) > R::ZERO { -R::ONE } else { R::ONE });
        (t_near, near_axis)
    } else if t_far > t_min {
        normal.set(far_axis, if ray.dir.get(far_axis) > R::ZERO { R::ONE } else { -R::ONE });
        (t_far, far_axis)
    } else {
        return None;
    };
    // On the face, the face's coordinate exactly.
    let mut point = ray.origin + ray.dir * t;
    point.set(axis, if normal.get(axis) > R::ZERO { hi.get(axis) } else { lo.get(axis) });
    Some(SurfaceHit { t, normal, point })
}

/// A disc (a cap) of the given centre, normal and radius: (t, point).
pub fn intersect_disc<R: Real>(
    ray: &Ray<R>,
    center: R::V,
    disc_normal: R::V,
    radius: R,
    t_min: R,
) -> Option<SurfaceHit<R>> {
    let denom = disc_normal.dot(ray.dir);
    if denom == R::ZERO {
        return None;
    }
    let t = plane_t(disc_normal, center, ray);
    if !(t > t_min) {
        return None;
    }
    let point = project_to_plane::<R>(ray.origin + ray.dir * t, center, disc_normal);
    let r = point - center;
    let d2 = r.dot(r);
    if d2 <= radius * radius {
        return Some(SurfaceHit { t, normal: disc_normal, point });
    }
    // The cap overlaps the side past its rim by the coordinates' rounding (see glsl/shapes.glsl).
    let len = d2.sqrt();
    let overlap = R::from_f64(const { crate::layout::real_constant("CAP_OVERLAP_ULPS") });
    let lip = overlap * R::UNIT_ROUNDOFF * abs3::<R>(r / len).dot(abs3::<R>(point) + abs3::<R>(center));
    (len <= radius + lip).then_some(SurfaceHit { t, normal: disc_normal, point })
}

/// Roots of a t² + 2 b t + c = 0 given disc = b² − ac ≥ 0, in the q form (no cancellation in
/// the smaller root).
pub fn q_roots<R: Real>(a: R, b: R, disc: R, c: R) -> [R; 2] {
    let q = -b - sign_of(b) * disc.sqrt();
    [q / a, if q != R::ZERO { c / q } else { R::ZERO }]
}

/// A ray in a cylinder's or cone's own frame (see glsl/shapes.glsl `axial_ray`).
pub struct AxialRay<R: Real> {
    pub axis: R::V,
    pub height: R,
    pub o_a: R,
    pub d_a: R,
    pub o_p: R::V,
    pub d_p: R::V,
}

pub fn axial_ray<R: Real>(ray: &Ray<R>, start: R::V, end: R::V) -> AxialRay<R> {
    let axis_v = end - start;
    let height = axis_v.length();
    let axis = axis_v / height;
    let o = ray.origin - start;
    let d_a = ray.dir.dot(axis);
    let o_a = o.dot(axis);
    AxialRay { axis, height, o_a, d_a, o_p: o - axis * o_a, d_p: ray.dir - axis * d_a }
}

/// Capped cylinder: the open side between the two cap planes, plus both caps, solved in the
/// cylinder's frame with the perpendicular-distance discriminant and a factored c (see
/// glsl/shapes.glsl).
pub fn intersect_cylinder<R: Real>(
    ray: &Ray<R>,
    bottom: R::V,
    top: R::V,
    radius: R,
    t_min: R,
) -> Option<SurfaceHit<R>> {
    let mut best: Option<SurfaceHit<R>> = None;
    let mut t = R::INF;
    let AxialRay { axis, height, o_a, d_a, o_p, d_p } = axial_ray(ray, bottom, top);
    let a = d_p.dot(d_p);
    if a > R::ZERO {
        let b = d_p.dot(o_p);
        let perp = o_p - d_p * (b / a);
        let ell = perp.length();
        let disc = a * ((radius - ell) * (radius + ell));
        if disc >= R::ZERO {
            let rho = o_p.length();
            let c = (rho - radius) * (rho + radius);
            for tc in q_roots(a, b, disc, c) {
                let h = o_a + tc * d_a;
                if tc > t_min && tc < t && h >= R::ZERO && h <= height {
                    t = tc;
                    let normal = safe_normalize::<R>(o_p + d_p * tc, -d_p);
                    // On the side: at height h on the axis, exactly radius away from it.
                    best = Some(SurfaceHit { t: tc, normal, point: bottom + axis * h + normal * radius });
                }
            }
        }
    }
    if let Some(cap) = intersect_disc(ray, bottom, -axis, radius, t_min) {
        if cap.t < t {
            t = cap.t;
            best = Some(cap);
        }
    }
    if let Some(cap) = intersect_disc(ray, top, axis, radius, t_min) {
        if cap.t < t {
            best = Some(cap);
        }
    }
    best
}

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

/// A far ray restarted at the point of its line nearest `center`, or the ray itself when its
/// origin is within sqrt(reach2) of it (see glsl/shapes.glsl `near_ray`); returns it and t_shift.
pub fn near_ray<R: Real>(ray: &Ray<R>, center: R::V, reach2: R) -> (Ray<R>, R) {
    let f = center - ray.origin;
    if f.dot(f) <= reach2 {
        return (*ray, R::ZERO);
    }
    let t_shift = f.dot(ray.dir) / ray.dir.dot(ray.dir);
    (Ray { origin: ray.origin + ray.dir * t_shift, dir: ray.dir }, t_shift)
}

/// The squared diameter of a cylinder's or cone's bounding sphere about its midpoint.
pub fn capped_reach2<R: Real>(axis_v: R::V, radius: R) -> R {
    axis_v.dot(axis_v) + R::from_f64(4.0) * radius * radius
}

pub fn intersect_cylinder_shifted<R: Real>(
    ray: &Ray<R>,
    bottom: R::V,
    top: R::V,
    radius: R,
    t_min: R,
) -> Option<SurfaceHit<R>> {
    let (solve_ray, t_shift) = near_ray(ray, (bottom + top) * R::HALF, capped_reach2(top - bottom, radius));
    intersect_cylinder(&solve_ray, bottom, top, radius, t_min - t_shift).map(|h| SurfaceHit { t: h.t + t_shift, ..h })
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

#[cfg(test)]
#[path = "shapes_tests.rs"]
mod tests;
