//! The CPU backend's tree: the binary BVH (src/flat/bvh.rs) collapsed to four children a node,
//! the children's boxes side by side per axis, so that one ray tests all four with a few 4-lane
//! operations (`Real::slab4`: SSE on x86-64, the plain loop elsewhere). Its leaves are the binary
//! tree's leaves, each as one `LeafBlock` (src/flat/leaf_block.rs), so every primitive is tested
//! by the same function as in the binary traversal. The node test is conservative
//! against the binary one (`reference::scene_hit::node_reached`): reciprocal directions, widened
//! as pbrt-v4 widens its own. The closest hit is a total order on (t, object, primitive), so the
//! same primitives win and the image is the same to the bit (tests/cpu_traversal.rs).

use crate::flat::leaf_block::LeafBlock;
use crate::layout::GpuBvhNode;
use crate::real::{slab4_plain, Real, Vector};
use rayon::prelude::*;

/// Children a node holds.
pub const WIDTH: usize = 4;

/// `count` of a slot that holds no child.
pub const EMPTY: u32 = u32::MAX;

/// One node: up to four children, each an inner node or a leaf. 128 bytes, two cache lines,
/// aligned to them.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct WideNode {
    /// `bounds[0]` the children's lower corners, `bounds[1]` their upper: `[corner][axis][child]`.
    pub bounds: [[[f32; WIDTH]; 3]; 2],
    /// An inner child's node index, or a leaf's block index.
    pub first: [u32; WIDTH],
    /// 0 for an inner child, a leaf's reference count, or EMPTY.
    pub count: [u32; WIDTH],
}

impl Default for WideNode {
    fn default() -> Self {
        // An empty slot's box is inverted (lower corner +∞, upper −∞): no ray reaches it.
        WideNode {
            bounds: [[[f32::INFINITY; WIDTH]; 3], [[f32::NEG_INFINITY; WIDTH]; 3]],
            first: [0; WIDTH],
            count: [EMPTY; WIDTH],
        }
    }
}

/// The collapsed tree; node 0 is the root (it holds the binary root's children, or the binary
/// root itself when that is a leaf).
#[derive(Clone, Debug)]
pub struct WideBvh<R: Real> {
    pub nodes: Vec<WideNode>,
    /// The leaves, in the order the collapse met them.
    pub blocks: Vec<LeafBlock<R>>,
    /// The deepest path in nodes (for the traversal's stack).
    pub depth: u32,
    /// Whether node and triangle tests take four lanes at once (`CpuPath::Simd`) or one at a time
    /// (`CpuPath::Plain`, what a machine without SSE or NEON would run): the same hits.
    pub simd: bool,
    /// Whether the CPU backend traces eight paths at once through it (`CpuPath::Packet`,
    /// src/flat/wide_packet.rs) rather than one at a time: the same hits.
    pub packets: bool,
    /// Whether the packet's node test takes its eight lanes at once (AVX2, f32:
    /// src/flat/packet_reach.rs) rather than lane by lane: the same hits.
    pub lanes8: bool,
}

fn area(n: &GpuBvhNode) -> f32 {
    let d = [0, 1, 2].map(|a| n.max_corner[a] - n.min_corner[a]);
    d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
}

impl<R: Real> WideBvh<R> {
    /// The four-wide tree of a binary one (nodes and leaf references; empty for an empty tree):
    /// each node takes its binary node's two children and opens the inner child of largest
    /// surface area until it has four. `corners(i)` is triangle i's, for the leaves' blocks.
    pub fn collapse(
        nodes: &[GpuBvhNode],
        refs: &[u32],
        corners: impl Fn(usize) -> ([R::V; 3], u32, u32) + Sync,
    ) -> Self {
        let mut wide = WideBvh { nodes: vec![], blocks: vec![], depth: 0, simd: true, packets: false, lanes8: false };
        if nodes.is_empty() {
            return wide;
        }
        // At most one wide node per binary inner node ((n - 1) / 2 of them; about n / 4 come):
        // reserved once, so the nodes are not grown and copied as they come (a third of the
        // collapse's time), and the pages never touched cost no memory.
        wide.nodes.reserve(nodes.len() / 2 + 1);
        wide.nodes.push(WideNode::default());
        let root = if nodes[0].count > 0 { vec![0] } else { vec![nodes[0].first, nodes[0].first + 1] };
        let mut leaves = Vec::with_capacity(nodes.len().div_ceil(2));
        wide.depth = wide.emit(nodes, &root, 0, &mut leaves);
        // Gathering the corners reads the triangles in leaf order, not their order in memory:
        // one cache miss each, most of the collapse's time, spread over the threads.
        wide.blocks = leaves
            .par_iter()
            .map(|&(first, count)| LeafBlock::new(&refs[first as usize..(first + count) as usize], &corners))
            .collect();
        wide
    }

