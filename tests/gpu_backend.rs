//! The Vulkan backend itself: both memory paths give the same image, validation stays silent,
//! and the kernel's debug output (primary object per pixel) is right where it can be known.

mod common;

use common::{render_cpu, render_with_context};
use std::path::Path;
use vkray::reference::scene_hit::NO_OBJECT;
use vkray::render::backend::Precision;
use vkray::scene::parse_scene;

fn small(name: &str) -> vkray::scene::Scene {
    let mut s = vkray::scene::load_scene(&common::project().join("scenes").join(name)).unwrap();
    s.settings.width = 96;
    s.settings.height = 64;
    s
}

#[test]
fn staging_path_matches_mapped_path() {
    let (Some(direct), Some(staged)) = (common::gpu_with(false), common::gpu_with(true)) else {
        return;
    };
    // default.json uses every primitive kind; meshes.json leaves most lists empty.
    for name in ["default.json", "meshes.json"] {
        let scene = small(name);
        let a = render_with_context(&direct, &scene, 0).unwrap();
        let b = render_with_context(&staged, &scene, 0).unwrap();
        // Same kernel, same inputs: bit-identical whichever way the bytes travelled.
        assert_eq!(a, b, "{name}");
    }
    assert_eq!(direct.validation_errors() + staged.validation_errors(), 0);
}

/// The layer the GPU tests rely on is there and its reports are counted: an invalid call (a
/// buffer of size 0, VUID-VkBufferCreateInfo-size-00912) raises the context's error count, which
/// every GPU test asserts is 0. Without the layer, or with its messages dropped, this fails.
#[test]
fn validation_reports_an_invalid_call() {
    use ash::vk;
    let Some(ctx) = common::gpu() else { return };
    let before = ctx.validation_errors();
    let info = vk::BufferCreateInfo::default()
        .size(0)
        .usage(vk::BufferUsageFlags::STORAGE_BUFFER)
        .sharing_mode(vk::SharingMode::EXCLUSIVE);
    // SAFETY: an invalid create-info on purpose; whatever the driver returns is destroyed.
    if let Ok(b) = unsafe { ctx.device.create_buffer(&info, None) } {
        unsafe { ctx.device.destroy_buffer(b, None) };
    }
    assert!(ctx.validation_errors() > before, "a size-0 buffer was not reported: validation is not on");
}

#[test]
fn primary_object_output_is_exact_on_a_known_layout() {
    let Some(ctx) = common::gpu() else { return };
    // A sphere filling the image centre in front of a back plane; top-left corner sees nothing.
    let text = r#"{"lights": [{"pos": [0, 10, -20], "color": [1,1,1], "intensity": 10, "attenuate": 1}],
        "objects": [
          {"type": "plane", "normal": [0, 0, -1], "dist": -30, "material": {"color": [1,1,1]}},
          {"type": "sphere", "center": [0, 0, 0], "radius": 5},
          {"type": "plane", "normal": [0, 1, 0], "dist": -100}
        ], "vkray": {"width": 64, "height": 48}}"#;
    let scene = parse_scene(text, std::path::Path::new("inline.json")).unwrap();
    let gpu = render_with_context(&ctx, &scene, 0).unwrap();
    let cpu = render_cpu(&scene, Precision::F64, None, 0).unwrap();
    let centre = (24 * 64 + 32) as usize;
    assert_eq!(gpu.object[centre], 1, "centre pixel sees the sphere");
    assert_eq!(gpu.object[0], 0, "top-left sees the back plane");
    assert_eq!(gpu.object, cpu.object);
    assert!(!gpu.object.contains(&NO_OBJECT));
}

