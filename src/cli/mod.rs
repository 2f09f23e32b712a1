//! The `vkray` command line.

use crate::gpu::list_devices;

mod animate;
mod bench;
mod compare;
mod probe;
mod render;
mod render_flags;
mod view;
use anyhow::Result;
use clap::{Parser, Subcommand};
use std::process::ExitCode;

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

#[derive(Subcommand)]
enum Command {
    /// Render one frame of a scene to a PNG file.
    Render(render::RenderArgs),
    /// Closest hits of rays (RAYS.json: [{"origin": [..], "direction": [..]}]) as JSON on stdout.
    Probe(probe::ProbeArgs),
    /// Compare two PNG images: RMSE, PSNR, max error, share of pixels off by > 1/255 and > 2/255.
    Compare(compare::CompareArgs),
    /// Open a window on the scene: drag to orbit, wheel to zoom, right-drag to pan, space to play,
    /// s to save the frame, c to print the camera; the scene file is watched and reloaded.
    View(view::ViewArgs),
    /// Render a frame range to a video (ffmpeg), GIF, APNG or PNG files; or mux finished frames.
    Animate(animate::AnimateArgs),
    /// Speed against error: time per frame per backend, and every setting's time and error
    /// against a converged CPU f64 reference; writes bench.md, bench.csv and bench.png.
    Bench(bench::BenchArgs),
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
            eprintln!("vkray: error: {}", describe_error(&e));
            ExitCode::FAILURE
        }
    }
}

/// An error and its causes, "what: why: why", each cause only where the text before does not
/// already say it (a cause a message quotes, such as an OS error, is not said twice).
pub fn describe_error(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let part = cause.to_string();
        if text.is_empty() {
            text = part;
        } else if !text.contains(&part) {
            text = format!("{text}: {part}");
        }
    }
    text
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Info => info(),
        Command::Animate(a) => animate::run(a),
        Command::View(a) => view::run(a),
        Command::Bench(a) => bench::run(a),
        Command::Probe(a) => probe::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Render(a) => render::run(a),
    }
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
        println!("   {}", d.ray_query.describe());
        println!("   {}", d.float_controls.describe());
        println!(
            "   maxMemoryAllocationSize {} MiB, device memory {} MiB, render targets up to {} MiB each (larger frames render in tiles)",
            d.max_allocation.min(u64::MAX >> 1) >> 20,
            d.device_memory >> 20,
            d.target_limit() >> 20
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_cause_the_message_already_quotes_is_not_said_twice() {
        let os = std::io::Error::new(std::io::ErrorKind::NotFound, "No such file or directory (os error 2)");
        let quoted = anyhow::Error::new(crate::scene::SceneError::Io { file: "a.json".into(), source: os });
        assert_eq!(super::describe_error(&quoted), "a.json: cannot read scene: No such file or directory (os error 2)");
        let chained = anyhow::anyhow!("disk full").context("writing a.png");
        assert_eq!(super::describe_error(&chained), "writing a.png: disk full");
    }
}