    /// Writes the node of binary children `children` into slot `at`; returns its subtree's depth.
    /// Each leaf goes into `leaves` as its range of references, its block's index its place there.
    fn emit(&mut self, binary: &[GpuBvhNode], start: &[u32], at: usize, leaves: &mut Vec<(u32, u32)>) -> u32 {
        // A fixed array: no allocation a node.
        let mut children = [0u32; WIDTH];
        children[..start.len()].copy_from_slice(start);
        let mut len = start.len();
        while len < WIDTH {
            let open = children[..len]
                .iter()
                .enumerate()
                .filter(|(_, &c)| binary[c as usize].count == 0)
                .max_by(|(_, &a), (_, &b)| area(&binary[a as usize]).total_cmp(&area(&binary[b as usize])))
                .map(|(i, _)| i);
            let Some(i) = open else { break };
            let first = binary[children[i] as usize].first;
            children[i] = first;
            children[len] = first + 1;
            len += 1;
        }
        let mut node = WideNode::default();
        let mut depth = 1;
        for (slot, &c) in children[..len].iter().enumerate() {
            let b = &binary[c as usize];
            for a in 0..3 {
                node.bounds[0][a][slot] = b.min_corner[a];
                node.bounds[1][a][slot] = b.max_corner[a];
            }
            if b.count > 0 {
                node.first[slot] = leaves.len() as u32;
                node.count[slot] = b.count;
                leaves.push((b.first, b.count));
            } else {
                let index = self.nodes.len();
                self.nodes.push(WideNode::default());
                node.first[slot] = index as u32;
                node.count[slot] = 0;
                depth = depth.max(1 + self.emit(binary, &[b.first, b.first + 1], index, leaves));
            }
        }
        self.nodes[at] = node;
        depth
    }

    /// Bytes the nodes and blocks take.
    pub fn bytes(&self) -> usize {
        self.nodes.len() * std::mem::size_of::<WideNode>() + self.blocks.len() * std::mem::size_of::<LeafBlock<R>>()
    }

    /// Visits the leaves a ray (origin, dir) reaches within [t_min, t_max], nearer first, and
    /// calls `leaf` with each one's block and its number of references; `leaf` returns the t_max
    /// to go on with (the best hit so far), or None to stop (an any-hit query that found one). A
    /// leaf is visited whenever the binary traversal would visit it. Returns how many nodes it
    /// tested.
    pub fn traverse(
        &self,
        origin: R::V,
        dir: R::V,
        t_min: R,
        t_max: R,
        leaf: impl FnMut(&LeafBlock<R>, usize) -> Option<R>,
    ) -> u32 {
        if self.nodes.is_empty() {
            return 0;
        }
        let ray = SlabRay::<R>::new(origin, dir);
        if self.simd {
            self.traverse_lanes::<true>(&ray, 0, t_min, t_max, leaf)
        } else {
            self.traverse_lanes::<false>(&ray, 0, t_min, t_max, leaf)
        }
    }

