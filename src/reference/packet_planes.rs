//! The packet's planes (src/reference/packet.rs): each plane against all eight lanes' rays in
//! 256-bit steps (AVX2, f32), where the CPU has AVX2, instead of hit_unbounded lane by lane.
//! Each lane's steps are intersect_plane's (src/reference/shapes/plane.rs), the same IEEE
//! operations in the same order (a dot product ((x·x') + (y·y')) + (z·z'), as the Vector trait
//! forms it), and each hit goes through consider_hit as there, so every lane keeps the hit
//! hit_unbounded keeps. No twin in glsl/: the kernel's lanes are the device's.

use super::scene_hit::{consider_hit, Hit, Query, ShapeKind, NO_OBJECT};
use super::types::SurfaceHit;
use crate::flat::packet_reach;
use crate::flat::wide_packet::{lanes_of, PACKET};
use crate::flat::SceneData;
use crate::real::{Real, Vector};

/// Whether find_hits can take `scene`'s unbounded primitives eight lanes at once: R is f32, the
/// CPU has AVX2 and every unbounded kind is a plane.
pub fn applies<R: Real>(scene: &SceneData<R>) -> bool {
    let only_planes = ShapeKind::ALL.into_iter().filter(|k| !k.bounded()).all(|k| k == ShapeKind::Plane);
    only_planes && scene.wide.as_ref().is_some_and(|w| w.lanes8) && R::as_f32s(&[R::ZERO]).is_some()
}

/// hit_unbounded for each lane of `lanes` (`hits[l]` starts as no_hit(t_max)); returns the lanes
/// whose any-hit query is answered. Callers check `applies` first.
pub fn hit_planes<R: Real>(
    scene: &SceneData<R>,
    queries: &[Query<R>; PACKET],
    lanes: u32,
    hits: &mut [Hit<R>; PACKET],
) -> u32 {
    let rows = packet_reach::lane_rows(|l| {
        let q = &queries[l];
        ([0, 1, 2].map(|a| q.ray.origin.get(a)), [0, 1, 2].map(|a| q.ray.dir.get(a)), q.t_min)
    });
    let rows = R::as_f32s(rows.as_flattened()).expect("hit_planes takes f32");
    let mut answered = 0u32;
    for (i, plane) in scene.prims.planes.iter().enumerate() {
        let (n, dist) = (plane.geom.normal, plane.geom.dist);
        let n32 = [0, 1, 2].map(|a| n.get(a).to_f64() as f32);
        let (met, t, point) = meet(rows, n32, dist.to_f64() as f32);
        let r = |x: f32| R::from_f64(x as f64);
        for l in lanes_of(met & lanes & !answered) {
            let h =
                SurfaceHit { t: r(t[l]), normal: n, point: R::V::new(r(point[0][l]), r(point[1][l]), r(point[2][l])) };
            consider_hit(&mut hits[l], h, plane.object, i as u32, plane.material, ShapeKind::Plane);
            if queries[l].any && hits[l].object != NO_OBJECT {
                answered |= 1 << l;
            }
        }
    }
    answered
}

/// The lanes whose ray (`rows`: origins, directions and t_min, PACKET lanes a row) meets the
/// plane (n, dist) past its t_min, and each lane's t and point: intersect_plane's.
fn meet(rows: &[f32], n: [f32; 3], dist: f32) -> (u32, [f32; PACKET], [[f32; PACKET]; 3]) {
    assert!(rows.len() == 7 * PACKET);
    debug_assert!(packet_reach::available());
    #[cfg(target_arch = "x86_64")]
    {
        // SAFETY: `applies` found AVX2; the length is checked above.
        unsafe { meet_avx2(rows, n, dist) }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (n, dist);
        unreachable!("the eight-lane plane test is x86-64's")
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn meet_avx2(rows: &[f32], n: [f32; 3], dist: f32) -> (u32, [f32; PACKET], [[f32; PACKET]; 3]) {
    use std::arch::x86_64::*;
    // SAFETY (the loads and stores): `rows` holds 7 rows of PACKET lanes (checked by `meet`);
    // every access is unaligned and within its array.
    let row = |r: usize| unsafe { _mm256_loadu_ps(rows.as_ptr().add(r * PACKET)) };
    let (o, d, t_min) = ([row(0), row(1), row(2)], [row(3), row(4), row(5)], row(6));
    let nv = n.map(|x| _mm256_set1_ps(x));
    let dot = |a: [__m256; 3], b: [__m256; 3]| {
        _mm256_add_ps(_mm256_add_ps(_mm256_mul_ps(a[0], b[0]), _mm256_mul_ps(a[1], b[1])), _mm256_mul_ps(a[2], b[2]))
    };
    let denom = dot(nv, d);
    let anchor = n.map(|x| _mm256_set1_ps(x * dist));
    let t = _mm256_div_ps(dot(nv, [0, 1, 2].map(|a| _mm256_sub_ps(anchor[a], o[a]))), denom);
    // denom == 0 rejects (ordered: a NaN denominator is not 0 and goes on, as there); then
    // !(t > t_min), which a NaN t also rejects.
    let met = _mm256_andnot_ps(
        _mm256_cmp_ps::<_CMP_EQ_OQ>(denom, _mm256_setzero_ps()),
        _mm256_cmp_ps::<_CMP_GT_OQ>(t, t_min),
    );
    let p = [0, 1, 2].map(|a| _mm256_add_ps(o[a], _mm256_mul_ps(d[a], t)));
    let off = dot([0, 1, 2].map(|a| _mm256_sub_ps(p[a], anchor[a])), nv);
    let mut ts = [0f32; PACKET];
    let mut point = [[0f32; PACKET]; 3];
    unsafe {
        _mm256_storeu_ps(ts.as_mut_ptr(), t);
        for a in 0..3 {
            _mm256_storeu_ps(point[a].as_mut_ptr(), _mm256_sub_ps(p[a], _mm256_mul_ps(nv[a], off)));
        }
    }
    (_mm256_movemask_ps(met) as u32, ts, point)
}
