//! Closest hit over the whole scene, mirroring glsl/scene_hit.glsl.

use super::animation::animated_center;
use super::scene_data::SceneData;
use super::shapes::*;
use crate::real::{Real, Vector};
use crate::scene::TriangleTest;

pub use crate::layout::NO_OBJECT;

#[derive(Debug, Clone, Copy)]
pub struct Hit<R: Real> {
    pub t: R,
    /// Geometric outward normal, not yet turned towards the ray.
    pub normal: R::V,
    /// The hit point recomputed from the surface.
    pub point: R::V,
    pub object: u32,
    pub material: u32,
    pub shape: Shape,
}

/// Which kind of primitive was hit (the kernel's SHAPE_* codes).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shape {
    Plane,
    Sphere,
    Triangle,
    Box,
    Cylinder,
    Cone,
}

pub fn no_hit<R: Real>(t_max: R) -> Hit<R> {
    Hit {
        t: t_max,
        normal: R::V::splat(R::ZERO),
        point: R::V::splat(R::ZERO),
        object: NO_OBJECT,
        material: 0,
        shape: Shape::Plane,
    }
}

/// Keep the nearer hit; an exact tie goes to the object earlier in the file.
pub fn consider_hit<R: Real>(best: &mut Hit<R>, h: SurfaceHit<R>, object: u32, material: u32, shape: Shape) {
    let SurfaceHit { t, normal, point } = h;
    let nearer = t < best.t;
    let tie_earlier = t == best.t && best.object != NO_OBJECT && object < best.object;
    if nearer || tie_earlier {
        *best = Hit { t, normal, point, object, material, shape };
    }
}

pub fn intersect_scene<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, t_max: R) -> Hit<R> {
    let num = &scene.numerics;
    let mut best = no_hit(t_max);
    for p in &scene.planes {
        if let Some(h) = intersect_plane(ray, p.geom.normal, p.geom.dist, t_min) {
            consider_hit(&mut best, h, p.object, p.material, Shape::Plane);
        }
    }
    for s in &scene.spheres {
        let center = animated_center(s.geom.center, s.geom.bounce_k1, s.geom.bounce_k2, scene.frame);
        let hit = if num.sphere_stable {
            intersect_sphere_stable(ray, center, s.geom.radius, t_min)
        } else {
            intersect_sphere_naive(ray, center, s.geom.radius, t_min)
        };
        if let Some(h) = hit {
            consider_hit(&mut best, h, s.object, s.material, Shape::Sphere);
        }
    }
    for tri in &scene.triangles {
        let g = &tri.geom;
        let hit = match scene.triangle {
            TriangleTest::Watertight => intersect_triangle_watertight(ray, g.v0, g.v1, g.v2, t_min),
            TriangleTest::Geometric => intersect_triangle_geometric(ray, g.v0, g.v1, g.v2, t_min),
            TriangleTest::Algebraic => intersect_triangle_algebraic(ray, g.v0, g.v1, g.v2, t_min),
        };
        if let Some(h) = hit {
            consider_hit(&mut best, h, tri.object, tri.material, Shape::Triangle);
        }
    }
    for b in &scene.boxes {
        if let Some(h) = intersect_box(ray, b.geom.min, b.geom.max, t_min) {
            consider_hit(&mut best, h, b.object, b.material, Shape::Box);
        }
    }
    for c in &scene.cylinders {
        let g = &c.geom;
        let hit = if num.quadric_shift {
            intersect_cylinder_shifted(ray, g.bottom, g.top, g.radius, t_min)
        } else {
            intersect_cylinder(ray, g.bottom, g.top, g.radius, t_min)
        };
        if let Some(h) = hit {
            consider_hit(&mut best, h, c.object, c.material, Shape::Cylinder);
        }
    }
    for c in &scene.cones {
        let g = &c.geom;
        let hit = if num.quadric_shift {
            intersect_cone_shifted(ray, g.bottom, g.top, g.radius, t_min)
        } else {
            intersect_cone(ray, g.bottom, g.top, g.radius, t_min)
        };
        if let Some(h) = hit {
            consider_hit(&mut best, h, c.object, c.material, Shape::Cone);
        }
    }
    best
}
