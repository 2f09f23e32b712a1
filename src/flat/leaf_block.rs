//! A leaf of the CPU backend's wide tree (src/flat/wide_bvh.rs) as the triangle test wants it:
//! its references and, lane by lane, its triangles' corners side by side per axis, so that one
//! ray runs the algebraic test's reject steps on all four with a few 4-lane operations
//! (`Real::algebraic_candidates`). The corners are the very numbers `Prims::triangles` holds,
//! so a lane's arithmetic is the scalar test's to the bit; a lane the test may accept is then
//! tested by the scalar test itself, which alone decides the hit, on the block's own copy of the
//! triangle with its object and material, so a leaf's test reads no other memory
//! (docs/cpu-speed.md).

use crate::layout::code;
use crate::real::{Real, Vector};
use crate::shape_kind::ShapeKind;

/// Primitives a leaf holds at most (src/flat/bvh.rs makes every leaf of at most this many).
pub const LANES: usize = 4;

/// One leaf: 192 bytes for f32, aligned to a cache line so that it spans three, not four (a
/// large allocation starts 16 bytes into a page).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub struct LeafBlock<R: Real> {
    /// `corners[vertex][axis][lane]`. A lane that holds another kind is NaN, which passes every
    /// reject step (a NaN compares false), so it always reaches its own test; an empty lane is
    /// never read.
    pub corners: [[[R; LANES]; 3]; 3],
    /// The leaf's references (kind << BVH_KIND_SHIFT | index), as the binary leaf lists them.
    pub refs: [u32; LANES],
    /// A triangle lane's object and material, so that its test reads nothing but the block.
    pub objects: [u32; LANES],
    pub materials: [u32; LANES],
}

impl<R: Real> LeafBlock<R> {
    /// The leaf of binary references `refs` (at most LANES); `corners(i)` is triangle i's.
    pub fn new(refs: &[u32], triangle: impl Fn(usize) -> ([R::V; 3], u32, u32)) -> Self {
        assert!(refs.len() <= LANES, "a leaf of {} references: at most {LANES}", refs.len());
        let nan = R::from_f64(f64::NAN);
        let mut block =
            LeafBlock { corners: [[[nan; LANES]; 3]; 3], refs: [0; LANES], objects: [0; LANES], materials: [0; LANES] };
        for (lane, &r) in refs.iter().enumerate() {
            block.refs[lane] = r;
            if r >> code::BVH_KIND_SHIFT == ShapeKind::Triangle.code() {
                let (v, object, material) = triangle((r & code::BVH_INDEX_MASK) as usize);
                (block.objects[lane], block.materials[lane]) = (object, material);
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
