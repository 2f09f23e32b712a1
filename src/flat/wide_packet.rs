//! The wide tree (src/flat/wide_bvh.rs) traversed by a packet of up to eight rays at once, as
//! Embree traverses coherent rays: a node is opened once for every lane that reaches it, and its
//! children go on the stack once, with the lanes that reach each and where the first enters it.
//! Each lane's node test is the single ray's (`SlabRay::reach`, conservative against the binary
//! tree's), so a lane visits every leaf its single ray would need; the closest hit is a total
//! order on (t, object, primitive), so every lane finds the hit its single ray finds
//! (tests/cpu_traversal.rs holds the frames to the binary tree's bit for bit).

use crate::flat::leaf_block::LeafBlock;
use crate::flat::packet_reach;
pub use crate::flat::packet_reach::PACKET;
use crate::flat::wide_bvh::{SlabRay, WideBvh, EMPTY, STACK, WIDTH};
use crate::real::Real;

/// A child on the packet's stack: its node or block, its reference count (0 for a node), the
/// lanes that reach it and the t at which the first of them enters it. A lane whose best hit is
/// nearer than that is past it; one that is not may still be (each lane's own entry t would say),
/// and then only tests its children's boxes, or the leaf, for nothing: the same hits.
#[derive(Clone, Copy)]
struct Entry<R: Real> {
    first: u32,
    count: u32,
    lanes: u32,
    near: R,
}

/// The lanes set in `mask`, lowest first.
pub fn lanes_of(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let l = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            l
        })
    })
}

impl<R: Real> WideBvh<R> {
    /// Visits, for each lane l of `lanes`, the leaves ray l (`rays[l]`: origin, direction) reaches
    /// within [t_min[l], t_max[l]], and calls `leaf` with the block, its number of references
    /// and l; `leaf` returns the lane's t_max to go on with, or None when the lane is done (an
    /// any-hit query that found one). A lane is offered every leaf its single ray's `traverse`
    /// would be; the lanes' leaves interleave, each lane's nearer first where the packet agrees.
    pub fn traverse_packet(
        &self,
        rays: &[(R::V, R::V); PACKET],
        lanes: u32,
        t_min: &[R; PACKET],
        t_max: &mut [R; PACKET],
        leaf: impl FnMut(&LeafBlock<R>, usize, usize) -> Option<R>,
    ) {
        if self.lanes8 {
            // SAFETY: `lanes8` is set only where packet_reach::available() found AVX2 (never off
            // x86-64).
            #[cfg(target_arch = "x86_64")]
            unsafe {
                self.packet_avx2(rays, lanes, t_min, t_max, leaf)
            }
        } else if self.simd {
            self.packet_lanes::<true>(rays, lanes, t_min, t_max, leaf)
        } else {
            self.packet_lanes::<false>(rays, lanes, t_min, t_max, leaf)
        }
    }

