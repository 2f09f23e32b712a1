//! The BVH over every bounded primitive of a flattened scene (spheres, triangles, cuboids,
//! cylinders, cones; planes stay a short list of their own), built with obvhs's PLOC builder and
//! flattened into the 32-byte nodes both backends traverse (`layout::GpuBvhNode`, pbrt-v4's
//! LinearBVHNode). Boxes are computed in f64, padded and rounded outward to f32, so that no hit
//! the linear loop finds is culled: the same image with and without the BVH.

use crate::flat::SceneData;
use crate::layout::{code, GpuBvhNode};
use crate::real::{Real, Vector};
use glam::{DVec3, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::BvhBuildParams;
use std::time::Duration;

/// A flattened BVH: nodes (root first), leaf references (kind << BVH_KIND_SHIFT | index) and
/// its depth (the root alone is 1).
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    pub nodes: Vec<GpuBvhNode>,
    pub refs: Vec<u32>,
    pub depth: u32,
}

/// f32 bounds that contain [lo, hi] after padding by 2⁻¹⁸ (~64 f32 ulps) of its magnitude: room
/// for what the intersectors accept just outside a shape (a cap's lip, an edge's rounding) and
/// for the rounding of the slab test itself.
fn outward(lo: DVec3, hi: DVec3) -> (Vec3A, Vec3A) {
    let pad = 2f64.powi(-18) * (lo.abs().max(hi.abs()).max_element() + (hi - lo).max_element());
    let down = |x: f64| {
        let f = (x - pad) as f32;
        if f as f64 > x - pad {
            f.next_down()
        } else {
            f
        }
    };
    let up = |x: f64| {
        let f = (x + pad) as f32;
        if (f as f64) < x + pad {
            f.next_up()
        } else {
            f
        }
    };
    (Vec3A::new(down(lo.x), down(lo.y), down(lo.z)), Vec3A::new(up(hi.x), up(hi.y), up(hi.z)))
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

/// Every bounded primitive's reference and box, in kind order (the linear loop's order).
fn primitives<R: Real>(s: &SceneData<R>) -> Vec<(u32, (DVec3, DVec3))> {
    let d = |v: R::V| v.to_dvec3();
    let r = |x: R| x.to_f64();
    let mut out = vec![];
    let reference = |kind: u32, i: usize| kind << code::BVH_KIND_SHIFT | i as u32;
    for (i, p) in s.spheres.iter().enumerate() {
        let g = &p.geom;
        let (c, rad) = (d(g.center), r(g.radius));
        // The bounce lifts the centre by k1·|roundEven(f/k2) − f/k2|: between 0 and k1/2.
        let lift = DVec3::new(0.0, r(g.bounce_k1) * 0.5, 0.0);
        let (lo, hi) = (c - DVec3::splat(rad), c + DVec3::splat(rad));
        out.push((reference(code::SHAPE_SPHERE, i), (lo.min(lo + lift), hi.max(hi + lift))));
    }
    for (i, p) in s.triangles.iter().enumerate() {
        let (a, b, c) = (d(p.geom.v0), d(p.geom.v1), d(p.geom.v2));
        out.push((reference(code::SHAPE_TRIANGLE, i), (a.min(b).min(c), a.max(b).max(c))));
    }
    for (i, p) in s.cuboids.iter().enumerate() {
        out.push((reference(code::SHAPE_CUBOID, i), (d(p.geom.min), d(p.geom.max))));
    }
    for (kind, list) in [(code::SHAPE_CYLINDER, &s.cylinders), (code::SHAPE_CONE, &s.cones)] {
        for (i, p) in list.iter().enumerate() {
            let (b, t, rad) = (d(p.geom.bottom), d(p.geom.top), r(p.geom.radius));
            let axis = (t - b).normalize();
            let (lo, hi) = disc_box(b, axis, rad);
            // A cylinder's top is a disc too; a cone's is its apex.
            let (tlo, thi) = if kind == code::SHAPE_CYLINDER { disc_box(t, axis, rad) } else { (t, t) };
            out.push((reference(kind, i), (lo.min(tlo), hi.max(thi))));
        }
    }
    out
}

/// Builds the BVH of `s`'s bounded primitives (empty when it has none).
pub fn build<R: Real>(s: &SceneData<R>) -> Bvh {
    let prims = primitives(s);
    if prims.is_empty() {
        return Bvh::default();
    }
    let boxes: Vec<Aabb> = prims
        .iter()
        .map(|(_, (lo, hi))| {
            let (a, b) = outward(*lo, *hi);
            Aabb::new(a, b)
        })
        .collect();
    // obvhs's fastest preset: on the 1,783,296-triangle bunny at 1280×720 (2 cores, Mesa 25.0.7)
    // it built in 0.45–0.58 s against medium's 0.78–1.04 s, and the frame rendered no slower
    // (CPU 0.18–0.19 s against 0.21–0.26 s, lavapipe 0.34–0.40 s against 0.39–0.42 s): for
    // Whitted rays the tree's quality is not where the time goes.
    let tree = obvhs::bvh2::builder::build_bvh2(&boxes, BvhBuildParams::very_fast_build(), &mut Duration::default());

    let refs: Vec<u32> = tree.primitive_indices.iter().map(|&i| prims[i as usize].0).collect();
    let nodes: Vec<GpuBvhNode> = tree
        .nodes
        .iter()
        .map(|n| GpuBvhNode {
            min_corner: [n.aabb.min.x, n.aabb.min.y, n.aabb.min.z],
            first: n.first_index,
            max_corner: [n.aabb.max.x, n.aabb.max.y, n.aabb.max.z],
            count: n.prim_count,
        })
        .collect();
    let depth = depth_of(&nodes, 0);
    Bvh { nodes, refs, depth }
}

fn depth_of(nodes: &[GpuBvhNode], i: usize) -> u32 {
    let n = &nodes[i];
    if n.count > 0 {
        1
    } else {
        1 + depth_of(nodes, n.first as usize).max(depth_of(nodes, n.first as usize + 1))
    }
}

impl Bvh {
    /// Bytes the tree takes on the device (nodes and leaf references).
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<GpuBvhNode>() + self.refs.len() * 4
    }

    /// Whether the kernel's traversal stack (BVH_STACK entries; an inner node keeps at most one
    /// child there, the farther, so depth − 1 entries at most) holds this tree.
    pub fn fits_the_stack(&self) -> bool {
        self.depth < code::BVH_STACK
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;
    use std::path::Path;

    #[test]
    fn every_primitive_is_in_one_leaf_inside_its_box() {
        let text = r#"{"lights": [], "objects": [
            {"type": "sphere", "center": [1, 2, 3], "radius": 0.5, "bounce": {"k1": 4, "k2": 10}},
            {"type": "triangle", "t1": [0, 0, 0], "t2": [1, 0, 0], "t3": [0, 1, 0]},
            {"type": "box", "minCorner": [-3, -3, -3], "maxCorner": [-2, -2, -2]},
            {"type": "cylinder", "bottomCenter": [5, 0, 0], "topCenter": [5, 0, 4], "radius": 1},
            {"type": "cone", "bottomCenter": [0, 5, 0], "topCenter": [1, 8, 1], "radius": 2},
            {"type": "plane", "normal": [0, 1, 0], "dist": -10}]}"#;
        let scene = parse_scene(text, Path::new("bvh.json")).unwrap();
        let data = SceneData::<f64>::new(&scene, 4, 4);
        let bvh = build(&data);
        let mut seen: Vec<u32> = bvh.refs.clone();
        seen.sort_unstable();
        let mut want: Vec<u32> = primitives(&data).iter().map(|(r, _)| *r).collect();
        want.sort_unstable();
        assert_eq!(seen, want, "every bounded primitive once, planes not");
        // Each leaf's box contains its primitives' exact boxes.
        let exact: std::collections::HashMap<u32, (DVec3, DVec3)> = primitives(&data).into_iter().collect();
        for n in bvh.nodes.iter().filter(|n| n.count > 0) {
            for r in &bvh.refs[n.first as usize..(n.first + n.count) as usize] {
                let (lo, hi) = exact[r];
                let (nlo, nhi) =
                    (DVec3::from_array(n.min_corner.map(f64::from)), DVec3::from_array(n.max_corner.map(f64::from)));
                assert!(nlo.cmple(lo).all() && nhi.cmpge(hi).all(), "leaf {n:?} must contain {lo} {hi}");
            }
        }
        assert!(bvh.fits_the_stack());
    }
}
