//! The CPU backend's packets: the paths of up to eight pixels of a tile traced in lockstep, one
//! query each a turn, their hits found together through the wide tree (src/flat/wide_packet.rs)
//! and each path then going on exactly as path_step goes on (trace::path_takes_hit). The lanes
//! run as glsl/render.comp's lanes do: a lane whose path ends starts its pixel's next sample, or
//! the tile's next pixel, in the same turn, so the lanes stay busy until the tile's last pixels.
//! No twin in glsl/: the kernel's lanes are the device's (docs/cpu-speed.md).

use super::packet_planes;
use super::pixel::finish_pixel;
use super::scene_hit::{find_hit, hit_block, hit_unbounded, no_hit, traverse_wide, Hit, Query};
use super::trace::{self, Camera, PathState, Primary};
use crate::flat::wide_packet::{lanes_of, PACKET};
use crate::flat::SceneData;
use crate::frame::Pixel;
use crate::real::{Real, Vector};
use crate::scene::TriangleTest;

/// Below this many lanes a packet's queries go through the tree one at a time (Embree's habit:
/// a packet of a few rays costs more than its rays; docs/cpu-speed.md has the measurement).
const MIN_LANES: u32 = 3;

/// The hits of the queries of `lanes` (bit l: `queries[l]`) into `hits`: for a closest-hit query
/// find_hit's very hit; for an any-hit query a hit exactly when find_hit finds one (which hit is
/// the traversal's order, and path_takes_hit reads only whether there is one).
pub fn find_hits<R: Real>(scene: &SceneData<R>, queries: &[Query<R>; PACKET], lanes: u32, hits: &mut [Hit<R>; PACKET]) {
    let wide = match &scene.wide {
        Some(wide) if scene.use_bvh && wide.packets && lanes.count_ones() >= MIN_LANES => wide,
        _ => {
            for l in lanes_of(lanes) {
                let q = &queries[l];
                hits[l] = find_hit(scene, &q.ray, q.t_min, q.t_max, q.any);
            }
            return;
        }
    };
    for l in lanes_of(lanes) {
        hits[l] = no_hit(queries[l].t_max);
    }
    let todo = if packet_planes::applies(scene) {
        lanes & !packet_planes::hit_planes(scene, queries, lanes, hits)
    } else {
        lanes_of(lanes).fold(0u32, |todo, l| {
            let q = &queries[l];
            let answered = hit_unbounded(scene, &q.ray, q.t_min, q.any, &mut hits[l]);
            todo | u32::from(!answered) << l
        })
    };
    if todo.count_ones() < MIN_LANES {
        for l in lanes_of(todo) {
            let q = &queries[l];
            traverse_wide(scene, &q.ray, q.t_min, q.any, &mut hits[l]);
        }
        return;
    }
    let filter = wide.simd && scene.triangle == TriangleTest::Algebraic;
    let rays = std::array::from_fn(|l| (queries[l].ray.origin, queries[l].ray.dir));
    let t_min = std::array::from_fn(|l| queries[l].t_min);
    let mut t_max = std::array::from_fn(|l| hits[l].t);
    wide.traverse_packet(&rays, todo, &t_min, &mut t_max, |block, count, l| {
        let q = &queries[l];
        hit_block(scene, block, count, filter, &q.ray, q.t_min, q.any, &mut hits[l])
    });
}

/// One lane's pixel: where it is, its samples so far, and the path of its current sample.
#[derive(Clone, Copy)]
struct Lane<R: Real> {
    x: u32,
    y: u32,
    index: u32,
    s: u32,
    color: R::V,
    first: Primary<R>,
    primary: Primary<R>,
    path: PathState<R>,
    /// Whether the path has a query pending; false once it ended (or before it started).
    more: bool,
}

