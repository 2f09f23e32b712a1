//! GPU f32 kernel against the CPU f64 reference on every scene in `scenes/` and under
//! `../shared/cos426/`, at 256x192, with the validation layer on.
//!
//! Threshold (the spine issue's): at most 0.5 % of pixels may differ by more than 2/255 in some
//! channel. f32 against f64 differs by ulps almost everywhere, which quantisation hides; what
//! remains are pixels where a ulp flips a discrete decision (a shadow edge, a silhouette, a
//! grazing mirror bounce), and those are a thin set of edge pixels, well under 0.5 %.
//! The primary object per pixel is compared too, under the same 0.5 % bound, and the first
//! disagreeing pixels are printed with both object indices so a failure is located.

mod common;

use common::{render_cpu, render_gpu_precision};
use std::path::Path;
use vkray::output::compare::{compare_frames, diff_image};
use vkray::output::image_out::write_png_atomic;
use vkray::render::backend::Precision;
use vkray::scene::load_scene;

const W: u32 = 256;
const H: u32 = 192;
const MAX_SHARE: f64 = 0.005;
/// The most pixels of a parity frame the reference may finish for a loop-capped driver (Mesa
/// 22.3): beyond it parity would be comparing the CPU with itself. Measured on 22.3.6 at 256x192
/// (2026-12-18): at most 0.51 % of a scene's pixels (turntable.json at frame 23, f64 kernel; the
/// soft-shadow scenes 0.09–0.10 %), so 2 % leaves a margin of four; no pixel on Mesa 25.
const MAX_CPU_SHARE: f64 = 0.02;

/// The kernel's frame at precision `precision`, and how many of its pixels the reference
/// finished (the loop cap's, on a truncating driver).
fn render_gpu_counted(
    ctx: &std::sync::Arc<vkray::gpu::Context>,
    scene: &vkray::scene::Scene,
    frame: u32,
    precision: Precision,
) -> anyhow::Result<(vkray::frame::Frame, usize)> {
    use vkray::gpu::Renderer;
    use vkray::render::backend::scene_data;
    Ok(match precision {
        Precision::F32 => {
            let r = Renderer::new(ctx, &scene_data::<f32>(scene, frame))?;
            (r.render(frame)?, r.finished_on_cpu())
        }
        Precision::F64 => {
            let r = Renderer::new(ctx, &scene_data::<f64>(scene, frame))?;
            (r.render(frame)?, r.finished_on_cpu())
        }
    })
}

