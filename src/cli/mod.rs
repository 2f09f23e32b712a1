//! The `vkray` command line.

use crate::backend::{self, Precision, RenderOptions};
use crate::gpu::{list_devices, ContextOptions};
use crate::image_out::write_png_atomic;
use crate::scene::load_scene;
use render_flags::RenderFlags;

mod animate;
mod render_flags;
mod view;
use anyhow::{Context as _, Result};
use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(Parser)]
#[command(
    name = "vkray",
    version,
    about = "Whitted-style ray tracer for COS 426 scenes: Vulkan compute kernel with a scalar Rust reference"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum ProbeBackend {
    Cpu,
    Gpu,
}

#[derive(Subcommand)]
enum Command {
    /// Render one frame of a scene to a PNG file.
    Render {
        /// Scene file (COS 426 JSON).
        scene: PathBuf,
        /// Output PNG (written atomically).
        #[arg(short, long)]
        output: PathBuf,
        /// Animation frame number.
        #[arg(long, default_value_t = 0)]
        frame: u32,
        /// Per-pixel debug outputs written beside the image as OpenEXR (OUTPUT.object.exr,
        /// .depth.exr, .normal.exr): what the primary ray met, the same on both backends.
        #[arg(long, value_enum, value_delimiter = ',', value_name = "object,depth,normal")]
        aov: Vec<crate::aov::Aov>,
        #[command(flatten)]
        flags: RenderFlags,
    },
    /// Closest hits of rays (RAYS.json: [{"origin": [..], "direction": [..]}]) as JSON on stdout.
    Probe {
        scene: PathBuf,
        #[arg(long)]
        rays: PathBuf,
        /// cpu, or gpu (the renderer's own intersection code in the f32 kernel).
        #[arg(long, value_enum, default_value = "cpu")]
        backend: ProbeBackend,
        /// Default: f64 on the CPU, f32 (the kernel's) on the GPU.
        #[arg(long, value_enum)]
        precision: Option<Precision>,
        #[arg(long, value_enum)]
        triangle: Option<render_flags::TriangleFlag>,
        /// Smallest accepted t (default: the scene's eps; 0 for rays spawned by offset origins).
        #[arg(long)]
        t_min: Option<f64>,
        #[arg(long, default_value_t = 0)]
        frame: u32,
        #[arg(long)]
        device: Option<String>,
    },
    /// Compare two PNG images: RMSE, PSNR, max error, share of pixels off by > 1/255 and > 2/255.
    Compare {
        a: PathBuf,
        b: PathBuf,
        /// Write |a - b| amplified 16x here.
        #[arg(long)]
        diff: Option<PathBuf>,
    },
    /// Open a window on the scene: drag to orbit, wheel to zoom, right-drag to pan, space to play,
    /// s to save the frame, c to print the camera; the scene file is watched and reloaded.
    View(view::ViewArgs),
    /// Render a frame range to a video (ffmpeg), GIF, APNG or PNG files; or mux finished frames.
    Animate(animate::AnimateArgs),
    /// Speed against error: time per frame per backend, and every setting's time and error
    /// against a converged CPU f64 reference; writes bench.md, bench.csv and bench.png.
    Bench {
        /// Scenes (default: scenes/default.json and scenes/bunny.json).
        scenes: Vec<PathBuf>,
        /// Output folder.
        #[arg(long, default_value = "bench")]
        out: PathBuf,
        /// Three repeats instead of five and fewer settings, for a quick look.
        #[arg(long)]
        quick: bool,
        /// Only the backends' times (whole process and steady frame): no settings, no
        /// references, no plot.
        #[arg(long)]
        backends_only: bool,
        #[arg(long, default_value_t = 640)]
        width: u32,
        #[arg(long, default_value_t = 480)]
        height: u32,
        /// Vulkan device: an index from `vkray info` or part of its name.
        #[arg(long)]
        device: Option<String>,
        #[arg(short, long)]
        quiet: bool,
    },
    /// List Vulkan devices and their limits.
    Info,
}

