//! Issue 22's acceleration structures (src/gpu/accel.rs) on a device with ray queries (lavapipe
//! from Mesa 25): built, compacted and synchronised under the validation layers (synchronisation
//! validation included: `submit` fails on any error), for scenes of every bounded kind, in both
//! triangle modes. Under CI=true a device without ray queries fails the test; elsewhere it skips.

mod common;

use std::sync::Arc;
use vkray::backend::scene_data;
use vkray::gpu::accel::{build, TriangleMode};
use vkray::gpu::{Context, ContextOptions};
use vkray::layout::code;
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
            let hw_triangles = mode == TriangleMode::Hardware && !data.triangles.is_empty();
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
