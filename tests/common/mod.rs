//! Shared test helpers: the GPU context (validation on), CI rules, scene discovery.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::Arc;
use vkray::frame::Frame;
use vkray::gpu::{Context, ContextOptions, NoDevice};
use vkray::render::backend::{scene_data, Precision};
use vkray::scene::Scene;
use vkray::settings::EnvSettings;

/// The CPU reference's whole frame of `scene` at animation frame `frame`, every output.
pub fn render_cpu(scene: &Scene, precision: Precision, threads: Option<usize>, frame: u32) -> anyhow::Result<Frame> {
    let run = || match precision {
        Precision::F32 => vkray::reference::render(&scene_data::<f32>(scene, frame)),
        Precision::F64 => vkray::reference::render(&scene_data::<f64>(scene, frame)),
    };
    Ok(match threads {
        Some(n) => rayon::ThreadPoolBuilder::new().num_threads(n).build()?.install(run),
        None => run(),
    })
}

/// The f32 kernel's whole frame, every output.
pub fn render_with_context(ctx: &Arc<Context>, scene: &Scene, frame: u32) -> anyhow::Result<Frame> {
    vkray::gpu::render_gpu(ctx, &scene_data::<f32>(scene, frame))
}

/// The kernel in the given precision (f64: the double build of the same kernel, reading the
/// scene as the f64 reference does, unrounded).
pub fn render_gpu_precision(
    ctx: &Arc<Context>,
    scene: &Scene,
    frame: u32,
    precision: Precision,
) -> anyhow::Result<Frame> {
    match precision {
        Precision::F32 => vkray::gpu::render_gpu(ctx, &scene_data::<f32>(scene, frame)),
        Precision::F64 => vkray::gpu::render_gpu(ctx, &scene_data::<f64>(scene, frame)),
    }
}

/// Whether this is a CI run: `CI` set to anything but "", "false" or "0" (CI services set
/// `CI=true`, some `CI=1`; `.ci/run` exports `CI=true`). Under CI a skip fails instead.
pub fn in_ci() -> bool {
    ci_value(std::env::var("CI").ok().as_deref())
}

pub fn ci_value(v: Option<&str>) -> bool {
    v.is_some_and(|v| !matches!(v.trim().to_ascii_lowercase().as_str(), "" | "false" | "0"))
}

/// A test that cannot check what it is for here: outside CI it says so and the caller returns;
/// under CI it fails (the machine CI runs on must have what every test needs).
pub fn skip(reason: &str) {
    assert!(!in_ci(), "{reason}: a test may not skip under CI");
    eprintln!("SKIPPED: {reason}");
}

/// The lavapipe (llvmpipe) context, whatever device the machine prefers: the tests of claims
/// about lavapipe (the bitwise twin) run there and nowhere else. None (a skip, failing under CI)
/// where there is none.
pub fn lavapipe() -> Option<Arc<Context>> {
    let opts = ContextOptions {
        validation: true,
        device: Some("llvmpipe".into()),
        env: EnvSettings::from_env(),
        ..Default::default()
    };
    match Context::new(&opts) {
        Ok(ctx) => Some(ctx),
        Err(e) => {
            skip(&format!("no lavapipe (llvmpipe) device: {e:#}"));
            None
        }
    }
}

/// A validated GPU context; None (a skip, with the reason) when no Vulkan device exists outside CI.
/// Under CI=true a missing device fails the test instead.
pub fn gpu() -> Option<Arc<Context>> {
    gpu_with(false)
}

/// As `gpu`, optionally forcing staging copies (the discrete-GPU memory path).
pub fn gpu_with(force_staging: bool) -> Option<Arc<Context>> {
    let opts = ContextOptions {
        validation: true,
        device: std::env::var("VKRAY_TEST_DEVICE").ok(),
        force_staging,
        // As the command line does: the disk's pipeline cache, VKRAY_FORCE_STAGING and the rest.
        env: EnvSettings::from_env(),
        ..Default::default()
    };
    match Context::new(&opts) {
        Ok(ctx) => {
            if let Ok(want) = std::env::var(EXPECT_DRIVER) {
                assert!(ctx.info.driver.contains(&want), "expected driver {want}, got {}", ctx.info.driver);
            }
            Some(ctx)
        }
        Err(e) if e.downcast_ref::<NoDevice>().is_some() && !in_ci() => {
            eprintln!("SKIPPED (no Vulkan device; CI=true would fail): {e}");
            None
        }
        Err(e) => panic!("GPU test needs a Vulkan device with validation layers: {e:#}"),
    }
}

/// Set in a test binary run again on another driver: the version its GPU context must report.
const EXPECT_DRIVER: &str = "VKRAY_EXPECT_DRIVER";

/// The ICD file of Mesa 22.3's lavapipe (the one a fresh Debian 12 installs, whose loop limit the
/// kernel's cap exists for), unpacked by `.ci/run` into target/mesa-22.3, or VKRAY_MESA22_ICD.
/// None with a message when absent outside CI; under CI=true its absence fails the test.
pub fn mesa_22_3() -> Option<PathBuf> {
    let icd = std::env::var_os("VKRAY_MESA22_ICD")
        .map(PathBuf::from)
        .unwrap_or_else(|| project().join("target/mesa-22.3/lvp_icd.json"));
    if icd.is_file() {
        return Some(icd);
    }
    assert!(!in_ci(), "Mesa 22.3's ICD not found at {} (.ci/run unpacks it)", icd.display());
    eprintln!("SKIPPED: Mesa 22.3's ICD not found at {} (.ci/run unpacks it)", icd.display());
    None
}

