//! `vkray bench`: per scene, time per frame on each backend (whole process and steady state,
//! ratios from the same run) and, for every setting that trades speed for accuracy, the time
//! and the error against a converged CPU f64 reference. Writes bench.md, bench.csv and
//! bench.png (time against RMSE) into the output folder.

mod plot;
mod report;
mod results;

pub use results::{BackendTime, Bench, SceneBench, Spread, Trade, CONVERGED_K, CONVERGED_SPP};

use crate::frame::{Frame, Outputs};
use crate::gpu::{Context, ContextOptions};
use crate::output::compare::compare_frames;
use crate::render::backend::{BackendChoice, CpuPath, Precision, RenderOptions, Source};
use crate::scene::{load_scene, Accel, Scene, ShadowPattern, SoftShadows, TriangleTest};
use crate::shape_kind::ShapeKind;
use anyhow::{Context as _, Result};
use std::path::{Path, PathBuf};
use std::time::Instant;

pub struct BenchOptions {
    pub scenes: Vec<PathBuf>,
    pub out: PathBuf,
    pub quick: bool,
    /// Only the backends' times: no settings, no references, no plot.
    pub backends_only: bool,
    pub width: u32,
    pub height: u32,
    pub device: Option<String>,
    pub quiet: bool,
    /// The environment's settings (src/settings.rs), for every device opened.
    pub env: crate::settings::EnvSettings,
}

/// A warm-up frame, then `repeats` timed frames, in one renderer; and the last frame.
fn steady(scene: &Scene, opts: &RenderOptions, repeats: usize) -> Result<(Spread, Frame)> {
    let mut source = Source::new(scene, opts)?;
    let mut frame = source.render(0)?.0;
    let mut times = vec![];
    for _ in 0..repeats {
        let t = Instant::now();
        frame = source.render(0)?.0;
        times.push(t.elapsed().as_secs_f64());
    }
    Ok((Spread::of(times), frame))
}

/// `vkray render` of the scene as a child process, start to PNG, `repeats` times.
fn whole_process(
    path: &Path,
    w: u32,
    h: u32,
    backend: &str,
    threads: Option<usize>,
    cpu_path: Option<CpuPath>,
    repeats: usize,
) -> Result<Spread> {
    let exe = std::env::current_exe()?;
    let dir = tempfile::tempdir()?;
    let out = dir.path().join("bench.png");
    let mut times = vec![];
    for _ in 0..repeats {
        let mut cmd = std::process::Command::new(&exe);
        cmd.args(["render", "--quiet", "--backend", backend, "--width", &w.to_string(), "--height", &h.to_string()]);
        if let Some(n) = threads {
            cmd.args(["--threads", &n.to_string()]);
        }
        if let Some(p) = cpu_path {
            cmd.args(["--cpu-path", p.name()]);
        }
        cmd.arg(path).arg("-o").arg(&out).stdout(std::process::Stdio::null());
        let t = Instant::now();
        let o = cmd.output()?;
        times.push(t.elapsed().as_secs_f64());
        anyhow::ensure!(o.status.success(), "vkray render {}: {}", path.display(), String::from_utf8_lossy(&o.stderr));
    }
    Ok(Spread::of(times))
}

/// The converged image a setting is measured against.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Reference {
    /// The scene with hard shadows, one camera ray per pixel, in f64.
    Hard,
    /// CONVERGED_K × CONVERGED_K shadow rays per light of this pattern.
    Soft(ShadowPattern),
    /// CONVERGED_SPP camera samples per pixel, hard shadows.
    Antialiased,
}

