//! The flags every rendering command shares (`render`, `animate`): they override the scene's
//! `vkray` block and choose the backend.

use crate::gpu::ContextOptions;
use crate::render::backend::{BackendChoice, CpuPath, Precision, RenderOptions};
use crate::scene::{Accel, PipelineChoice, Scene, ShadowPattern, SoftShadows, TriangleTest};
use anyhow::Result;
use clap::Args;

#[derive(Debug, Clone, Args)]
pub struct RenderFlags {
    /// Image width in pixels (overrides the scene's vkray.width; default 800).
    #[arg(long, allow_negative_numbers = true, value_parser = side())]
    pub width: Option<u32>,
    /// Image height in pixels (overrides the scene's vkray.height; default 600).
    #[arg(long, allow_negative_numbers = true, value_parser = side())]
    pub height: Option<u32>,
    /// auto (the default): the GPU kernel on a GPU; the CPU reference where the only Vulkan device
    /// is a CPU driver (lavapipe) or none exists.
    #[arg(long, value_enum)]
    pub backend: Option<BackendChoice>,
    /// Working precision (default f32): the CPU reference, or the GPU kernel's double build
    /// (shaderFloat64).
    #[arg(long, value_enum)]
    pub precision: Option<Precision>,
    /// Threads of the CPU backend (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// How the CPU backend finds hits: packet (the default), eight paths of a tile at once
    /// through its four-wide tree with four-lane node and triangle tests; simd, the same tests one
    /// ray at a time; plain, the same tree a lane at a time; binary, the kernel's binary tree. The
    /// same image on each, for measurement.
    #[arg(long, value_enum)]
    pub cpu_path: Option<CpuPath>,
    /// Vulkan device: an index from `vkray info` or part of its name.
    #[arg(long)]
    pub device: Option<String>,
    /// Triangle test (overrides the scene's vkray.triangle).
    #[arg(long, value_enum)]
    pub triangle: Option<TriangleTest>,
    /// Acceleration: bvh (the default); none, every ray tests every primitive (the same image,
    /// for measurement); hw, the device's acceleration structures and ray queries (GPU f32, a
    /// device with VK_KHR_ray_query); hw-exact, the same with every primitive resolved by vkray's
    /// own tests (the bvh image bit for bit). Overrides the scene's vkray.accel.
    #[arg(long, value_enum)]
    pub accel: Option<Accel>,
    /// GPU pipeline: specialised to what the scene uses (the default) or generic, every path kept
    /// (the same image, for measurement; overrides the scene's vkray.pipeline).
    #[arg(long, value_enum)]
    pub pipeline: Option<PipelineChoice>,
    /// Soft shadows: K x K shadow rays per light, optionally with a pattern
    /// (grid, jittered, sphereAngles, sphereSolidAngle), e.g. `5:jittered`; 0 for hard shadows.
    #[arg(long, value_name = "K[:PATTERN]", value_parser = parse_soft_shadows)]
    pub soft_shadows: Option<(u32, Option<ShadowPattern>)>,
    /// Camera samples per pixel: stratified jitter over the pixel (overrides vkray.spp; 1, the
    /// default, traces the pixel centre as the assignment does).
    #[arg(long)]
    pub spp: Option<u32>,
    /// Print the wall time of each phase (load, flatten and BVH build, device, upload, render,
    /// write) and the BVH's size to stderr.
    #[arg(long)]
    pub timings: bool,
    /// No progress display (it is drawn only when stderr is a terminal anyway).
    #[arg(short, long)]
    pub quiet: bool,
}

impl RenderFlags {
    /// Checks the flags and writes them into the scene's settings.
    pub fn apply(&self, s: &mut Scene) -> Result<()> {
        let max = crate::scene::load::MAX_SIDE as u32;
        for (name, v) in [("--width", self.width), ("--height", self.height)] {
            if let Some(v) = v {
                anyhow::ensure!((1..=max).contains(&v), "{name} must be in 1..={max}, got {v}");
            }
        }
        if let Some(n) = self.spp {
            let most = crate::scene::load::MAX_SPP;
            anyhow::ensure!((1..=most).contains(&n), "--spp must be in 1..={most}, got {n}");
            s.settings.spp = n;
        }
        if self.threads == Some(0) {
            anyhow::bail!("--threads must be at least 1");
        }
        if self.cpu_path.is_some() && self.backend == Some(BackendChoice::Gpu) {
            anyhow::bail!("--cpu-path chooses how the CPU backend traces; it does nothing with --backend gpu");
        }
        if let Some(want) = &self.device {
            check_device(want)?;
        }
        s.settings.width = self.width.unwrap_or(s.settings.width);
        s.settings.height = self.height.unwrap_or(s.settings.height);
        s.settings.triangle = self.triangle.unwrap_or(s.settings.triangle);
        s.settings.accel = self.accel.unwrap_or(s.settings.accel);
        s.settings.pipeline = self.pipeline.unwrap_or(s.settings.pipeline);
        if let Some((k, pattern)) = self.soft_shadows {
            s.settings.soft_shadows = (k > 0).then(|| {
                let base = s.settings.soft_shadows.unwrap_or(SoftShadows::DEFAULT);
                SoftShadows { samples: k, pattern: pattern.unwrap_or(base.pattern), ..base }
            });
        }
        Ok(())
    }

