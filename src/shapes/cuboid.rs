//! The axis-aligned box (a file's `box`).

use super::{arr, FlatShape};
use crate::layout::GpuCuboid;
use crate::real::{Real, Vector};
use crate::scene::json::{Node, Reader};
use crate::scene::SceneError;
use glam::DVec3;
use serde_json::{Map, Value};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid<R: Real> {
    pub min: R::V,
    pub max: R::V,
}

impl Cuboid<f64> {
    pub const KEYS: &'static [&'static str] = &["minCorner", "maxCorner"];

    pub fn read(r: &mut Reader, n: &Node, m: &Map<String, Value>, _: &super::ReadContext) -> Result<Self, SceneError> {
        let min: DVec3 = r.vec3(&r.required(n, m, "minCorner")?)?;
        let max: DVec3 = r.vec3(&r.required(n, m, "maxCorner")?)?;
        if min.cmpgt(max).any() {
            return Err(r.error(&n.path, format!("minCorner {min} exceeds maxCorner {max} on some axis")));
        }
        Ok(Cuboid { min, max })
    }
}

impl<R: Real> Cuboid<R> {
    pub fn from_model(m: &Cuboid<f64>) -> Self {
        Cuboid { min: R::V::from_dvec3(m.min), max: R::V::from_dvec3(m.max) }
    }

    pub fn record(&self, object: u32, material: u32) -> GpuCuboid<R> {
        GpuCuboid { min_corner: arr(self.min), material, max_corner: arr(self.max), object }
    }
}

impl<R: Real> FlatShape for Cuboid<R> {
    fn bounds(&self) -> Option<(DVec3, DVec3)> {
        Some((self.min.to_dvec3(), self.max.to_dvec3()))
    }
    fn problem(&self) -> Option<String> {
        let (lo, hi) = (self.min.to_dvec3(), self.max.to_dvec3());
        (!(lo.is_finite() && hi.is_finite() && lo.cmple(hi).all()))
            .then(|| format!("corners {lo:?} {hi:?} not finite or not ordered"))
    }
}
