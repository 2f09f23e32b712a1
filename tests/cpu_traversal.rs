//! The CPU backend's own traversal (the four-wide tree, src/flat/wide_bvh.rs, with its leaf
//! blocks' four-lane triangle tests or without them) against the reference's binary one
//! (`traverse_bvh`, the kernel's twin): the same hits for random rays and the same frames, bit
//! for bit, on every shipped and COS 426 scene in f32 and f64, with soft shadows, several samples
//! a pixel and animation frames. `CpuPath::Plain` is what a machine without SSE gets and
//! `CpuPath::PacketSse` what one without AVX2 gets, so the comparison covers those machines on
//! this one.

mod common;

use std::path::PathBuf;
use vkray::choices::CpuPath;
use vkray::flat::wide_bvh::{EMPTY, WIDTH};
use vkray::flat::wide_packet::PACKET;
use vkray::flat::SceneData;
use vkray::frame::Frame;
use vkray::real::Real;
use vkray::reference::packet::find_hits;
use vkray::reference::scene_hit::{find_hit, no_hit, Query, NO_OBJECT};
use vkray::reference::shapes::Ray;
use vkray::render::backend::scene_data;
use vkray::scene::{Scene, ShadowPattern, SoftShadows};

fn scenes() -> Vec<PathBuf> {
    let mut all = common::scenes_under(&common::project().join("scenes"));
    all.extend(common::cos426_dir().map(|d| common::scenes_under(&d)).unwrap_or_default());
    all
}

/// The frame with the binary tree (the reference's), then with each CPU path; whether the wide
/// tree was in use.
fn every_path<R: Real>(scene: &Scene, frame: u32) -> (Frame, Vec<(CpuPath, Frame)>, bool) {
    let binary = scene_data::<R>(scene, frame);
    let mut used = false;
    let paths = CpuPath::ALL
        .iter()
        .copied()
        .map(|path| {
            let data = binary.clone().with_cpu_tree(path);
            used |= data.wide.is_some();
            (path, vkray::reference::render(&data))
        })
        .collect();
    (vkray::reference::render(&binary), paths, used)
}

fn assert_same(name: &str, a: &Frame, b: &Frame) {
    let bits = |f: &Frame| {
        (
            f.color.iter().flat_map(|c| c.map(f32::to_bits)).collect::<Vec<_>>(),
            f.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>(),
            f.normal.iter().flat_map(|n| n.map(f32::to_bits)).collect::<Vec<_>>(),
        )
    };
    assert_eq!(a.object, b.object, "{name}: primary objects");
    let (ca, da, na) = bits(a);
    let (cb, db, nb) = bits(b);
    let differ = ca.iter().zip(&cb).filter(|(x, y)| x != y).count();
    assert_eq!(differ, 0, "{name}: {differ} colour channels differ");
    assert!(da == db && na == nb, "{name}: depth or normal differ");
}

/// Every scene, both precisions, as the scene says and with soft shadows and 4 samples a pixel
/// (a 2 × 2 pattern keeps it cheap); animated scenes also at a later frame.
#[test]
fn the_wide_tree_renders_every_scene_as_the_binary_tree_does() {
    let mut wide_used = 0;
    for path in scenes() {
        let name = path.display().to_string();
        let scene = common::scene_at(&path, 40, 30);
        let mut soft = scene.clone();
        soft.settings.soft_shadows = Some(SoftShadows { samples: 2, radius: 0.5, pattern: ShadowPattern::Jittered });
        soft.settings.spp = 4;
        let later = scene.settings.animation.as_ref().map(|_| 7);
        for (variant, s, frame) in [("as given", &scene, 0), ("soft, 4 spp", &soft, later.unwrap_or(0))] {
            let (a, paths, used) = every_path::<f32>(s, frame);
            for (path, b) in &paths {
                assert_same(&format!("{name} f32 {variant} {path:?}"), &a, b);
            }
            let (a, paths, _) = every_path::<f64>(s, frame);
            for (path, b) in &paths {
                assert_same(&format!("{name} f64 {variant} {path:?}"), &a, b);
            }
            wide_used += usize::from(used);
        }
    }
    assert!(wide_used >= 8, "the wide tree was in use for {wide_used} renders: the comparison must exercise it");
}