    /// The flags given that change how frames render (all but `--quiet`): what `animate
    /// --from-frames`, which renders nothing, refuses.
    pub fn given(&self) -> Vec<&'static str> {
        let given = [
            ("--width", self.width.is_some()),
            ("--height", self.height.is_some()),
            ("--backend", self.backend.is_some()),
            ("--precision", self.precision.is_some()),
            ("--threads", self.threads.is_some()),
            ("--cpu-path", self.cpu_path.is_some()),
            ("--device", self.device.is_some()),
            ("--triangle", self.triangle.is_some()),
            ("--accel", self.accel.is_some()),
            ("--pipeline", self.pipeline.is_some()),
            ("--soft-shadows", self.soft_shadows.is_some()),
            ("--spp", self.spp.is_some()),
            ("--timings", self.timings),
        ];
        given.into_iter().filter(|&(_, on)| on).map(|(flag, _)| flag).collect()
    }

    pub fn options(&self, frame: u32, env: &crate::settings::EnvSettings) -> RenderOptions {
        RenderOptions {
            backend: self.backend.unwrap_or(BackendChoice::Auto),
            precision: self.precision.unwrap_or(Precision::F32),
            frame,
            threads: self.threads.map(threads_on_this_machine),
            cpu_path: self.cpu_path.unwrap_or(CpuPath::Packet),
            gpu: ContextOptions { device: self.device.clone(), env: env.clone(), ..Default::default() },
            outputs: crate::frame::Outputs::IMAGE,
        }
    }
}

pub fn parse_soft_shadows(arg: &str) -> Result<(u32, Option<ShadowPattern>), String> {
    let (k, pattern) = match arg.split_once(':') {
        Some((k, p)) => (k, Some(p)),
        None => (arg, None),
    };
    let k: u32 = k.parse().map_err(|_| format!("K must be a whole number, got {k:?}"))?;
    if k > SoftShadows::MAX_SAMPLES {
        return Err(format!("K must be at most {} (K x K rays per light), got {k}", SoftShadows::MAX_SAMPLES));
    }
    let pattern = match pattern {
        None => None,
        Some(p) => match ShadowPattern::NAMES.iter().find(|(name, _)| *name == p) {
            Some((_, v)) => Some(*v),
            None => {
                let names: Vec<&str> = ShadowPattern::NAMES.iter().map(|(n, _)| *n).collect();
                return Err(format!("unknown pattern {p:?}; expected one of {}", names.join(", ")));
            }
        },
    };
    Ok((k, pattern))
}

/// A `--device` that names no device is refused whatever the backend (the CPU backend opens none,
/// so it is checked here, against the devices `vkray info` lists).
pub fn check_device(want: &str) -> Result<()> {
    let devices =
        crate::gpu::list_devices().map_err(|e| e.context(format!("--device {want:?}: listing the Vulkan devices")))?;
    crate::gpu::device_choice::check_named(want, &devices)
}

/// A frame side as clap reads it: 1..=MAX_SIDE, so `--width -5` and `--width=0` are told the range
/// that holds, not u32's.
pub fn side() -> clap::builder::RangedI64ValueParser<u32> {
    clap::value_parser!(u32).range(1..=crate::scene::load::MAX_SIDE as i64)
}

/// `--threads N` above the machine's cores runs on the cores: more threads only share them (1,000
/// threads took 1.19 s to start against 0.003 s), so the rest are not started, and stderr says so.
fn threads_on_this_machine(asked: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if asked > cores {
        eprintln!("vkray: --threads {asked}: this machine runs {cores} at once; using {cores}");
        return cores;
    }
    asked
}
