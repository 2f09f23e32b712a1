//! Issue 22's acceleration structures (src/gpu/accel.rs) on a device with ray queries (lavapipe
//! from Mesa 25): built, compacted and synchronised under the validation layers (synchronisation
//! validation included: `submit` fails on any error), for scenes of every bounded kind, in both
//! triangle modes. Under CI=true a device without ray queries fails the test; elsewhere it skips.

mod common;

use std::sync::Arc;
use vkray::gpu::accel::{build, TriangleMode};
use vkray::gpu::{Context, ContextOptions, Renderer};
use vkray::layout::code;
use vkray::render::backend::scene_data;
use vkray::shape_kind::ShapeKind;

fn ray_query_context() -> Option<Arc<Context>> {
    let plain = common::gpu()?;
    if !plain.info.ray_query.supported() {
        assert!(!common::in_ci(), "CI's lavapipe must have ray queries: {}", plain.info.ray_query.describe());
        eprintln!("SKIPPED: {} has no ray queries ({})", plain.info.name, plain.info.ray_query.describe());
        return None;
    }
    let opts = ContextOptions {
        validation: true,
        device: std::env::var("VKRAY_TEST_DEVICE").ok(),
        ray_query: true,
        env: vkray::settings::EnvSettings::from_env(),
        ..Default::default()
    };
    Some(Context::new(&opts).expect("a context with ray queries on a device that has them"))
}

#[test]
fn structures_build_compact_and_name_every_box_primitive() {
    let Some(ctx) = ray_query_context() else { return };
    for path in ["scenes/default.json", "scenes/bunny.json", "scenes/primitives.json", "scenes/bounce.json"] {
        let scene = vkray::scene::load_scene(std::path::Path::new(path)).unwrap();
        let data = scene_data::<f32>(&scene, 0);
        for mode in [TriangleMode::Hardware, TriangleMode::Exact] {
            let accel = build(&ctx, &data, mode).unwrap_or_else(|e| panic!("{path} {mode:?}: {e:#}"));
            let s = accel.stats;
            assert!(s.bytes > 0 && s.bytes <= s.built_bytes, "{path} {mode:?}: {s:?}");
            // The box structure names each primitive vkray resolves itself, once, in kind order.
            let boxed: Vec<ShapeKind> = ShapeKind::BOUNDED
                .into_iter()
                .filter(|k| mode == TriangleMode::Exact || *k != ShapeKind::Triangle)
                .collect();
            let want: Vec<u32> = boxed
                .iter()
                .flat_map(|k| (0..data.count(*k) as u32).map(move |i| k.code() << code::BVH_KIND_SHIFT | i))
                .collect();
            assert_eq!(accel.box_refs, want, "{path} {mode:?}");
            assert_eq!(accel.boxes.is_some(), !want.is_empty(), "{path} {mode:?}");
            let hw_triangles = mode == TriangleMode::Hardware && !data.prims.triangles.is_empty();
            assert_eq!(accel.triangles.is_some(), hw_triangles, "{path} {mode:?}");
            assert!(accel.top.address != 0);
        }
    }
    assert_eq!(ctx.validation_errors(), 0);
}

#[test]
fn a_context_without_ray_queries_cannot_build() {
    let Some(ctx) = common::gpu() else { return };
    let scene = vkray::scene::load_scene(std::path::Path::new("scenes/default.json")).unwrap();
    let err = build(&ctx, &scene_data::<f32>(&scene, 0), TriangleMode::Hardware).err().expect("an error");
    assert!(format!("{err:#}").contains("without ray queries"), "{err:#}");
}