/// Environment that selects Mesa 22.3's lavapipe for a child process.
pub fn mesa_22_3_env(icd: &Path) -> Vec<(&'static str, std::ffi::OsString)> {
    vec![("VK_DRIVER_FILES", icd.into()), ("VK_ICD_FILENAMES", icd.into()), (EXPECT_DRIVER, "Mesa 22.3".into())]
}

/// Runs every other test of this binary again on Mesa 22.3 and asserts they pass; a no-op inside
/// such a run, or (outside CI) without the driver.
pub fn rerun_on_mesa_22_3(me: &str) {
    if std::env::var_os(EXPECT_DRIVER).is_some() {
        return;
    }
    let Some(icd) = mesa_22_3() else { return };
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args(["--skip", me, "--nocapture"])
        .envs(mesa_22_3_env(&icd))
        .output()
        .expect("run the test binary again");
    let text = format!("{}{}", String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    println!("{text}");
    assert!(out.status.success(), "on Mesa 22.3:\n{text}");
    assert!(!text.contains("SKIPPED (no Vulkan device"), "Mesa 22.3 gave no device:\n{text}");
}

pub fn project() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `../shared/cos426` (or VKRAY_COS426_DIR); None with a message when absent outside CI.
pub fn cos426_dir() -> Option<PathBuf> {
    let dir =
        std::env::var_os("VKRAY_COS426_DIR").map(PathBuf::from).unwrap_or_else(|| project().join("../shared/cos426"));
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(!in_ci(), "COS 426 scenes not found at {} (set VKRAY_COS426_DIR)", dir.display());
    eprintln!("SKIPPED: COS 426 scenes not found at {} (set VKRAY_COS426_DIR)", dir.display());
    None
}

/// Every `*.json` under `dir`, recursively, sorted.
pub fn scenes_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "json") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

pub fn out_dir(name: &str) -> PathBuf {
    let d = project().join("target/test-output").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The vkray binary run in the project folder with `envs` added; its output.
pub fn vkray(args: &[&str], envs: &[(&str, &str)]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_vkray"))
        .args(args)
        .current_dir(project())
        .envs(envs.iter().copied())
        .output()
        .expect("run vkray")
}

/// As `vkray`, but killed once it has run for `limit`: None then (it hung).
pub fn vkray_within(args: &[&str], envs: &[(&str, &str)], limit: std::time::Duration) -> Option<std::process::Output> {
    use std::process::Stdio;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_vkray"))
        .args(args)
        .current_dir(project())
        .envs(envs.iter().copied())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run vkray");
    // Read as it comes, so that a full pipe cannot stop it and pass for a hang.
    let drain = |mut r: Box<dyn std::io::Read + Send>| {
        std::thread::spawn(move || {
            let mut bytes = vec![];
            let _ = r.read_to_end(&mut bytes);
            bytes
        })
    };
    let stdout = drain(Box::new(child.stdout.take().expect("piped")));
    let stderr = drain(Box::new(child.stderr.take().expect("piped")));
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for vkray") {
            break status;
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    };
    Some(std::process::Output { status, stdout: stdout.join().unwrap(), stderr: stderr.join().unwrap() })
}

/// Its stdout and stderr, for messages.
pub fn text(o: &std::process::Output) -> String {
    format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr))
}

/// A scene file (absolute, or relative to the project) loaded at width x height.
pub fn scene_at(path: &Path, width: u32, height: u32) -> vkray::scene::Scene {
    let mut s = vkray::scene::load_scene(&project().join(path)).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    s.settings.width = width;
    s.settings.height = height;
    s
}

/// Random rays into `data`'s scene: from points on a sphere around its primitives' box (and a
/// few from inside), aimed at random points of that box.
pub fn random_rays(data: &vkray::flat::SceneData<f32>, n: usize, seed: u64) -> Vec<vkray::layout::GpuProbeRay> {
    let (mut lo, mut hi) = (glam::DVec3::splat(f64::INFINITY), glam::DVec3::splat(f64::NEG_INFINITY));
    for kind in vkray::shape_kind::ShapeKind::BOUNDED {
        let list = data.shapes(kind);
        for i in 0..list.len() {
            let (a, b) = list.shape(i).bounds().unwrap();
            (lo, hi) = (lo.min(a), hi.max(b));
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (glam::DVec3::splat(-10.0), glam::DVec3::splat(10.0));
    }
    let (centre, radius) = ((lo + hi) / 2.0, (hi - lo).length().max(1.0));
    let mut state = seed;
    let mut next = move || {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|i| {
            let target = lo + (hi - lo) * glam::DVec3::new(next(), next(), next());
            let origin = if i % 8 == 0 {
                lo + (hi - lo) * glam::DVec3::new(next(), next(), next())
            } else {
                let d = glam::DVec3::new(next() - 0.5, next() - 0.5, next() - 0.5).normalize_or(glam::DVec3::X);
                centre + d * radius
            };
            let dir = (target - origin).normalize_or(glam::DVec3::Y);
            vkray::layout::GpuProbeRay {
                origin: origin.as_vec3().to_array(),
                _pad0: 0,
                dir: dir.as_vec3().to_array(),
                _pad1: 0,
            }
        })
        .collect()
}
