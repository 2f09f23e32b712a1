//! The intersectors' shared helpers, mirroring glsl/shapes.glsl function for function and
//! operation for operation; each kind's intersector, hit and magnitude are in its own file
//! (src/reference/shapes/NAME.rs, as glsl/shapes/NAME.glsl). Each intersector returns the nearest
//! valid hit with t > t_min: its t, the outward geometric normal and the hit point recomputed
//! from the surface. `!(t > t_min)` is deliberate where it appears: it rejects NaN, as the GLSL
//! does.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

/// Each kind's file, by the kind table.
macro_rules! shape_modules {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        $(
            pub mod $name;
            pub use $name::*;
        )*
    };
}

shape_kinds!(shape_modules);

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

#[cfg(test)]
#[path = "shapes_tests.rs"]
mod tests;