fn check_scene(
    ctx: &std::sync::Arc<vkray::gpu::Context>,
    path: &Path,
    frame: u32,
    precision: Precision,
) -> Result<String, String> {
    let mut scene = load_scene(path).map_err(|e| e.to_string())?;
    scene.settings.width = W;
    scene.settings.height = H;
    let (gpu, finished) = render_gpu_counted(ctx, &scene, frame, precision).map_err(|e| format!("{e:#}"))?;
    let cpu = render_cpu(&scene, Precision::F64, None, frame).map_err(|e| format!("{e:#}"))?;
    let stats = compare_frames(&gpu, &cpu);
    let cpu_share = finished as f64 / stats.pixels as f64;
    let mut report = format!(
        "{} frame {frame} [gpu {precision:?}]: {stats}; {finished} pixels ({:.3} %) finished on the CPU",
        path.display(),
        100.0 * cpu_share
    );
    if cpu_share > MAX_CPU_SHARE {
        report += &format!(
            "\n    more than {:.1} % finished on the CPU: parity would compare the CPU with itself",
            100.0 * MAX_CPU_SHARE
        );
    }
    if finished > 0 && !vkray::gpu::loop_budget::truncates_loops(&ctx.info) {
        report += "\n    pixels finished on the CPU on a driver that does not truncate loops";
    }
    let mismatches: Vec<String> = (0..gpu.object.len())
        .filter(|&i| gpu.object[i] != cpu.object[i])
        .take(5)
        .map(|i| format!("({}, {}) gpu {} cpu {}", i as u32 % W, i as u32 / W, gpu.object[i], cpu.object[i]))
        .collect();
    if !mismatches.is_empty() {
        report += &format!(
            "\n    primary-object disagreements (first 5; 4294967295 is NO_OBJECT): {}",
            mismatches.join("; ")
        );
    }
    let object_share = stats.object_mismatch as f64 / stats.pixels as f64;
    let failed = stats.share_over_2() > MAX_SHARE
        || object_share > MAX_SHARE
        || cpu_share > MAX_CPU_SHARE
        || (finished > 0 && !vkray::gpu::loop_budget::truncates_loops(&ctx.info));
    // VKRAY_PARITY_IMAGES=1 writes the images for passing scenes too, to inspect the residue.
    if failed || std::env::var("VKRAY_PARITY_IMAGES").is_ok_and(|v| v == "1") {
        let name = path.file_stem().unwrap().to_string_lossy().to_string();
        let parent = path
            .parent()
            .and_then(|p| p.parent())
            .and_then(|p| p.file_name())
            .map(|s| s.to_string_lossy().to_string())
            .unwrap_or_default();
        let dir = common::out_dir(&format!("parity/{parent}-{name}"));
        write_png_atomic(&gpu.to_rgba8(), &dir.join("gpu.png")).unwrap();
        write_png_atomic(&cpu.to_rgba8(), &dir.join("cpu.png")).unwrap();
        write_png_atomic(&diff_image(&gpu, &cpu), &dir.join("diff.png")).unwrap();
        report += &format!("\n    images written to {}", dir.display());
    }
    if failed {
        return Err(report);
    }
    Ok(report)
}

fn check_all(scenes: Vec<std::path::PathBuf>, precision: Precision) {
    check_frames(scenes.into_iter().map(|p| (p, 0)).collect(), precision)
}