pub fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) if e.downcast_ref::<animate::Interrupted>().is_some() => {
            eprintln!("vkray: {e:#}");
            ExitCode::from(130)
        }
        Err(e) => {
            eprintln!("vkray: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Info => info(),
        Command::Animate(a) => animate::run(a),
        Command::View(a) => view::run(a),
        Command::Bench { scenes, out, quick, backends_only, width, height, device, quiet } => {
            let max = crate::scene::load::MAX_SIDE as u32;
            anyhow::ensure!(
                (1..=max).contains(&width) && (1..=max).contains(&height),
                "--width and --height must be in 1..={max}"
            );
            let scenes = if scenes.is_empty() {
                vec![PathBuf::from("scenes/default.json"), PathBuf::from("scenes/bunny.json")]
            } else {
                scenes
            };
            let opts = crate::bench::BenchOptions {
                scenes,
                out: out.clone(),
                quick,
                backends_only,
                width,
                height,
                device,
                quiet,
            };
            let b = crate::bench::run(&opts)?;
            println!(
                "{} scenes on {} at {width}x{height} -> {}/bench.md, bench.csv{}",
                b.scenes.len(),
                b.device,
                out.display(),
                if backends_only { "" } else { ", bench.png" }
            );
            Ok(())
        }
        Command::Probe { scene, rays, backend, precision, triangle, t_min, frame, device } => {
            let mut s = load_scene(&scene)?;
            for w in &s.warnings {
                eprintln!("vkray: warning: {w}");
            }
            if let Some(t) = triangle {
                s.settings.triangle = t.test();
            }
            let rays = crate::probe::read_rays(&rays)?;
            let ctx = match backend {
                ProbeBackend::Gpu => Some(crate::gpu::Context::new(&ContextOptions { device, ..Default::default() })?),
                ProbeBackend::Cpu => None,
            };
            let precision = precision.unwrap_or(if ctx.is_some() { Precision::F32 } else { Precision::F64 });
            let hits = crate::probe::probe(&s, &rays, ctx.as_ref(), precision, t_min, frame)?;
            println!("{}", serde_json::to_string_pretty(&hits)?);
            Ok(())
        }
        Command::Compare { a, b, diff } => {
            let open = |p: &PathBuf| -> Result<image::RgbaImage> {
                crate::image_out::read_rgba8(p).with_context(|| format!("{}: cannot read image", p.display()))
            };
            let (ia, ib) = (open(&a)?, open(&b)?);
            anyhow::ensure!(
                ia.dimensions() == ib.dimensions(),
                "{} is {}x{} but {} is {}x{}",
                a.display(),
                ia.width(),
                ia.height(),
                b.display(),
                ib.width(),
                ib.height()
            );
            let s = crate::compare::compare_images(&ia, &ib);
            println!(
                "RMSE {:.4}/255, PSNR {:.2} dB, max abs {}/255, >1/255 {:.4}%, >2/255 {:.4}% of {} px",
                s.rmse,
                s.psnr(),
                s.max_abs,
                100.0 * s.share_over_1(),
                100.0 * s.share_over_2(),
                s.pixels
            );
            if let Some(d) = diff {
                write_png_atomic(&crate::compare::diff_images(&ia, &ib), &d)?;
            }
            Ok(())
        }
        Command::Render { scene, output, frame, aov, flags } => {
            let load = Instant::now();
            let mut s = load_scene(&scene)?;
            let load = load.elapsed();
            for w in &s.warnings {
                eprintln!("vkray: warning: {w}");
            }
            flags.apply(&mut s)?;
            let opts = RenderOptions { outputs: crate::aov::outputs(&aov), ..flags.options(frame) };
            let start = Instant::now();
            let spinner = crate::progress::spinner(flags.quiet);
            spinner.set_message(format!("rendering {} at {}x{}", scene.display(), s.settings.width, s.settings.height));
            let rendered = backend::render(&s, &opts);
            spinner.finish_and_clear();
            let rendered = rendered?;
            let elapsed = start.elapsed();
            if let Some(why) = &rendered.fallback {
                eprintln!("vkray: {why}");
                eprintln!("vkray: falling back to the CPU backend");
            }
            if let (Some(why), false) = (&rendered.chosen, flags.quiet) {
                eprintln!("vkray: {why}");
            }
            if rendered.finished_on_cpu > 0 {
                eprintln!(
                    "vkray: {} pixels passed this driver's loop limit (lavapipe before Mesa 25) and were finished on the CPU",
                    rendered.finished_on_cpu
                );
            }
            let write = Instant::now();
            write_outputs(rendered.frame, &aov, &output)?;
            if flags.timings {
                let bvh = match rendered.bvh {
                    Some(b) => {
                        format!(
                            "; BVH {} nodes, {:.1} MiB, depth {}",
                            b.nodes,
                            b.bytes as f64 / (1 << 20) as f64,
                            b.depth
                        )
                    }
                    None => "; no BVH".into(),
                };
                eprintln!(
                    "vkray: timings: load {:.3} s, {}, write {:.3} s{bvh}",
                    load.as_secs_f64(),
                    rendered.phases,
                    write.elapsed().as_secs_f64()
                );
            }
            println!(
                "{}: {}x{} on {} in {:.3} s -> {}",
                scene.display(),
                s.settings.width,
                s.settings.height,
                rendered.device,
                elapsed.as_secs_f64(),
                output.display()
            );
            Ok(())
        }
    }
}

/// The image and its AOVs, each encoded on a thread of its own, then all committed (or none).
fn write_outputs(frame: crate::frame::Frame, aovs: &[crate::aov::Aov], output: &std::path::Path) -> Result<()> {
    let files = std::thread::scope(|scope| {
        let frame = &frame;
        let aov_jobs: Vec<_> =
            aovs.iter().map(|&a| scope.spawn(move || crate::aov::encode(frame, a, output))).collect();
        let image = crate::image_out::encode_png(&frame.rgba8, frame.width, frame.height, output);
        let mut files = vec![image];
        files.extend(aov_jobs.into_iter().map(|j| j.join().expect("an AOV encoder panicked")));
        files.into_iter().collect::<Result<Vec<_>>>()
    })
    .with_context(|| format!("writing {}", output.display()))?;
    crate::image_out::commit_all(files)
}

fn info() -> Result<()> {
    let devices = list_devices()?;
    if devices.is_empty() {
        println!("no Vulkan devices (install mesa-vulkan-drivers for lavapipe)");
    }
    for d in devices {
        let unsupported = if d.supported { "" } else { " - unsupported: vkray needs Vulkan 1.1" };
        println!("{}: {} ({:?}), Vulkan {}, driver {}{unsupported}", d.index, d.name, d.kind, d.api, d.driver);
        println!(
            "   shaderFloat64 {}, subgroup {}, maxStorageBufferRange {} MiB, push constants {} B, workgroup invocations {}, workgroup count {:?}, host-visible device-local memory {}",
            d.float64,
            d.subgroup_size,
            d.max_storage_buffer_range >> 20,
            d.max_push_constants,
            d.max_workgroup_invocations,
            d.max_workgroup_count,
            d.host_visible_device_local
        );
    }
    Ok(())
}