#[test]
fn empty_scene_is_black_and_hits_nothing() {
    let Some(ctx) = common::gpu() else { return };
    let mut scene = parse_scene(r#"{"lights": [], "objects": []}"#, std::path::Path::new("empty.json")).unwrap();
    scene.settings.width = 17; // not a multiple of the 8x8 workgroup
    scene.settings.height = 9;
    let f = render_with_context(&ctx, &scene, 0).unwrap();
    assert_eq!(f.color.len(), 17 * 9);
    assert!(f.object.iter().all(|&o| o == NO_OBJECT));
    assert!(f.color.iter().all(|c| c[..3] == [0.0, 0.0, 0.0]));
    assert_eq!(ctx.validation_errors(), 0);
}

/// A descriptor set binds buffers by binding number and must supply every binding its kernel's
/// set declares: one left out is an error naming both lists, not a buffer read at the wrong
/// binding.
#[test]
fn a_descriptor_set_must_bind_every_binding_of_its_kernel() {
    use vkray::gpu::descriptor::DescriptorSet;
    use vkray::gpu::pipeline::PipelineKey;
    use vkray::gpu::transfer::upload;
    use vkray::layout::{probe_binding, GpuProbePush, OPTICS_PROBE_BINDINGS};
    let Some(ctx) = common::gpu() else { return };
    let key = PipelineKey { kernel: "optics_probe.spv", spec: vec![] };
    let push = std::mem::size_of::<GpuProbePush>() as u32;
    let pipeline = ctx.pipeline(key, vkray::gpu::probe::OPTICS_PROBE_SPV, &[&[OPTICS_PROBE_BINDINGS]], push).unwrap();
    let input = upload(&ctx, &[(probe_binding::INPUT, bytemuck::cast_slice(&[[0.0f32; 4]]), "input")]).unwrap();
    let e = DescriptorSet::new(&ctx, &pipeline, 0, input).err().expect("the output binding is missing").to_string();
    assert!(e.contains("given bindings [0]") && e.contains("[0, 1]"), "{e}");
    assert_eq!(ctx.validation_errors(), 0);
}

/// One context shared by several threads: jobs serialise on the context's queue and command pool
/// (Vulkan requires external synchronisation of both; the validation layer's thread-safety
/// checks report unsynchronised use), and every thread gets the single-threaded image.
#[test]
fn threads_share_one_context_safely() {
    use common::render_with_context;
    let Some(ctx) = common::gpu() else { return };
    let mut scene = vkray::scene::load_scene(&common::project().join("scenes/primitives.json")).unwrap();
    scene.settings.width = 8;
    scene.settings.height = 8;
    let want = render_with_context(&ctx, &scene, 0).unwrap();
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..8)
            .map(|_| s.spawn(|| (0..8).map(|_| render_with_context(&ctx, &scene, 0).unwrap()).collect::<Vec<_>>()))
            .collect();
        for h in handles {
            for frame in h.join().unwrap() {
                assert!(frame == want, "a frame rendered on another thread differs");
            }
        }
    });
    assert_eq!(ctx.validation_errors(), 0, "validation (thread safety) errors");
}

/// A 0-byte output on the staging path (the default on discrete GPUs) records no copy: Vulkan
/// forbids empty copies, and the validation layer used to report one for a probe of no rays.
#[test]
fn empty_outputs_need_no_copy_on_the_staging_path() {
    let Some(ctx) = common::gpu_with(true) else { return };
    let scene = vkray::scene::parse_scene(
        r#"{"lights": [], "objects": [{"type": "sphere", "center": [0, 0, 5], "radius": 1}]}"#,
        std::path::Path::new("one.json"),
    )
    .unwrap();
    let hits = vkray::probe::probe_gpu(&ctx, &scene, &[], None, 0).expect("a probe of no rays");
    assert!(hits.is_empty());
    assert_eq!(ctx.validation_errors(), 0, "validation errors on the staging path");
}