/// Random rays into the bunny, closest and any hit, on both wide paths: the same primitive, t
/// and point.
#[test]
fn the_wide_tree_finds_the_binary_trees_hit_for_random_rays() {
    let scene = common::scene_at(&common::project().join("scenes/bunny.json"), 8, 8);
    let binary = scene_data::<f32>(&scene, 0);
    let simd = binary.clone().with_cpu_tree(CpuPath::Simd);
    let plain = binary.clone().with_cpu_tree(CpuPath::Plain);
    assert!(simd.wide.as_ref().is_some_and(|w| w.simd) && plain.wide.as_ref().is_some_and(|w| !w.simd));
    let mut hits = 0;
    for r in common::random_rays(&binary, 20_000, 11) {
        let ray = Ray::<f32> { origin: r.origin.into(), dir: glam::Vec3A::from(r.dir).normalize() };
        for (wide, any) in [(&simd, false), (&simd, true), (&plain, false), (&plain, true)] {
            let a = find_hit(&binary, &ray, binary.eps, f32::INFINITY, any);
            let b = find_hit(wide, &ray, wide.eps, f32::INFINITY, any);
            if any {
                assert_eq!(a.object == NO_OBJECT, b.object == NO_OBJECT, "{ray:?}: any hit");
            } else {
                assert_eq!(
                    (a.t.to_bits(), a.object, a.primitive, a.point, a.normal),
                    (b.t.to_bits(), b.object, b.primitive, b.point, b.normal),
                    "{ray:?}"
                );
                hits += usize::from(a.object != NO_OBJECT);
            }
        }
    }
    assert!(hits > 4_000, "{hits} of 2 × 20,000 rays hit: the rays must meet the mesh");
}

/// Rays at the bunny's floor (y = 0) where its test has edges: along it (a zero denominator),
/// from on it and just off it (t at t_min), from below, and nearly parallel.
fn floor_rays(eps: f32) -> Vec<Ray<f32>> {
    let mut rays = vec![];
    for (i, y) in [0.0f32, -0.0, eps, -eps, 2.0 * eps, 1e-30, 3.0, -3.0].into_iter().enumerate() {
        for (j, dy) in [0.0f32, -0.0, -1e-7, 1e-7, -0.3, 0.3, -1.0, f32::MIN_POSITIVE].into_iter().enumerate() {
            let origin = glam::Vec3A::new(i as f32 - 4.0, y, j as f32 * 0.7 - 2.0);
            rays.push(Ray { origin, dir: glam::Vec3A::new(0.6, dy, -0.8).normalize() });
        }
    }
    rays
}

/// Random rays into the bunny and rays at its floor in packets (`reference::packet::find_hits`,
/// every lane count from 1 to 8, closest and any hit mixed within a packet, some lanes' t_max
/// cut short), with the node and plane tests eight lanes at once (where this CPU has AVX2) and
/// lane by lane: each lane gets the binary tree's closest hit to the bit, and for an any-hit
/// query a hit exactly when the binary tree finds one.
#[test]
fn packets_find_each_rays_hit() {
    let scene = common::scene_at(&common::project().join("scenes/bunny.json"), 8, 8);
    let level = scene_data::<f32>(&scene, 0);
    // The floor's normal is an axis, which hides the order of a dot product's terms (two are 0):
    // the same scene with it tilted and a second, steeper plane too.
    let mut tilted = level.clone();
    let floor = tilted.prims.planes[0];
    tilted.prims.planes[0].geom.normal = glam::Vec3A::new(0.13, 0.97, -0.21).normalize();
    tilted.prims.planes[0].geom.dist = 0.37;
    tilted.prims.planes.push(floor);
    tilted.prims.planes[1].geom.normal = glam::Vec3A::new(-0.71, 0.45, 0.3).normalize();
    tilted.prims.planes[1].geom.dist = -1.3;
    for binary in [&level, &tilted] {
        for path in [CpuPath::Packet, CpuPath::PacketSse] {
            let packets = binary.clone().with_cpu_tree(path);
            let eight = path == CpuPath::Packet && vkray::flat::packet_reach::available();
            assert!(packets.wide.as_ref().is_some_and(|w| w.packets && w.simd && w.lanes8 == eight));
            packets_match_single_rays(binary, &packets);
        }
    }
}

