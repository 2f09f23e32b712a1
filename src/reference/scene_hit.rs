//! Closest hit over the whole scene, mirroring glsl/scene_hit.glsl.

use super::animation::animated_center;
use super::shapes::*;
use super::spawn::spawn_error;
use crate::flat::SceneData;
use crate::layout::{code, GpuBvhNode};
use crate::real::{abs3, max_abs3, Real, Vector};
use crate::scene::TriangleTest;

pub use super::types::{no_hit, Hit, Query};
pub use crate::layout::NO_OBJECT;

pub use crate::shape_kind::ShapeKind;

/// Keep the nearer hit; an exact tie goes to the object earlier in the file, and within one
/// object (a mesh's triangles) to the primitive earlier in its buffer: a total order on
/// (t, object, primitive), so the winner does not depend on the order primitives are visited.
pub fn consider_hit<R: Real>(
    best: &mut Hit<R>,
    h: SurfaceHit<R>,
    object: u32,
    primitive: u32,
    material: u32,
    shape: ShapeKind,
) {
    let SurfaceHit { t, normal, point } = h;
    let nearer = t < best.t;
    let earlier = object < best.object || (object == best.object && primitive < best.primitive);
    let tie_earlier = t == best.t && best.object != NO_OBJECT && earlier;
    if nearer || tie_earlier {
        *best = Hit { t, normal, point, object, primitive, material, shape, err: R::ZERO };
    }
}

/// Per coordinate, the magnitude of the numbers that made the hit point there or that the next
/// ray's solve meets there (see glsl/scene_hit.glsl).
pub fn hit_magnitude<R: Real>(scene: &SceneData<R>, h: &Hit<R>) -> R::V {
    let m = abs3::<R>(h.point);
    let i = h.primitive as usize;
    match h.shape {
        ShapeKind::Plane => {
            let pl = &scene.planes[i].geom;
            m + abs3::<R>(pl.normal * pl.dist)
        }
        ShapeKind::Sphere => {
            let s = &scene.spheres[i].geom;
            let center = animated_center(s.center, s.bounce_k1, s.bounce_k2, scene.frame);
            m + abs3::<R>(center) + R::V::splat(s.radius)
        }
        ShapeKind::Triangle => {
            let t = &scene.triangles[i].geom;
            m + max_abs3::<R>(t.v0, t.v1, t.v2)
        }
        ShapeKind::Cuboid => {
            let b = &scene.cuboids[i].geom;
            m + max_abs3::<R>(b.min, b.max, R::V::splat(R::ZERO))
        }
        // Both read as the kernel's Capped (bottom, top, radius).
        ShapeKind::Cylinder => {
            let c = &scene.cylinders[i].geom;
            m + abs3::<R>(c.bottom) + abs3::<R>(c.top) + R::V::splat(c.radius)
        }
        ShapeKind::Cone => {
            let c = &scene.cones[i].geom;
            m + abs3::<R>(c.bottom) + abs3::<R>(c.top) + R::V::splat(c.radius)
        }
    }
}

/// One primitive of each kind, by its index in its buffer, considered for the closest hit.
pub fn hit_plane<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, i: usize, best: &mut Hit<R>) {
    let p = &scene.planes[i];
    if let Some(h) = intersect_plane(ray, p.geom.normal, p.geom.dist, t_min) {
        consider_hit(best, h, p.object, i as u32, p.material, ShapeKind::Plane);
    }
}

pub fn hit_sphere<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, i: usize, best: &mut Hit<R>) {
    let s = &scene.spheres[i];
    let center = animated_center(s.geom.center, s.geom.bounce_k1, s.geom.bounce_k2, scene.frame);
    let hit = if scene.numerics.sphere_stable {
        intersect_sphere_stable(ray, center, s.geom.radius, t_min)
    } else {
        intersect_sphere_naive(ray, center, s.geom.radius, t_min)
    };
    if let Some(h) = hit {
        consider_hit(best, h, s.object, i as u32, s.material, ShapeKind::Sphere);
    }
}