/// A validation error fails the job it happens in, not every later job on the same context.
#[test]
fn a_validation_error_fails_only_its_own_job() {
    use ash::vk;
    use common::render_with_context;
    let Some(ctx) = common::gpu() else { return };
    // Provoke one error outside any job: a zero-sized buffer (VUID-VkBufferCreateInfo-size-00912).
    let info = vk::BufferCreateInfo::default().size(0).usage(vk::BufferUsageFlags::STORAGE_BUFFER);
    if let Ok(b) = unsafe { ctx.device.create_buffer(&info, None) } {
        unsafe { ctx.device.destroy_buffer(b, None) };
    }
    assert_eq!(ctx.validation_errors(), 1, "the provoked error must be counted");
    let mut scene = vkray::scene::load_scene(&common::project().join("scenes/primitives.json")).unwrap();
    scene.settings.width = 16;
    scene.settings.height = 12;
    render_with_context(&ctx, &scene, 0).expect("a later, valid job succeeds");
}

/// A renderer lives across frames: the scene is uploaded once and each frame only changes the
/// push constant, with the same bytes as a fresh render of that frame; the pipeline comes from the
/// context's cache, which a second renderer of the same scene reuses.
#[test]
fn a_renderer_renders_every_frame_as_a_fresh_render() {
    use common::render_with_context;
    use vkray::gpu::Renderer;
    use vkray::render::backend::scene_data;
    let Some(ctx) = common::gpu() else { return };
    let mut scene = vkray::scene::load_scene(&common::project().join("scenes/bounce.json")).unwrap();
    scene.settings.width = 40;
    scene.settings.height = 30;
    let renderer = Renderer::new(&ctx, &scene_data::<f32>(&scene, 0)).unwrap();
    let cached = ctx.cached_pipelines();
    for frame in [0, 7, 15, 30] {
        assert!(renderer.render(frame).unwrap() == render_with_context(&ctx, &scene, frame).unwrap(), "frame {frame}");
    }
    assert_eq!(ctx.cached_pipelines(), cached, "the same scene must reuse its pipeline");
    assert_eq!(ctx.validation_errors(), 0);
}

/// The pipeline cache lives on disk, one file per device named by its pipelineCacheUUID, with a
/// header the driver wrote (Vulkan's: length 32, version 1, vendor, device, UUID); data it
/// rejects (garbage in the file) does not stop a render and is replaced; `off` writes nothing.
#[test]
fn the_pipeline_cache_is_kept_on_disk_per_device() {
    let Some(ctx) = common::gpu() else { return };
    let uuid = ctx.info.pipeline_cache_uuid;
    let dir = common::out_dir("pipeline-cache");
    let file = vkray::gpu::pipeline_cache::cache_file(&dir, &uuid);
    let _ = std::fs::remove_file(&file);
    let out = dir.join("out.png");
    let render = |cache: &std::path::Path| {
        let args = ["render", "scenes/default.json", "--width", "16", "--height", "12", "--backend", "gpu", "-o"];
        let args: Vec<&str> = args.into_iter().chain([out.to_str().unwrap()]).collect();
        let o = common::vkray(&args, &[("VKRAY_CACHE_DIR", cache.to_str().unwrap()), ("VKRAY_VALIDATION", "1")]);
        let text = common::text(&o);
        assert!(o.status.success() && !text.contains("validation error"), "{text}");
    };
    let header_ok = |bytes: &[u8]| {
        bytes.len() >= 32
            && u32::from_le_bytes(bytes[0..4].try_into().unwrap()) == 32
            && u32::from_le_bytes(bytes[4..8].try_into().unwrap()) == 1
            && bytes[16..32] == uuid
    };
    render(&dir);
    let saved = std::fs::read(&file).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
    assert!(header_ok(&saved), "{} has no valid header: {:?}", file.display(), &saved[..saved.len().min(32)]);
    std::fs::write(&file, b"not a pipeline cache, and longer than its header would be").unwrap();
    render(&dir);
    assert!(header_ok(&std::fs::read(&file).unwrap()), "garbage in the cache file was not replaced");
    let off = dir.join("off");
    let _ = std::fs::remove_dir_all(&off);
    render(std::path::Path::new("off"));
    assert!(!std::path::Path::new("off").exists() && !off.exists());
}

