//! A long run in one process (issue 12 item 5): frames of an animation through the persistent
//! renderer, with a fresh renderer now and then (buffers and descriptor pools made and
//! released), must keep resident memory flat; and a whole `vkray animate` under the
//! validation layer ends with no error (its object tracking reports anything left undestroyed
//! when the device goes). VKRAY_SOAK_FRAMES sets the length (default 100; the closing note of
//! issue 12 used 1,000).

mod common;

use vkray::frame::Outputs;

fn resident_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let line = status.lines().find(|l| l.starts_with("VmRSS:")).expect("VmRSS in /proc/self/status");
    line.split_whitespace().nth(1).unwrap().parse().unwrap()
}

/// Held by each test for its whole run: the memory test reads the whole process's resident
/// memory, which a sibling test making and dropping a device context would move.
static ALONE: std::sync::Mutex<()> = std::sync::Mutex::new(());

fn frames() -> u32 {
    std::env::var("VKRAY_SOAK_FRAMES").ok().and_then(|v| v.parse().ok()).unwrap_or(100)
}

#[test]
fn resident_memory_stays_flat_over_many_frames() {
    use vkray::gpu::Renderer;
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    let Some(ctx) = common::gpu() else { return };
    let scene = common::scene_at(std::path::Path::new("scenes/bounce.json"), 96, 72);
    let data = vkray::render::backend::scene_data::<f32>(&scene, 0);
    let n = frames();
    let mut renderer = Renderer::with_outputs(&ctx, &data, Outputs::IMAGE).unwrap();
    let (mut at_10, mut checksum) = (0, 0u64);
    for f in 0..n {
        // Every 25 frames the renderer is replaced: its buffers and descriptor pools released
        // and made again (the pipeline stays in the context's cache).
        if f % 25 == 24 {
            drop(renderer);
            renderer = Renderer::with_outputs(&ctx, &data, Outputs::IMAGE).unwrap();
        }
        let frame = renderer.render(f).unwrap();
        checksum = checksum.wrapping_add(frame.rgba8.iter().map(|&b| b as u64).sum::<u64>());
        if std::env::var("VKRAY_SOAK_TRACE").is_ok() && f % 50 == 0 {
            eprintln!("frame {f}: {} KiB", resident_kib());
        }
        if f == 10 {
            at_10 = resident_kib();
        }
    }
    let at_end = resident_kib();
    eprintln!("resident memory: frame 10 {at_10} KiB, frame {n} {at_end} KiB (checksum {checksum})");
    // Allocator slack comes and goes; a leak of one frame's image per frame (27 KiB) would pass
    // this bound within about 75 frames.
    assert!(at_end <= at_10 + 2 * 1024, "resident memory grew from {at_10} KiB to {at_end} KiB over {n} frames");
    assert_eq!(ctx.validation_errors(), 0);
}

#[test]
fn a_long_animation_ends_validation_clean() {
    let _alone = ALONE.lock().unwrap_or_else(|e| e.into_inner());
    if common::gpu().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("soak.gif");
    let frames = format!("0..{}", frames());
    let args = ["animate", "scenes/bounce.json", "--width", "48", "--height", "36", "--backend", "gpu", "--frames"];
    let args: Vec<&str> = args.into_iter().chain([frames.as_str(), "-o", out.to_str().unwrap()]).collect();
    let o = common::vkray(&args, &[("VKRAY_VALIDATION", "1")]);
    let text = common::text(&o);
    assert!(o.status.success(), "{text}");
    assert!(!text.contains("validation error"), "{text}");
    assert!(out.exists());
}