pub fn hit_triangle<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, i: usize, best: &mut Hit<R>) {
    let tri = &scene.triangles[i];
    let g = &tri.geom;
    let hit = match scene.triangle {
        TriangleTest::Watertight => intersect_triangle_watertight(ray, g.v0, g.v1, g.v2, t_min),
        TriangleTest::Geometric => intersect_triangle_geometric(ray, g.v0, g.v1, g.v2, t_min),
        TriangleTest::Algebraic => intersect_triangle_algebraic(ray, g.v0, g.v1, g.v2, t_min),
    };
    if let Some(h) = hit {
        consider_hit(best, h, tri.object, i as u32, tri.material, ShapeKind::Triangle);
    }
}

pub fn hit_cuboid<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, i: usize, best: &mut Hit<R>) {
    let b = &scene.cuboids[i];
    if let Some(h) = intersect_cuboid(ray, b.geom.min, b.geom.max, t_min) {
        consider_hit(best, h, b.object, i as u32, b.material, ShapeKind::Cuboid);
    }
}

pub fn hit_cylinder<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, i: usize, best: &mut Hit<R>) {
    let c = &scene.cylinders[i];
    let g = &c.geom;
    let hit = if scene.numerics.quadric_shift {
        intersect_cylinder_shifted(ray, g.bottom, g.top, g.radius, t_min)
    } else {
        intersect_cylinder(ray, g.bottom, g.top, g.radius, t_min)
    };
    if let Some(h) = hit {
        consider_hit(best, h, c.object, i as u32, c.material, ShapeKind::Cylinder);
    }
}

pub fn hit_cone<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, i: usize, best: &mut Hit<R>) {
    let c = &scene.cones[i];
    let g = &c.geom;
    let hit = if scene.numerics.quadric_shift {
        intersect_cone_shifted(ray, g.bottom, g.top, g.radius, t_min)
    } else {
        intersect_cone(ray, g.bottom, g.top, g.radius, t_min)
    };
    if let Some(h) = hit {
        consider_hit(best, h, c.object, i as u32, c.material, ShapeKind::Cone);
    }
}

/// Primitive i of `kind`, considered for the closest hit: the one dispatch on a kind.
pub fn hit_kind<R: Real>(scene: &SceneData<R>, kind: ShapeKind, ray: &Ray<R>, t_min: R, i: usize, best: &mut Hit<R>) {
    match kind {
        ShapeKind::Plane => hit_plane(scene, ray, t_min, i, best),
        ShapeKind::Sphere => hit_sphere(scene, ray, t_min, i, best),
        ShapeKind::Triangle => hit_triangle(scene, ray, t_min, i, best),
        ShapeKind::Cuboid => hit_cuboid(scene, ray, t_min, i, best),
        ShapeKind::Cylinder => hit_cylinder(scene, ray, t_min, i, best),
        ShapeKind::Cone => hit_cone(scene, ray, t_min, i, best),
    }
}

/// Whether the ray's [t_min, t_max] meets the node's box, and where it enters it: Some(t_near)
/// (see glsl/scene_hit.glsl).
pub fn node_reached<R: Real>(ray: &Ray<R>, node: &GpuBvhNode, t_min: R, t_max: R) -> Option<R> {
    let mut t_near = t_min;
    let mut t_far = t_max;
    for a in 0..3 {
        let (lo, hi) = (R::from_f64(node.min_corner[a] as f64), R::from_f64(node.max_corner[a] as f64));
        let (o, d) = (ray.origin.get(a), ray.dir.get(a));
        if d == R::ZERO {
            if o < lo || o > hi {
                return None;
            }
            continue;
        }
        let mut t0 = (lo - o) / d;
        let mut t1 = (hi - o) / d;
        if t0 > t1 {
            std::mem::swap(&mut t0, &mut t1);
        }
        if t0 > t_near {
            t_near = t0;
        }
        if t1 < t_far {
            t_far = t1;
        }
    }
    (t_near <= t_far).then_some(t_near)
}

