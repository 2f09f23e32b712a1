//! `vkray info`: the Vulkan devices and their limits; with `--kernels SCENE`, what the chosen
//! device's compiler makes of the render kernels that scene would run (gpu/kernel_stats.rs).

use super::render_flags::parse_soft_shadows;
use crate::flat::SceneData;
use crate::frame::Outputs;
use crate::gpu::kernel_stats::Executable;
use crate::gpu::{list_devices, Context, ContextOptions, RenderKernel};
use crate::scene::{load_scene_warning, Accel, Scene, ShadowPattern, SoftShadows};
use anyhow::Result;
use clap::Args;
use std::io::Write;
use std::path::PathBuf;
use std::sync::Arc;

#[derive(Args)]
pub struct InfoArgs {
    /// Compile the render kernels SCENE would run (f32, f64 where the device has shaderFloat64,
    /// and the ray-query kernel where it has ray queries) on the device and print its compiler's
    /// statistics for each (VK_KHR_pipeline_executable_properties: registers, spills, scratch,
    /// occupancy, as the driver reports them).
    #[arg(long, value_name = "SCENE")]
    kernels: Option<PathBuf>,
    /// Vulkan device for --kernels: an index from `vkray info` or part of its name.
    #[arg(long, requires = "kernels")]
    device: Option<String>,
    /// Soft shadows for --kernels (K[:PATTERN], as `vkray render` takes them).
    #[arg(long, value_name = "K[:PATTERN]", value_parser = parse_soft_shadows, requires = "kernels")]
    soft_shadows: Option<(u32, Option<ShadowPattern>)>,
    /// With --kernels: print the statistics as JSON instead of text.
    #[arg(long, requires = "kernels")]
    json: bool,
}

pub fn run(a: InfoArgs, env: &crate::settings::EnvSettings) -> Result<()> {
    match &a.kernels {
        Some(scene) => kernels(&a, scene, env),
        None => devices(),
    }
}

fn devices() -> Result<()> {
    let devices = list_devices()?;
    let mut out = std::io::stdout().lock();
    if devices.is_empty() {
        writeln!(out, "no Vulkan devices (install mesa-vulkan-drivers for lavapipe)")?;
    }
    for d in devices {
        let unsupported = if !d.supported {
            " - unsupported: vkray needs Vulkan 1.1"
        } else if d.is_null_device() {
            " - a null device (RADV_FORCE_FAMILY): compiles kernels for --kernels, renders nothing"
        } else {
            ""
        };
        writeln!(out, "{}: {} ({:?}), Vulkan {}, driver {}{unsupported}", d.index, d.name, d.kind, d.api, d.driver)?;
        writeln!(
            out,
            "   shaderFloat64 {}, subgroup {}, maxStorageBufferRange {} MiB, push constants {} B, workgroup invocations {}, workgroup count {:?}, host-visible device-local memory {}",
            d.float64,
            d.subgroup_size,
            d.max_storage_buffer_range >> 20,
            d.max_push_constants,
            d.max_workgroup_invocations,
            d.max_workgroup_count,
            d.host_visible_device_local
        )?;
        writeln!(out, "   {}", d.ray_query.describe())?;
        writeln!(out, "   {}", d.float_controls.describe())?;
        let stats = if d.kernel_statistics {
            "kernel statistics yes (vkray info --kernels SCENE)"
        } else {
            "kernel statistics no (no VK_KHR_pipeline_executable_properties)"
        };
        writeln!(out, "   {stats}")?;
        let floor = crate::gpu::band::floor(&d);
        let resident = match d.resident_lanes {
            Some(n) => format!("{n} invocations resident at once (its driver's shader-core properties)"),
            None => "resident invocations not reported".to_string(),
        };
        let floor = if floor == 1 {
            "no floor under a submission's band (a CPU driver)".to_string()
        } else {
            format!("a submission's band has at least {floor} pixels")
        };
        writeln!(out, "   {resident}; {floor}")?;
        writeln!(
            out,
            "   maxMemoryAllocationSize {} MiB, device memory {} MiB, render targets up to {} MiB each (larger frames render in tiles)",
            d.max_allocation.min(u64::MAX >> 1) >> 20,
            d.device_memory >> 20,
            d.target_limit() >> 20
        )?;
    }
    Ok(())
}

/// One kernel the scene would run, and what the compiler reported for it.
struct Compiled {
    kernel: &'static str,
    precision: &'static str,
    accel: &'static str,
    executables: Vec<Executable>,
}

