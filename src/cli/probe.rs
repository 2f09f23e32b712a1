//! `vkray probe`: closest hits of given rays, as JSON.

use crate::gpu::ContextOptions;
use crate::render::backend::Precision;
use crate::scene::load_scene_warning;
use anyhow::Result;
use clap::{Args, ValueEnum};
use std::path::PathBuf;

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ProbeBackend {
    Cpu,
    Gpu,
}

#[derive(Args)]
pub struct ProbeArgs {
    /// Scene file (COS 426 JSON).
    scene: PathBuf,
    /// The rays: a JSON list of {"origin": [x, y, z], "direction": [x, y, z]}.
    #[arg(long)]
    rays: PathBuf,
    /// cpu, or gpu (the renderer's own intersection code in the f32 kernel).
    #[arg(long, value_enum, default_value = "cpu")]
    backend: ProbeBackend,
    /// Default: f64 on the CPU, f32 (the kernel's) on the GPU.
    #[arg(long, value_enum)]
    precision: Option<Precision>,
    /// Triangle test (overrides the scene's vkray.triangle).
    #[arg(long, value_enum)]
    triangle: Option<crate::scene::TriangleTest>,
    /// Smallest accepted t (default: the scene's eps; 0 for rays spawned by offset origins).
    #[arg(long)]
    t_min: Option<f64>,
    /// Animation frame number (where the spheres are).
    #[arg(long, default_value_t = 0)]
    frame: u32,
    /// Vulkan device for --backend gpu: an index from `vkray info` or part of its name.
    #[arg(long)]
    device: Option<String>,
}

pub fn run(a: ProbeArgs, env: &crate::settings::EnvSettings) -> Result<()> {
    let ProbeArgs { scene, rays, backend, precision, triangle, t_min, frame, device } = a;
    if let Some(t) = t_min {
        // NaN fails every comparison, so every ray would miss; a negative t reaches behind the origin.
        anyhow::ensure!(t.is_finite() && t >= 0.0, "--t-min must be a finite number at least 0, got {t}");
    }
    if let Some(want) = &device {
        crate::cli::render_flags::check_device(want)?;
    }
    let mut s = load_scene_warning(&scene)?;
    if let Some(t) = triangle {
        s.settings.triangle = t;
    }
    let rays = crate::probe::read_rays(&rays)?;
    let ctx = match backend {
        ProbeBackend::Gpu => {
            Some(crate::gpu::Context::new(&ContextOptions { device, env: env.clone(), ..Default::default() })?)
        }
        ProbeBackend::Cpu => None,
    };
    let precision = precision.unwrap_or(if ctx.is_some() { Precision::F32 } else { Precision::F64 });
    let hits = crate::probe::probe(&s, &rays, ctx.as_ref(), precision, t_min, frame)?;
    crate::cli::stdout::say(format_args!("{}", serde_json::to_string_pretty(&hits)?))?;
    Ok(())
}