/// Through the ray query, every ray finds what the kernel's own BVH traversal finds: in the exact
/// mode the same hit bit for bit (t, object, normal, point, spawn error: the same intersectors
/// and the same tie rule); with the device's triangle test the same object, and t within the
/// float rounding of a different triangle test (and some leeway on silhouettes, below).
#[test]
fn ray_queries_find_what_the_bvh_finds() {
    let Some(ctx) = ray_query_context() else { return };
    for path in ["scenes/default.json", "scenes/bunny.json", "scenes/primitives.json", "scenes/bounce.json"] {
        let scene = vkray::scene::load_scene(std::path::Path::new(path)).unwrap();
        let mut data = scene_data::<f32>(&scene, 0);
        data.frame = 3; // an animated sphere away from its rest
        let rays = common::random_rays(&data, 4096, 7);
        let want = vkray::gpu::probe::probe_rays(&ctx, &data, &rays).unwrap();
        assert!(
            want.iter().filter(|h| h.object != vkray::layout::NO_OBJECT).count() > rays.len() / 4,
            "{path}: most rays miss"
        );
        let exact = build(&ctx, &data, TriangleMode::Exact).unwrap();
        let got = vkray::gpu::probe::probe_rays_rq(&ctx, &data, &exact, &rays).unwrap();
        // The hit's fields (a kernel need not write the struct's padding).
        let fields = |h: &vkray::layout::GpuProbeHit| (h.point, h.t, h.normal, h.object, h.err);
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert_eq!(fields(g), fields(w), "{path} exact mode, ray {i}: {:?}", rays[i]);
        }
        let hardware = build(&ctx, &data, TriangleMode::Hardware).unwrap();
        let got = vkray::gpu::probe::probe_rays_rq(&ctx, &data, &hardware, &rays).unwrap();
        let mut differ = 0;
        for (g, w) in got.iter().zip(&want) {
            let close = (g.t - w.t).abs() <= 1e-4 * w.t.abs().max(1.0);
            if g.object != w.object || !(close || g.t == w.t) {
                differ += 1;
            }
        }
        eprintln!("{path}: {differ} of {} rays differ with the device's triangle test", rays.len());
        // A different triangle test may decide a ray that grazes an edge the other way: allow
        // 0.5 % of rays (the parity bar's share), no more.
        assert!(
            differ * 200 <= rays.len(),
            "{path}: {differ} of {} rays differ with the device's triangle test",
            rays.len()
        );
    }
    assert_eq!(ctx.validation_errors(), 0);
}

/// Every shipped scene and every COS 426 scene, at a small size, rendered by the kernel through
/// ray queries: in the exact mode every output equals the BVH kernel's bit for bit (the same
/// intersectors, the same tie rule), and with the device's triangle test the image is within the
/// parity bar of the CPU f64 reference (≤ 0.5 % of pixels off by more than 2/255, as
/// tests/parity.rs asks of the BVH kernel). Generic pipelines (the same images, one pipeline per
/// kernel for all scenes: the sweep is about traversal, not specialisation) except for two
/// scenes, which also run specialised.
#[test]
fn frames_through_ray_queries_match_the_bvh_and_the_reference() {
    let Some(ctx) = ray_query_context() else { return };
    let mut paths = common::scenes_under(std::path::Path::new("scenes"));
    if let Some(dir) = common::cos426_dir() {
        paths.extend(common::scenes_under(&dir));
    }
    assert!(paths.len() >= 10, "scenes found: {paths:?}");
    let mut checked = 0;
    for path in &paths {
        let Ok(mut scene) = vkray::scene::load_scene(path) else { continue };
        (scene.settings.width, scene.settings.height) = (96, 72);
        let frame = if scene.settings.animation.is_some() { 5 } else { 0 };
        let mut data = scene_data::<f32>(&scene, frame);
        let name = path.file_name().unwrap().to_string_lossy();
        data.specialise = path.starts_with("scenes") && (name == "bunny.json" || name == "default.json");
        data.accel = vkray::scene::Accel::Bvh;
        let bvh = Renderer::new(&ctx, &data).unwrap().render(frame).unwrap();
        data.accel = vkray::scene::Accel::HwExact;
        let exact = Renderer::new(&ctx, &data).unwrap().render(frame).unwrap();
        assert!(exact == bvh, "{}: the exact mode differs from the BVH", path.display());
        data.accel = vkray::scene::Accel::Hw;
        let hw = Renderer::new(&ctx, &data).unwrap().render(frame).unwrap();
        let cpu = vkray::reference::render(&scene_data::<f64>(&scene, frame));
        let stats = vkray::output::compare::compare_frames(&hw, &cpu);
        assert!(stats.share_over_2() <= 0.005, "{}: device triangle test against CPU f64: {stats}", path.display());
        checked += 1;
    }
    assert!(checked >= 10, "{checked} scenes rendered");
    assert_eq!(ctx.validation_errors(), 0);
}