/// The closest hit among the bounded primitives through the BVH, nearer child first, or with
/// `any` the first hit found (see glsl/scene_hit.glsl).
pub fn traverse_bvh<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, any: bool, best: &mut Hit<R>) {
    let (nodes, refs) = (&scene.bvh.nodes, &scene.bvh.refs);
    let mut stack = [0u32; code::BVH_STACK as usize];
    let mut stack_t = [R::ZERO; code::BVH_STACK as usize];
    let mut top = 0;
    if node_reached(ray, &nodes[0], t_min, best.t).is_none() {
        return;
    }
    let mut index = 0u32;
    loop {
        let node = &nodes[index as usize];
        if node.count == 0 {
            let (first, second) = (node.first, node.first + 1);
            let hit0 = node_reached(ray, &nodes[first as usize], t_min, best.t);
            let hit1 = node_reached(ray, &nodes[second as usize], t_min, best.t);
            match (hit0, hit1) {
                (Some(t0), Some(t1)) => {
                    let second_first = t1 < t0;
                    stack[top] = if second_first { first } else { second };
                    stack_t[top] = if second_first { t0 } else { t1 };
                    top += 1;
                    index = if second_first { second } else { first };
                    continue;
                }
                (Some(_), None) => {
                    index = first;
                    continue;
                }
                (None, Some(_)) => {
                    index = second;
                    continue;
                }
                (None, None) => {}
            }
        } else {
            for &r in &refs[node.first as usize..(node.first + node.count) as usize] {
                let (kind, i) = (r >> code::BVH_KIND_SHIFT, (r & code::BVH_INDEX_MASK) as usize);
                let kind = ShapeKind::from_code(kind).expect("a BVH reference's kind is a SHAPE_* code");
                hit_kind(scene, kind, ray, t_min, i, best);
                if any && best.object != NO_OBJECT {
                    return;
                }
            }
        }
        // The nearest kept node the ray still reaches before the best hit.
        let mut found = false;
        while top > 0 && !found {
            top -= 1;
            found = stack_t[top] <= best.t;
        }
        if !found {
            return;
        }
        index = stack[top];
    }
}

/// The hit with t in (t_min, t_max) that consider_hit keeps (`any`: the first one found), without
/// its spawn error (see glsl/scene_hit.glsl).
pub fn find_hit<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, t_max: R, any: bool) -> Hit<R> {
    let mut best = no_hit(t_max);
    for i in 0..scene.count(ShapeKind::Plane) {
        hit_plane(scene, ray, t_min, i, &mut best);
        if any && best.object != NO_OBJECT {
            return best;
        }
    }
    if scene.use_bvh {
        traverse_bvh(scene, ray, t_min, any, &mut best);
        return best;
    }
    for kind in ShapeKind::BOUNDED {
        for i in 0..scene.count(kind) {
            hit_kind(scene, kind, ray, t_min, i, &mut best);
            if any && best.object != NO_OBJECT {
                return best;
            }
        }
    }
    best
}

/// The hit with the spawn error of its point (none for no hit).
pub fn with_spawn_error<R: Real>(scene: &SceneData<R>, mut h: Hit<R>) -> Hit<R> {
    if h.object != NO_OBJECT {
        h.err = spawn_error(abs3::<R>(h.normal).dot(hit_magnitude(scene, &h)));
    }
    h
}

/// The closest hit, with the spawn error of its point.
pub fn intersect_scene<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, t_max: R) -> Hit<R> {
    with_spawn_error(scene, find_hit(scene, ray, t_min, t_max, false))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    /// The tie key is (t, object, primitive), so the winner does not depend on the order in which
    /// primitives are visited (the BVH visits them in its own order).
    #[test]
    fn ties_do_not_depend_on_visiting_order() {
        let hit = |x: f64| SurfaceHit::<f64> { t: 2.0, normal: DVec3::Y, point: DVec3::splat(x) };
        for (object_a, prim_a, object_b, prim_b) in [(3, 7, 3, 5), (2, 9, 4, 1), (6, 0, 5, 8)] {
            let mut forward = no_hit(f64::INF);
            consider_hit(&mut forward, hit(1.0), object_a, prim_a, 0, ShapeKind::Triangle);
            consider_hit(&mut forward, hit(2.0), object_b, prim_b, 0, ShapeKind::Triangle);
            let mut backward = no_hit(f64::INF);
            consider_hit(&mut backward, hit(2.0), object_b, prim_b, 0, ShapeKind::Triangle);
            consider_hit(&mut backward, hit(1.0), object_a, prim_a, 0, ShapeKind::Triangle);
            assert_eq!((forward.object, forward.primitive), (backward.object, backward.primitive));
            assert_eq!(forward.point, backward.point, "the same hit record wins both ways");
            let want = (object_a, prim_a).min((object_b, prim_b));
            assert_eq!((forward.object, forward.primitive), want);
        }
    }
}
