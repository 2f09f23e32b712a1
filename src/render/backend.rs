//! Choosing and running a backend: the GPU kernel (f32) or the CPU reference (f32 or f64).

use crate::flat::SceneData;
use crate::frame::{Frame, Outputs};
use crate::gpu::{self, Context, ContextOptions, NoDevice};
use crate::render::cpu_renderer::CpuRenderer;
use crate::render::frame_renderer::FrameRenderer;
use crate::scene::Scene;
use anyhow::{bail, Result};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Wall time per phase of one render, in order (`vkray render --timings`).
#[derive(Debug, Default, Clone)]
pub struct Phases(pub Vec<(&'static str, Duration)>);

impl Phases {
    pub fn time<T>(&mut self, name: &'static str, f: impl FnOnce() -> T) -> T {
        let start = Instant::now();
        let out = f();
        self.0.push((name, start.elapsed()));
        out
    }

    pub fn get(&self, name: &str) -> Option<Duration> {
        self.0.iter().find(|(n, _)| *n == name).map(|(_, d)| *d)
    }
}

impl std::fmt::Display for Phases {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        let parts: Vec<String> = self.0.iter().map(|(n, d)| format!("{n} {:.3} s", d.as_secs_f64())).collect();
        write!(f, "{}", parts.join(", "))
    }
}

pub use crate::choices::{BackendChoice, CpuPath, Precision};

#[derive(Debug, Clone)]
pub struct RenderOptions {
    pub backend: BackendChoice,
    pub precision: Precision,
    pub frame: u32,
    pub threads: Option<usize>,
    /// How the CPU backend finds hits (the same image on each).
    pub cpu_path: CpuPath,
    pub gpu: ContextOptions,
    /// What each frame keeps beside its 8-bit colour.
    pub outputs: Outputs,
}

/// A finished render and where it ran.
pub struct Rendered {
    pub frame: Frame,
    pub device: String,
    /// Set when the GPU was asked for (auto) but could not be used.
    pub fallback: Option<String>,
    /// Set when auto chose the CPU backend over a CPU Vulkan driver: the line that says why.
    pub chosen: Option<String>,
    /// Pixels the GPU's loop cap stopped and the reference finished (a lavapipe before Mesa 25).
    pub finished_on_cpu: usize,
    pub phases: Phases,
    /// The flattened scene's BVH (None when not used).
    pub bvh: Option<BvhStats>,
}

/// The size of a scene's BVH, for `--timings`.
#[derive(Debug, Clone, Copy)]
pub struct BvhStats {
    pub nodes: usize,
    pub bytes: usize,
    pub depth: u32,
}

/// Scene data for one frame of an image of the scene's size.
pub fn scene_data<R: crate::real::Real>(scene: &Scene, frame: u32) -> SceneData<R> {
    let (w, h) = (scene.settings.width, scene.settings.height);
    let mut data = SceneData::<R>::new(scene, w, h);
    data.frame = frame;
    if scene.camera_motion.is_some() {
        data.set_camera(&scene.camera_at(frame).basis(w, h));
    }
    data
}

fn bvh_stats<R: crate::real::Real>(data: &SceneData<R>) -> Option<BvhStats> {
    data.use_bvh.then(|| BvhStats { nodes: data.bvh.nodes.len(), bytes: data.bvh.bytes(), depth: data.bvh.depth })
}

/// One frame, through the same `Source` an animation uses (its phases timed for `--timings`).
pub fn render(scene: &Scene, opts: &RenderOptions) -> Result<Rendered> {
    let mut phases = Phases::default();
    let mut source = Source::timed(scene, opts, &mut phases)?;
    let (frame, finished_on_cpu) = phases.time("render", || source.render_or_fall_back(scene, opts, opts.frame))?;
    let Source { device, fallback, chosen, bvh, .. } = source;
    Ok(Rendered { frame, device, fallback, chosen, finished_on_cpu, phases, bvh })
}

/// A renderer for a sequence of frames of one scene (`vkray render`, `animate`, `bench`), the
/// backend and precision chosen once here: the scene is flattened (and its BVH built) once; on
/// the GPU it is uploaded and the pipeline made once, and each frame only changes the push
/// constant (and, for a moving camera, the GLOBALS buffer).
pub struct Source {
    pub renderer: Box<dyn FrameRenderer>,
    pub device: String,
    /// Set when the GPU was asked for (auto) but could not be used.
    pub fallback: Option<String>,
    /// Set when auto chose the CPU backend over a CPU Vulkan driver: the line that says why.
    pub chosen: Option<String>,
    pub bvh: Option<BvhStats>,
    scene: Scene,
}

/// A GPU renderer at the scene's size and the BVH's size.
fn gpu_source<R: gpu::pack::KernelReal>(
    ctx: &Arc<Context>,
    scene: &Scene,
    outputs: Outputs,
    phases: &mut Phases,
) -> Result<(Box<dyn FrameRenderer>, Option<BvhStats>)> {
    let data = phases.time("flatten+bvh", || scene_data::<R>(scene, 0));
    let (bvh, (w, h)) = (bvh_stats(&data), (data.width, data.height));
    let renderer =
        phases.time("upload+pipeline", || gpu::open::open_gpu(ctx, data, outputs).and_then(|make| make(w, h)))?;
    Ok((renderer, bvh))
}

/// The CPU renderer on `pool` and the BVH's size (flattened on the pool: the BVH build uses the
/// threads the user gave).
fn cpu_source<R: crate::real::Real>(
    scene: &Scene,
    opts: &RenderOptions,
    pool: rayon::ThreadPool,
    phases: &mut Phases,
) -> (Box<dyn FrameRenderer>, Option<BvhStats>) {
    let outputs = opts.outputs;
    let data = pool.install(|| phases.time("flatten+bvh", || scene_data::<R>(scene, 0).with_cpu_tree(opts.cpu_path)));
    let bvh = bvh_stats(&data);
    (Box::new(CpuRenderer::new(data, pool, outputs)), bvh)
}

impl Source {
    pub fn new(scene: &Scene, opts: &RenderOptions) -> Result<Source> {
        Self::timed(scene, opts, &mut Phases::default())
    }

    /// As `new`, timing the device start, flattening (with the BVH) and upload into `phases`.
    pub fn timed(scene: &Scene, opts: &RenderOptions, phases: &mut Phases) -> Result<Source> {
        let (w, h) = (scene.settings.width, scene.settings.height);
        crate::render::host_memory::check_host_memory(w, h, opts.outputs, crate::render::host_memory::available())?;
        let threads = opts.threads.unwrap_or_else(rayon::current_num_threads);
        // The camera path only: the frames' primitives live in the flattened data.
        let camera_scene = Scene {
            path: scene.path.clone(),
            lights: vec![],
            objects: vec![],
            camera: scene.camera,
            camera_motion: scene.camera_motion.clone(),
            settings: scene.settings,
            warnings: vec![],
        };
        let cpu = |fallback: Option<String>, chosen: Option<String>, phases: &mut Phases| -> Result<Source> {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build()?;
            let (renderer, bvh) = match opts.precision {
                Precision::F32 => cpu_source::<f32>(scene, opts, pool, phases),
                Precision::F64 => cpu_source::<f64>(scene, opts, pool, phases),
            };
            let device = format!("cpu reference ({}, {threads} threads)", opts.precision.name());
            Ok(Source { renderer, device, fallback, chosen, bvh, scene: camera_scene.clone() })
        };
        // The hardware modes trace through the GPU's ray queries: asked for, they take the GPU
        // whatever auto would choose, and a device without them is an error naming what it lacks.
        let hardware = scene.settings.accel.is_hardware();
        if opts.backend == BackendChoice::Cpu {
            if hardware {
                bail!(
                    "{}: --accel {} traces through the GPU's ray queries, which the CPU backend has not; use --accel bvh or --backend gpu",
                    scene.path.display(),
                    scene.settings.accel.name()
                );
            }
            return cpu(None, None, phases);
        }
        if opts.backend == BackendChoice::Auto && !hardware {
            if let Some(why) = crate::render::auto_backend::no_gpu_here(
                opts.gpu.device.as_deref(),
                opts.gpu.env.auto_probe_vulkan,
                threads,
            ) {
                return cpu(None, Some(why), phases);
            }
        }
        // Auto without a named device declines a CPU driver as the context opens (one instance,
        // no logical device made): the CPU backend renders instead (crate::render::auto_backend).
        let auto = opts.backend == BackendChoice::Auto;
        let options = ContextOptions {
            decline_cpu_driver: auto
                && !hardware
                && crate::render::auto_backend::declines_cpu_driver(opts.gpu.device.as_deref()),
            ray_query: hardware,
            float64: opts.precision == Precision::F64,
            ..opts.gpu.clone()
        };
        let ctx = match phases.time("device", || Context::new(&options)) {
            Ok(ctx) => ctx,
            Err(e) if auto => match e.downcast_ref::<NoDevice>() {
                Some(NoDevice::OnlyCpuDriver(name)) => {
                    let why = crate::render::auto_backend::why_cpu(name, threads);
                    return cpu(None, Some(why), phases);
                }
                Some(_) => return cpu(Some(e.to_string()), None, phases),
                None => return Err(e),
            },
            Err(e) => return Err(e),
        };
        let made = match opts.precision {
            Precision::F32 => gpu_source::<f32>(&ctx, scene, opts.outputs, phases),
            Precision::F64 => gpu_source::<f64>(&ctx, scene, opts.outputs, phases),
        };
        match made {
            Ok((renderer, bvh)) => {
                let device = format!("{} (gpu {})", ctx.info.name, opts.precision.name());
                // Acceleration structures are f32: the f64 kernel traces its BVH, and says so.
                let chosen = (hardware && opts.precision == Precision::F64).then(|| {
                    format!(
                        "--accel {}: the f64 kernel traces its own BVH (acceleration structures are f32)",
                        scene.settings.accel.name()
                    )
                });
                Ok(Source { renderer, device, fallback: None, chosen, bvh, scene: camera_scene })
            }
            // A scene or frame past the device's buffer limit renders on the CPU when the user
            // did not ask for the GPU.
            Err(e) if opts.backend == BackendChoice::Auto && gpu::error::cpu_may_take_over(&e) => {
                cpu(Some(e.to_string()), None, &mut Phases::default())
            }
            Err(e) => Err(e),
        }
    }

    /// As `render`, but where the GPU is lost or hangs (`gpu::DeviceLost`) and the user did not
    /// ask for the GPU (`--backend auto`), the CPU backend takes over from this frame on (the
    /// scene is flattened again from `scene`) and `fallback` says why.
    pub fn render_or_fall_back(&mut self, scene: &Scene, opts: &RenderOptions, n: u32) -> Result<(Frame, usize)> {
        match self.render(n) {
            Err(e) if opts.backend == BackendChoice::Auto && gpu::error::cpu_may_take_over(&e) => {
                let cpu = RenderOptions { backend: BackendChoice::Cpu, ..opts.clone() };
                *self = Source { fallback: Some(format!("{e:#}")), ..Source::new(scene, &cpu)? };
                self.render(n)
            }
            r => r,
        }
    }

    /// Renders animation frame `n`; also returns how many pixels the CPU finished (a truncating
    /// lavapipe's loop cap).
    pub fn render(&mut self, n: u32) -> Result<(Frame, usize)> {
        if self.scene.camera_motion.is_some() {
            let (w, h) = self.renderer.size();
            self.renderer.set_camera(&self.scene.camera_at(n).basis(w, h))?;
        }
        self.renderer.render(n)
    }
}
