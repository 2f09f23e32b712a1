//! The per-pixel outputs (issue 10 items 4 and 5): the kernel's 8-bit colour is the quantised
//! linear colour to the byte (its `quantize` against the Rust twin), a renderer asked for the
//! image only reads back the same bytes and nothing else, and the debug outputs (object, depth,
//! normal) are the same on both backends, through the library and through `vkray render --aov`.

mod common;

use std::path::Path;
use vkray::frame::{Frame, Outputs};
use vkray::gpu::Renderer;
use vkray::reference::output::quantize;
use vkray::render::backend::scene_data;

fn small_scenes() -> Vec<std::path::PathBuf> {
    let mut v = common::scenes_under(&common::project().join("scenes"));
    if let Some(d) = common::cos426_dir() {
        v.extend(common::scenes_under(&d));
    }
    v
}

use common::scene_at as load;

/// Pixels where two frames' `what` differ, as "(x, y) a vs b" for the first few.
fn differ<T: PartialEq + std::fmt::Debug>(a: &[T], b: &[T], w: u32) -> (usize, Vec<String>) {
    assert_eq!(a.len(), b.len());
    let bad: Vec<usize> = (0..a.len()).filter(|&i| a[i] != b[i]).collect();
    let shown = bad.iter().take(3).map(|&i| format!("({}, {}) {:?} vs {:?}", i as u32 % w, i as u32 / w, a[i], b[i]));
    (bad.len(), shown.collect())
}