fn check_frames(scenes: Vec<(std::path::PathBuf, u32)>, precision: Precision) {
    let Some(ctx) = common::gpu() else { return };
    assert!(!scenes.is_empty(), "no scenes found");
    let mut failures = vec![];
    for (path, frame) in scenes {
        match check_scene(&ctx, &path, frame, precision) {
            Ok(report) => println!("{report}"),
            Err(report) => {
                println!("FAIL {report}");
                failures.push(report);
            }
        }
    }
    assert_eq!(ctx.validation_errors(), 0, "Vulkan validation errors");
    assert!(failures.is_empty(), "{} scene(s) failed parity:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn parity_project_scenes() {
    check_all(common::scenes_under(&common::project().join("scenes")), Precision::F32);
}

#[test]
fn parity_cos426_scenes() {
    let Some(dir) = common::cos426_dir() else { return };
    check_all(common::scenes_under(&dir), Precision::F32);
}

/// The double build of the kernel against the same f64 reference, same bound. It differs from
/// the reference only where GLSL's float-only pow and sin/cos round differently.
/// Parity at an animation frame other than 0: every animated scene at frame 13 (spheres moved up
/// their bounce, a moving camera elsewhere), both kernels. One frame each: the binary runs twice.
#[test]
fn parity_at_later_animation_frames() {
    let mut scenes = common::scenes_under(&common::project().join("scenes"));
    if let Some(dir) = common::cos426_dir() {
        scenes.extend(common::scenes_under(&dir));
    }
    let animated: Vec<(std::path::PathBuf, u32)> = scenes
        .into_iter()
        .filter(|p| load_scene(p).is_ok_and(|s| s.settings.animation.is_some()))
        .map(|p| (p, 13))
        .collect();
    assert!(!animated.is_empty(), "no animated scene");
    check_frames(animated.clone(), Precision::F32);
    check_frames(animated, Precision::F64);
}

#[test]
fn parity_f64_kernel() {
    let mut scenes = common::scenes_under(&common::project().join("scenes"));
    if let Some(dir) = common::cos426_dir() {
        scenes.extend(common::scenes_under(&dir));
    }
    check_all(scenes, Precision::F64);
}

/// The double kernel reads the scene in double (issue 7): a sphere of radius 1e-4 at
/// x = 1000.00003, whose centre f32 rounds by 3e-5 (a third of its radius), seen from 4e-4 away
/// by a camera at x = 1000 (exact in f32, so the rounding moves the sphere against the eye).
/// GPU f64 and CPU f64 must see the same silhouette pixel for pixel; with the f32 buffers the
/// double kernel used to read, the sphere moved by a third of its radius.
#[test]
fn f64_kernel_reads_the_unrounded_scene() {
    let Some(ctx) = common::gpu() else { return };
    if !ctx.info.float64 {
        common::skip(&format!("{} has no shaderFloat64", ctx.info.name));
        return;
    }
    let text = r#"{
        "lights": [{"pos": [1000.0, 0.001, -0.001], "color": [1, 1, 1], "intensity": 1, "attenuate": 1}],
        "objects": [{"type": "sphere", "center": [1000.00003, 0.00002, 0], "radius": 0.0001}],
        "vkray": {"width": 64, "height": 48, "eps": 1e-9,
                  "camera": {"position": [1000.0, 0.00002, -0.0004], "lookAt": [1000.0, 0.00002, 0], "up": [0, 1, 0], "fovY": 40}}
    }"#;
    let scene = vkray::scene::parse_scene(text, Path::new("f64.json")).unwrap();
    let gpu = render_gpu_precision(&ctx, &scene, 0, Precision::F64).unwrap();
    let cpu = render_cpu(&scene, Precision::F64, None, 0).unwrap();
    let hits = cpu.object.iter().filter(|&&o| o == 0).count();
    assert!(hits > 200 && hits < cpu.object.len() - 200, "the sphere must fill part of the frame: {hits}");
    let differ = (0..cpu.object.len()).filter(|&i| gpu.object[i] != cpu.object[i]).count();
    assert_eq!(differ, 0, "GPU f64 and CPU f64 see different silhouettes on {differ} pixels");
    // The case is sensitive to f32 rounding of the scene: the f32 render's silhouette moves.
    let f32_render = render_cpu(&scene, Precision::F32, None, 0).unwrap();
    let moved = (0..cpu.object.len()).filter(|&i| f32_render.object[i] != cpu.object[i]).count();
    assert!(moved > 20, "f32 rounding should move the silhouette; it moved {moved} pixels");
    let max = gpu
        .color
        .iter()
        .zip(&cpu.color)
        .flat_map(|(a, b)| (0..3).map(move |k| (a[k] - b[k]).abs()))
        .fold(0.0f32, f32::max);
    // Both evaluate the same f64 arithmetic; only pow (float in both) may round differently.
    assert!(max < 1e-5, "colours differ by {max}");
    assert_eq!(ctx.validation_errors(), 0);
}