/// Synchronisation validation is on in the tests: two copies through one buffer with no barrier
/// between them (a read-after-write hazard) fail their submission, and the same copies with the
/// barrier pass. So a broken barrier in the renderer would fail the GPU tests.
#[test]
fn a_missing_barrier_is_a_validation_error() {
    use ash::vk;
    use vkray::gpu::buffer::Buffer;
    use vkray::gpu::submit::{submit, Stage};
    let Some(ctx) = common::gpu() else { return };
    let usage = vk::BufferUsageFlags::TRANSFER_SRC | vk::BufferUsageFlags::TRANSFER_DST;
    let [a, b, c] = [0, 1, 2].map(|_| Buffer::new(&ctx, 1024, usage, true).unwrap());
    let broken = submit(&ctx, |rec| {
        rec.copy(&a, &b, 1024);
        rec.copy(&b, &c, 1024);
    });
    assert!(broken.is_err(), "a read-after-write without a barrier must be reported");
    let before = ctx.validation_errors();
    submit(&ctx, |rec| {
        rec.copy(&a, &b, 1024);
        rec.barrier(Stage::Transfer, Stage::Transfer);
        rec.copy(&b, &c, 1024);
    })
    .expect("with the barrier the same copies are valid");
    assert_eq!(ctx.validation_errors(), before);
}

/// An allocation beyond the device's heap is a clear error (typed, so `auto` can fall back),
/// and the context stays usable for the next job.
#[test]
fn an_allocation_beyond_the_heap_is_a_clear_error() {
    use ash::vk;
    use vkray::gpu::buffer::{Buffer, OutOfMemory};
    let Some(ctx) = common::gpu() else { return };
    let heap = ctx.memory.memory_heaps[..ctx.memory.memory_heap_count as usize].iter().map(|h| h.size).max().unwrap();
    let before = ctx.validation_errors();
    let e = match Buffer::new(&ctx, heap * 2, vk::BufferUsageFlags::TRANSFER_DST, false) {
        Ok(_) => panic!("a {heap}-byte heap gave a buffer twice its size"),
        Err(e) => e,
    };
    let text = format!("{e:#}");
    eprintln!("{text}");
    assert!(e.downcast_ref::<OutOfMemory>().is_some() && text.contains("no memory left"), "{text}");
    // The validation layer reports the oversized allocation itself (allocationSize over the heap,
    // VUID-vkAllocateMemory-pAllocateInfo-01713): that is the one error this test causes.
    assert!(ctx.validation_errors() - before <= 1);
    let scene = common::scene_at(Path::new("scenes/primitives.json"), 16, 12);
    common::render_with_context(&ctx, &scene, 0).expect("a later job succeeds");
}

/// A device that leaves pixels unwritten (alpha 0) where no loop cap runs is a driver fault: the
/// frame is an error naming it, never an image with pixels nobody rendered (issue 23 item 5).
#[test]
fn unwritten_pixels_without_a_loop_cap_are_an_error() {
    let Some(ctx) = common::gpu() else { return };
    if vkray::gpu::loop_budget::truncates_loops(&ctx.info) {
        common::skip(&format!("{}: its loops are capped, so alpha 0 is the reference's to finish", ctx.info.name));
        return;
    }
    let scene = small("primitives.json");
    let data = vkray::render::backend::scene_data::<f32>(&scene, 0);
    let renderer = vkray::gpu::Renderer::new(&ctx, &data).unwrap();
    let mut frame = renderer.render(0).unwrap();
    renderer.finish(0, &mut frame).expect("a whole frame finishes");
    frame.rgba8[4 * 17 + 3] = 0;
    let err = renderer.finish(0, &mut frame).expect_err("an unwritten pixel is an error").to_string();
    assert!(err.contains("1 of 6144 pixels unwritten") && err.contains(&ctx.info.name), "{err}");
}

