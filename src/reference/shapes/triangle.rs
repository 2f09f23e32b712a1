//! The triangle (Triangle): its intersector(s), its hit and its magnitude, mirroring
//! glsl/shapes/triangle.glsl function for function.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::*;
use crate::reference::shape_hit::ShapeHit;
use crate::flat::{SceneData, Triangle};
use crate::real::{max_abs3, Real, Vector};
use crate::scene::TriangleTest;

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
    // The normal only for a ray that meets the triangle: most tests end above.
    let normal = safe_normalize::<R>(e1.cross(e2), -ray.dir);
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
    let denom = n.dot(ray.dir);
    if denom == R::ZERO {
        return None;
    }
    let normal = safe_normalize::<R>(n, -ray.dir);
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
    // The normal only for a ray inside the edges: most tests end above.
    let normal = safe_normalize::<R>((v1 - v0).cross(v2 - v0), -ray.dir);
    let t = plane_t(normal, v0, ray);
    if !(t > t_min) {
        return None;
    }
    let point = (v0 * e0 + v1 * e1 + v2 * e2) / det;
    Some(SurfaceHit { t, normal, point })
}

impl<R: Real> ShapeHit<R> for Triangle<R> {
    fn hit(&self, scene: &SceneData<R>, ray: &Ray<R>, t_min: R) -> Option<SurfaceHit<R>> {
        match scene.triangle {
            TriangleTest::Watertight => intersect_triangle_watertight(ray, self.v0, self.v1, self.v2, t_min),
            TriangleTest::Geometric => intersect_triangle_geometric(ray, self.v0, self.v1, self.v2, t_min),
            TriangleTest::Algebraic => intersect_triangle_algebraic(ray, self.v0, self.v1, self.v2, t_min),
        }
    }

    fn magnitude(&self, _: &SceneData<R>, m: R::V) -> R::V {
        m + max_abs3::<R>(self.v0, self.v1, self.v2)
    }
}
