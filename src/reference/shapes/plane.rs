//! The plane (Plane): its intersector(s), its hit and its magnitude, mirroring
//! glsl/shapes/plane.glsl function for function.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use super::*;
use crate::reference::shape_hit::ShapeHit;
use crate::flat::{Plane, SceneData};
use crate::real::{abs3, Real, Vector};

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

impl<R: Real> ShapeHit<R> for Plane<R> {
    fn hit(&self, _: &SceneData<R>, ray: &Ray<R>, t_min: R) -> Option<SurfaceHit<R>> {
        intersect_plane(ray, self.normal, self.dist, t_min)
    }

    fn magnitude(&self, _: &SceneData<R>, m: R::V) -> R::V {
        m + abs3::<R>(self.normal * self.dist)
    }
}
