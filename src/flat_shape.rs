//! What each flattened shape knows about itself (pbrt-v4's habit: a shape owns its bounds): its
//! box for the BVH and what the kernel needs of its numbers. `SceneData::shapes` hands out each
//! kind's list behind one interface, so the BVH build, the invariants and the counts are loops
//! over `ShapeKind`, and a new kind is one `impl FlatShape` and one arm of `shapes`.

use crate::real::{Real, Vector};
use crate::scene_data::{Cone, Cuboid, Cylinder, Plane, Prim, SceneData, Sphere, Triangle};
use crate::shape_kind::ShapeKind;
use glam::DVec3;

pub trait FlatShape: Sync {
    /// Its box, exact in f64 (bvh.rs pads it and rounds it outward); None for an unbounded
    /// shape (a plane, which the kernel loops over outside the BVH).
    fn bounds(&self) -> Option<(DVec3, DVec3)>;

    /// What breaks the kernel's promises about its numbers (docs: src/invariants.rs), if anything.
    fn problem(&self) -> Option<String>;
}

/// The primitives of one kind, whatever their shape's type.
pub trait ShapeList: Sync {
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn shape(&self, i: usize) -> &dyn FlatShape;
    /// Primitive i's object index (its place in the file) and material index.
    fn object_material(&self, i: usize) -> (u32, u32);
}

impl<G: FlatShape> ShapeList for Vec<Prim<G>> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }
    fn shape(&self, i: usize) -> &dyn FlatShape {
        &self[i].geom
    }
    fn object_material(&self, i: usize) -> (u32, u32) {
        (self[i].object, self[i].material)
    }
}

impl<R: Real> SceneData<R> {
    /// The primitives of `kind` (a mesh's triangles included).
    pub fn shapes(&self, kind: ShapeKind) -> &dyn ShapeList {
        match kind {
            ShapeKind::Plane => &self.planes,
            ShapeKind::Sphere => &self.spheres,
            ShapeKind::Triangle => &self.triangles,
            ShapeKind::Cuboid => &self.cuboids,
            ShapeKind::Cylinder => &self.cylinders,
            ShapeKind::Cone => &self.cones,
        }
    }

    /// How many primitives of `kind` the scene has.
    pub fn count(&self, kind: ShapeKind) -> usize {
        self.shapes(kind).len()
    }
}

fn finite<R: Real>(v: R::V) -> bool {
    v.to_dvec3().is_finite()
}

fn positive<R: Real>(x: R) -> bool {
    x.to_f64().is_finite() && x > R::ZERO
}

/// The box of a disc of centre c, unit normal a and radius r: r·sqrt(1 − a_i²) on each axis.
fn disc_box(c: DVec3, a: DVec3, r: f64) -> (DVec3, DVec3) {
    let e = DVec3::new(
        r * (1.0 - a.x * a.x).max(0.0).sqrt(),
        r * (1.0 - a.y * a.y).max(0.0).sqrt(),
        r * (1.0 - a.z * a.z).max(0.0).sqrt(),
    );
    (c - e, c + e)
}

/// A capped shape's ends and radius valid: finite, radius > 0, an axis of positive length.
fn capped_problem<R: Real>(bottom: R::V, top: R::V, radius: R) -> Option<String> {
    let axis = (top - bottom).to_dvec3();
    (!(finite::<R>(bottom) && finite::<R>(top) && positive(radius) && axis.length() > 0.0))
        .then(|| "ends, radius (> 0) or axis length not finite and positive".into())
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