#[test]
fn gpu_colour_bytes_are_the_quantised_linear_colour_and_aovs_match_the_cpu() {
    let Some(ctx) = common::gpu() else { return };
    let (w, h) = (64, 48);
    let mut problems = vec![];
    for path in small_scenes() {
        let scene = load(&path, w, h);
        let data = scene_data::<f32>(&scene, 0);
        let all = Renderer::new(&ctx, &data).unwrap().render(0).unwrap();
        let name = path.strip_prefix(common::project()).unwrap_or(&path).display().to_string();
        // The kernel's quantize and pack against the Rust twin, on the kernel's own linear colour.
        let want: Vec<u8> =
            all.color.iter().flat_map(|c| [quantize(c[0]), quantize(c[1]), quantize(c[2]), 255]).collect();
        let (n, shown) = differ(&all.rgba8.chunks(4).collect::<Vec<_>>(), &want.chunks(4).collect::<Vec<_>>(), w);
        if n > 0 {
            problems.push(format!("{name}: {n} pixels' bytes are not quantize(linear): {shown:?}"));
        }
        // Asked for the image only: the same bytes, and nothing else read back.
        let image = Renderer::with_outputs(&ctx, &data, Outputs::IMAGE).unwrap().render(0).unwrap();
        if image.rgba8 != all.rgba8 {
            problems.push(format!("{name}: the image-only render's bytes differ from the full render's"));
        }
        assert_eq!(image.outputs(), Outputs::IMAGE, "{name}");
        assert!(image.color.is_empty() && image.object.is_empty() && image.depth.is_empty() && image.normal.is_empty());
        // What the primary ray met does not involve pow, so the twins agree on it bit for bit.
        let cpu: Frame = vkray::reference::render(&data);
        for (what, (n, shown)) in [
            ("object", differ(&all.object, &cpu.object, w)),
            (
                "depth",
                differ(
                    &all.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>(),
                    &cpu.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>(),
                    w,
                ),
            ),
            (
                "normal",
                differ(
                    &all.normal.iter().map(|n| n.map(f32::to_bits)).collect::<Vec<_>>(),
                    &cpu.normal.iter().map(|n| n.map(f32::to_bits)).collect::<Vec<_>>(),
                    w,
                ),
            ),
        ] {
            if n > 0 {
                problems.push(format!("{name}: {what} differs from the CPU's at {n} pixels: {shown:?}"));
            }
        }
        // And they say what they claim: where the ray hit, a unit normal facing the camera ray and
        // a depth that puts the hit in front of the eye.
        for i in 0..(w * h) as usize {
            let n = all.normal[i];
            let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
            let hit = all.object[i] != vkray::layout::NO_OBJECT;
            let ok = if hit {
                (len - 1.0).abs() < 1e-5 && all.depth[i] > 0.0 && all.depth[i] < 1e29
            } else {
                len == 0.0 && all.depth[i] >= 1e29
            };
            if !ok {
                problems
                    .push(format!("{name}: pixel {i}: object {} depth {} normal {n:?}", all.object[i], all.depth[i]));
                break;
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
    assert_eq!(ctx.validation_errors(), 0);
}

/// The CPU backend keeps only what it is asked for, and the same values as with everything.
#[test]
fn cpu_outputs_are_opt_in() {
    let scene = load(Path::new("scenes/primitives.json"), 32, 24);
    let data = scene_data::<f32>(&scene, 0);
    let all = vkray::reference::render(&data);
    let some = Outputs { depth: true, ..Outputs::IMAGE };
    let part = vkray::reference::render_outputs(&data, some);
    assert_eq!(part.outputs(), some);
    assert_eq!(part.rgba8, all.rgba8);
    assert_eq!(part.depth, all.depth);
}

/// Reads channel `name` of an EXR file as f32 (u32 channels converted).
fn exr_channel(path: &Path, name: &str) -> Vec<f64> {
    use exr::prelude::*;
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let ch = image
        .layer_data
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("{}: no channel {name}", path.display()));
    match &ch.sample_data {
        FlatSamples::F32(v) => v.iter().map(|&x| x as f64).collect(),
        FlatSamples::U32(v) => v.iter().map(|&x| x as f64).collect(),
        FlatSamples::F16(v) => v.iter().map(|x| x.to_f32() as f64).collect(),
    }
}

/// Issue 38 item 4: `-o a.exr` is the linear colour unclamped (docs/usage.md), read as the f32
/// channels it holds, not through the quantising reader. A BASIC plane filling the view of the
/// fixed camera (z = 5, every camera ray meets it) with colour (2.5, 1.5, 0.5) and one light it
/// can see: every pixel is that colour once (BASIC is its colour once per visible light), above
/// 1 in two channels. The three numbers are exact in f32, and the colour passes through nothing
/// but the visibility factor 1: held exactly. The PNG of the same render is clamped: 255, 255,
/// 128 (0.5 · 255 = 127.5, rounded half up).
#[test]
fn an_exr_keeps_colours_above_one() {
    let dir = tempfile::tempdir().unwrap();
    let scene = dir.path().join("bright.json");
    std::fs::write(
        &scene,
        r#"{"lights": [{"pos": [0, 0, -10], "color": [1, 1, 1], "intensity": 1, "attenuate": 1}],
            "objects": [{"type": "plane", "normal": [0, 0, 1], "dist": 5, "material": {"type": "BASIC_MATERIAL", "color": [2.5, 1.5, 0.5]}}],
            "vkray": {"width": 4, "height": 3}}"#,
    )
    .unwrap();
    for (backend, run) in [("cpu", true), ("gpu", common::gpu().is_some())] {
        if !run {
            continue;
        }
        let exr = dir.path().join(format!("{backend}.exr"));
        let png = dir.path().join(format!("{backend}.png"));
        for out in [&exr, &png] {
            let o = common::vkray(
                &["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--backend", backend],
                &[],
            );
            assert!(o.status.success(), "{}", common::text(&o));
        }
        for (channel, want) in [("R", 2.5), ("G", 1.5), ("B", 0.5)] {
            let got = exr_channel(&exr, channel);
            assert_eq!(got, vec![want; 12], "{backend}: channel {channel} of the EXR");
        }
        let bytes = image::open(&png).unwrap().to_rgba8().into_raw();
        assert!(bytes.chunks(4).all(|p| p == [255, 255, 128, 255]), "{backend}: the PNG: {:?}", &bytes[..4]);
    }
}

#[test]
fn render_aov_writes_the_same_files_on_both_backends() {
    let dir = common::out_dir("aov");
    // Sky around a sphere, a tilted cone and a mirror box: misses, curved and flat normals, and
    // depth through a reflection that must not leak into the primary's.
    let scene = dir.join("scene.json");
    std::fs::write(
        &scene,
        r#"{"lights": [{"pos": [5, 8, -5], "color": [1, 1, 1], "intensity": 40, "attenuate": 1}],
            "objects": [
              {"type": "sphere", "center": [-2, 0, 8], "radius": 1.5, "material": {"color": [0.8, 0.2, 0.2]}},
              {"type": "cone", "bottomCenter": [2, -1.5, 9], "topCenter": [2.8, 1.8, 9.5], "radius": 1.2, "material": {"color": [0.2, 0.6, 0.9]}},
              {"type": "box", "minCorner": [-1, -3.5, 7], "maxCorner": [1, -2.5, 11], "material": {"reflectType": "MIRROR_REFLECT", "color": [1, 1, 1], "reflectivity": 0.8}}
            ]}"#,
    )
    .unwrap();
    let run = |backend: &str, out: &Path| {
        let (scene, out) = (scene.to_str().unwrap(), out.to_str().unwrap());
        let args = ["render", scene, "--width", "48", "--height", "36", "--aov", "object,depth,normal", "--backend"];
        let o = common::vkray(&[&args[..], &[backend, "-o", out]].concat(), &[]);
        let text = common::text(&o);
        (o.status.success(), text)
    };
    let cpu = dir.join("cpu.png");
    let (ok, text) = run("cpu", &cpu);
    assert!(ok, "{text}");
    let object = exr_channel(&dir.join("cpu.object.exr"), "object");
    let depth = exr_channel(&dir.join("cpu.depth.exr"), "Z");
    let normal_x = exr_channel(&dir.join("cpu.normal.exr"), "R");
    assert_eq!(object.len(), 48 * 36);
    let misses = object.iter().filter(|&&o| o == u32::MAX as f64).count();
    assert!(misses > 0 && misses < object.len(), "the scene has sky and objects: {misses} misses");
    for i in 0..object.len() {
        let miss = object[i] == u32::MAX as f64;
        assert_eq!(miss, depth[i] == f64::INFINITY, "pixel {i}: object {} depth {}", object[i], depth[i]);
        assert!(!miss || normal_x[i] == 0.0);
    }
    if common::gpu().is_some() {
        let gpu = dir.join("gpu.png");
        let (ok, text) = run("gpu", &gpu);
        assert!(ok, "{text}");
        for aov in ["object", "depth", "normal"] {
            let a = std::fs::read(dir.join(format!("gpu.{aov}.exr"))).unwrap();
            let b = std::fs::read(dir.join(format!("cpu.{aov}.exr"))).unwrap();
            assert!(a == b, "{aov}: the GPU's file differs from the CPU's");
        }
    }
    // One output that cannot be written (a directory in the way): an error, and none of the others.
    let blocked = dir.join("blocked.png");
    for aov in ["png", "object.exr", "depth.exr"] {
        let _ = std::fs::remove_file(dir.join(format!("blocked.{aov}")));
    }
    std::fs::create_dir_all(dir.join("blocked.normal.exr")).unwrap();
    let (ok, text) = run("cpu", &blocked);
    assert!(!ok && text.contains("blocked.normal.exr") && text.contains("directory"), "{text}");
    for f in ["blocked.png", "blocked.object.exr", "blocked.depth.exr"] {
        assert!(!dir.join(f).exists(), "{f} was written though the render failed");
    }
    let stray: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".vkray-"))
        .collect();
    assert!(stray.is_empty(), "temporaries left: {stray:?}");
}