/// A setting to measure: (group, label, change to the scene, precision, reference).
type Variant = (&'static str, String, Box<dyn Fn(&mut Scene)>, Precision, Reference);

/// `gpu`: the trades run on a GPU; `ray_query`: it has ray queries (`--accel hw`).
fn variants(scene: &Scene, quick: bool, gpu: bool, ray_query: bool) -> Vec<Variant> {
    let mut v: Vec<Variant> = vec![];
    let hard = |s: &mut Scene| s.settings.soft_shadows = None;
    v.push(("exactness", "f32 kernel".into(), Box::new(hard), Precision::F32, Reference::Hard));
    v.push(("exactness", "f64 kernel".into(), Box::new(hard), Precision::F64, Reference::Hard));
    if gpu {
        // The same image as the f32 kernel's: only its speed is at stake.
        let f = |s: &mut Scene| {
            s.settings.soft_shadows = None;
            s.settings.pipeline = crate::scene::PipelineChoice::Generic;
        };
        v.push(("exactness", "generic pipeline".into(), Box::new(f), Precision::F32, Reference::Hard));
    }
    let data = crate::render::backend::scene_data::<f32>(scene, 0);
    if !data.prims.triangles.is_empty() {
        for (name, t) in [("geometric", TriangleTest::Geometric), ("watertight", TriangleTest::Watertight)] {
            let f = move |s: &mut Scene| {
                s.settings.soft_shadows = None;
                s.settings.triangle = t;
            };
            v.push(("exactness", format!("triangle {name}"), Box::new(f), Precision::F32, Reference::Hard));
        }
    }
    // The linear loop costs primitives × rays: measured only where it ends in reasonable time.
    let bounded: usize = ShapeKind::BOUNDED.iter().map(|&k| data.count(k)).sum();
    if bounded <= 2000 {
        let f = |s: &mut Scene| {
            s.settings.soft_shadows = None;
            s.settings.accel = Accel::None;
        };
        v.push(("exactness", "no BVH".into(), Box::new(f), Precision::F32, Reference::Hard));
    }
    if gpu && ray_query {
        for (name, accel) in [("ray queries (hw)", Accel::Hw), ("ray queries, exact (hw-exact)", Accel::HwExact)] {
            let f = move |s: &mut Scene| {
                s.settings.soft_shadows = None;
                s.settings.accel = accel;
            };
            v.push(("exactness", name.into(), Box::new(f), Precision::F32, Reference::Hard));
        }
    }
    for n in if quick { &[1u32, 4][..] } else { &[1, 4, 16][..] } {
        let n = *n;
        let f = move |s: &mut Scene| {
            s.settings.soft_shadows = None;
            s.settings.spp = n;
        };
        v.push(("antialiasing", format!("spp {n}"), Box::new(f), Precision::F32, Reference::Antialiased));
    }
    if !scene.lights.is_empty() {
        let radius = scene.settings.soft_shadows.map_or(1.0, |s| s.radius);
        let ks: &[u32] = if quick { &[2, 4] } else { &[1, 2, 4, 8] };
        let patterns: &[ShadowPattern] = if quick {
            &[ShadowPattern::Grid, ShadowPattern::Jittered]
        } else {
            &[
                ShadowPattern::Grid,
                ShadowPattern::Jittered,
                ShadowPattern::SphereAngles,
                ShadowPattern::SphereSolidAngle,
            ]
        };
        for &pattern in patterns {
            for &k in ks {
                let f =
                    move |s: &mut Scene| s.settings.soft_shadows = Some(SoftShadows { samples: k, radius, pattern });
                v.push((
                    "soft shadows",
                    format!("{pattern:?} k={k}"),
                    Box::new(f),
                    Precision::F32,
                    Reference::Soft(pattern),
                ));
            }
        }
    }
    v
}

/// The outputs of the settings' renders and their references: the image and the primary object.
const WITH_OBJECT: Outputs = Outputs { object: true, ..Outputs::IMAGE };

pub fn run(o: &BenchOptions) -> Result<Bench> {
    // Three runs at least, so that every time has a range to judge a difference by.
    let repeats = if o.quick { 3 } else { 5 };
    let threads = rayon::current_num_threads();
    let ctx = Context::new(&ContextOptions { device: o.device.clone(), env: o.env.clone(), ..Default::default() }).ok();
    let (device, driver) = match &ctx {
        Some(c) => (c.info.name.clone(), c.info.driver.clone()),
        None => ("none (no Vulkan device)".into(), "-".into()),
    };
    let has_gpu = ctx.is_some();
    let ray_query = ctx.as_ref().is_some_and(|c| c.info.ray_query.supported());
    drop(ctx);
    // What `vkray render` with no --backend would run on here (the same rule, crate::render::auto_backend).
    let auto_without_vulkan =
        crate::render::auto_backend::no_gpu_here(o.device.as_deref(), o.env.auto_probe_vulkan, threads);
    let auto = match (&o.device, crate::gpu::list_devices()) {
        _ if auto_without_vulkan.is_some() => {
            "the CPU backend (no GPU device node on this machine, so it does not ask Vulkan)".into()
        }
        (None, Ok(devices)) => match crate::render::auto_backend::pick(&devices, threads) {
            crate::render::auto_backend::AutoPick::Cpu(_) => {
                format!("the CPU backend ({device} is a CPU Vulkan driver)")
            }
            crate::render::auto_backend::AutoPick::Gpu if has_gpu => format!("the GPU ({device})"),
            crate::render::auto_backend::AutoPick::Gpu => "the CPU backend (no Vulkan device)".into(),
        },
        _ if has_gpu => format!("the GPU ({device}, named by --device)"),
        _ => "the CPU backend (no Vulkan device)".into(),
    };
    let gpu = |precision| RenderOptions {
        backend: BackendChoice::Gpu,
        precision,
        frame: 0,
        threads: None,
        cpu_path: CpuPath::Simd,
        gpu: ContextOptions { device: o.device.clone(), env: o.env.clone(), ..Default::default() },
        // Settings are compared by primary object too.
        outputs: WITH_OBJECT,
    };
    let cpu = |n: Option<usize>, precision, cpu_path| RenderOptions {
        backend: BackendChoice::Cpu,
        precision,
        frame: 0,
        threads: n,
        cpu_path,
        gpu: ContextOptions::default(),
        outputs: WITH_OBJECT,
    };
    let mut scenes = vec![];
    let bar = crate::progress::bar(o.scenes.len() as u64, "scenes", o.quiet);
    for path in &o.scenes {
        let mut scene = load_scene(path)?;
        scene.settings.width = o.width;
        scene.settings.height = o.height;
        let name = path.display().to_string();
        bar.set_message(name.clone());
        let mut backends: Vec<(String, &str, Option<usize>, RenderOptions)> = vec![];
        if has_gpu {
            backends.push(("GPU".into(), "gpu", None, gpu(Precision::F32)));
        }
        backends.push(("CPU, 1 thread".into(), "cpu", Some(1), cpu(Some(1), Precision::F32, CpuPath::Packet)));
        backends.push((format!("CPU, {threads} threads"), "cpu", None, cpu(None, Precision::F32, CpuPath::Packet)));
        // The CPU backend's other ways to find hits, the same image each (docs/cpu-speed.md).
        for (way, what) in [
            (CpuPath::PacketSse, "packets, each ray's node and plane tests in turn"),
            (CpuPath::Simd, "one ray at a time"),
            (CpuPath::Plain, "the wide tree a lane at a time"),
            (CpuPath::Binary, "the binary tree"),
        ] {
            let label = format!("CPU, {threads} threads, --cpu-path {} ({what})", way.name());
            backends.push((label, "cpu", None, cpu(None, Precision::F32, way)));
        }
        let mut times = vec![];
        for (label, flag, n, opts) in &backends {
            let cpu_path = (*flag == "cpu").then_some(opts.cpu_path);
            let process = whole_process(path, o.width, o.height, flag, *n, cpu_path, repeats.min(3))
                .with_context(|| format!("timing {name} on {label}"))?;
            // Timed with what `vkray render` reads back: the 8-bit image only.
            let opts = RenderOptions { outputs: Outputs::IMAGE, ..opts.clone() };
            let (frame, _) = steady(&scene, &opts, repeats)?;
            times.push(BackendTime { backend: label.clone(), process, frame });
        }
        if o.backends_only {
            scenes.push(SceneBench { scene: name, times, trades: vec![] });
            bar.inc(1);
            continue;
        }
        // Every setting starts from the scene with one camera sample per pixel.
        scene.settings.spp = 1;
        // Trades run on the GPU where there is one, else on the CPU with all threads.
        let primary = |p| if has_gpu { gpu(p) } else { cpu(None, p, CpuPath::Packet) };
        let mut references: Vec<(Reference, Frame)> = vec![];
        let mut trades = vec![];
        for (group, setting, change, precision, key) in variants(&scene, o.quick, has_gpu, ray_query) {
            let mut s = scene.clone();
            change(&mut s);
            if !references.iter().any(|(k, _)| *k == key) {
                let mut r = scene.clone();
                r.settings.soft_shadows = match key {
                    Reference::Soft(pattern) => Some(SoftShadows {
                        samples: CONVERGED_K,
                        radius: scene.settings.soft_shadows.map_or(1.0, |s| s.radius),
                        pattern,
                    }),
                    _ => None,
                };
                r.settings.spp = if key == Reference::Antialiased { CONVERGED_SPP } else { 1 };
                let reference = Source::new(&r, &cpu(None, Precision::F64, CpuPath::Packet))?.render(0)?.0;
                references.push((key, reference));
            }
            let reference = &references.iter().find(|(k, _)| *k == key).expect("made above").1;
            let (spread, frame) = steady(&s, &primary(precision), repeats)?;
            let error = compare_frames(&frame, reference);
            trades.push(Trade { scene: name.clone(), group, setting, frame: spread, error, dominated_by: vec![] });
        }
        mark_dominated(&mut trades);
        scenes.push(SceneBench { scene: name, times, trades });
        bar.inc(1);
    }
    bar.finish_and_clear();
    let commit = std::process::Command::new("git")
        .args(["describe", "--always", "--dirty"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| format!("v{}", env!("CARGO_PKG_VERSION")));
    let trades_on =
        if has_gpu { format!("{device} (f32 unless noted)") } else { format!("the CPU backend, {threads} threads") };
    let args: Vec<String> = std::env::args().skip(1).collect();
    let command = format!("vkray {}", args.join(" "));
    let bench = Bench {
        device,
        driver,
        threads,
        width: o.width,
        height: o.height,
        commit,
        repeats,
        trades_on,
        auto,
        command,
        scenes,
    };
    std::fs::create_dir_all(&o.out).with_context(|| format!("cannot create {}", o.out.display()))?;
    let write = |name: &str, bytes: &[u8]| -> Result<()> {
        let path = o.out.join(name);
        let mut f = crate::output::image_out::AtomicFile::new(&path, ".tmp")?;
        std::io::Write::write_all(f.file(), bytes).with_context(|| format!("cannot write {}", path.display()))?;
        f.commit()
    };
    write("bench.md", report::markdown(&bench).as_bytes())?;
    write("bench.csv", report::csv(&bench).as_bytes())?;
    if !o.backends_only {
        write("bench.png", &plot::speed_against_error(&bench)?)?;
    } else {
        // An earlier full run's plot would sit beside a table it no longer draws.
        let stale = o.out.join("bench.png");
        if stale.is_file() {
            std::fs::remove_file(&stale).with_context(|| format!("cannot remove the old {}", stale.display()))?;
        }
    }
    Ok(bench)
}

/// Marks each setting dominated by those of its scene and group that are faster beyond the
/// noise (their slowest frame before its fastest) and at least as accurate (RMSE, which does
/// not vary between runs). Two settings whose frame ranges overlap are never ranked by speed: on
/// these hosts a few percent on one sample is noise.
fn mark_dominated(trades: &mut [Trade]) {
    let marks: Vec<Vec<String>> = trades
        .iter()
        .map(|a| {
            trades
                .iter()
                .filter(|b| b.group == a.group && b.frame.clearly_below(&a.frame) && b.error.rmse <= a.error.rmse)
                .map(|b| b.setting.clone())
                .collect()
        })
        .collect();
    for (t, m) in trades.iter_mut().zip(marks) {
        t.dominated_by = m;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::compare::Stats;

    fn trade(name: &str, min: f64, max: f64, rmse: f64) -> Trade {
        Trade {
            scene: "x".into(),
            group: "g",
            setting: name.into(),
            frame: Spread { median: (min + max) / 2.0, min, max },
            error: Stats { pixels: 1, over_1: 0, over_2: 0, max_abs: 0, rmse, object_mismatch: 0 },
            dominated_by: vec![],
        }
    }

    #[test]
    fn domination_needs_both_axes() {
        let mut v = vec![
            trade("fast-bad", 1.0, 1.2, 5.0),
            trade("slow-good", 3.0, 3.3, 1.0),
            trade("slow-bad", 3.0, 3.3, 6.0),
            trade("same", 1.0, 1.2, 5.0),
        ];
        mark_dominated(&mut v);
        assert!(v[0].dominated_by.is_empty() && v[1].dominated_by.is_empty() && v[3].dominated_by.is_empty());
        // slow-good is more accurate but not faster beyond the noise: it does not dominate.
        assert_eq!(v[2].dominated_by, ["fast-bad", "same"]);
    }

    #[test]
    fn overlapping_times_never_dominate() {
        // "quick" has the faster median and the lower error, but its range overlaps "noisy"'s.
        let mut v = vec![trade("quick", 1.00, 1.06, 1.0), trade("noisy", 1.05, 1.10, 2.0)];
        mark_dominated(&mut v);
        assert!(v.iter().all(|t| t.dominated_by.is_empty()));
        // Beyond the noise, the same pair is ranked.
        v[1].frame = Spread { median: 1.08, min: 1.07, max: 1.10 };
        mark_dominated(&mut v);
        assert_eq!(v[1].dominated_by, ["quick"]);
        assert!(v[0].dominated_by.is_empty());
    }

    #[test]
    fn spread_is_median_and_range() {
        let s = Spread::of(vec![0.3, 0.1, 0.2, 0.5, 0.4]);
        assert_eq!((s.median, s.min, s.max), (0.3, 0.1, 0.5));
    }
}
