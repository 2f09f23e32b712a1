//! A leaf of the CPU backend's wide tree (src/flat/wide_bvh.rs) as the triangle test wants it:
//! its references and, lane by lane, its triangles' corners side by side per axis, so that one
//! ray runs the algebraic test's reject steps on all four with a few 4-lane operations
//! (`Real::algebraic_candidates`). The corners are the very numbers `Prims::triangles` holds,
//! so a lane's arithmetic is the scalar test's to the bit; a lane the test may accept is then
//! tested by the scalar test itself, which alone decides the hit (docs/cpu-speed.md).

use crate::layout::code;
use crate::real::{Real, Vector};
use crate::shape_kind::ShapeKind;

/// Primitives a leaf holds at most (src/flat/bvh.rs makes every leaf of at most this many).
pub const LANES: usize = 4;

/// One leaf: 160 bytes for f32 (two and a half cache lines), aligned for 16-byte loads.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
pub struct LeafBlock<R: Real> {
    /// `corners[vertex][axis][lane]`. A lane that holds another kind is NaN, which passes every
    /// reject step (a NaN compares false), so it always reaches its own test; an empty lane is
    /// never read.
    pub corners: [[[R; LANES]; 3]; 3],
    /// The leaf's references (kind << BVH_KIND_SHIFT | index), as the binary leaf lists them.
    pub refs: [u32; LANES],
}

impl<R: Real> LeafBlock<R> {
    /// The leaf of binary references `refs` (at most LANES); `corners(i)` is triangle i's.
    pub fn new(refs: &[u32], corners: impl Fn(usize) -> [R::V; 3]) -> Self {
        assert!(refs.len() <= LANES, "a leaf of {} references: at most {LANES}", refs.len());
        let nan = R::from_f64(f64::NAN);
        let mut block = LeafBlock { corners: [[[nan; LANES]; 3]; 3], refs: [0; LANES] };
        for (lane, &r) in refs.iter().enumerate() {
            block.refs[lane] = r;
            if r >> code::BVH_KIND_SHIFT == ShapeKind::Triangle.code() {
                let v = corners((r & code::BVH_INDEX_MASK) as usize);
                for (vertex, p) in v.iter().enumerate() {
                    for axis in 0..3 {
                        block.corners[vertex][axis][lane] = p.get(axis);
                    }
                }
            }
        }
        block
    }
}