/// A frame too large for one buffer renders in tiles (issue 12 item 3); tiles of 8 and 24 rows
/// (the last one partial, an odd width) give the very frame an untiled render gives, every
/// output, on scenes with textures, soft shadows, camera samples and motion.
#[test]
fn tiled_frames_equal_untiled_ones() {
    let Some(ctx) = common::gpu() else { return };
    for (scene, frame, spp) in [
        ("scenes/primitives.json", 0, 1),
        ("scenes/bounce.json", 7, 1),
        ("scenes/checker.json", 0, 4),
        ("scenes/soft_jittered.json", 0, 1),
    ] {
        let mut s = load(Path::new(scene), 37, 29);
        s.settings.spp = spp;
        let data = scene_data::<f32>(&s, frame);
        let whole = Renderer::new(&ctx, &data).unwrap().render(frame).unwrap();
        for rows in [8, 24] {
            let tiled = Renderer::with_tile_rows(&ctx, &data, Outputs::ALL, rows).unwrap().render(frame).unwrap();
            assert!(tiled == whole, "{scene}: tiles of {rows} rows give another frame");
        }
    }
    assert_eq!(ctx.validation_errors(), 0);
}

/// Targets are capped by the device's limits (issue 23 item 4: the storage-buffer range, the
/// allocation limit, a share of device memory, 256 MiB), here lowered through the context: the
/// frame then renders in tiles of the rows that fit and is the very frame of one tile; a cap below
/// one workgroup row is a clear error naming the limit.
#[test]
fn a_lowered_target_limit_renders_in_tiles_the_same_frame() {
    let Some(ctx) = common::gpu() else { return };
    let (w, h) = (37, 29);
    let capped = |bytes: u64| {
        let opts = vkray::gpu::ContextOptions {
            validation: true,
            device: std::env::var("VKRAY_TEST_DEVICE").ok(),
            max_target_bytes: Some(bytes),
            env: vkray::settings::EnvSettings::from_env(),
            ..Default::default()
        };
        vkray::gpu::Context::new(&opts).unwrap()
    };
    // Eight rows of the widest target (linear colour and normals: 16 bytes a pixel), and a bit.
    let small = capped(w as u64 * 16 * 8 + 100);
    assert!(small.target_limit() < ctx.target_limit());
    let s = load(Path::new("scenes/soft_jittered.json"), w, h);
    let data = scene_data::<f32>(&s, 0);
    let tiled = Renderer::new(&small, &data).unwrap();
    let whole = Renderer::new(&ctx, &data).unwrap();
    assert_eq!((tiled.tile_rows(), whole.tile_rows()), (8, h));
    let (a, b) = (tiled.render(0).unwrap(), whole.render(0).unwrap());
    assert!(a == b, "tiles under a lowered target limit give another frame");
    let tiny = capped(w as u64 * 16);
    let err = Renderer::new(&tiny, &data).err().expect("a limit below one workgroup row is refused").to_string();
    assert!(err.contains("workgroup row") && err.contains(&tiny.target_limit().to_string()), "{err}");
    assert_eq!(ctx.validation_errors() + small.validation_errors() + tiny.validation_errors(), 0);
}

