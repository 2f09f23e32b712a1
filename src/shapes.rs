//! Each kind of primitive on the host, one file a kind (pbrt-v4's habit: a shape owns its
//! creation, its bounds and its record): its flat form in precision R (what both backends read),
//! how a scene file gives it (its keys and their checks), its box for the BVH, what would break
//! the kernel's promises about its numbers, and its record for the upload. The dispatches over
//! kinds (the model's `Shape`, the reader, flattening, the upload, the reference's hits) are
//! generated from the kind table (src/shape_table.rs), so a new kind is a line there, its file
//! here, glsl/shapes/NAME.glsl and src/reference/shapes/NAME.rs.

/// Each kind's file, by the kind table.
macro_rules! shape_modules {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        $(
            pub mod $name;
            pub use $name::$kind;
        )*

        /// Every kind's flat type, for a glob import.
        pub mod kinds {
            $(pub use super::$name::$kind;)*
        }
    };
}

shape_kinds!(shape_modules);

use crate::real::{Real, Vector};
use crate::scene::json::{Node, Reader};
use crate::scene::SceneError;
use glam::DVec3;
use serde_json::{Map, Value};

pub trait FlatShape: Sync {
    /// Its box, exact in f64 (bvh.rs pads it and rounds it outward); None for an unbounded
    /// shape (a plane, which the kernel loops over outside the BVH).
    fn bounds(&self) -> Option<(DVec3, DVec3)>;

    /// What breaks the kernel's promises about its numbers (docs: src/flat/invariants.rs), if anything.
    fn problem(&self) -> Option<String>;
}

/// What a shape's reader needs from the rest of the scene.
#[derive(Debug, Clone, Copy)]
pub struct ReadContext {
    /// The scene's bounce animation (k1, k2), or (0, 1): none.
    pub bounce: (f64, f64),
}

/// A vector as a record's array.
pub fn arr<R: Real>(v: R::V) -> [R; 3] {
    [v.get(0), v.get(1), v.get(2)]
}

pub(crate) fn finite<R: Real>(v: R::V) -> bool {
    v.to_dvec3().is_finite()
}

pub(crate) fn positive<R: Real>(x: R) -> bool {
    x.to_f64().is_finite() && x > R::ZERO
}

/// The box of a disc of centre c, unit normal a and radius r: r·sqrt(1 − a_i²) on each axis.
pub(crate) fn disc_box(c: DVec3, a: DVec3, r: f64) -> (DVec3, DVec3) {
    let e = DVec3::new(
        r * (1.0 - a.x * a.x).max(0.0).sqrt(),
        r * (1.0 - a.y * a.y).max(0.0).sqrt(),
        r * (1.0 - a.z * a.z).max(0.0).sqrt(),
    );
    (c - e, c + e)
}

/// A capped shape's ends and radius valid: finite, radius > 0, an axis of positive length.
pub(crate) fn capped_problem<R: Real>(bottom: R::V, top: R::V, radius: R) -> Option<String> {
    let axis = (top - bottom).to_dvec3();
    (!(finite::<R>(bottom) && finite::<R>(top) && positive(radius) && axis.length() > 0.0))
        .then(|| "ends, radius (> 0) or axis length not finite and positive".into())
}

/// The ends and radius of a cylinder or a cone (`bottomCenter`, `topCenter`, `radius`), checked
/// as the kernel will compute with them.
pub(crate) fn read_capped(r: &Reader, n: &Node, m: &Map<String, Value>) -> Result<(DVec3, DVec3, f64), SceneError> {
    let bottom = r.vec3(&r.required(n, m, "bottomCenter")?)?;
    let top = r.vec3(&r.required(n, m, "topCenter")?)?;
    let radius = r.positive(&r.required(n, m, "radius")?)?;
    if bottom == top {
        return Err(r.error(&n.path, "bottomCenter and topCenter coincide: the axis has no length"));
    }
    // The kernel divides by the axis length and squares the radius in f32: ends that only f64
    // tells apart (or a radius whose square underflows) would make the object vanish there, so
    // the check is made as the kernel computes.
    let axis32 = top.as_vec3() - bottom.as_vec3();
    if axis32.dot(axis32) == 0.0 {
        return Err(r.error(
            &n.path,
            format!(
                "bottomCenter {bottom} and topCenter {top} coincide once rounded to f32, the kernel's precision: \
                 the axis has no length"
            ),
        ));
    }
    if (radius as f32) * (radius as f32) == 0.0 {
        return Err(r.error(&n.path, format!("radius {radius:e} is too small for the kernel's f32: its square is 0")));
    }
    Ok((bottom, top, radius))
}
