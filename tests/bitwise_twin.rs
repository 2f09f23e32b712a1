//! The GPU f32 kernel is the bitwise twin of the CPU f32 reference: on every shipped scene their
//! f32 colour buffers (before 8-bit quantisation) are compared bit for bit, on lavapipe, which
//! neither fuses multiply-adds nor reorders (README, "Where the twin is exact").
//!
//! The only operations whose results a Vulkan device may round its own way are the
//! transcendentals (pow for Phong highlights, sin/cos for spherical soft-shadow samples). Which
//! pixels depend on one is found, not assumed: the reference is rendered a second time with every
//! transcendental perturbed (real.rs PERTURB_TRANSCENDENTALS), and the pixels that change are
//! the only ones allowed to differ from the GPU (perturbed up and down by 2⁻¹², ~2000 ulps: the
//! Vulkan bound for pow grows with the exponent, 3 + 2·|y| ulps, ~200 for a shininess of 100). The one other licence Vulkan gives a device is to
//! flush subnormal floats to zero, which lavapipe does: a pixel whose colours agree once
//! subnormals are read as 0 (a glass path that ends in a ~1e-41 contribution) is counted as such.
//! Everywhere else a single differing bit fails the test. The differing pixels are counted and
//! printed, and must stay under 5 % of the image.
//!
//! This test sets a process-wide hook, so it is the only test in its binary.

mod common;

use common::{render_cpu, render_gpu_precision};
use std::sync::atomic::Ordering;
use vkray::frame::Frame;
use vkray::real::{PERTURB_DOWN, PERTURB_TRANSCENDENTALS};
use vkray::render::backend::Precision;
use vkray::scene::load_scene;

const W: u32 = 160;
const H: u32 = 120;

#[test]
fn gpu_f32_is_the_bitwise_twin_of_cpu_f32() {
    // The twin is exact only on a device that neither fuses nor reorders: lavapipe (llvmpipe),
    // chosen by name whatever else the machine has. Elsewhere the parity test's tolerance applies
    // (README, "Where the twin is exact").
    let Some(ctx) = common::lavapipe() else { return };
    println!("bitwise twin checked on {} ({})", ctx.info.name, ctx.info.driver);
    let mut scenes = common::scenes_under(&common::project().join("scenes"));
    if let Some(dir) = common::cos426_dir() {
        scenes.extend(common::scenes_under(&dir));
    }
    assert!(!scenes.is_empty());
    let mut failures = vec![];
    // Every scene at frame 0, and the animated ones again at frame 7 (spheres moved, a moving
    // camera elsewhere): the twin holds at every frame, not only the first.
    let mut runs: Vec<(&std::path::PathBuf, u32)> = scenes.iter().map(|p| (p, 0)).collect();
    runs.extend(scenes.iter().filter(|p| load_scene(p).unwrap().settings.animation.is_some()).map(|p| (p, 7)));
    assert!(runs.iter().any(|r| r.1 == 7), "no animated scene");
    for (path, frame) in runs {
        let mut scene = load_scene(path).unwrap();
        scene.settings.width = W;
        scene.settings.height = H;
        let gpu = render_gpu_precision(&ctx, &scene, frame, Precision::F32).unwrap();
        let cpu = render_cpu(&scene, Precision::F32, None, frame).unwrap();
        let perturbed = |down: bool| -> Frame {
            PERTURB_DOWN.store(down, Ordering::Relaxed);
            PERTURB_TRANSCENDENTALS.store(true, Ordering::Relaxed);
            let f = render_cpu(&scene, Precision::F32, None, frame).unwrap();
            PERTURB_TRANSCENDENTALS.store(false, Ordering::Relaxed);
            f
        };
        let (up, down) = (perturbed(false), perturbed(true));
        let bits = |c: &[f32; 4]| c.map(f32::to_bits);
        let flushed = |c: &[f32; 4]| c.map(|x| if x.is_subnormal() { 0 } else { x.to_bits() });
        let (mut differ, mut transcendental, mut subnormal, mut unexplained) = (0, 0, 0, vec![]);
        for i in 0..cpu.color.len() {
            let depends = bits(&cpu.color[i]) != bits(&up.color[i]) || bits(&cpu.color[i]) != bits(&down.color[i]);
            transcendental += usize::from(depends);
            if bits(&gpu.color[i]) != bits(&cpu.color[i]) {
                differ += 1;
                if !depends && flushed(&gpu.color[i]) == flushed(&cpu.color[i]) {
                    subnormal += 1;
                } else if !depends {
                    unexplained.push(format!(
                        "({}, {}) gpu {:?} cpu {:?}",
                        i as u32 % W,
                        i as u32 / W,
                        gpu.color[i],
                        cpu.color[i]
                    ));
                }
            }
        }
        let objects_differ = (0..cpu.object.len()).filter(|&i| gpu.object[i] != cpu.object[i]).count();
        let pixels = cpu.color.len();
        println!(
            "{} frame {frame}: {differ} of {pixels} pixels differ bitwise ({:.3} %): {} among the {transcendental} that depend on \
             pow/sin/cos, {subnormal} by a flushed subnormal, {} unexplained; primary object differs on {objects_differ}",
            path.display(),
            100.0 * differ as f64 / pixels as f64,
            differ - subnormal - unexplained.len(),
            unexplained.len()
        );
        if !unexplained.is_empty() || objects_differ > 0 || differ as f64 > 0.05 * pixels as f64 {
            failures.push(format!(
                "{} frame {frame}: {differ} differing pixels, {objects_differ} differing primary objects, {} not explained by a \
                 transcendental (first: {})",
                path.display(),
                unexplained.len(),
                unexplained.iter().take(3).cloned().collect::<Vec<_>>().join("; ")
            ));
        }
    }
    assert_eq!(ctx.validation_errors(), 0, "Vulkan validation errors");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