/// Submissions sized by cost (issue 23 item 1): whatever bands a frame is cut into (whole rows,
/// part of a row, runs of a pixel's samples summed across submissions in the kernel's ACCUM), the
/// frame is the one-submission frame, every output, in both precisions, with camera samples, soft
/// shadows and motion. Under a tiny loop cap (lavapipe: the kernel is the reference's bitwise
/// twin) a pixel the cap stops in one band must reach the reference, never a later band's sum of
/// a stale partial. Every renderer is alive before any renders (no stale targets to compare).
#[test]
fn frames_equal_however_the_submissions_cut_them() {
    let Some(ctx) = common::gpu() else { return };
    let (w, h) = (15, 9);
    for (scene, spp, frame) in
        [("scenes/primitives.json", 3, 0), ("scenes/soft_jittered.json", 2, 0), ("scenes/bounce.json", 5, 4)]
    {
        let mut s = load(Path::new(scene), w, h);
        s.settings.spp = spp;
        let data = scene_data::<f32>(&s, frame);
        let per_row = w as u64 * spp as u64;
        let budgets = [3, per_row / 2, per_row - 1, per_row + 3, 3 * per_row];
        let cut: Vec<(u64, Renderer<f32>)> = budgets
            .iter()
            .map(|&b| {
                let mut r = Renderer::new(&ctx, &data).unwrap();
                r.set_band_samples(Some(b));
                (b, r)
            })
            .collect();
        // A GPU's floor (band::floor) on this device: no band under `floor` pixels, so costly
        // bands become sample passes over several rows (a floor over a row: 2 rows and a pixel,
        // widened to the rest where fewer than that would trail) or over the rest of a row (4
        // pixels), and the whole tile where the floor passes it.
        let floored: Vec<(u64, u64, Renderer<f32>)> = [4, 2 * w as u64 + 1, 2 * (w * h) as u64]
            .into_iter()
            .flat_map(|floor| [1, per_row / 2, 3 * per_row].map(|b| (floor, b)))
            .map(|(floor, b)| {
                let mut r = Renderer::with_band_floor(&ctx, &data, Outputs::ALL, floor).unwrap();
                r.set_band_samples(Some(b));
                (floor, b, r)
            })
            .collect();
        // The measured pace aiming at no time at all: after the first band every band is the
        // least the pace gives (one camera sample), whatever the device's speed, so the count is
        // known; the same frame.
        let mut paced = Renderer::new(&ctx, &data).unwrap();
        paced.set_submission_target(std::time::Duration::ZERO);
        let one = Renderer::new(&ctx, &data).unwrap();
        let whole = one.render(frame).unwrap();
        assert_eq!(one.submissions(), 1, "{scene}: a small frame is one submission at the default pace");
        // The first frame's first band is the estimate's; the second frame is cut by the pace
        // the first one measured.
        assert!(paced.render(frame).unwrap() == whole, "{scene}: the paced bands give another frame");
        let before = paced.submissions();
        assert!(paced.render(frame).unwrap() == whole, "{scene}: the paced bands give another frame");
        let n = paced.submissions() - before;
        assert_eq!(n, w as u64 * h as u64 * spp as u64, "{scene}: submissions aiming at no time");
        for (budget, r) in &cut {
            let f = r.render(frame).unwrap();
            let least = (w as u64 * h as u64 * spp as u64).div_ceil(*budget);
            assert!(r.submissions() >= least, "{scene}: {} submissions for bands of {budget}", r.submissions());
            assert!(f == whole, "{scene}: bands of {budget} camera samples give another frame");
        }
        for (floor, budget, r) in &floored {
            let f = r.render(frame).unwrap();
            assert!(f == whole, "{scene}: bands of {budget} camera samples over a floor of {floor} give another frame");
        }
        if ctx.info.float64 {
            let data = scene_data::<f64>(&s, frame);
            let mut cut = Renderer::new(&ctx, &data).unwrap();
            cut.set_band_samples(Some(per_row / 2 - 1));
            let one = Renderer::new(&ctx, &data).unwrap();
            let mut floored = Renderer::with_band_floor(&ctx, &data, Outputs::ALL, 2 * w as u64 + 1).unwrap();
            floored.set_band_samples(Some(per_row / 2 - 1));
            let (a, b) = (cut.render(frame).unwrap(), one.render(frame).unwrap());
            assert!(a == b, "{scene}: f64 bands of samples give another frame");
            assert!(floored.render(frame).unwrap() == b, "{scene}: f64 passes over rows give another frame");
        }
        if ctx.info.name.contains("llvmpipe") {
            let mut capped = Renderer::with_loop_cap(&ctx, &data, Outputs::ALL, 24).unwrap();
            capped.set_band_samples(Some(2));
            let f = capped.render(frame).unwrap();
            assert!(capped.finished_on_cpu() > 0, "{scene}: the cap of 24 stopped no pixel");
            // The reference finishes the stopped pixels: the twin to the bit except where pow
            // (Phong) rounds its own way on the device, a few ulps (tests/bitwise_twin.rs), so
            // the linear colour is held to 1e-5; a sum of a stale partial would be off by a
            // whole sample's colour.
            let close = f
                .color
                .iter()
                .zip(&whole.color)
                .all(|(a, b)| (0..4).all(|k| (a[k] - b[k]).abs() <= 1e-5 * b[k].abs().max(1.0)));
            assert!(close, "{scene}: a loop-capped frame in bands of samples has another colour");
            let same = (&f.rgba8, &f.object, &f.depth, &f.normal)
                == (&whole.rgba8, &whole.object, &whole.depth, &whole.normal);
            assert!(same, "{scene}: a loop-capped frame in bands of samples differs");
        } else {
            common::skip(&format!(
                "{}: not llvmpipe, so not the reference's bitwise twin: the loop-capped check is lavapipe's",
                ctx.info.name
            ));
        }
    }
    assert_eq!(ctx.validation_errors(), 0);
}