/// Renderers of one scene on the device (DeviceScene: uploaded once, as the viewer's full-size and
/// preview renderers and every resize share it) render what renderers with their own upload
/// render, at their own sizes, and each keeps its own camera: moving one leaves the other's frame
/// as it was (a shared GLOBALS would move both).
#[test]
fn renderers_sharing_one_scene_render_as_their_own_uploads() {
    use vkray::flat::SceneData;
    use vkray::gpu::{DeviceScene, Renderer};
    let Some(ctx) = common::gpu() else { return };
    let scene = small("primitives.json");
    let at = |w: u32, h: u32| SceneData::<f32>::new(&scene, w, h);
    let (big, little) = (at(24, 18), at(12, 9));
    let on_device = DeviceScene::upload(&ctx, &big, false).unwrap();
    let mut a = Renderer::with_scene(&ctx, &on_device, &big, vkray::frame::Outputs::ALL).unwrap();
    let b = Renderer::with_scene(&ctx, &on_device, &little, vkray::frame::Outputs::ALL).unwrap();
    let own_a = Renderer::new(&ctx, &big).unwrap().render(0).unwrap();
    let own_b = Renderer::new(&ctx, &little).unwrap().render(0).unwrap();
    assert!(a.render(0).unwrap() == own_a, "the shared scene's full-size frame differs");
    assert!(b.render(0).unwrap() == own_b, "the shared scene's small frame differs");
    let mut basis = scene.camera_at(0).basis(24, 18);
    basis.eye += glam::DVec3::new(3.0, 1.0, 0.0);
    a.set_camera(&basis).unwrap();
    assert!(a.render(0).unwrap() != own_a, "the camera did not move");
    assert!(b.render(0).unwrap() == own_b, "moving one renderer's camera moved the other's");
    assert_eq!(ctx.validation_errors(), 0);
}

/// Issue 38 item 5: VKRAY_SUBMISSION_MS is the time a renderer's submissions aim at, read from
/// the environment the context is opened with, and at least 1 ms (0 would cut a frame into
/// single camera samples); without it, docs/real-gpus.md's aims: 250 ms on a CPU driver, 75 ms
/// on a GPU.
#[test]
fn the_submission_aim_is_vkray_submission_ms_and_at_least_1_ms() {
    use std::time::Duration;
    let Some(plain) = common::gpu() else { return };
    // One sphere: the least kernel to compile, three times.
    let text = r#"{"lights": [], "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {}}],
        "vkray": {"width": 8, "height": 6}}"#;
    let scene = parse_scene(text, Path::new("sphere.json")).unwrap();
    let data = vkray::render::backend::scene_data::<f32>(&scene, 0);
    let cpu_driver = plain.info.kind == ash::vk::PhysicalDeviceType::CPU;
    let default = Duration::from_millis(if cpu_driver { 250 } else { 75 });
    let aim =
        |ctx: &std::sync::Arc<vkray::gpu::Context>| vkray::gpu::Renderer::new(ctx, &data).unwrap().submission_target();
    if std::env::var_os("VKRAY_SUBMISSION_MS").is_none() {
        assert_eq!(aim(&plain), default, "the default aim on {}", plain.info.name);
    }
    for (value, want) in [("0", 1), ("40", 40)] {
        let opts = vkray::gpu::ContextOptions {
            validation: true,
            device: Some(plain.info.name.clone()),
            env: vkray::settings::EnvSettings::from_lookup(|k| (k == "VKRAY_SUBMISSION_MS").then(|| value.to_string())),
            ..Default::default()
        };
        let ctx = vkray::gpu::Context::new(&opts).unwrap();
        assert_eq!(aim(&ctx), Duration::from_millis(want), "VKRAY_SUBMISSION_MS={value}");
        assert_eq!(ctx.validation_errors(), 0);
    }
}