/// Issue 37 item 2: `hw`'s triangles are opaque, so the device keeps the nearest itself (RT cores'
/// fast path) and the kernel meets it with the boxes' best after traversal. Its image stays
/// within the parity bar of `hw-exact`'s (≤ 0.5 % of pixels off by more than 2/255, the share
/// tests/parity.rs allows a different arithmetic: the device's triangle test rounds otherwise
/// than vkray's, so a ray grazing an edge or a silhouette may go the other way, and between two
/// triangles at exactly the same t the device keeps one; docs/ray-queries.md has the measured
/// share, far below the bar), while `hw-exact` stays the BVH's image bit for bit. The meshes
/// cover a good part of each image, so triangles lost by the traversal could not pass.
#[test]
fn opaque_triangles_match_the_exact_mode() {
    let Some(ctx) = ray_query_context() else { return };
    for (path, frame) in [("scenes/bunny.json", 0), ("scenes/turntable.json", 15), ("scenes/meshes.json", 0)] {
        let mut scene = vkray::scene::load_scene(std::path::Path::new(path)).unwrap();
        (scene.settings.width, scene.settings.height) = (160, 120);
        let mut data = scene_data::<f32>(&scene, frame);
        data.accel = vkray::scene::Accel::Bvh;
        let bvh = Renderer::new(&ctx, &data).unwrap().render(frame).unwrap();
        data.accel = vkray::scene::Accel::HwExact;
        let exact = Renderer::new(&ctx, &data).unwrap().render(frame).unwrap();
        assert!(exact == bvh, "{path}: the exact mode differs from the BVH");
        data.accel = vkray::scene::Accel::Hw;
        let hw = Renderer::new(&ctx, &data).unwrap().render(frame).unwrap();
        let stats = vkray::output::compare::compare_frames(&hw, &exact);
        eprintln!("{path}: opaque triangles against the exact mode: {stats}");
        assert!(stats.share_over_2() <= 0.005, "{path}: opaque triangles against the exact mode: {stats}");
        let mut no_mesh = scene.clone();
        no_mesh.objects.retain(|o| !matches!(o.shape, vkray::scene::Shape::Mesh { .. }));
        let floor = Renderer::new(&ctx, &scene_data::<f32>(&no_mesh, frame)).unwrap().render(frame).unwrap();
        let covered = vkray::output::compare::compare_frames(&exact, &floor).share_over_2();
        assert!(covered > 0.05, "{path}: the meshes change only {:.1} % of the image", covered * 100.0);
    }
    assert_eq!(ctx.validation_errors(), 0);
}

/// No ray from inside a closed mesh escapes through ray queries, in either triangle mode, with
/// rays aimed exactly at vertices, edge midpoints and centroids, near and far from the origin
/// (tests/hard_cases.rs family 7, through the device's traversal).
#[test]
fn closed_meshes_do_not_leak_through_ray_queries() {
    let Some(ctx) = ray_query_context() else { return };
    let mut state = 11u64;
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for offset in [glam::DVec3::ZERO, glam::DVec3::new(1e3, -1e3, 1e3), glam::DVec3::new(1e5, 1e5, -1e5)] {
        let (tris, json) = vkray::lab::hardcases::icosahedron(3.0, offset);
        let scene = vkray::lab::hardcases::scene_of(&json, r#""triangle": "watertight""#);
        let mut data = scene_data::<f32>(&scene, 0);
        data.eps = 0.0;
        let mut rays = vec![];
        for _ in 0..4 {
            let o = offset + glam::DVec3::new(next(), next(), next()) * 0.5;
            for t in &tris {
                for target in [t[0], t[1], t[2], (t[0] + t[1]) * 0.5, (t[1] + t[2]) * 0.5, (t[0] + t[1] + t[2]) / 3.0] {
                    let d = (target - o).normalize();
                    rays.push(vkray::layout::GpuProbeRay {
                        origin: o.as_vec3().to_array(),
                        _pad0: 0,
                        dir: d.as_vec3().to_array(),
                        _pad1: 0,
                    });
                }
            }
        }
        for mode in [TriangleMode::Exact, TriangleMode::Hardware] {
            let accel = build(&ctx, &data, mode).unwrap();
            let hits = vkray::gpu::probe::probe_rays_rq(&ctx, &data, &accel, &rays).unwrap();
            let escaped = hits.iter().filter(|h| h.object == vkray::layout::NO_OBJECT).count();
            assert_eq!(escaped, 0, "{mode:?} at {offset}: {escaped} of {} rays escaped", rays.len());
        }
    }
}

/// Splits every face into four at its edges' midpoints, each midpoint made once and shared by
/// both faces of its edge (the mesh stays closed where it was), the surface unchanged.
fn split_faces(mesh: &vkray::scene::TriangleMesh) -> vkray::scene::TriangleMesh {
    let mut vertices = mesh.vertices.clone();
    let mut midpoints = std::collections::HashMap::new();
    let mut midpoint = |a: u32, b: u32| {
        *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
            vertices.push((vertices[a as usize] + vertices[b as usize]) * 0.5);
            vertices.len() as u32 - 1
        })
    };
    let mut faces = Vec::with_capacity(mesh.faces.len() * 4);
    for &[a, b, c] in &mesh.faces {
        let (ab, bc, ca) = (midpoint(a, b), midpoint(b, c), midpoint(c, a));
        faces.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
    }
    vkray::scene::TriangleMesh { vertices, faces }
}