/// However many pixels each lane renders (glsl/render.comp's lane loop), the frame is the one of
/// one pixel a lane: every output, with several camera samples and soft shadows, tiled or not,
/// and at a size whose rows are not a multiple of a lane's pixels times the workgroup's rows.
/// Every renderer is alive before any renders and one pixel a lane renders last, at a size no
/// other test uses, so no target can hold a stale copy of the frame it is compared with.
#[test]
fn frames_equal_whatever_the_pixels_per_lane() {
    let Some(ctx) = common::gpu() else { return };
    for (scene, spp) in [("scenes/primitives.json", 3), ("scenes/soft_jittered.json", 1), ("scenes/bunny.json", 2)] {
        let mut s = load(Path::new(scene), 41, 23);
        s.settings.spp = spp;
        let data = scene_data::<f32>(&s, 2);
        let lanes = [2, 5, 16].map(|n| (n, Renderer::with_pixels_per_lane(&ctx, &data, Outputs::ALL, n).unwrap()));
        let tiled = Renderer::with_tile_rows(&ctx, &data, Outputs::ALL, 8).unwrap();
        let one = Renderer::with_pixels_per_lane(&ctx, &data, Outputs::ALL, 1).unwrap();
        let frames: Vec<(u32, Frame)> = lanes.iter().map(|(n, r)| (*n, r.render(2).unwrap())).collect();
        let tiled = tiled.render(2).unwrap();
        let one = one.render(2).unwrap();
        for (pixels, frame) in frames {
            assert!(frame == one, "{scene}: {pixels} pixels a lane give another frame than one");
        }
        assert!(tiled == one, "{scene}: tiles of 8 rows at the device's own pixels a lane give another frame");
    }
    assert_eq!(ctx.validation_errors(), 0);
}

