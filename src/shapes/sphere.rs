//! The sphere, with the bounce animation's triangle wave (scene-format.md §3).

use super::{arr, finite, positive, FlatShape, ReadContext};
use crate::layout::GpuSphere;
use crate::real::{Real, Vector};
use crate::scene::json::{Node, Reader};
use crate::scene::SceneError;
use glam::DVec3;
use serde_json::{Map, Value};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere<R: Real> {
    pub center: R::V,
    pub radius: R,
    /// The bounce animation's k1, k2 (k1 = 0: static).
    pub bounce_k1: R,
    pub bounce_k2: R,
}

impl Sphere<f64> {
    pub const KEYS: &'static [&'static str] = &["center", "radius", "bounce"];

    /// `bounce`: absent or true follows the scene's animation, false keeps the sphere still, an
    /// object {k1, k2} gives its own wave.
    pub fn read(r: &mut Reader, n: &Node, m: &Map<String, Value>, ctx: &ReadContext) -> Result<Self, SceneError> {
        let center = r.vec3(&r.required(n, m, "center")?)?;
        let radius = r.positive(&r.required(n, m, "radius")?)?;
        let (k1, k2) = match r.field(n, m, "bounce") {
            None => ctx.bounce,
            Some(b) if b.value == &Value::Bool(true) => ctx.bounce,
            Some(b) if b.value == &Value::Bool(false) => (0.0, 1.0),
            Some(b) => {
                let bm = r.object(&b, &["k1", "k2"])?;
                (r.number(&r.required(&b, bm, "k1")?)?, r.positive(&r.required(&b, bm, "k2")?)?)
            }
        };
        Ok(Sphere { center, radius, bounce_k1: k1, bounce_k2: k2 })
    }
}

impl<R: Real> Sphere<R> {
    pub fn from_model(m: &Sphere<f64>) -> Self {
        let r = R::from_f64;
        Sphere { center: R::V::from_dvec3(m.center), radius: r(m.radius), bounce_k1: r(m.bounce_k1), bounce_k2: r(m.bounce_k2) }
    }

    pub fn record(&self, object: u32, material: u32) -> GpuSphere<R> {
        GpuSphere {
            center: arr(self.center),
            radius: self.radius,
            material,
            object,
            bounce_k1: self.bounce_k1,
            bounce_k2: self.bounce_k2,
        }
    }
}

impl<R: Real> FlatShape for Sphere<R> {
    fn bounds(&self) -> Option<(DVec3, DVec3)> {
        let (c, rad) = (self.center.to_dvec3(), self.radius.to_f64());
        // The bounce lifts the centre by k1·|roundEven(f/k2) − f/k2|: between 0 and k1/2, so the
        // box holds every frame's sphere.
        let lift = DVec3::new(0.0, self.bounce_k1.to_f64() * 0.5, 0.0);
        let (lo, hi) = (c - DVec3::splat(rad), c + DVec3::splat(rad));
        Some((lo.min(lo + lift), hi.max(hi + lift)))
    }
    fn problem(&self) -> Option<String> {
        let bounce = self.bounce_k1.to_f64().is_finite() && self.bounce_k2.to_f64().is_finite();
        (!(finite::<R>(self.center) && positive(self.radius) && bounce))
            .then(|| "centre, radius (> 0) or bounce not finite".into())
    }
}
