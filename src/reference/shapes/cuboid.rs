//! The box (Cuboid): its intersector(s), its hit and its magnitude, mirroring
//! glsl/shapes/cuboid.glsl function for function.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::*;
use crate::reference::shape_hit::ShapeHit;
use crate::flat::{Cuboid, SceneData};
use crate::real::{max_abs3, Real, Vector};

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

impl<R: Real> ShapeHit<R> for Cuboid<R> {
    fn hit(&self, _: &SceneData<R>, ray: &Ray<R>, t_min: R) -> Option<SurfaceHit<R>> {
        intersect_cuboid(ray, self.min, self.max, t_min)
    }

    fn magnitude(&self, _: &SceneData<R>, m: R::V) -> R::V {
        m + max_abs3::<R>(self.min, self.max, R::V::splat(R::ZERO))
    }
}
