//! The records the reference passes between its functions, mirroring glsl/types.glsl's (the ray,
//! a primitive's and the scene's hit, a traversal's query, the camera, the surface a path shades,
//! what the primary ray met); types.glsl's vector helpers have their twins in src/real.rs. Records
//! only, so every module of the reference imports these and none imports another for a type.

use crate::layout::NO_OBJECT;
use crate::real::{Real, Vector};
use crate::shape_kind::ShapeKind;

#[derive(Debug, Clone, Copy)]
pub struct Ray<R: Real> {
    pub origin: R::V,
    pub dir: R::V,
}

/// A primitive's hit (glsl/types.glsl `SurfaceHit`): t, the outward geometric normal and the
/// point recomputed from the surface.
#[derive(Debug, Clone, Copy)]
pub struct SurfaceHit<R: Real> {
    pub t: R,
    pub normal: R::V,
    pub point: R::V,
}

#[derive(Debug, Clone, Copy)]
pub struct Hit<R: Real> {
    pub t: R,
    /// Geometric outward normal, not yet turned towards the ray.
    pub normal: R::V,
    /// The hit point recomputed from the surface.
    pub point: R::V,
    pub object: u32,
    /// Index in its kind's buffer: with `object`, the tie-break key (see consider_hit).
    pub primitive: u32,
    pub material: u32,
    pub shape: ShapeKind,
    /// spawn_error of the hit: how far off the surface spawned rays start.
    pub err: R,
}

/// One traversal of the scene (glsl/types.glsl `Query`): the hit with t in (t_min, t_max) that
/// consider_hit keeps, or with `any` (a shadow ray) the first one found.
#[derive(Debug, Clone, Copy)]
pub struct Query<R: Real> {
    pub ray: Ray<R>,
    pub t_min: R,
    pub t_max: R,
    pub any: bool,
}

pub fn no_hit<R: Real>(t_max: R) -> Hit<R> {
    Hit {
        t: t_max,
        normal: R::V::splat(R::ZERO),
        point: R::V::splat(R::ZERO),
        object: NO_OBJECT,
        primitive: 0,
        material: 0,
        shape: ShapeKind::Plane,
        err: R::ZERO,
    }
}

/// The camera basis in the reference's precision (glsl/types.glsl `Camera`): `right` and `up`
/// carry the field-of-view and aspect scale (src/scene/camera.rs).
#[derive(Debug, Clone, Copy)]
pub struct Camera<R: Real> {
    pub eye: R::V,
    pub forward: R::V,
    pub right: R::V,
    pub up: R::V,
}

/// Where a path segment shades and continues from (glsl/types.glsl `Surface`).
#[derive(Debug, Clone, Copy)]
pub struct Surface<R: Real> {
    pub point: R::V,
    /// Turned towards the incoming ray.
    pub normal: R::V,
    /// Whether the normal had to be turned: the ray was inside.
    pub inside: bool,
    /// As the intersector gave it (textures use it, so both sides of a plane match).
    pub geometric_normal: R::V,
    pub shape: ShapeKind,
    /// spawn_error of the point.
    pub err: R,
}

/// What the primary ray met, for the per-pixel outputs (glsl/types.glsl `Primary`): its object
/// (NO_OBJECT for none), the distance along the unit camera ray (INF for none) and the normal
/// turned towards the ray (zero for none).
#[derive(Debug, Clone, Copy)]
pub struct Primary<R: Real> {
    pub object: u32,
    pub t: R,
    pub normal: R::V,
}

impl<R: Real> Primary<R> {
    pub fn none() -> Self {
        Primary { object: NO_OBJECT, t: R::INF, normal: R::V::splat(R::ZERO) }
    }
}
