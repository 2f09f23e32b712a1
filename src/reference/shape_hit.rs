//! What the reference asks of each kind's flat shape (its file in src/reference/shapes/
//! implements it, as glsl/shapes/NAME.glsl defines `hit` and `magnitude` for its record): the
//! dispatches over kinds in scene_hit.rs are generated from the kind table.

use super::types::{Ray, SurfaceHit};
use crate::flat::SceneData;
use crate::real::Real;

pub trait ShapeHit<R: Real> {
    /// Its nearest hit past t_min, in `scene` (its numerics, its frame).
    fn hit(&self, scene: &SceneData<R>, ray: &Ray<R>, t_min: R) -> Option<SurfaceHit<R>>;

    /// `m`, a hit point's magnitude per coordinate, plus what the shape adds to it: the numbers
    /// that made the point there (glsl/scene_hit.glsl's hit_magnitude).
    fn magnitude(&self, scene: &SceneData<R>, m: R::V) -> R::V;
}
