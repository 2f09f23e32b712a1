//! Closest hit over the whole scene, mirroring glsl/scene_hit.glsl.
//! Over the 400 lines the project keeps to: the twin of one GLSL file, function for function
//! (tests/mirror.rs), with its unit tests.

use super::shape_hit::ShapeHit;
use super::shapes::*;
use super::spawn::spawn_error;
use crate::flat::leaf_block::LeafBlock;
use crate::flat::SceneData;
use crate::layout::{code, GpuBvhNode};
use crate::real::{abs3, Real, Vector};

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

/// The dispatches over kinds, generated from the kind table as the kernel's are (see
/// glsl/scene_hit.glsl): each kind's own hit and magnitude are its `ShapeHit` (its file in
/// src/reference/shapes/).
macro_rules! reference_dispatch {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        /// Primitive i of `kind`, considered for the closest hit: the one dispatch on a kind.
        pub fn hit_kind<R: Real>(scene: &SceneData<R>, kind: ShapeKind, ray: &Ray<R>, t_min: R, i: usize, best: &mut Hit<R>) {
            match kind {
                $(ShapeKind::$kind => {
                    let p = &scene.prims.$list[i];
                    if let Some(h) = p.geom.hit(scene, ray, t_min) {
                        consider_hit(best, h, p.object, i as u32, p.material, kind);
                    }
                })*
            }
        }

        /// Per coordinate, the magnitude of the numbers that made the hit point there or that
        /// the next ray's solve meets there.
        pub fn hit_magnitude<R: Real>(scene: &SceneData<R>, h: &Hit<R>) -> R::V {
            let m = abs3::<R>(h.point);
            let i = h.primitive as usize;
            match h.shape {
                $(ShapeKind::$kind => scene.prims.$list[i].geom.magnitude(scene, m),)*
            }
        }
    };
}

shape_kinds!(reference_dispatch);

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

/// The restart trail of traverse_bvh_trail (see glsl/scene_hit.glsl): bit 64 − d for depth d.
pub fn trail_bit(trail: u64, d: u32) -> bool {
    (trail >> (64 - d)) & 1 != 0
}

pub fn trail_set(trail: u64, d: u32) -> u64 {
    trail | 1 << (64 - d)
}

/// The trail once the subtree at depth d is finished, and the depth whose last child comes next
/// (0: the whole tree is done, as it is when the subtree was the root's).
pub fn trail_pop(trail: u64, d: u32) -> (u64, u32) {
    if d == 0 {
        return (trail, 0);
    }
    let step = 1u64 << (64 - d);
    // The bits below d cleared, one added at d.
    let (sum, out_of_root) = (trail & !(step - 1)).overflowing_add(step);
    if out_of_root {
        return (sum, 0);
    }
    (sum, 64 - sum.trailing_zeros())
}