fn kernels(a: &InfoArgs, path: &std::path::Path, env: &crate::settings::EnvSettings) -> Result<()> {
    let mut scene = load_scene_warning(path)?;
    if let Some((k, pattern)) = a.soft_shadows {
        scene.settings.soft_shadows = (k > 0).then(|| {
            let base = scene.settings.soft_shadows.unwrap_or(SoftShadows::DEFAULT);
            SoftShadows { samples: k, pattern: pattern.unwrap_or(base.pattern), ..base }
        });
    }
    let options =
        ContextOptions { device: a.device.clone(), kernel_statistics: true, env: env.clone(), ..Default::default() };
    let ctx = Context::new(&options)?;
    let device = ctx.info.clone();
    let mut compiled = vec![];
    if !device.kernel_statistics {
        if a.json {
            crate::cli::stdout::say(format_args!(
                "{}",
                serde_json::json!({ "device": device.name, "statistics": false, "kernels": [] })
            ))?;
        } else {
            crate::cli::stdout::say(format_args!(
                "{}: no kernel statistics (the device does not offer VK_KHR_pipeline_executable_properties)",
                device.name
            ))?;
        }
        return Ok(());
    }
    // The kernels' own traversal: the scene's setting unless it asks for the device's.
    let own = if scene.settings.accel.is_hardware() { Accel::Bvh } else { scene.settings.accel };
    let accel_name = |a: Accel| if a == Accel::None { "none" } else { "bvh" };
    scene.settings.accel = own;
    compiled.push(compile::<f32>(&ctx, &scene, "f32", accel_name(own))?);
    if device.float64 {
        compiled.push(compile::<f64>(&ctx, &scene, "f64", accel_name(own))?);
    }
    if device.ray_query.supported() {
        let rq = Context::new(&ContextOptions { ray_query: true, ..options })?;
        scene.settings.accel = Accel::Hw;
        compiled.push(compile::<f32>(&rq, &scene, "f32", "hw")?);
    }
    let mut out = std::io::stdout().lock();
    if a.json {
        let kernels: Vec<_> = compiled
            .iter()
            .map(|c| {
                let executables: Vec<_> = c
                    .executables
                    .iter()
                    .map(|e| {
                        let stats: serde_json::Map<String, serde_json::Value> =
                            e.statistics.iter().map(|(n, v)| (n.clone(), serde_json::json!(v.as_f64()))).collect();
                        serde_json::json!({
                            "name": e.name, "description": e.description,
                            "subgroup_size": e.subgroup_size, "statistics": stats,
                        })
                    })
                    .collect();
                serde_json::json!({
                    "kernel": c.kernel, "precision": c.precision, "accel": c.accel, "executables": executables,
                })
            })
            .collect();
        let doc = serde_json::json!({ "device": device.name, "statistics": true, "kernels": kernels });
        writeln!(out, "{doc}")?;
        return Ok(());
    }
    writeln!(out, "{} ({}), {}:", device.name, device.driver, path.display())?;
    for c in &compiled {
        for e in &c.executables {
            writeln!(out, "{} ({}, {}): {}, subgroup {}", c.kernel, c.precision, c.accel, e.name, e.subgroup_size)?;
            let line: Vec<String> = e.statistics.iter().map(|(n, v)| format!("{n} {v}")).collect();
            writeln!(out, "   {}", line.join(", "))?;
        }
    }
    Ok(())
}

fn compile<R: crate::gpu::pack::KernelReal>(
    ctx: &Arc<Context>,
    scene: &Scene,
    precision: &'static str,
    accel: &'static str,
) -> Result<Compiled> {
    let data = SceneData::<R>::new(scene, scene.settings.width, scene.settings.height);
    let loop_cap = crate::gpu::loop_budget::loop_cap(&ctx.info);
    let lanes = crate::gpu::lane_work::pixels_per_lane(&ctx.info, None, ctx.pixels_per_lane.as_deref())?;
    let traversal = crate::gpu::traversal::Traversal::for_device(&ctx.info);
    let k = RenderKernel::for_scene(&data, loop_cap, lanes, Outputs::IMAGE, traversal);
    let executables = ctx.kernel_statistics(&k.key, k.spv, k.sets, k.push_size)?;
    Ok(Compiled { kernel: k.key.kernel, precision, accel, executables })
}