    /// `traverse`, the node test four lanes at once (SIMD) or one at a time, from node `start`
    /// (the root, or a subtree a packet's last ray goes on in alone: src/flat/wide_packet.rs).
    pub(crate) fn traverse_lanes<const SIMD: bool>(
        &self,
        ray: &SlabRay<R>,
        start: u32,
        t_min: R,
        mut t_max: R,
        mut leaf: impl FnMut(&LeafBlock<R>, usize) -> Option<R>,
    ) -> u32 {
        let mut tested = 0;
        // (first, count, entry t): an inner node keeps at most WIDTH - 1 children here. Left
        // uninitialised: zeroing it was a fifth of a frame (a memset a ray).
        let mut stack = [std::mem::MaybeUninit::<(u32, u32, R)>::uninit(); STACK];
        let mut top = 0usize;
        let mut node = start;
        loop {
            let n = &self.nodes[node as usize];
            let (mut reached, near) = ray.reach::<SIMD>(n, t_min, t_max);
            tested += 1;
            // The reached children, nearest first (an insertion sort of at most four).
            let mut order = [(0u32, 0u32, R::ZERO); WIDTH];
            let mut hits = 0;
            while reached != 0 {
                let c = reached.trailing_zeros() as usize;
                reached &= reached - 1;
                if n.count[c] == EMPTY {
                    continue;
                }
                let t = near[c];
                let mut j = hits;
                while j > 0 && order[j - 1].2 > t {
                    order[j] = order[j - 1];
                    j -= 1;
                }
                order[j] = (n.first[c], n.count[c], t);
                hits += 1;
            }
            assert!(top + hits <= STACK, "the wide BVH is deeper than its traversal's stack");
            for &entry in order[..hits].iter().rev() {
                stack[top].write(entry);
                top += 1;
            }
            // The nearest kept child the ray still reaches before the best hit: leaves are
            // tested as they come, an inner node ends the search.
            let mut next = None;
            while top > 0 {
                top -= 1;
                // SAFETY: entries below `top` were written above.
                let (first, count, t) = unsafe { stack[top].assume_init() };
                if t > ray.widen(t_max) {
                    continue;
                }
                if count == 0 {
                    next = Some(first);
                    break;
                }
                match leaf(&self.blocks[first as usize], count as usize) {
                    Some(t) => t_max = t,
                    None => return tested,
                }
            }
            match next {
                Some(n) => node = n,
                None => return tested,
            }
        }
    }
}

/// Stack entries the traversal holds: WIDTH - 1 a level below the root, for trees as deep as the
/// binary tree may be (code::BVH_STACK levels) and then some.
pub(crate) const STACK: usize = (WIDTH - 1) * 64 + WIDTH;

/// A ray as the slab test wants it: per axis its origin, the reciprocal of its direction, and
/// which corner it meets first.
pub(crate) struct SlabRay<R: Real> {
    pub(crate) origin: [R; 3],
    pub(crate) inv: [R; 3],
    near_corner: [usize; 3],
    /// 1 + 2γ₃ (pbrt-v4's widening, Ize 2013): covers the reciprocal's rounding against the binary
    /// test's true division.
    pub(crate) widening: R,
}

impl<R: Real> SlabRay<R> {
    pub(crate) fn new(origin: R::V, dir: R::V) -> Self {
        let u = R::UNIT_ROUNDOFF;
        let three_u = R::from_u32(3) * u;
        let gamma3 = three_u / (R::ONE - three_u);
        let inv = [0, 1, 2].map(|a| R::ONE / dir.get(a));
        SlabRay {
            origin: [0, 1, 2].map(|a| origin.get(a)),
            // A zero direction's reciprocal is ±∞ by its sign, which picks the corners so that
            // the slab is all or nothing (NaN at a face, 0·∞, leaves the interval as it is).
            near_corner: [0, 1, 2].map(|a| usize::from(inv[a] < R::ZERO)),
            inv,
            widening: R::ONE + R::TWO * gamma3,
        }
    }

    pub(crate) fn widen(&self, t: R) -> R {
        t * self.widening
    }

    /// Which children's boxes the ray reaches within [t_min, t_max] (bit c for child c) and the t
    /// at which it enters each.
    #[inline(always)]
    pub(crate) fn reach<const SIMD: bool>(&self, n: &WideNode, t_min: R, t_max: R) -> (u32, [R; WIDTH]) {
        let mut near = [t_min; WIDTH];
        let mut far = [t_max; WIDTH];
        for a in 0..3 {
            let lo = &n.bounds[self.near_corner[a]][a];
            let hi = &n.bounds[1 - self.near_corner[a]][a];
            if SIMD {
                R::slab4(lo, hi, self.origin[a], self.inv[a], &mut near, &mut far);
            } else {
                slab4_plain(lo, hi, self.origin[a], self.inv[a], &mut near, &mut far);
            }
        }
        let mut reached = 0;
        for c in 0..WIDTH {
            reached |= u32::from(near[c] <= self.widen(far[c])) << c;
        }
        (reached, near)
    }
}
