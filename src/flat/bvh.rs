//! The BVH over every bounded primitive of a flattened scene (spheres, triangles, cuboids,
//! cylinders, cones; planes stay a short list of their own), built with obvhs's PLOC builder and
//! flattened into the 32-byte nodes both backends traverse (`layout::GpuBvhNode`, pbrt-v4's
//! LinearBVHNode). Boxes are computed in f64, padded and rounded outward to f32, so that no hit
//! the linear loop finds is culled: the same image with and without the BVH.

pub use crate::flat::scene_data::Bvh;
use crate::flat::scene_data::SceneData;
use crate::layout::{code, GpuBvhNode};
use crate::real::Real;
use crate::shape_kind::ShapeKind;
use glam::{DVec3, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::BvhBuildParams;
use rayon::prelude::*;
use std::time::Duration;

/// f32 bounds that contain [lo, hi] after padding by 2⁻¹⁸ (~64 f32 ulps) of its magnitude: room
/// for what the intersectors accept just outside a shape (a cap's lip, an edge's rounding) and
/// for the rounding of the slab test itself.
pub(crate) fn outward(lo: DVec3, hi: DVec3) -> (Vec3A, Vec3A) {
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

/// Every bounded primitive's reference and box (each shape's own, `FlatShape::bounds`), in kind
/// order (the linear loop's order).
fn primitives<R: Real>(s: &SceneData<R>) -> Vec<(u32, (DVec3, DVec3))> {
    let mut out = vec![];
    for kind in ShapeKind::BOUNDED {
        let list = s.shapes(kind);
        // A mesh has millions: every core.
        out.par_extend((0..list.len()).into_par_iter().map(|i| {
            let bounds = list.shape(i).bounds().expect("a bounded kind's shapes have bounds");
            (kind.code() << code::BVH_KIND_SHIFT | i as u32, bounds)
        }));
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
        .par_iter()
        .map(|(_, (lo, hi))| {
            let (a, b) = outward(*lo, *hi);
            Aabb::new(a, b)
        })
        .collect();
    // obvhs's fastest preset (PLOC, no reinsertion, a primitive a leaf) and our own collapse of
    // every subtree of at most LEAF_SIZE primitives: obvhs's SAH collapse was a large part of
    // the build, and neither it nor a slower preset made a faster frame (docs/scale.md has the
    // figures from 10³ to 1.8·10⁶ triangles).
    let params = BvhBuildParams::fastest_build();
    let tree = obvhs::bvh2::builder::build_bvh2(&boxes, params, &mut Duration::default());

    let prim_refs: Vec<u32> = prims.iter().map(|p| p.0).collect();
    if let Some(layout) = Layout::new(&tree, &prim_refs, LEAF_SIZE) {
        return layout.run();
    }
    let flat = Flatten::run(&tree, prim_refs, LEAF_SIZE);
    let depth = depth_of(&flat.nodes, 0);
    Bvh { nodes: flat.nodes, refs: flat.refs, depth }
}

/// Flatten's layout, the same to the bit, written in parallel: where every inner node's children
/// come after it in obvhs's array (as its builder lays them out), one backward pass gives each
/// subtree's primitives, output nodes and depth, so every subtree knows where its nodes and
/// references go and the two halves of a large one are written at once, each its own slices.
struct Layout<'a> {
    tree: &'a obvhs::bvh2::Bvh2,
    prim_refs: &'a [u32],
    leaf_size: u32,
    /// Primitives under each of obvhs's nodes.
    under: Vec<u32>,
    /// Output nodes below each node (0 for one that becomes a leaf).
    below: Vec<u32>,
    depth: Vec<u32>,
}

/// Subtrees of more primitives than this have their halves written on two threads.
const PARALLEL_FROM: u32 = 1 << 14;

impl<'a> Layout<'a> {
    fn new(tree: &'a obvhs::bvh2::Bvh2, prim_refs: &'a [u32], leaf_size: u32) -> Option<Self> {
        let nodes = &tree.nodes;
        if nodes.is_empty() || !nodes.iter().enumerate().all(|(i, n)| n.prim_count > 0 || n.first_index as usize > i) {
            return None;
        }
        let (mut under, mut below, mut depth) = (vec![0; nodes.len()], vec![0; nodes.len()], vec![0; nodes.len()]);
        for i in (0..nodes.len()).rev() {
            let n = &nodes[i];
            let (l, r) = (n.first_index as usize, n.first_index as usize + 1);
            under[i] = if n.prim_count > 0 { n.prim_count } else { under[l] + under[r] };
            (below[i], depth[i]) = if n.prim_count > 0 || under[i] <= leaf_size {
                (0, 1)
            } else {
                (2 + below[l] + below[r], 1 + depth[l].max(depth[r]))
            };
        }
        Some(Layout { tree, prim_refs, leaf_size, under, below, depth })
    }

    fn run(&self) -> Bvh {
        let mut nodes = vec![GpuBvhNode::default(); 1 + self.below[0] as usize];
        let mut refs = vec![0; self.under[0] as usize];
        let (root, rest) = nodes.split_at_mut(1);
        self.write(0, &mut root[0], rest, 1, &mut refs, 0);
        Bvh { nodes, refs, depth: self.depth[0] }
    }

    /// Node i into `slot`, its output descendants (its children's pair first) into `nodes`, the
    /// first of which is node `node_base`, and its references into `refs` from `ref_base`.
    fn write(
        &self,
        i: usize,
        slot: &mut GpuBvhNode,
        nodes: &mut [GpuBvhNode],
        node_base: u32,
        refs: &mut [u32],
        ref_base: u32,
    ) {
        let n = &self.tree.nodes[i];
        let (min_corner, max_corner) =
            ([n.aabb.min.x, n.aabb.min.y, n.aabb.min.z], [n.aabb.max.x, n.aabb.max.y, n.aabb.max.z]);
        if n.prim_count > 0 || self.under[i] <= self.leaf_size {
            let mut k = 0;
            self.gather(i, refs, &mut k);
            *slot = GpuBvhNode { min_corner, first: ref_base, max_corner, count: self.under[i] };
            return;
        }
        *slot = GpuBvhNode { min_corner, first: node_base, max_corner, count: 0 };
        let (l, r) = (n.first_index as usize, n.first_index as usize + 1);
        let (pair, rest) = nodes.split_at_mut(2);
        let (left_slot, right_slot) = pair.split_at_mut(1);
        let (left_nodes, right_nodes) = rest.split_at_mut(self.below[l] as usize);
        let (left_refs, right_refs) = refs.split_at_mut(self.under[l] as usize);
        let right_base = node_base + 2 + self.below[l];
        let mut left = || self.write(l, &mut left_slot[0], left_nodes, node_base + 2, left_refs, ref_base);
        let mut right =
            || self.write(r, &mut right_slot[0], right_nodes, right_base, right_refs, ref_base + self.under[l]);
        if self.under[i] > PARALLEL_FROM {
            rayon::join(left, right);
        } else {
            left();
            right();
        }
    }

    fn gather(&self, i: usize, refs: &mut [u32], k: &mut usize) {
        let n = &self.tree.nodes[i];
        if n.prim_count > 0 {
            let (first, end) = (n.first_index as usize, (n.first_index + n.prim_count) as usize);
            for &p in &self.tree.primitive_indices[first..end] {
                refs[*k] = self.prim_refs[p as usize];
                *k += 1;
            }
        } else {
            self.gather(n.first_index as usize, refs, k);
            self.gather(n.first_index as usize + 1, refs, k);
        }
    }
}

/// A subtree of at most this many primitives is one leaf. 2, 4 and 8 rendered within noise of
/// each other on 10³–10⁶ triangles; 8 was the slowest on the largest mesh, 1 needs 3× the nodes
/// (116 MiB at 1.8·10⁶ triangles, near lavapipe's 128 MiB storage-buffer range).
const LEAF_SIZE: u32 = 4;

/// obvhs's tree laid out for the kernel: depth first, a node's two children side by side, and
/// every subtree of at most `leaf_size` primitives made one leaf (whose references are then
/// contiguous). A walk from the root, for any tree; `Layout` writes the same in parallel.
struct Flatten<'a> {
    tree: &'a obvhs::bvh2::Bvh2,
    /// Each input primitive's reference.
    prim_refs: Vec<u32>,
    leaf_size: u32,
    /// Primitives under each of obvhs's nodes.
    under: Vec<u32>,
    nodes: Vec<GpuBvhNode>,
    refs: Vec<u32>,
}

impl<'a> Flatten<'a> {
    fn run(tree: &'a obvhs::bvh2::Bvh2, prim_refs: Vec<u32>, leaf_size: u32) -> Self {
        let mut f = Flatten {
            tree,
            refs: Vec::with_capacity(prim_refs.len()),
            prim_refs,
            leaf_size,
            under: vec![0; tree.nodes.len()],
            nodes: Vec::with_capacity(tree.nodes.len()),
        };
        f.count(0);
        f.nodes.push(GpuBvhNode::default());
        f.emit(0, 0);
        f
    }

    fn count(&mut self, i: usize) -> u32 {
        let n = &self.tree.nodes[i];
        let c = if n.prim_count > 0 {
            n.prim_count
        } else {
            let first = n.first_index as usize;
            self.count(first) + self.count(first + 1)
        };
        self.under[i] = c;
        c
    }

    fn gather(&mut self, i: usize) {
        let n = &self.tree.nodes[i];
        if n.prim_count > 0 {
            let (first, end) = (n.first_index as usize, (n.first_index + n.prim_count) as usize);
            let ids = &self.tree.primitive_indices[first..end];
            self.refs.extend(ids.iter().map(|&p| self.prim_refs[p as usize]));
        } else {
            self.gather(n.first_index as usize);
            self.gather(n.first_index as usize + 1);
        }
    }

    /// Writes obvhs's node `i` into slot `at`.
    fn emit(&mut self, i: usize, at: usize) {
        let n = &self.tree.nodes[i];
        let (min_corner, max_corner) =
            ([n.aabb.min.x, n.aabb.min.y, n.aabb.min.z], [n.aabb.max.x, n.aabb.max.y, n.aabb.max.z]);
        if n.prim_count > 0 || self.under[i] <= self.leaf_size {
            let first = self.refs.len() as u32;
            self.gather(i);
            self.nodes[at] = GpuBvhNode { min_corner, first, max_corner, count: self.refs.len() as u32 - first };
        } else {
            let children = self.nodes.len();
            self.nodes.extend([GpuBvhNode::default(); 2]);
            self.nodes[at] = GpuBvhNode { min_corner, first: children as u32, max_corner, count: 0 };
            let first = n.first_index as usize;
            self.emit(first, children);
            self.emit(first + 1, children + 1);
        }
    }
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

    /// Whether both kernel traversals hold this tree: the stack (BVH_STACK entries; an inner node
    /// keeps at most one child there, the farther, so depth − 1 entries at most), and the restart
    /// trail (one bit a level below the root, 64 in all; a short-stack entry names its node in
    /// BVH_TRAIL_DEPTH_SHIFT bits).
    pub fn fits_the_stack(&self) -> bool {
        self.depth < code::BVH_STACK && self.nodes.len() <= code::BVH_TRAIL_NODE_MASK as usize + 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;
    use std::path::Path;

    /// The parallel layout is the walk's, node for node and reference for reference, on a mesh
    /// large enough to be written on two threads.
    #[test]
    fn the_parallel_layout_is_the_walks() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let scene = crate::scene::load_scene(&root.join("scenes/bunny.json")).unwrap();
        let data = SceneData::<f32>::new(&scene, 4, 4);
        let prims = primitives(&data);
        let boxes: Vec<Aabb> =
            prims.iter().map(|(_, (lo, hi))| Aabb::new(outward(*lo, *hi).0, outward(*lo, *hi).1)).collect();
        let tree = obvhs::bvh2::builder::build_bvh2(&boxes, BvhBuildParams::fastest_build(), &mut Duration::default());
        let prim_refs: Vec<u32> = prims.iter().map(|p| p.0).collect();
        let layout = Layout::new(&tree, &prim_refs, LEAF_SIZE).expect("obvhs puts children after their parent");
        assert!(layout.under[0] > PARALLEL_FROM, "the mesh must be split across threads");
        let fast = layout.run();
        let walk = Flatten::run(&tree, prim_refs.clone(), LEAF_SIZE);
        assert_eq!(fast.nodes.len(), walk.nodes.len());
        for (k, (a, b)) in fast.nodes.iter().zip(&walk.nodes).enumerate() {
            assert_eq!(bytemuck::bytes_of(a), bytemuck::bytes_of(b), "node {k}: {a:?} against {b:?}");
        }
        assert_eq!(fast.refs, walk.refs);
        assert_eq!(fast.depth, depth_of(&walk.nodes, 0));
    }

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

    /// Primitives under node `i` of the flattened tree, and checks on the way: children inside
    /// their parent's box, every leaf of 1..=LEAF_SIZE references, every inner node above it.
    fn under(bvh: &Bvh, i: usize) -> u32 {
        let n = &bvh.nodes[i];
        if n.count > 0 {
            assert!((1..=LEAF_SIZE).contains(&n.count), "leaf {n:?}");
            return n.count;
        }
        for c in [n.first as usize, n.first as usize + 1] {
            let k = &bvh.nodes[c];
            assert!(
                (0..3).all(|a| n.min_corner[a] <= k.min_corner[a] && k.max_corner[a] <= n.max_corner[a]),
                "{k:?} outside {n:?}"
            );
        }
        let total = under(bvh, n.first as usize) + under(bvh, n.first as usize + 1);
        assert!(total > LEAF_SIZE, "a subtree of {total} primitives must be one leaf: {n:?}");
        total
    }

    #[test]
    fn small_subtrees_become_one_leaf_and_every_triangle_is_kept() {
        // A 20 × 25 field of triangles (two a cell) and a few spheres: 1,000 + 7 primitives.
        let mut objects = vec![];
        for x in 0..20 {
            for z in 0..25 {
                let (x, z) = (x as f64, z as f64);
                objects.push(format!(
                    r#"{{"type": "triangle", "t1": [{x}, 0, {z}], "t2": [{}, 0, {z}], "t3": [{x}, 0.5, {}]}}"#,
                    x + 1.0,
                    z + 1.0
                ));
                objects.push(format!(
                    r#"{{"type": "triangle", "t1": [{}, 0, {z}], "t2": [{}, 0.3, {}], "t3": [{x}, 0.5, {}]}}"#,
                    x + 1.0,
                    x + 1.0,
                    z + 1.0,
                    z + 1.0
                ));
            }
        }
        for i in 0..7 {
            objects.push(format!(r#"{{"type": "sphere", "center": [{i}, 2, 3], "radius": 0.4}}"#));
        }
        let text = format!(r#"{{"lights": [], "objects": [{}]}}"#, objects.join(","));
        let scene = parse_scene(&text, Path::new("field.json")).unwrap();
        let data = SceneData::<f32>::new(&scene, 4, 4);
        let bvh = build(&data);
        assert_eq!(under(&bvh, 0), 1007);
        let mut seen = bvh.refs.clone();
        seen.sort_unstable();
        seen.dedup();
        assert_eq!(seen.len(), 1007, "every primitive exactly once");
        assert_eq!(bvh.depth, depth_of(&bvh.nodes, 0));
        assert!(bvh.fits_the_stack());
    }
}