/// No silent truncation (issue 8): llvmpipe before Mesa 25 ends loops after 65,535 iterations per
/// batch of invocations. The scene: a field of 70,000 small triangles lit through one occluding
/// triangle listed last, tested by the linear loop (`accel: none`), so a single loop passes the
/// limit. Without the kernel's loop cap (LOOP_CAP u32::MAX) such a driver ends loops there (a
/// quarter of the pixels came out wrong on Mesa 22.3.6 before a lane stored a pixel only at the
/// loop turn after its path ended), which shows the limit is real; with it, the flagged
/// pixels are finished by the reference and the image matches CPU f64 as every parity scene does;
/// so does the BVH's, and the COS 426 default scene with 16×16 soft-shadow samples, which used to
/// come out 3.6 % wrong. On a driver that does not truncate nothing is flagged.
#[test]
fn loop_limit_is_never_silent() {
    use vkray::gpu::loop_budget::truncates_loops;
    use vkray::gpu::Renderer;
    use vkray::render::backend::scene_data;
    use vkray::scene::Accel;
    let Some(ctx) = common::gpu() else { return };
    let truncates = truncates_loops(&ctx.info);
    let field = |n: usize| {
        let side = (n as f64).sqrt().ceil() as usize;
        let d = 8.0 / side as f64;
        let mut objects = vec![];
        for i in 0..n {
            let (x, z) = ((i % side) as f64 * d - 4.0, (i / side) as f64 * d - 4.0);
            objects.push(format!(
                r#"{{"type": "triangle", "t1": [{x}, 0, {z}], "t2": [{}, 0, {z}], "t3": [{x}, 0, {}]}}"#,
                x + d,
                z + d
            ));
        }
        // The occluder, last: a triangle between the light and the left half of the field.
        objects.push(r#"{"type": "triangle", "t1": [-6, 2, -6], "t2": [0.5, 2, -6], "t3": [0.5, 2, 8]}"#.into());
        let text = format!(
            r#"{{"lights": [{{"pos": [0, 6, 0], "color": [1, 1, 1], "intensity": 30, "attenuate": 1}}],
                "objects": [{}],
                "vkray": {{"width": 16, "height": 12, "accel": "none",
                          "camera": {{"position": [0, 9, -1], "lookAt": [0, 0, 0], "up": [0, 1, 0], "fovY": 45}}}}}}"#,
            objects.join(",")
        );
        vkray::scene::parse_scene(&text, Path::new("field.json")).unwrap()
    };
    let big = field(70_000);
    let cpu = render_cpu(&big, Precision::F64, None, 0).unwrap();
    let shadowed = cpu.color.iter().filter(|c| c[0] == 0.0).count();
    assert!(shadowed > 20 && shadowed < cpu.color.len() - 20, "the occluder must shadow part of the field");
    let data = scene_data::<f32>(&big, 0);
    if truncates {
        let renderer = Renderer::with_loop_cap(&ctx, &data, vkray::frame::Outputs::ALL, u32::MAX).unwrap();
        let uncapped = renderer.render(0).unwrap();
        let stats = compare_frames(&uncapped, &cpu);
        println!(
            "70,001 triangles without the loop cap: {stats}; {} pixels finished on the CPU",
            renderer.finished_on_cpu()
        );
        // The limit is real: the driver ended loops and left pixels unstored. Even then no pixel
        // is wrong: a lane stores a pixel at the loop turn after its path ended, which a driver
        // that has ended the loop never reaches, and the host finishes what is unstored.
        assert!(renderer.finished_on_cpu() > 0, "the truncation the cap exists for did not show");
        assert!(stats.share_over_2() <= MAX_SHARE && stats.object_mismatch == 0, "{stats}");
    }
    let renderer = Renderer::new(&ctx, &data).unwrap();
    let gpu = renderer.render(0).unwrap();
    let stats = compare_frames(&gpu, &cpu);
    println!("70,001 triangles with the loop cap: {stats}; {} pixels finished on the CPU", renderer.finished_on_cpu());
    assert!(stats.share_over_2() <= MAX_SHARE && stats.object_mismatch == 0, "{stats}");
    assert_eq!(renderer.finished_on_cpu() > 0, truncates, "pixels are flagged exactly where loops are cut");
    let mut with_bvh = big.clone();
    with_bvh.settings.accel = Accel::Bvh;
    let mut cos426 = common::cos426_dir().map(|d| load_scene(&d.join("fall2023/scenes/default.json")).unwrap());
    if let Some(s) = &mut cos426 {
        s.settings.width = 48;
        s.settings.height = 36;
        s.settings.soft_shadows =
            Some(vkray::scene::SoftShadows { samples: 16, radius: 1.0, pattern: vkray::scene::ShadowPattern::Grid });
    }
    for s in std::iter::once(&with_bvh).chain(cos426.as_ref()) {
        let gpu = render_gpu_precision(&ctx, s, 0, Precision::F32).unwrap();
        let stats = compare_frames(&gpu, &render_cpu(s, Precision::F64, None, 0).unwrap());
        println!("{stats}");
        assert!(stats.share_over_2() <= MAX_SHARE, "{stats}");
    }
    assert_eq!(ctx.validation_errors(), 0);
}