/// traverse_bvh with a restart trail and a stack of `SHORT` entries (the kernel's on GPUs, with
/// BVH_SHORT_STACK; see glsl/scene_hit.glsl): the same hit as traverse_bvh. The CPU backend runs
/// traverse_bvh; this twin holds the kernel's trail to it, with stacks short enough to restart
/// often.
pub fn traverse_bvh_trail<R: Real, const SHORT: usize>(
    scene: &SceneData<R>,
    ray: &Ray<R>,
    t_min: R,
    any: bool,
    best: &mut Hit<R>,
) {
    let (nodes, refs) = (&scene.bvh.nodes, &scene.bvh.refs);
    if node_reached(ray, &nodes[0], t_min, best.t).is_none() {
        return;
    }
    let (mut trail, mut depth, mut index) = (0u64, 0u32, 0u32);
    // (node, its depth, its t_near), the newest first.
    let mut kept: [(u32, u32, R); SHORT] = [(0, 0, R::ZERO); SHORT];
    let mut kept_n = 0;
    loop {
        let node = &nodes[index as usize];
        if node.count == 0 {
            let (first, second) = (node.first, node.first + 1);
            let hit0 = node_reached(ray, &nodes[first as usize], t_min, best.t);
            let hit1 = node_reached(ray, &nodes[second as usize], t_min, best.t);
            let d = depth + 1;
            let last = trail_bit(trail, d);
            match (hit0, hit1) {
                (Some(t0), Some(t1)) => {
                    let second_first = t1 < t0;
                    let (near, far) = if second_first { (second, first) } else { (first, second) };
                    if last {
                        index = far;
                    } else {
                        kept.copy_within(0..SHORT - 1, 1);
                        kept[0] = (far, d, if second_first { t0 } else { t1 });
                        kept_n = (kept_n + 1).min(SHORT);
                        index = near;
                    }
                    depth = d;
                    continue;
                }
                (Some(_), None) | (None, Some(_)) => {
                    trail = trail_set(trail, d);
                    index = if hit0.is_some() { first } else { second };
                    depth = d;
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
        // The next level with work left: its last child from the short stack, or from the root.
        loop {
            (trail, depth) = trail_pop(trail, depth);
            if depth == 0 {
                return;
            }
            if kept_n == 0 || kept[0].1 != depth {
                (index, depth) = (0, 0);
                break;
            }
            let (node, _, t) = kept[0];
            kept.copy_within(1.., 0);
            kept_n -= 1;
            index = node;
            if t <= best.t {
                break;
            }
        }
    }
}

/// traverse_bvh through the CPU backend's wide tree (src/flat/wide_bvh.rs): the same hit. With
/// the algebraic test, a leaf's triangles go through its reject steps four lanes at once first
/// (`Real::algebraic_candidates`: exactly the lanes hit_kind's test gets past those steps), so
/// hit_kind, which alone decides, sees only the lanes it could accept.
pub fn traverse_wide<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, any: bool, best: &mut Hit<R>) {
    let Some(wide) = &scene.wide else { return traverse_bvh(scene, ray, t_min, any, best) };
    let filter = wide.simd && scene.triangle == crate::scene::TriangleTest::Algebraic;
    let _nodes_tested = wide.traverse(ray.origin, ray.dir, t_min, best.t, |block, count| {
        hit_block(scene, block, count, filter, ray, t_min, any, best)
    });
}

/// Asks the CPU to bring `x`'s first cache line in (x86-64; nothing elsewhere).
#[inline(always)]
fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch reads nothing the program sees and cannot fault.
    unsafe {
        std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(x as *const T as *const i8)
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

/// A leaf block's `count` references considered for `best` (traverse_wide's leaves, and the
/// packets' of src/reference/packet.rs); with `filter`, through the algebraic test's reject steps
/// four lanes at once first. The t to go on with, or None once an any-hit query has its hit.
#[allow(clippy::too_many_arguments)]
pub fn hit_block<R: Real>(
    scene: &SceneData<R>,
    block: &LeafBlock<R>,
    count: usize,
    filter: bool,
    ray: &Ray<R>,
    t_min: R,
    any: bool,
    best: &mut Hit<R>,
) -> Option<R> {
    let mut lanes = (1u32 << count) - 1;
    if filter {
        let (origin, dir) = ([0, 1, 2].map(|a| ray.origin.get(a)), [0, 1, 2].map(|a| ray.dir.get(a)));
        lanes &= R::algebraic_candidates(&block.corners, origin, dir);
    }
    while lanes != 0 {
        let lane = lanes.trailing_zeros() as usize;
        lanes &= lanes - 1;
        let r = block.refs[lane];
        let (kind, i) = (r >> code::BVH_KIND_SHIFT, (r & code::BVH_INDEX_MASK) as usize);
        let kind = ShapeKind::from_code(kind).expect("a BVH reference's kind is a SHAPE_* code");
        if kind == ShapeKind::Triangle {
            // hit_kind's triangle arm on the block's copy of the triangle (the same numbers), so
            // the test reads no other memory.
            let c = &block.corners;
            let v = |k: usize| R::V::new(c[k][0][lane], c[k][1][lane], c[k][2][lane]);
            let geom = crate::shapes::triangle::Triangle::<R> { v0: v(0), v1: v(1), v2: v(2) };
            if let Some(h) = geom.hit(scene, ray, t_min) {
                consider_hit(best, h, block.objects[lane], i as u32, block.materials[lane], kind);
                if !any && best.primitive == i as u32 && best.shape == ShapeKind::Triangle {
                    // The hit's spawn error reads the triangle itself (hit_magnitude), after the
                    // traversal: fetched now, its cache miss overlaps the rest of the traversal.
                    prefetch(&scene.prims.triangles[i]);
                }
            }
        } else {
            hit_kind(scene, kind, ray, t_min, i, best);
        }
        if any && best.object != NO_OBJECT {
            return None;
        }
    }
    Some(best.t)
}

/// find_hit's first loop: the unbounded primitives (planes), which no tree holds, considered for
/// `best`; whether an any-hit query has its hit.
pub fn hit_unbounded<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, any: bool, best: &mut Hit<R>) -> bool {
    for kind in ShapeKind::ALL.into_iter().filter(|k| !k.bounded()) {
        for i in 0..scene.count(kind) {
            hit_kind(scene, kind, ray, t_min, i, best);
            if any && best.object != NO_OBJECT {
                return true;
            }
        }
    }
    false
}

/// The hit with t in (t_min, t_max) that consider_hit keeps (`any`: the first one found), without
/// its spawn error (see glsl/scene_hit.glsl).
pub fn find_hit<R: Real>(scene: &SceneData<R>, ray: &Ray<R>, t_min: R, t_max: R, any: bool) -> Hit<R> {
    let mut best = no_hit(t_max);
    if hit_unbounded(scene, ray, t_min, any, &mut best) {
        return best;
    }
    if scene.use_bvh {
        match &scene.wide {
            Some(_) => traverse_wide(scene, ray, t_min, any, &mut best),
            None => traverse_bvh(scene, ray, t_min, any, &mut best),
        }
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

    #[test]
    fn the_trail_counts_levels_as_a_binary_number() {
        // Depth 3 finished on its first child: its last child comes next; the bits below cleared.
        let t = trail_set(trail_set(0, 2), 5);
        assert_eq!(trail_pop(t, 3), (trail_set(trail_set(0, 2), 3), 3));
        // Finished on its last child, as was its parent: the carry clears both and sets bit 1,
        // the next level with work left.
        let t = trail_set(trail_set(trail_set(0, 2), 3), 5);
        assert_eq!(trail_pop(t, 3), (trail_set(0, 1), 1), "bits below 3 cleared, the carry stops at 1");
        // Across the two words the kernel holds (depths 32 and 33).
        assert_eq!(trail_pop(trail_set(0, 33), 33), (trail_set(0, 32), 32));
        assert_eq!(trail_pop(0, 64), (1, 64));
        // Every level below the root on its last child: the tree is done.
        let all = (1..=40).fold(0, trail_set);
        assert_eq!(trail_pop(all, 40).1, 0);
        assert_eq!(trail_pop(trail_set(0, 1), 1).1, 0);
        assert_eq!(trail_pop(0, 0).1, 0, "the root's subtree is the tree");
    }

    /// A fixed LCG's numbers in [0, 1).
    fn uniform() -> impl FnMut() -> f64 {
        let mut state = 0x9e37_79b9_7f4a_7c15u64;
        move || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// Random rays from around and inside the scene's bounds, in every direction.
    fn rays<R: Real>(lo: DVec3, hi: DVec3, n: usize) -> Vec<Ray<R>> {
        let mut next = uniform();
        let size = hi - lo;
        (0..n)
            .map(|_| {
                let o = lo - size * 0.25 + DVec3::new(next(), next(), next()) * size * 1.5;
                let d = DVec3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize_or(DVec3::Z);
                Ray { origin: R::V::from_dvec3(o), dir: R::V::from_dvec3(d) }
            })
            .collect()
    }

    /// Rays that start between two spheres of a chain (centres `xs` on the x axis) and run along
    /// it either way, so they meet the spheres deep in the tree.
    fn chain_rays<R: Real>(xs: &[f64], n: usize) -> Vec<Ray<R>> {
        let mut next = uniform();
        (0..n)
            .map(|_| {
                let i = ((next() * (xs.len() - 1) as f64) as usize).min(xs.len() - 2);
                let o = DVec3::new(xs[i] + (xs[i + 1] - xs[i]) * next(), next() - 0.5, next() - 0.5);
                let along = if next() < 0.5 { -1.0 } else { 1.0 };
                let d = DVec3::new(along, (next() - 0.5) * 0.2, (next() - 0.5) * 0.2).normalize();
                Ray { origin: R::V::from_dvec3(o), dir: R::V::from_dvec3(d) }
            })
            .collect()
    }

    /// The restart trail with stacks of 1, 2 and the kernel's BVH_SHORT_STACK entries finds the
    /// very hit the 64-entry stack finds, closest and any, on a mesh, on every bounded kind, and
    /// on a tree deeper than 32 levels (the kernel keeps the trail in two words).
    #[test]
    fn the_trail_finds_the_stacks_hit() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let bunny = crate::scene::load_scene(&root.join("scenes/bunny.json")).unwrap();
        // Spheres at 1.5^i: a chain of a tree, each level splitting one sphere off.
        let xs: Vec<f64> = (0..100).map(|i| 1.4f64.powi(i) - 1.0).collect();
        let chain: Vec<String> =
            xs.iter().map(|x| format!(r#"{{"type": "sphere", "center": [{x}, 0, 0], "radius": 0.4}}"#)).collect();
        let chain = format!(r#"{{"lights": [], "objects": [{}]}}"#, chain.join(","));
        let chain = crate::scene::parse_scene(&chain, std::path::Path::new("chain.json")).unwrap();
        let kinds = r#"{"lights": [], "objects": [
            {"type": "sphere", "center": [1, 2, 3], "radius": 0.5},
            {"type": "sphere", "center": [1.2, 2, 3], "radius": 0.5},
            {"type": "triangle", "t1": [0, 0, 0], "t2": [1, 0, 0], "t3": [0, 1, 0]},
            {"type": "triangle", "t1": [0, 0, 0], "t2": [1, 0, 0], "t3": [0, 1, 0]},
            {"type": "box", "minCorner": [-3, -3, -3], "maxCorner": [-2, -2, -2]},
            {"type": "cylinder", "bottomCenter": [5, 0, 0], "topCenter": [5, 0, 4], "radius": 1},
            {"type": "cone", "bottomCenter": [0, 5, 0], "topCenter": [1, 8, 1], "radius": 2}]}"#;
        let kinds = crate::scene::parse_scene(kinds, std::path::Path::new("kinds.json")).unwrap();
        for (name, scene) in [("bunny", &bunny), ("chain", &chain), ("kinds", &kinds)] {
            let data = SceneData::<f32>::new(scene, 8, 8);
            assert!(data.use_bvh, "{name}: the BVH is in use");
            if name == "chain" {
                assert!(data.bvh.depth > 34, "chain: depth {} crosses the trail's word", data.bvh.depth);
            }
            let root = &data.bvh.nodes[0];
            let (lo, hi) = (root.min_corner.map(f64::from), root.max_corner.map(f64::from));
            let t_min = data.eps;
            let mut hits = 0;
            let rays = if name == "chain" {
                chain_rays::<f32>(&xs, 3000)
            } else {
                rays::<f32>(DVec3::from(lo), DVec3::from(hi), 3000)
            };
            for ray in rays {
                for any in [false, true] {
                    let mut want = no_hit(f32::INF);
                    traverse_bvh(&data, &ray, t_min, any, &mut want);
                    let mut got = [no_hit(f32::INF), no_hit(f32::INF), no_hit(f32::INF)];
                    traverse_bvh_trail::<f32, 1>(&data, &ray, t_min, any, &mut got[0]);
                    traverse_bvh_trail::<f32, 2>(&data, &ray, t_min, any, &mut got[1]);
                    traverse_bvh_trail::<f32, { code::BVH_SHORT_STACK as usize }>(&data, &ray, t_min, any, &mut got[2]);
                    for g in got {
                        if any {
                            assert_eq!(g.object == NO_OBJECT, want.object == NO_OBJECT, "{name}: any {ray:?}");
                        } else {
                            assert_eq!(
                                (g.t.to_bits(), g.object, g.primitive, g.point, g.normal),
                                (want.t.to_bits(), want.object, want.primitive, want.point, want.normal),
                                "{name}: {ray:?}"
                            );
                        }
                    }
                    hits += usize::from(want.object != NO_OBJECT);
                }
            }
            assert!(hits > 300, "{name}: {hits} hits of 6000 queries; the rays must meet the scene");
        }
    }
}
