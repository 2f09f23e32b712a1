//! The capped cone: its base disc's centre as `bottom` (the file's `bottomCenter`), its apex as
//! `top` (`topCenter`).

use super::{arr, capped_problem, disc_box, read_capped, FlatShape};
use crate::layout::GpuCone;
use crate::real::{Real, Vector};
use crate::scene::json::{Node, Reader};
use crate::scene::SceneError;
use glam::DVec3;
use serde_json::{Map, Value};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cone<R: Real> {
    pub bottom: R::V,
    pub top: R::V,
    pub radius: R,
}

impl Cone<f64> {
    pub const KEYS: &'static [&'static str] = &["bottomCenter", "topCenter", "radius"];

    pub fn read(r: &mut Reader, n: &Node, m: &Map<String, Value>, _: &super::ReadContext) -> Result<Self, SceneError> {
        let (bottom, top, radius) = read_capped(r, n, m)?;
        Ok(Cone { bottom, top, radius })
    }
}

impl<R: Real> Cone<R> {
    pub fn from_model(m: &Cone<f64>) -> Self {
        Cone { bottom: R::V::from_dvec3(m.bottom), top: R::V::from_dvec3(m.top), radius: R::from_f64(m.radius) }
    }

    pub fn record(&self, object: u32, material: u32) -> GpuCone<R> {
        GpuCone { bottom: arr(self.bottom), radius: self.radius, top: arr(self.top), material, object }
    }
}

impl<R: Real> FlatShape for Cone<R> {
    fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let (b, apex, rad) = (self.bottom.to_dvec3(), self.top.to_dvec3(), self.radius.to_f64());
        let (lo, hi) = disc_box(b, (apex - b).normalize(), rad);
        Some((lo.min(apex), hi.max(apex)))
    }
    fn problem(&self) -> Option<String> {
        capped_problem(self.bottom, self.top, self.radius)
    }
}