/// The parity tests once more on Mesa 22.3, the lavapipe a fresh Debian 12 installs and the one
/// whose loop limit the kernel's cap exists for (the suite itself runs on Mesa 25, `.ci/run`).
/// Measured on 2 cores before the bunny scenes: this binary took 9 s on Mesa 25.0.7 and 20 s on
/// 22.3.6; with them, both drivers together take about 45 s of a 7-minute CI run; the rest of the suite does not depend on the driver's
/// loop handling and runs once.
#[test]
fn parity_holds_on_mesa_22_3() {
    common::rerun_on_mesa_22_3("parity_holds_on_mesa_22_3");
}

/// The BVH changes which primitives a ray tests, never what it finds (issue 8, "same images with
/// and without the BVH"): on every shipped scene the CPU f32 and f64 frames are identical to the
/// bit with `accel: bvh` and `accel: none`, and so are the GPU's (ties resolve by (t, object,
/// primitive), whatever order the tree visits primitives in); and the GPU's generic pipeline (every
/// shape, texture and shading path kept) gives the specialised one's frame.
#[test]
fn bvh_and_linear_loop_give_the_same_image() {
    use vkray::scene::Accel;
    let gpu = common::gpu();
    let mut scenes = common::scenes_under(&common::project().join("scenes"));
    if let Some(dir) = common::cos426_dir() {
        scenes.extend(common::scenes_under(&dir));
    }
    for path in scenes {
        let mut scene = load_scene(&path).unwrap();
        scene.settings.width = 64;
        scene.settings.height = 48;
        let mut linear = scene.clone();
        linear.settings.accel = Accel::None;
        scene.settings.accel = Accel::Bvh;
        for p in [Precision::F32, Precision::F64] {
            let (a, b) = (render_cpu(&scene, p, None, 0).unwrap(), render_cpu(&linear, p, None, 0).unwrap());
            assert!(
                a == b,
                "{}: CPU {p:?} differs with and without the BVH: {}",
                path.display(),
                compare_frames(&a, &b)
            );
        }
        if let Some(ctx) = &gpu {
            let render = |s: &vkray::scene::Scene| {
                let renderer =
                    vkray::gpu::Renderer::new(ctx, &vkray::render::backend::scene_data::<f32>(s, 0)).unwrap();
                (renderer.render(0).unwrap(), renderer.finished_on_cpu())
            };
            let ((a, cut_a), (b, cut_b)) = (render(&scene), render(&linear));
            // Pixels a truncating driver's loop cap stopped were finished by the reference, whose
            // transcendentals (pow, exp) differ from the kernel's by ulps: those frames must give
            // the same image, to the byte, rather than the same floats.
            let same = if cut_a + cut_b > 0 { a.to_rgba8() == b.to_rgba8() } else { a == b };
            assert!(same, "{}: GPU differs with and without the BVH: {}", path.display(), compare_frames(&a, &b));
            // The pipeline specialised to the scene against the generic one, every path kept.
            let mut generic = scene.clone();
            generic.settings.pipeline = vkray::scene::PipelineChoice::Generic;
            let (g, cut_g) = render(&generic);
            let same = if cut_a + cut_g > 0 { a.to_rgba8() == g.to_rgba8() } else { a == g };
            assert!(same, "{}: the generic pipeline differs: {}", path.display(), compare_frames(&a, &g));
        }
    }
    if let Some(ctx) = gpu {
        assert_eq!(ctx.validation_errors(), 0);
    }
}
