//! The `vkray` command line.

use crate::backend::{self, BackendChoice, Precision, RenderOptions};
use crate::gpu::{list_devices, ContextOptions};
use crate::image_out::write_png_atomic;
use crate::scene::{load_scene, TriangleTest};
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

#[derive(Clone, Copy, ValueEnum)]
enum TriangleFlag {
    Algebraic,
    Geometric,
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
        #[arg(long)]
        width: Option<u32>,
        #[arg(long)]
        height: Option<u32>,
        /// auto: the GPU kernel, or the CPU reference when no Vulkan device exists.
        #[arg(long, value_enum, default_value = "auto")]
        backend: BackendChoice,
        /// Working precision of the CPU reference.
        #[arg(long, value_enum, default_value = "f32")]
        precision: Precision,
        /// Animation frame number.
        #[arg(long, default_value_t = 0)]
        frame: u32,
        /// Threads of the CPU backend (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Vulkan device: an index from `vkray info` or part of its name.
        #[arg(long)]
        device: Option<String>,
        /// Triangle test (overrides the scene's vkray.triangle).
        #[arg(long, value_enum)]
        triangle: Option<TriangleFlag>,
    },
    /// List Vulkan devices and their limits.
    Info,
}

pub fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("vkray: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Info => info(),
        Command::Render {
            scene,
            output,
            width,
            height,
            backend,
            precision,
            frame,
            threads,
            device,
            triangle,
        } => {
            let mut s = load_scene(&scene)?;
            for w in &s.warnings {
                eprintln!("vkray: warning: {w}");
            }
            let max = crate::scene::load::MAX_SIDE as u32;
            for (name, v) in [("--width", width), ("--height", height)] {
                if let Some(v) = v {
                    anyhow::ensure!(
                        (1..=max).contains(&v),
                        "{name} must be in 1..={max}, got {v}"
                    );
                }
            }
            if threads == Some(0) {
                anyhow::bail!("--threads must be at least 1");
            }
            s.settings.width = width.unwrap_or(s.settings.width);
            s.settings.height = height.unwrap_or(s.settings.height);
            if let Some(t) = triangle {
                s.settings.triangle = match t {
                    TriangleFlag::Algebraic => TriangleTest::Algebraic,
                    TriangleFlag::Geometric => TriangleTest::Geometric,
                };
            }
            let opts = RenderOptions {
                backend,
                precision,
                frame,
                threads,
                gpu: ContextOptions {
                    device,
                    ..Default::default()
                },
            };
            let start = Instant::now();
            let rendered = backend::render(&s, &opts)?;
            let elapsed = start.elapsed();
            if let Some(why) = &rendered.fallback {
                eprintln!("vkray: {why}");
                eprintln!("vkray: falling back to the CPU backend");
            }
            write_png_atomic(&rendered.frame.to_rgba8(), &output)
                .with_context(|| format!("writing {}", output.display()))?;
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

fn info() -> Result<()> {
    let devices = list_devices()?;
    if devices.is_empty() {
        println!("no Vulkan devices (install mesa-vulkan-drivers for lavapipe)");
    }
    for d in devices {
        println!(
            "{}: {} ({:?}), Vulkan {}, driver {}",
            d.index, d.name, d.kind, d.api, d.driver
        );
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
