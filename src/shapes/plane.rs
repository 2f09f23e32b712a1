//! The plane: points x with normal·x = dist, the normal stored unit length. Unbounded: the kernel
//! loops over planes outside the BVH.

use super::{arr, finite, FlatShape};
use crate::layout::GpuPlane;
use crate::real::{Real, Vector};
use crate::scene::json::{Node, Reader};
use crate::scene::SceneError;
use glam::DVec3;
use serde_json::{Map, Value};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane<R: Real> {
    pub normal: R::V,
    pub dist: R,
}

impl Plane<f64> {
    pub const KEYS: &'static [&'static str] = &["normal", "dist"];

    /// The file's normal need not be unit: it is scaled to unit length, dist with it.
    pub fn read(r: &mut Reader, n: &Node, m: &Map<String, Value>, _: &super::ReadContext) -> Result<Self, SceneError> {
        let normal: DVec3 = r.nonzero_vec3(&r.required(n, m, "normal")?)?;
        let dist = r.number(&r.required(n, m, "dist")?)?;
        let len = normal.length();
        Ok(Plane { normal: normal / len, dist: dist / len })
    }
}

impl<R: Real> Plane<R> {
    pub fn from_model(m: &Plane<f64>) -> Self {
        Plane { normal: R::V::from_dvec3(m.normal), dist: R::from_f64(m.dist) }
    }

    pub fn record(&self, object: u32, material: u32) -> GpuPlane<R> {
        GpuPlane { normal: arr(self.normal), dist: self.dist, material, object }
    }
}

impl<R: Real> FlatShape for Plane<R> {
    fn bounds(&self) -> Option<(DVec3, DVec3)> {
        None
    }
    fn problem(&self) -> Option<String> {
        let len = self.normal.to_dvec3().length();
        (!(finite::<R>(self.normal) && self.dist.to_f64().is_finite() && (len - 1.0).abs() < 1e-5))
            .then(|| format!("normal {:?} is not unit, or dist not finite", self.normal.to_dvec3()))
    }
}