fn packets_match_single_rays(binary: &SceneData<f32>, packets: &SceneData<f32>) {
    let mut rays: Vec<Ray<f32>> = common::random_rays(binary, 16_000, 5)
        .into_iter()
        .map(|r| Ray { origin: r.origin.into(), dir: glam::Vec3A::from(r.dir).normalize() })
        .collect();
    rays.extend(floor_rays(binary.eps));
    let (mut hits, mut any_hits, mut checked) = (0, 0, 0);
    for (k, chunk) in rays.chunks(PACKET).enumerate() {
        let lanes =
            if k % 3 == 0 { (1u32 << chunk.len()) - 1 } else { ((k as u32).wrapping_mul(0x9e37_79b9) >> 7) & 0xff };
        let queries: [Query<f32>; PACKET] = std::array::from_fn(|l| {
            let ray = chunk.get(l).copied().unwrap_or(chunk[0]);
            // Every third lane any-hit; every fifth a t_max short of the mesh's far side.
            let t_max = if (k + l) % 5 == 0 { 3.0 } else { f32::INFINITY };
            Query { ray, t_min: binary.eps, t_max, any: (k + l) % 3 == 0 }
        });
        let lanes = lanes & ((1u32 << chunk.len()) - 1);
        let mut got = [no_hit(0.0f32); PACKET];
        find_hits(packets, &queries, lanes, &mut got);
        for l in (0..PACKET).filter(|l| lanes >> l & 1 != 0) {
            let q = &queries[l];
            let want = find_hit(binary, &q.ray, q.t_min, q.t_max, q.any);
            let g = &got[l];
            if q.any {
                assert_eq!(g.object == NO_OBJECT, want.object == NO_OBJECT, "lane {l} of {lanes:#b}: any hit {q:?}");
                any_hits += usize::from(want.object != NO_OBJECT);
            } else {
                assert_eq!(
                    (g.t.to_bits(), g.object, g.primitive, g.point, g.normal),
                    (want.t.to_bits(), want.object, want.primitive, want.point, want.normal),
                    "lane {l} of {lanes:#b}: {q:?}"
                );
                hits += usize::from(want.object != NO_OBJECT);
            }
            checked += 1;
        }
    }
    assert!(checked > 10_000, "{checked} lanes checked");
    assert!(hits > 1_500 && any_hits > 700, "{hits} closest and {any_hits} any hits: the rays must meet the mesh");
}

/// Axis-aligned rays along faces of the boxes (a zero direction component with the origin on a
/// box's face: the slab test's 0·∞ case) still find what the binary tree finds.
#[test]
fn axis_aligned_rays_on_box_faces_find_the_same_hit() {
    let scene = common::scene_at(&common::project().join("scenes/bunny.json"), 8, 8);
    let binary = scene_data::<f32>(&scene, 0);
    let wide = binary.clone().with_cpu_tree(CpuPath::Simd);
    let mut hits = 0;
    let mut rays = vec![];
    for n in binary.bvh.nodes.iter().step_by(37) {
        for axis in 0..3 {
            for sign in [1.0f32, -1.0] {
                // From outside the root along `axis`, through the node's lower corner's other
                // two coordinates: on two faces of the node's box at once.
                let mut origin = glam::Vec3A::from(n.min_corner);
                origin[axis] = if sign > 0.0 { -100.0 } else { 100.0 };
                let mut dir = glam::Vec3A::ZERO;
                dir[axis] = sign;
                let ray = Ray::<f32> { origin, dir };
                let a = find_hit(&binary, &ray, binary.eps, f32::INFINITY, false);
                let b = find_hit(&wide, &ray, wide.eps, f32::INFINITY, false);
                assert_eq!((a.t.to_bits(), a.object, a.primitive), (b.t.to_bits(), b.object, b.primitive), "{ray:?}");
                hits += usize::from(a.object != NO_OBJECT);
                rays.push((ray, a));
            }
        }
    }
    assert!(hits > 0, "some face rays must hit");
    // The same rays eight a packet, both ways.
    for packets in [CpuPath::Packet, CpuPath::PacketSse].map(|p| binary.clone().with_cpu_tree(p)) {
        for chunk in rays.chunks(PACKET) {
            let queries: [Query<f32>; PACKET] = std::array::from_fn(|l| {
                let ray = chunk.get(l).map_or(chunk[0].0, |c| c.0);
                Query { ray, t_min: binary.eps, t_max: f32::INFINITY, any: false }
            });
            let mut got = [no_hit(0.0f32); PACKET];
            find_hits(&packets, &queries, (1u32 << chunk.len()) - 1, &mut got);
            for (g, (ray, a)) in got.iter().zip(chunk) {
                assert_eq!(
                    (a.t.to_bits(), a.object, a.primitive),
                    (g.t.to_bits(), g.object, g.primitive),
                    "packet: {ray:?}"
                );
            }
        }
    }
}

