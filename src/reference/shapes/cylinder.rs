//! The cylinder (Cylinder): its intersector(s), its hit and its magnitude, mirroring
//! glsl/shapes/cylinder.glsl function for function.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::*;
use crate::reference::shape_hit::ShapeHit;
use crate::flat::{Cylinder, SceneData};
use crate::real::{abs3, Real, Vector};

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

impl<R: Real> ShapeHit<R> for Cylinder<R> {
    fn hit(&self, scene: &SceneData<R>, ray: &Ray<R>, t_min: R) -> Option<SurfaceHit<R>> {
        if scene.numerics.quadric_shift {
            intersect_cylinder_shifted(ray, self.bottom, self.top, self.radius, t_min)
        } else {
            intersect_cylinder(ray, self.bottom, self.top, self.radius, t_min)
        }
    }

    fn magnitude(&self, _: &SceneData<R>, m: R::V) -> R::V {
        m + abs3::<R>(self.bottom) + abs3::<R>(self.top) + R::V::splat(self.radius)
    }
}