/// The issue's 10⁶-triangle bar: the bunny split three times (1,783,296 triangles, the size of
/// docs/ray-queries.md's largest row) through the device's triangle test within the parity bar
/// of CPU f64, and the exact mode still the BVH's image bit for bit.
#[test]
fn a_million_triangles_through_ray_queries_stay_within_the_parity_bar() {
    let Some(ctx) = ray_query_context() else { return };
    let mut scene = vkray::scene::load_scene(std::path::Path::new("scenes/bunny.json")).unwrap();
    (scene.settings.width, scene.settings.height) = (128, 96);
    let mesh = scene
        .objects
        .iter_mut()
        .find_map(|o| match &mut o.shape {
            vkray::scene::Shape::Mesh { mesh, .. } => Some(mesh),
            _ => None,
        })
        .expect("bunny.json has a mesh");
    for _ in 0..3 {
        *mesh = split_faces(mesh);
    }
    assert!(mesh.len() >= 1_000_000, "{} triangles", mesh.len());
    let mut data = scene_data::<f32>(&scene, 0);
    data.accel = vkray::scene::Accel::Bvh;
    let bvh = Renderer::new(&ctx, &data).unwrap().render(0).unwrap();
    data.accel = vkray::scene::Accel::HwExact;
    let exact = Renderer::new(&ctx, &data).unwrap().render(0).unwrap();
    assert!(exact == bvh, "the exact mode differs from the BVH on the split bunny");
    data.accel = vkray::scene::Accel::Hw;
    let hw = Renderer::new(&ctx, &data).unwrap().render(0).unwrap();
    drop(data);
    let cpu = vkray::reference::render(&scene_data::<f64>(&scene, 0));
    let stats = vkray::output::compare::compare_frames(&hw, &cpu);
    eprintln!("split bunny, device triangle test against CPU f64: {stats}");
    assert!(stats.share_over_2() <= 0.005, "device triangle test against CPU f64: {stats}");
    // The image has the mesh in it (a camera that missed it would pass the bar trivially).
    let differs_from_floor = vkray::output::compare::compare_frames(&hw, &{
        let mut no_mesh = scene.clone();
        no_mesh.objects.retain(|o| !matches!(o.shape, vkray::scene::Shape::Mesh { .. }));
        vkray::reference::render(&scene_data::<f64>(&no_mesh, 0))
    });
    assert!(differs_from_floor.share_over_2() > 0.1, "the bunny covers little of the frame: {differs_from_floor}");
    assert_eq!(ctx.validation_errors(), 0);
}

/// Issue 37 item 2: on a device whose build inputs are not host-visible (forced staging here), the
/// inputs reach the build through a staging copy whose barrier targets the build stage; the
/// validation layer (synchronisation validation on) reports nothing, and the structures are the
/// size of those built from mapped memory. (Debian 12's layer, 1.3.239, did not flag the old
/// transfer-to-transfer barrier either: it does not follow hazards across submissions.)
#[test]
fn staged_build_inputs_are_fenced_for_the_build() {
    let Some(mapped) = ray_query_context() else { return };
    let opts = ContextOptions {
        validation: true,
        device: std::env::var("VKRAY_TEST_DEVICE").ok(),
        ray_query: true,
        force_staging: true,
        env: vkray::settings::EnvSettings::from_env(),
        ..Default::default()
    };
    let staged = Context::new(&opts).expect("a staging context");
    let scene = vkray::scene::load_scene(std::path::Path::new("scenes/bunny.json")).unwrap();
    let data = scene_data::<f32>(&scene, 0);
    for mode in [TriangleMode::Hardware, TriangleMode::Exact] {
        let a = build(&staged, &data, mode).unwrap();
        let b = build(&mapped, &data, mode).unwrap();
        assert_eq!((a.stats.built_bytes, a.stats.bytes), (b.stats.built_bytes, b.stats.bytes), "{mode:?}");
    }
    assert_eq!(staged.validation_errors(), 0, "the staged build broke a synchronisation rule");
}