/// The collapse keeps every binary leaf once, with its box and its references in order, and
/// fills nodes: no node but a leaf-only root holds fewer than two children, and the tree is
/// shallower. Each leaf block holds its triangles' corners as `Prims::triangles` has them.
#[test]
fn the_collapse_keeps_every_leaf_once() {
    let scene = common::scene_at(&common::project().join("scenes/bunny.json"), 8, 8);
    let data: SceneData<f32> = scene_data(&scene, 0);
    let wide = data.clone().with_wide_tree().wide.expect("the bunny has a tree");
    let mut leaves: Vec<(Vec<u32>, [f32; 3], [f32; 3])> = vec![];
    let mut children = 0;
    for node in &wide.nodes {
        let used = (0..WIDTH).filter(|&c| node.count[c] != EMPTY).count();
        assert!(used >= 2, "{node:?}");
        children += used;
        for c in (0..WIDTH).filter(|&c| node.count[c] != EMPTY && node.count[c] > 0) {
            let (lo, hi) = ([0, 1, 2].map(|a| node.bounds[0][a][c]), [0, 1, 2].map(|a| node.bounds[1][a][c]));
            let block = &wide.blocks[node.first[c] as usize];
            let refs = &block.refs[..node.count[c] as usize];
            for (lane, &r) in refs.iter().enumerate() {
                let prim = &data.prims.triangles[(r & vkray::layout::code::BVH_INDEX_MASK) as usize];
                let t = &prim.geom;
                for (vertex, p) in [t.v0, t.v1, t.v2].iter().enumerate() {
                    let got = [0, 1, 2].map(|a| block.corners[vertex][a][lane]);
                    assert_eq!(got.map(f32::to_bits), p.to_array().map(f32::to_bits), "leaf block lane {lane}");
                }
                // The triangle's test reads its object and material from the block too.
                assert_eq!((block.objects[lane], block.materials[lane]), (prim.object, prim.material), "lane {lane}");
            }
            leaves.push((refs.to_vec(), lo, hi));
        }
    }
    let mut want: Vec<(Vec<u32>, [f32; 3], [f32; 3])> = data
        .bvh
        .nodes
        .iter()
        .filter(|n| n.count > 0)
        .map(|n| (data.bvh.refs[n.first as usize..(n.first + n.count) as usize].to_vec(), n.min_corner, n.max_corner))
        .collect();
    leaves.sort_by(|a, b| a.0.cmp(&b.0));
    want.sort_by(|a, b| a.0.cmp(&b.0));
    assert_eq!(leaves, want, "the wide tree's leaves are the binary tree's");
    assert_eq!(children, wide.nodes.len() - 1 + want.len(), "every node but the root is one node's child");
    assert!(wide.depth < data.bvh.depth, "depth {} against the binary {}", wide.depth, data.bvh.depth);
    assert!(children as f64 / wide.nodes.len() as f64 > 3.0, "nodes are mostly full");
}