/// Renders `pixels` (a tile's, in the order lanes should take them) eight at a time, handing each
/// finished pixel to `put` with its place: each pixel as render_pixel renders it, to the bit.
pub fn render_tile<R: Real>(
    scene: &SceneData<R>,
    mut pixels: impl Iterator<Item = (u32, u32)>,
    mut put: impl FnMut(u32, u32, &Pixel),
) {
    let (w, h) = (scene.width, scene.height);
    let spp = scene.spp.max(1);
    let cam = Camera { eye: scene.eye, forward: scene.forward, right: scene.right, up: scene.up };
    let start_sample = |lane: &mut Lane<R>, q: &mut Query<R>| {
        let (ox, oy) = trace::pixel_sample::<R>(lane.index, scene.frame, lane.s, spp, scene.spp_columns);
        let ray = trace::camera_ray(&cam, [lane.x, lane.y], [w, h], ox, oy);
        lane.primary = Primary::none();
        lane.path = trace::path_start(ray);
        // Primary rays reject t <= eps (the assignment's rule).
        *q = Query { ray, t_min: scene.eps, t_max: R::INF, any: false };
        lane.more = scene.max_depth > 0;
    };
    // In place: a Lane is a few hundred bytes, and building a new one to move into its slot for
    // each pixel was a copy too many (docs/cpu-speed.md).
    let start_pixel = |lane: &mut Lane<R>, (x, y): (u32, u32), q: &mut Query<R>| {
        (lane.x, lane.y, lane.index, lane.s) = (x, y, y * w + x, 0);
        lane.color = R::V::splat(R::ZERO);
        lane.first = Primary::none();
        start_sample(lane, q);
    };
    let placeholder = Query {
        ray: super::shapes::Ray { origin: R::V::splat(R::ZERO), dir: R::V::splat(R::ZERO) },
        t_min: R::ZERO,
        t_max: R::ZERO,
        any: false,
    };
    let mut queries = [placeholder; PACKET];
    let mut hits = [no_hit(R::ZERO); PACKET];
    let mut lanes: [Option<Lane<R>>; PACKET] = [None; PACKET];
    for (l, slot) in lanes.iter_mut().enumerate() {
        *slot = pixels.next().map(|p| {
            let zero = R::V::splat(R::ZERO);
            let mut lane = Lane {
                x: 0,
                y: 0,
                index: 0,
                s: 0,
                color: zero,
                first: Primary::none(),
                primary: Primary::none(),
                path: trace::path_start(placeholder.ray),
                more: false,
            };
            start_pixel(&mut lane, p, &mut queries[l]);
            lane
        });
    }
    loop {
        // Lanes whose path ended finish its sample and start the next one, or the next pixel.
        let mut active = 0u32;
        for (l, slot) in lanes.iter_mut().enumerate() {
            while let Some(lane) = slot {
                if lane.more {
                    active |= 1 << l;
                    break;
                }
                lane.color += lane.path.color;
                if lane.s == 0 {
                    lane.first = lane.primary;
                }
                lane.s += 1;
                if lane.s < spp {
                    start_sample(lane, &mut queries[l]);
                    continue;
                }
                put(lane.x, lane.y, &finish_pixel(lane.color, spp, &lane.first));
                match pixels.next() {
                    Some(p) => start_pixel(lane, p, &mut queries[l]),
                    None => *slot = None,
                }
            }
        }
        if active == 0 {
            return;
        }
        find_hits(scene, &queries, active, &mut hits);
        for l in lanes_of(active) {
            let lane = lanes[l].as_mut().expect("an active lane has a pixel");
            let key = lane.index.wrapping_add(lane.s.wrapping_mul(w.wrapping_mul(h)));
            match trace::path_takes_hit(scene, &mut lane.path, &queries[l], &hits[l], key, &mut lane.primary) {
                Some(next) => queries[l] = next,
                None => lane.more = false,
            }
        }
    }
}

/// Whether the CPU backend renders `scene` in packets (`CpuPath::Packet` on a wide tree).
pub fn uses_packets<R: Real>(scene: &SceneData<R>) -> bool {
    scene.use_bvh && scene.wide.as_ref().is_some_and(|w| w.packets)
}
