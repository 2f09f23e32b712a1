//! The capped cylinder, between the centres of its end discs.

use super::{arr, capped_problem, disc_box, read_capped, FlatShape};
use crate::layout::GpuCylinder;
use crate::real::{Real, Vector};
use crate::scene::json::{Node, Reader};
use crate::scene::SceneError;
use glam::DVec3;
use serde_json::{Map, Value};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder<R: Real> {
    pub bottom: R::V,
    pub top: R::V,
    pub radius: R,
}

impl Cylinder<f64> {
    pub const KEYS: &'static [&'static str] = &["bottomCenter", "topCenter", "radius"];

    pub fn read(r: &mut Reader, n: &Node, m: &Map<String, Value>, _: &super::ReadContext) -> Result<Self, SceneError> {
        let (bottom, top, radius) = read_capped(r, n, m)?;
        Ok(Cylinder { bottom, top, radius })
    }
}

impl<R: Real> Cylinder<R> {
    pub fn from_model(m: &Cylinder<f64>) -> Self {
        Cylinder { bottom: R::V::from_dvec3(m.bottom), top: R::V::from_dvec3(m.top), radius: R::from_f64(m.radius) }
    }

    pub fn record(&self, object: u32, material: u32) -> GpuCylinder<R> {
        GpuCylinder { bottom: arr(self.bottom), radius: self.radius, top: arr(self.top), material, object }
    }
}

impl<R: Real> FlatShape for Cylinder<R> {
    fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let (b, t, rad) = (self.bottom.to_dvec3(), self.top.to_dvec3(), self.radius.to_f64());
        let axis = (t - b).normalize();
        let ((lo, hi), (tlo, thi)) = (disc_box(b, axis, rad), disc_box(t, axis, rad));
        Some((lo.min(tlo), hi.max(thi)))
    }
    fn problem(&self) -> Option<String> {
        capped_problem(self.bottom, self.top, self.radius)
    }
}
