//! The triangle (a file's `triangle`, and each face of a mesh).

use super::{arr, finite, FlatShape};
use crate::layout::GpuTriangle;
use crate::real::{Real, Vector};
use crate::scene::json::{Node, Reader};
use crate::scene::SceneError;
use glam::DVec3;
use serde_json::{Map, Value};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle<R: Real> {
    pub v0: R::V,
    pub v1: R::V,
    pub v2: R::V,
}

impl Triangle<f64> {
    pub const KEYS: &'static [&'static str] = &["t1", "t2", "t3"];

    pub fn read(r: &mut Reader, n: &Node, m: &Map<String, Value>, _: &super::ReadContext) -> Result<Self, SceneError> {
        let v = |key: &str| -> Result<DVec3, SceneError> { r.vec3(&r.required(n, m, key)?) };
        Ok(Triangle { v0: v("t1")?, v1: v("t2")?, v2: v("t3")? })
    }
}

impl<R: Real> Triangle<R> {
    pub fn from_model(m: &Triangle<f64>) -> Self {
        let v = R::V::from_dvec3;
        Triangle { v0: v(m.v0), v1: v(m.v1), v2: v(m.v2) }
    }

    pub fn record(&self, object: u32, material: u32) -> GpuTriangle<R> {
        GpuTriangle { v0: arr(self.v0), material, v1: arr(self.v1), object, v2: arr(self.v2) }
    }
}

impl<R: Real> FlatShape for Triangle<R> {
    fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let (a, b, c) = (self.v0.to_dvec3(), self.v1.to_dvec3(), self.v2.to_dvec3());
        Some((a.min(b).min(c), a.max(b).max(c)))
    }
    fn problem(&self) -> Option<String> {
        (!(finite::<R>(self.v0) && finite::<R>(self.v1) && finite::<R>(self.v2)))
            .then(|| "a vertex is not finite".into())
    }
}