/// `render_rows` in steps (the viewer's refine) builds the frame `render` gives, tiled or not,
/// whatever the steps' sizes: steps that are not whole workgroup rows included.
#[test]
fn frames_rendered_in_steps_equal_whole_ones() {
    let Some(ctx) = common::gpu() else { return };
    for scene in ["scenes/primitives.json", "scenes/soft_jittered.json"] {
        let s = load(Path::new(scene), 37, 29);
        let data = scene_data::<f32>(&s, 3);
        for renderer in [
            Renderer::with_outputs(&ctx, &data, Outputs::ALL).unwrap(),
            Renderer::with_tile_rows(&ctx, &data, Outputs::ALL, 8).unwrap(),
        ] {
            let whole = renderer.render(3).unwrap();
            for step in [5, 13, 64] {
                let mut frame = vkray::frame::Frame::with_room(37, 29, Outputs::ALL);
                let mut steps = 0;
                while !renderer.render_rows(3, &mut frame, step).unwrap() {
                    steps += 1;
                    assert!(
                        frame.height == steps * step,
                        "{scene}: {} rows after {steps} steps of {step}",
                        frame.height
                    );
                }
                renderer.finish(3, &mut frame).unwrap();
                assert!(frame == whole, "{scene}: steps of {step} rows give another frame");
            }
        }
    }
    assert_eq!(ctx.validation_errors(), 0);
}
