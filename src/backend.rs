//! Choosing and running a backend: the GPU kernel (f32) or the CPU reference (f32 or f64).

use crate::gpu::{self, Context, ContextOptions, NoDevice};
use crate::image_out::Frame;
use crate::reference::{self, SceneData};
use crate::scene::Scene;
use anyhow::{bail, Result};
use std::sync::Arc;

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum BackendChoice {
    /// The GPU kernel, falling back to the CPU reference when no Vulkan device exists.
    Auto,
    Gpu,
    Cpu,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Precision {
    F32,
    F64,
}

#[derive(Debug, Clone)]
pub struct RenderOptions {
    pub backend: BackendChoice,
    pub precision: Precision,
    pub frame: u32,
    pub threads: Option<usize>,
    pub gpu: ContextOptions,
}

/// A finished render and where it ran.
pub struct Rendered {
    pub frame: Frame,
    pub device: String,
    /// Set when the GPU was asked for (auto) but could not be used.
    pub fallback: Option<String>,
}

pub fn render_cpu(scene: &Scene, precision: Precision, threads: Option<usize>) -> Result<Frame> {
    let (w, h) = (scene.settings.width, scene.settings.height);
    let run = || match precision {
        Precision::F32 => reference::render(&SceneData::<f32>::new(scene, w, h)),
        Precision::F64 => reference::render(&SceneData::<f64>::new(scene, w, h)),
    };
    Ok(match threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()?
            .install(run),
        None => run(),
    })
}

pub fn render_with_context(ctx: &Arc<Context>, scene: &Scene, frame: u32) -> Result<Frame> {
    let (w, h) = (scene.settings.width, scene.settings.height);
    gpu::render_gpu(ctx, &SceneData::<f32>::new(scene, w, h), frame)
}

pub fn render(scene: &Scene, opts: &RenderOptions) -> Result<Rendered> {
    let cpu_name = |p: Precision| {
        format!(
            "cpu reference ({}, {} threads)",
            if p == Precision::F32 { "f32" } else { "f64" },
            opts.threads.unwrap_or_else(rayon::current_num_threads)
        )
    };
    if opts.backend == BackendChoice::Cpu {
        let frame = render_cpu(scene, opts.precision, opts.threads)?;
        return Ok(Rendered {
            frame,
            device: cpu_name(opts.precision),
            fallback: None,
        });
    }
    if opts.precision == Precision::F64 {
        bail!("--precision f64 is not available on the GPU backend yet; use --backend cpu");
    }
    match Context::new(&opts.gpu) {
        Ok(ctx) => {
            let frame = render_with_context(&ctx, scene, opts.frame)?;
            Ok(Rendered {
                frame,
                device: format!("{} (gpu f32)", ctx.info.name),
                fallback: None,
            })
        }
        Err(e) if opts.backend == BackendChoice::Auto && e.downcast_ref::<NoDevice>().is_some() => {
            let frame = render_cpu(scene, Precision::F32, opts.threads)?;
            Ok(Rendered {
                frame,
                device: cpu_name(Precision::F32),
                fallback: Some(e.to_string()),
            })
        }
        Err(e) => Err(e),
    }
}
