//! The render kernel's two BVH traversals (src/gpu/traversal.rs): the restart trail with a short
//! stack that GPUs run and the 64-entry stack that CPU drivers run find the same hits and make
//! the same frames, bit for bit. Both run here on lavapipe, whichever the device would take, under
//! the validation layers.

mod common;

use vkray::frame::Outputs;
use vkray::gpu::probe::probe_rays_traversal;
use vkray::gpu::traversal::Traversal;
use vkray::gpu::Renderer;
use vkray::render::backend::scene_data;

/// A chain of spheres at 1.4^i along x: the BVH splits one off a level, so the tree is deeper
/// than the trail's first word (32 levels) and the short stack overflows on every ray along it.
fn chain_scene() -> std::path::PathBuf {
    let spheres: Vec<String> = (0..100)
        .map(|i| format!(r#"{{"type": "sphere", "center": [{}, 0, 0], "radius": 0.4}}"#, 1.4f64.powi(i) - 1.0))
        .collect();
    let text = format!(
        r#"{{"vkray": {{"camera": {{"position": [-3, 0.3, 0.2], "lookAt": [10, 0, 0], "up": [0, 1, 0], "fovY": 60}}}},
            "lights": [{{"pos": [-2, 3, 1], "color": [1, 1, 1], "intensity": 1, "attenuate": 1}}],
            "objects": [{}]}}"#,
        spheres.join(",")
    );
    let path = common::out_dir("traversal").join("chain.json");
    std::fs::write(&path, text).unwrap();
    path
}

/// Rays that start between two spheres of the chain and run parallel to it either way, so they
/// meet spheres deep in its tree.
fn chain_rays(n: usize) -> Vec<vkray::layout::GpuProbeRay> {
    let mut state = 5u64;
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let i = (next() * 98.0) as i32;
            let (a, b) = (1.4f64.powi(i) - 1.0, 1.4f64.powi(i + 1) - 1.0);
            // Within the spheres' radius of the axis, along it: the next sphere either way is met.
            let origin = glam::DVec3::new(a + (b - a) * next(), (next() - 0.5) * 0.5, (next() - 0.5) * 0.5);
            let dir = glam::DVec3::new(if next() < 0.5 { -1.0 } else { 1.0 }, 0.0, 0.0);
            vkray::layout::GpuProbeRay {
                origin: origin.as_vec3().to_array(),
                _pad0: 0,
                dir: dir.as_vec3().to_array(),
                _pad1: 0,
            }
        })
        .collect()
}

#[test]
fn the_trail_finds_the_stacks_hit_for_every_ray() {
    let Some(ctx) = common::lavapipe() else { return };
    let chain = chain_scene();
    let mut scenes: Vec<std::path::PathBuf> =
        ["scenes/bunny.json", "scenes/primitives.json", "scenes/meshes.json"].iter().map(Into::into).collect();
    scenes.push(chain.clone());
    for path in &scenes {
        let scene = vkray::scene::load_scene(&common::project().join(path)).unwrap();
        let data = scene_data::<f32>(&scene, 0);
        assert!(data.use_bvh, "{}: the BVH is in use", path.display());
        if path == &chain {
            assert!(data.bvh.depth > 34, "the chain's tree is {} deep", data.bvh.depth);
        }
        let rays = if path == &chain { chain_rays(4096) } else { common::random_rays(&data, 4096, 11) };
        let stack = probe_rays_traversal(&ctx, &data, &rays, Traversal::Stack).unwrap();
        let trail = probe_rays_traversal(&ctx, &data, &rays, Traversal::Trail).unwrap();
        let met = stack.iter().filter(|h| h.object != vkray::layout::NO_OBJECT).count();
        assert!(met > rays.len() / 8, "{}: only {met} rays meet the scene", path.display());
        let fields = |h: &vkray::layout::GpuProbeHit| (h.point, h.t, h.normal, h.object, h.err);
        for (i, (t, s)) in trail.iter().zip(&stack).enumerate() {
            assert_eq!(fields(t), fields(s), "{}, ray {i}: {:?}", path.display(), rays[i]);
        }
    }
    assert_eq!(ctx.validation_errors(), 0);
}

#[test]
fn frames_are_the_same_with_either_traversal() {
    let Some(ctx) = common::lavapipe() else { return };
    let chain = chain_scene();
    let cases: [(&std::path::Path, Option<u32>); 4] = [
        (std::path::Path::new("scenes/bunny.json"), None),
        (std::path::Path::new("scenes/glass_tir_reflect.json"), None),
        (std::path::Path::new("scenes/primitives.json"), Some(3)),
        (&chain, None),
    ];
    for (path, soft) in cases {
        let mut scene = common::scene_at(path, 64, 48);
        if let Some(k) = soft {
            scene.settings.soft_shadows =
                Some(vkray::scene::SoftShadows { samples: k, ..vkray::scene::SoftShadows::DEFAULT });
        }
        let data = scene_data::<f32>(&scene, 0);
        let frame = |t| Renderer::with_traversal(&ctx, &data, Outputs::ALL, t).unwrap().render(0).unwrap();
        let (stack, trail) = (frame(Traversal::Stack), frame(Traversal::Trail));
        assert!(
            stack.object.iter().any(|&o| o != vkray::layout::NO_OBJECT),
            "{}: the scene is in view",
            path.display()
        );
        assert_eq!(stack.rgba8, trail.rgba8, "{}: colour", path.display());
        let bits = |f: &vkray::frame::Frame| f.color.iter().flatten().map(|c| c.to_bits()).collect::<Vec<u32>>();
        assert_eq!(bits(&stack), bits(&trail), "{}: linear colour", path.display());
        assert_eq!(stack.object, trail.object, "{}: objects", path.display());
    }
    assert_eq!(ctx.validation_errors(), 0);
}