    /// The traversal compiled for AVX2 as a whole, so that the eight-lane node test is inlined
    /// into it: called per node instead, it cost as much as it saved (docs/cpu-speed.md).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn packet_avx2(
        &self,
        rays: &[(R::V, R::V); PACKET],
        lanes: u32,
        t_min: &[R; PACKET],
        t_max: &mut [R; PACKET],
        leaf: impl FnMut(&LeafBlock<R>, usize, usize) -> Option<R>,
    ) {
        self.packet_lanes::<true>(rays, lanes, t_min, t_max, leaf)
    }

    #[inline(always)]
    fn packet_lanes<const SIMD: bool>(
        &self,
        rays: &[(R::V, R::V); PACKET],
        lanes: u32,
        t_min: &[R; PACKET],
        t_max: &mut [R; PACKET],
        mut leaf: impl FnMut(&LeafBlock<R>, usize, usize) -> Option<R>,
    ) {
        if self.nodes.is_empty() || lanes == 0 {
            return;
        }
        let slab: [SlabRay<R>; PACKET] = std::array::from_fn(|l| SlabRay::new(rays[l].0, rays[l].1));
        // The eight-lane node test where this tree takes it and R is f32.
        let rows = self.lanes8.then(|| packet_reach::lane_rows(|l| (slab[l].origin, slab[l].inv, t_min[l])));
        let rows8 = rows.as_ref().and_then(|rows| R::as_f32s(rows.as_flattened()));
        let widening8 = R::as_f32s(std::slice::from_ref(&slab[0].widening)).map_or(0.0, |w| w[0]);
        // Left uninitialised, as the single ray's stack is (zeroing it costs a memset a packet).
        let mut stack = [std::mem::MaybeUninit::<Entry<R>>::uninit(); STACK];
        let mut top = 0usize;
        let (mut node, mut live) = (0u32, lanes);
        // Lanes whose query is answered (an any hit found).
        let mut done = 0u32;
        loop {
            let n = &self.nodes[node as usize];
            let mut reaching = [0u32; WIDTH];
            // Per child the t at which its first lane enters it: the lanes' own entry t are not
            // kept (a store per lane and child; docs/cpu-speed.md).
            let mut nearest = [R::INF; WIDTH];
            match (rows8, R::as_f32s(t_max)) {
                (Some(rows8), Some(t_max8)) => {
                    let (r, e) = packet_reach::reach(n, rows8, t_max8, widening8, live);
                    reaching = r;
                    nearest = e.map(|t| R::from_f64(t as f64));
                }
                _ => {
                    for l in lanes_of(live) {
                        let (reached, entry) = slab[l].reach::<SIMD>(n, t_min[l], t_max[l]);
                        for c in 0..WIDTH {
                            let r = reached >> c & 1;
                            reaching[c] |= r << l;
                            let e = if r != 0 { entry[c] } else { R::INF };
                            nearest[c] = if e < nearest[c] { e } else { nearest[c] };
                        }
                    }
                }
            }
            // The reached children, the one some lane enters first on top.
            let mut order = [0usize; WIDTH];
            let mut hits = 0;
            for c in 0..WIDTH {
                if reaching[c] == 0 || n.count[c] == EMPTY {
                    continue;
                }
                let mut j = hits;
                while j > 0 && nearest[order[j - 1]] > nearest[c] {
                    order[j] = order[j - 1];
                    j -= 1;
                }
                order[j] = c;
                hits += 1;
            }
            assert!(top + hits <= STACK, "the wide BVH is deeper than its traversal's stack");
            for &c in order[..hits].iter().rev() {
                stack[top].write(Entry { first: n.first[c], count: n.count[c], lanes: reaching[c], near: nearest[c] });
                top += 1;
            }
            // The next node some lane still reaches before its best hit; leaves as they come.
            let mut next = None;
            while top > 0 {
                top -= 1;
                // SAFETY: entries below `top` were written above.
                let e = unsafe { stack[top].assume_init_ref() };
                let mut keep = 0;
                for l in lanes_of(e.lanes & !done) {
                    // As the single ray's pop (`t > widen(t_max)` skips), on the lanes' nearest
                    // entry: never NaN (a box is reached only at a t that compares).
                    let beyond = e.near > slab[l].widen(t_max[l]);
                    keep |= u32::from(!beyond) << l;
                }
                if keep == 0 {
                    continue;
                }
                if e.count == 0 && keep.count_ones() == 1 {
                    // One ray left in this subtree: it goes on alone, without the packet's
                    // bookkeeping (Embree's habit); the same leaves as in the packet.
                    let l = keep.trailing_zeros() as usize;
                    let (mut t, mut answered) = (t_max[l], false);
                    self.traverse_lanes::<SIMD>(&slab[l], e.first, t_min[l], t_max[l], |block, count| {
                        let r = leaf(block, count, l);
                        match r {
                            Some(to) => t = to,
                            None => answered = true,
                        }
                        r
                    });
                    t_max[l] = t;
                    done |= u32::from(answered) << l;
                    if done == lanes {
                        return;
                    }
                    continue;
                }
                if e.count == 0 {
                    next = Some((e.first, keep));
                    break;
                }
                let block = &self.blocks[e.first as usize];
                for l in lanes_of(keep) {
                    match leaf(block, e.count as usize, l) {
                        Some(t) => t_max[l] = t,
                        None => done |= 1 << l,
                    }
                }
                if done == lanes {
                    return;
                }
            }
            match next {
                Some((first, keep)) => (node, live) = (first, keep),
                None => return,
            }
        }
    }
}
