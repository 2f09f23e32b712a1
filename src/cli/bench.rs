//! `vkray bench`: the command line of src/bench.

use anyhow::Result;
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct BenchArgs {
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
    /// Width of every measured frame.
    #[arg(long, default_value_t = 640, allow_negative_numbers = true, value_parser = crate::cli::render_flags::side())]
    width: u32,
    /// Height of every measured frame.
    #[arg(long, default_value_t = 480, allow_negative_numbers = true, value_parser = crate::cli::render_flags::side())]
    height: u32,
    /// Vulkan device: an index from `vkray info` or part of its name.
    #[arg(long)]
    device: Option<String>,
    /// No progress display (it is drawn only when stderr is a terminal anyway).
    #[arg(short, long)]
    quiet: bool,
}

pub fn run(a: BenchArgs, env: &crate::settings::EnvSettings) -> Result<()> {
    let BenchArgs { scenes, out, quick, backends_only, width, height, device, quiet } = a;
    if let Some(want) = &device {
        crate::cli::render_flags::check_device(want)?;
    }
    // Said before any work, in words ("File exists" was the OS's).
    anyhow::ensure!(
        !out.exists() || out.is_dir(),
        "--out {}: exists and is not a folder; --out names the folder bench writes bench.md and bench.csv into",
        out.display()
    );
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
        env: env.clone(),
    };
    let b = crate::bench::run(&opts)?;
    crate::cli::stdout::say(format_args!(
        "{} scenes on {} at {width}x{height} -> {}/bench.md, bench.csv{}",
        b.scenes.len(),
        b.device,
        out.display(),
        if backends_only { "" } else { ", bench.png" }
    ))?;
    Ok(())
}
