//! The packet's node test across its rays (src/flat/wide_packet.rs): one child's box against all
//! eight lanes in one 256-bit step (AVX2, f32), instead of each lane's four-child test in turn.
//! Each lane's steps are its single ray's (`SlabRay::reach`: the near and far corners picked by
//! the direction's sign, (corner − o)·inv, folded by maxps/minps in axis order, reached where
//! near <= far·widening), so every lane gets the same children and entry t as lane by lane.
//! Chosen at run time where the CPU has AVX2; elsewhere the packet tests lane by lane.

use crate::flat::wide_bvh::{WideNode, WIDTH};
use crate::real::Real;

/// Rays a packet holds at most (src/flat/wide_packet.rs): the lanes of one 256-bit step.
pub const PACKET: usize = 8;

/// The packet's rays as the eight-lane tests load them, `[row][lane]`: per axis the lanes'
/// origins, then per axis their directions (the node test: their reciprocals), then their t_min.
pub type LaneRows<R> = [[R; PACKET]; 7];

/// The rows of lanes whose rays `lane(l)` gives as (origin, direction, t_min).
#[inline(always)]
pub fn lane_rows<R: Real>(lane: impl Fn(usize) -> ([R; 3], [R; 3], R)) -> LaneRows<R> {
    let lanes: [_; PACKET] = std::array::from_fn(lane);
    std::array::from_fn(|r| {
        std::array::from_fn(|l| match r {
            0..3 => lanes[l].0[r],
            3..6 => lanes[l].1[r - 3],
            _ => lanes[l].2,
        })
    })
}

/// Whether this CPU runs `reach` (x86-64 with AVX2).
pub fn available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// For each child of `node`: the lanes of `live` whose ray (`rows`, flattened `LaneRows<f32>`)
/// reaches its box within [t_min, t_max] (bit l for lane l), and the least t at which one of
/// them enters it (the kernel's INF when none does). Callers check `available()` first.
#[inline(always)]
pub fn reach(node: &WideNode, rows: &[f32], t_max: &[f32], widening: f32, live: u32) -> ([u32; WIDTH], [f32; WIDTH]) {
    assert!(rows.len() == 7 * PACKET && t_max.len() == PACKET);
    #[cfg(target_arch = "x86_64")]
    {
        debug_assert!(available());
        // SAFETY: callers take this test only where `available()` found AVX2; the slices' lengths
        // are checked above.
        unsafe { reach_avx2(node, rows, t_max, widening, live) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (node, widening, live);
        unreachable!("the eight-lane node test is x86-64's")
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn reach_avx2(
    node: &WideNode,
    rows: &[f32],
    t_max: &[f32],
    widening: f32,
    live: u32,
) -> ([u32; WIDTH], [f32; WIDTH]) {
    use std::arch::x86_64::*;
    // SAFETY (the loads): `rows` holds 7 rows of PACKET lanes and `t_max` one (checked by
    // `reach`); every load is unaligned.
    let row = |r: usize| unsafe { _mm256_loadu_ps(rows.as_ptr().add(r * PACKET)) };
    let origin = [row(0), row(1), row(2)];
    let inv = [row(3), row(4), row(5)];
    let t_min = row(6);
    let t_max = unsafe { _mm256_loadu_ps(t_max.as_ptr()) };
    // The single ray's near_corner: the upper corner where inv < 0 (a NaN picks the lower one,
    // as `inv < 0` is false there too).
    let zero = _mm256_setzero_ps();
    let negative = inv.map(|i| _mm256_cmp_ps::<_CMP_LT_OQ>(i, zero));
    let lane_bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
    let live_lanes =
        _mm256_castsi256_ps(_mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(live as i32), lane_bits), lane_bits));
    let widening = _mm256_set1_ps(widening);
    let mut reaching = [0u32; WIDTH];
    let inf = <f32 as Real>::INF;
    let mut nearest = [inf; WIDTH];
    for c in 0..WIDTH {
        let (mut near, mut far) = (t_min, t_max);
        for a in 0..3 {
            let lo = _mm256_set1_ps(node.bounds[0][a][c]);
            let hi = _mm256_set1_ps(node.bounds[1][a][c]);
            let t_lo = _mm256_mul_ps(_mm256_sub_ps(lo, origin[a]), inv[a]);
            let t_hi = _mm256_mul_ps(_mm256_sub_ps(hi, origin[a]), inv[a]);
            let t0 = _mm256_blendv_ps(t_lo, t_hi, negative[a]);
            let t1 = _mm256_blendv_ps(t_hi, t_lo, negative[a]);
            // maxps(a, b) and minps(a, b) are a > b ? a : b and a < b ? a : b: the single ray's
            // selects, NaN included.
            near = _mm256_max_ps(t0, near);
            far = _mm256_min_ps(t1, far);
        }
        let reached = _mm256_and_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(near, _mm256_mul_ps(far, widening)), live_lanes);
        let lanes = _mm256_movemask_ps(reached) as u32;
        reaching[c] = lanes;
        if lanes != 0 {
            // The least entry t of the reaching lanes: near is never NaN (it starts at t_min and a
            // NaN step leaves it), so the order of the mins does not matter but for the sign of a
            // zero, which no comparison of it sees.
            let v = _mm256_blendv_ps(_mm256_set1_ps(inf), near, reached);
            let m = _mm_min_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps::<1>(v));
            let m = _mm_min_ps(m, _mm_movehl_ps(m, m));
            let m = _mm_min_ss(m, _mm_shuffle_ps::<0b01>(m, m));
            nearest[c] = _mm_cvtss_f32(m);
        }
    }
    (reaching, nearest)
}
