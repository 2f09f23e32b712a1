//! The renderer: one scene on the device (uploaded once, its own descriptor set), the render
//! pipeline specialised to it (from the context's cache) and targets for its resolution. Each
//! frame only the push constant changes, so an animation pays for the upload and the pipeline
//! once.
//!
//! Over the 400 lines the project keeps to (not split yet, issue 34): the renderer's build, its
//! frames and its bands' submissions share its targets and descriptor sets.

use super::buffer::Buffer;
use super::context::Context;
use super::descriptor::DescriptorSet;
use super::device_scene::DeviceScene;
use super::pack::{spec_constants, KernelReal};
use super::pipeline::{Pipeline, PipelineKey};
use super::submit::{Stage, Stream};
use super::transfer::Output;
use super::traversal::Traversal;
use crate::flat::SceneData;
use crate::frame::Pixel;
use crate::frame::{Frame, Outputs};
use crate::layout::{set, target_binding, GpuPush, WORKGROUP};
use anyhow::{bail, Result};
use ash::vk;
use rayon::prelude::*;
use std::rc::Rc;
use std::sync::Arc;

pub struct Renderer<R: KernelReal> {
    ctx: Arc<Context>,
    /// The scene as uploaded, kept only where a pixel can be left unstored (a loop cap, or a
    /// truncating lavapipe): the reference finishes those pixels. Behind a lock so a frame sets its animation
    /// frame in place instead of copying the scene.
    data: Option<std::sync::Mutex<SceneData<R>>>,
    /// Pixels the reference finished in the last frame.
    finished_on_cpu: std::cell::Cell<usize>,
    pipeline: Arc<Pipeline>,
    scene: DescriptorSet,
    targets: DescriptorSet,
    outputs: Outputs,
    /// (binding, readback) of each target the kernel writes: RGBA8 first, then those asked for.
    written: Vec<(u32, Output)>,
    width: u32,
    height: u32,
    spp: u32,
    /// Rows per tile: the whole frame where its targets fit one buffer.
    tile: u32,
    /// Pixels each invocation renders (src/gpu/lane_work.rs).
    pixels_per_lane: u32,
    /// The GLOBALS buffer's contents: a camera move rewrites its basis and nothing else.
    globals: crate::layout::GpuGlobals<R>,
    /// The scene on the device, shared with every renderer of it (its buffers, and the
    /// acceleration structures the ACCEL_SET points at).
    _device_scene: Rc<DeviceScene>,
    /// Tracing through ray queries (`--accel hw`): the ACCEL_SET that points at the scene's
    /// acceleration structures.
    accel: Option<DescriptorSet>,
    /// A camera sample's estimated work (src/gpu/band.rs), and the measured pace of the last
    /// band, kept from frame to frame.
    sample_cost: f64,
    pace: std::cell::Cell<super::band::Pace>,
    /// The fewest pixels a band has (band::floor): what the device holds at once.
    floor: u64,
    /// A fixed band size in camera samples instead of the pace (tests: many bands, one image).
    fixed_band: Option<u64>,
    /// Submissions made since the renderer was built.
    submissions: std::cell::Cell<u64>,
}

/// The render kernel that traces through ray queries (f32 only).
static RENDER_RQ_SPV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/render_rq.spv"));

/// Bytes per pixel of each target binding.
fn target_bytes(binding: u32) -> u64 {
    match binding {
        target_binding::COLOR_OUT | target_binding::NORMAL_OUT => 16,
        _ => 4,
    }
}

/// Words of ACCUM a column (glsl/render.comp): r, g, b and a count in the kernel's reals.
fn accum_words<R: KernelReal>() -> u64 {
    4 * std::mem::size_of::<R>() as u64 / 4
}

/// The time a submission aims at: the environment's (`VKRAY_SUBMISSION_MS`, where a display
/// driver's watchdog is stricter than usual or a CPU driver's frames should not be cut), else
/// `band::target`.
fn submission_target(ctx: &Context) -> std::time::Duration {
    let cpu_driver = ctx.info.kind == vk::PhysicalDeviceType::CPU;
    ctx.submission_target.unwrap_or(super::band::target(cpu_driver))
}

/// The render kernel a scene runs: its SPIR-V, its specialisation (the pipeline's key), its
/// binding tables per set and its push-constant size. The renderer makes its pipeline from it;
/// `vkray info --kernels` compiles the same one to read the device compiler's statistics.
pub struct RenderKernel {
    pub key: PipelineKey,
    pub spv: &'static [u8],
    pub sets: &'static [&'static [&'static [(u32, crate::layout::BindingKind)]]],
    pub push_size: u32,
    /// Tracing through ray queries (`--accel hw`, f32 only).
    pub ray_query: bool,
}

impl RenderKernel {
    pub fn for_scene<R: KernelReal>(
        data: &SceneData<R>,
        loop_cap: u32,
        pixels_per_lane: u32,
        outputs: Outputs,
        traversal: Traversal,
    ) -> Self {
        let ray_query = Renderer::<R>::traces_ray_queries(data);
        let (kernel, spv) =
            if ray_query { ("render_rq.spv", RENDER_RQ_SPV) } else { (R::RENDER_KERNEL, R::RENDER_SPV) };
        let key = PipelineKey { kernel, spec: spec_constants(data, loop_cap, pixels_per_lane, outputs, traversal) };
        let sets: &'static [&'static [&'static [(u32, crate::layout::BindingKind)]]] =
            if ray_query { R::RQ_SETS } else { R::SETS };
        RenderKernel { key, spv, sets, push_size: std::mem::size_of::<GpuPush>() as u32, ray_query }
    }
}

/// Bands a renderer keeps submitted at once: two, so the device never waits on the host between
/// bands; each stays within the submission target, so the queue holds twice that at most, far
/// below a watchdog.
const BANDS_IN_FLIGHT: usize = 2;

/// What a renderer is built with: the device's own choices unless a test gives others.
struct Build {
    loop_cap: u32,
    tile_rows: Option<u32>,
    pixels_per_lane: Option<u32>,
    traversal: Option<Traversal>,
    band_floor: u64,
    /// The scene already on the device (DeviceScene), else uploaded for this renderer.
    scene: Option<Rc<DeviceScene>>,
}

impl Build {
    fn new(ctx: &Context) -> Build {
        Build {
            loop_cap: super::loop_budget::loop_cap(&ctx.info),
            tile_rows: None,
            pixels_per_lane: None,
            traversal: None,
            band_floor: super::band::floor(&ctx.info),
            scene: None,
        }
    }
}

impl<R: KernelReal> Renderer<R> {
    /// Uploads `data` (at its resolution: the camera basis depends on it) for the kernel of
    /// precision R (f64 needs shaderFloat64), reading back every output (`Outputs::ALL`).
    pub fn new(ctx: &Arc<Context>, data: &SceneData<R>) -> Result<Self> {
        Self::with_outputs(ctx, data, Outputs::ALL)
    }

    /// As `new`, the kernel specialised to write (and the host to read back) only `outputs`.
    pub fn with_outputs(ctx: &Arc<Context>, data: &SceneData<R>, outputs: Outputs) -> Result<Self> {
        Self::with_loop_cap(ctx, data, outputs, super::loop_budget::loop_cap(&ctx.info))
    }

    /// As `with_outputs` with the kernel's loop cap given: u32::MAX on a truncating driver gives
    /// wrong images. Only the test that shows the limit is real uses it.
    #[doc(hidden)]
    pub fn with_loop_cap(ctx: &Arc<Context>, data: &SceneData<R>, outputs: Outputs, loop_cap: u32) -> Result<Self> {
        Self::build(ctx, data, outputs, Build { loop_cap, ..Build::new(ctx) })
    }

    /// As `with_outputs`, in tiles of at most `rows` rows (whole workgroups; tests compare tiled
    /// and untiled frames at sizes both can do).
    #[doc(hidden)]
    pub fn with_tile_rows(ctx: &Arc<Context>, data: &SceneData<R>, outputs: Outputs, rows: u32) -> Result<Self> {
        Self::build(ctx, data, outputs, Build { tile_rows: Some(rows), ..Build::new(ctx) })
    }

    /// As `with_outputs` with each invocation rendering up to `pixels` pixels: tests compare frames
    /// across lane workloads.
    #[doc(hidden)]
    pub fn with_pixels_per_lane(
        ctx: &Arc<Context>,
        data: &SceneData<R>,
        outputs: Outputs,
        pixels: u32,
    ) -> Result<Self> {
        Self::build(ctx, data, outputs, Build { pixels_per_lane: Some(pixels), ..Build::new(ctx) })
    }

    /// As `with_outputs` with the BVH traversal given, whatever the device would take: tests
    /// hold both traversals to one image on any device.
    #[doc(hidden)]
    pub fn with_traversal(
        ctx: &Arc<Context>,
        data: &SceneData<R>,
        outputs: Outputs,
        traversal: Traversal,
    ) -> Result<Self> {
        Self::build(ctx, data, outputs, Build { traversal: Some(traversal), ..Build::new(ctx) })
    }

    /// As `with_outputs`, on `scene` (already on the device, uploaded from data of any size by
    /// `DeviceScene::upload` with ray queries where `data` traces through them): nothing of the
    /// scene is uploaded again, only this renderer's GLOBALS (camera) and targets.
    pub fn with_scene(
        ctx: &Arc<Context>,
        scene: &Rc<DeviceScene>,
        data: &SceneData<R>,
        outputs: Outputs,
    ) -> Result<Self> {
        Self::build(ctx, data, outputs, Build { scene: Some(scene.clone()), ..Build::new(ctx) })
    }

    /// Whether this renderer's kernel traces through ray queries (its DeviceScene needs the
    /// acceleration structures).
    pub fn traces_ray_queries(data: &SceneData<R>) -> bool {
        // Acceleration structures are f32: the f64 kernel traces its BVH (backend.rs says so).
        data.accel.is_hardware() && R::PRECISION == crate::choices::Precision::F32
    }

    /// As `with_outputs` with no band under `pixels` pixels, whatever the device's floor
    /// (band::floor): tests cut frames on a CPU driver into the shapes a GPU gets.
    #[doc(hidden)]
    pub fn with_band_floor(ctx: &Arc<Context>, data: &SceneData<R>, outputs: Outputs, pixels: u64) -> Result<Self> {
        Self::build(ctx, data, outputs, Build { band_floor: pixels.max(1), ..Build::new(ctx) })
    }

    fn build(ctx: &Arc<Context>, data: &SceneData<R>, outputs: Outputs, build: Build) -> Result<Self> {
        let Build { loop_cap, tile_rows, pixels_per_lane, traversal, band_floor: floor, scene } = build;
        if R::PRECISION == crate::choices::Precision::F64 && !ctx.info.float64 {
            bail!(
                "{} has no shaderFloat64, so the f64 kernel cannot run on it; use --precision f32 or --backend cpu",
                ctx.info.name
            );
        }
        let (w, h) = (data.width, data.height);
        let pixels_per_lane =
            super::lane_work::pixels_per_lane(&ctx.info, pixels_per_lane, ctx.pixels_per_lane.as_deref())?;
        let traversal = traversal.unwrap_or(Traversal::for_device(&ctx.info));
        let kernel = RenderKernel::for_scene(data, loop_cap, pixels_per_lane, outputs, traversal);
        let ray_query = kernel.ray_query;
        let pipeline = ctx.pipeline(kernel.key, kernel.spv, kernel.sets, kernel.push_size)?;
        let device_scene = match scene {
            Some(shared) => shared,
            None => DeviceScene::upload(ctx, data, ray_query)?,
        };
        let globals = super::pack::globals(data);
        let scene = device_scene.scene_set(&pipeline, &globals)?;
        let accel = match (&device_scene.accel, ray_query) {
            (Some(structures), true) => Some(structures.descriptor_set(ctx, &pipeline)?),
            (None, true) => {
                bail!("the scene was put on the device without acceleration structures, for another kernel")
            }
            (_, false) => None,
        };
        // A frame whose widest target passes the device's target limit (DeviceInfo::target_limit)
        // renders in tiles of whole workgroup rows, each target holding one tile.
        let written_bindings = [
            (target_binding::RGBA8_OUT, true),
            (target_binding::COLOR_OUT, outputs.linear),
            (target_binding::OBJECT_OUT, outputs.object),
            (target_binding::DEPTH_OUT, outputs.depth),
            (target_binding::NORMAL_OUT, outputs.normal),
        ];
        let widest = written_bindings.iter().filter(|(_, on)| *on).map(|(b, _)| target_bytes(*b)).max().unwrap_or(4);
        let fit = ctx.target_limit() / (w as u64 * widest);
        let fit = tile_rows.map_or(fit, |r| fit.min(r as u64)) / WORKGROUP.1 as u64 * WORKGROUP.1 as u64;
        if fit == 0 {
            return Err(super::transfer::TooLarge {
                what: format!("one workgroup row of a {w}-pixel-wide frame"),
                size: w as u64 * widest * WORKGROUP.1 as u64,
                limit: ctx.target_limit(),
                device: ctx.info.name.clone(),
                hint: "; render narrower, or with --backend cpu",
            }
            .into());
        }
        let tile = fit.min(h as u64) as u32;
        let pixels = w as u64 * tile as u64;
        let names = ["colour", "linear colour", "object", "depth", "normal"];
        let (mut bound, mut written) = (vec![], vec![]);
        for ((binding, on), name) in written_bindings.into_iter().zip(names) {
            if on {
                let size = pixels * target_bytes(binding);
                let (buf, out) = Output::new(ctx, size, &format!("a {w}x{tile} {name} buffer"))?;
                bound.push((binding, buf));
                written.push((binding, out));
            } else {
                // The layout needs every binding; the specialised kernel never touches this one.
                bound.push((binding, Buffer::new(ctx, 16, vk::BufferUsageFlags::STORAGE_BUFFER, false)?));
            }
        }
        // ACCUM holds the partial sums of the most rows a run of sample passes covers (band.rs).
        let sums_rows = super::band::Bands::sums_rows(w, floor).min(tile);
        let sums = w as u64 * sums_rows as u64 * accum_words::<R>() * 4;
        let usage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
        bound.push((target_binding::ACCUM, Buffer::new(ctx, sums, usage, false)?));
        let targets = DescriptorSet::new(ctx, &pipeline, set::IO_SET, bound)?;
        Ok(Renderer {
            ctx: ctx.clone(),
            // A truncating driver keeps it even without the cap (a test's setting): a loop it ends
            // leaves its lane's pixels unstored, alpha 0, for the reference.
            data: (loop_cap != u32::MAX || super::loop_budget::truncates_loops(&ctx.info))
                .then(|| std::sync::Mutex::new(data.clone())),
            finished_on_cpu: Default::default(),
            pipeline,
            scene,
            targets,
            outputs,
            written,
            width: w,
            height: h,
            spp: data.spp.max(1),
            tile,
            pixels_per_lane,
            globals,
            _device_scene: device_scene,
            accel,
            sample_cost: super::band::sample_cost(
                data.lights.len(),
                data.shadow_samples,
                data.max_depth,
                R::PRECISION == crate::choices::Precision::F64,
            ),
            pace: std::cell::Cell::new(super::band::Pace::new(submission_target(ctx))),
            floor,
            fixed_band: None,
            submissions: Default::default(),
        })
    }

    /// Renders animation frame `frame_number`.
    pub fn render(&self, frame_number: u32) -> Result<Frame> {
        let mut frame = Frame::with_room(self.width, self.height, self.outputs);
        self.render_rows(frame_number, &mut frame, self.height)?;
        self.finish(frame_number, &mut frame)?;
        Ok(frame)
    }

    /// The next `rows` rows (at most the rest) of animation frame `frame_number` into `frame`, a
    /// frame of this renderer's size and outputs being built top to bottom: what `render` does in
    /// one call, in steps a caller can stop between (`vkray view` refines a frame this way so input
    /// never waits on a whole frame). Returns whether the frame now has all its rows; then
    /// `finish` completes it.
    pub fn render_rows(&self, frame_number: u32, frame: &mut Frame, rows: u32) -> Result<bool> {
        let (w, h) = (self.width, self.height);
        let end = (frame.height + rows).min(h);
        while frame.height < end {
            let first = frame.height;
            let rows = self.tile.min(end - first);
            self.render_tile(frame_number, first, rows)?;
            let len = |binding: u32| w as u64 * rows as u64 * target_bytes(binding);
            for (binding, out) in &self.written {
                // In place: a tile is copied once, into the frame.
                let bytes = out.bytes(self.targets.buffer(*binding), len(*binding));
                match *binding {
                    target_binding::RGBA8_OUT => frame.rgba8.extend_from_slice(bytes),
                    target_binding::COLOR_OUT => {
                        frame.color.extend(bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(bytes))
                    }
                    target_binding::OBJECT_OUT => frame.object.extend(bytemuck::pod_collect_to_vec::<u8, u32>(bytes)),
                    target_binding::DEPTH_OUT => frame.depth.extend(bytemuck::pod_collect_to_vec::<u8, f32>(bytes)),
                    target_binding::NORMAL_OUT => frame.normal.extend(
                        bytemuck::pod_collect_to_vec::<u8, [f32; 4]>(bytes).into_iter().map(|n| [n[0], n[1], n[2]]),
                    ),
                    _ => unreachable!("a target binding of src/layout.rs"),
                }
            }
            frame.height += rows;
        }
        Ok(frame.height == h)
    }

    /// Completes a frame `render_rows` filled: the pixels the loop cap stopped (alpha 0) are
    /// finished by the reference twin. Alpha 0 where no loop cap runs (a faulty device or
    /// driver) is an error: no image is returned with pixels nobody rendered.
    pub fn finish(&self, frame_number: u32, frame: &mut Frame) -> Result<()> {
        debug_assert_eq!(frame.outputs(), self.outputs);
        debug_assert_eq!(frame.height, self.height, "finish wants every row");
        let w = self.width;
        let cut: Vec<usize> = (0..frame.rgba8.len() / 4).filter(|&i| frame.rgba8[4 * i + 3] == 0).collect();
        if !cut.is_empty() {
            let Some(lock) = self.data.as_ref() else {
                bail!(
                    "{} left {} of {} pixels unwritten (alpha 0) with no loop cap to explain it: a driver fault; \
                     render with --backend cpu",
                    self.ctx.info.name,
                    cut.len(),
                    frame.rgba8.len() / 4
                );
            };
            let mut data = lock.lock().unwrap_or_else(|e| e.into_inner());
            data.frame = frame_number;
            let data = &*data;
            let done: Vec<Pixel> =
                cut.par_iter().map(|&i| crate::reference::render_pixel(data, i as u32 % w, i as u32 / w)).collect();
            for (&i, p) in cut.iter().zip(&done) {
                frame.set(i, p);
            }
        }
        self.finished_on_cpu.set(cut.len());
        Ok(())
    }

    /// Rows first..first + rows into the targets: bands sized by the pace (src/gpu/band.rs), one
    /// submission each, two in flight (the device starts a band while the host records the next),
    /// the last one reading the tile back.
    fn render_tile(&self, frame_number: u32, first: u32, rows: u32) -> Result<()> {
        let w = self.width;
        let mut bands = super::band::Bands::new(w, self.spp, first, first + rows, self.floor);
        let mut pace = self.pace.get();
        let mut first_band = true;
        let mut stream = Stream::new(&self.ctx)?;
        // Each band in flight: its budget units and when it was submitted. A band's time runs
        // from its submission or the end of the band before it, whichever is later.
        let mut flying = std::collections::VecDeque::new();
        let mut last_end = std::time::Instant::now();
        let mut landed = |stream: &mut Stream,
                          flying: &mut std::collections::VecDeque<(f64, std::time::Instant)>,
                          pace: &mut super::band::Pace|
         -> Result<()> {
            stream.wait_oldest()?;
            let (units, submitted) = flying.pop_front().expect("a band in flight");
            let end = std::time::Instant::now();
            pace.measured(units, end - submitted.max(last_end));
            last_end = end;
            Ok(())
        };
        loop {
            let budget = self.fixed_band.unwrap_or((pace.units() / self.sample_cost) as u64);
            let Some(band) = bands.next(budget) else { break };
            let last = bands.done();
            stream.submit(|rec| {
                // Alpha 0 marks a pixel for the reference to finish (Renderer::finish): a pixel no
                // lane completed, one the loop cap stopped included, stays so. The tile's first
                // band clears the whole tile before any lane writes.
                if first_band {
                    rec.fill_zero(self.targets.buffer(target_binding::RGBA8_OUT), w as u64 * rows as u64 * 4);
                }
                if band.clears_sums {
                    // The run's sums are indexed from its first row's column 0 (render.comp).
                    let sums = band.rows as u64 * w as u64 * accum_words::<R>() * 4;
                    rec.fill_zero(self.targets.buffer(target_binding::ACCUM), sums);
                } else if band.uses_sums(self.spp) {
                    // The sums the band before wrote (submission order alone makes no memory
                    // dependency).
                    rec.barrier(Stage::Shader, Stage::Shader);
                }
                match &self.accel {
                    Some(set) => rec.bind(&self.pipeline, &[self.scene.set, self.targets.set, set.set]),
                    None => rec.bind(&self.pipeline, &[self.scene.set, self.targets.set]),
                }
                let push = GpuPush {
                    frame: frame_number,
                    width: w,
                    height: self.height,
                    row_offset: band.row,
                    target_row: first,
                    row_end: band.row + band.rows,
                    col_offset: band.cols.0,
                    col_end: band.cols.1,
                    sample_begin: band.samples.0,
                    sample_end: band.samples.1,
                };
                // A band of rows: each lane renders up to pixels_per_lane of its pixels; a band
                // of one row: a pixel a lane, the workgroup's lanes in a line (glsl/render.comp).
                let groups = if band.rows == 1 {
                    [(band.cols.1 - band.cols.0).div_ceil(WORKGROUP.0 * WORKGROUP.1), 1, 1]
                } else {
                    [w.div_ceil(WORKGROUP.0), band.rows.div_ceil(WORKGROUP.1 * self.pixels_per_lane), 1]
                };
                rec.push_and_dispatch(&self.pipeline, bytemuck::bytes_of(&push), groups);
                // The last band's barriers also cover the earlier bands' writes (submission order).
                if last {
                    if self.written.iter().any(|(_, o)| o.needs_copy()) {
                        rec.barrier(Stage::Shader, Stage::Transfer);
                        for (binding, out) in &self.written {
                            let len = w as u64 * rows as u64 * target_bytes(*binding);
                            out.record_readback(rec, self.targets.buffer(*binding), len);
                        }
                        rec.barrier(Stage::Transfer, Stage::Host);
                    } else {
                        rec.barrier(Stage::Shader, Stage::Host);
                    }
                }
            })?;
            first_band = false;
            self.submissions.set(self.submissions.get() + 1);
            flying.push_back((band.camera_samples() as f64 * self.sample_cost, std::time::Instant::now()));
            if stream.in_flight() >= BANDS_IN_FLIGHT {
                landed(&mut stream, &mut flying, &mut pace)?;
            }
        }
        while !flying.is_empty() {
            landed(&mut stream, &mut flying, &mut pace)?;
        }
        stream.finish()?;
        self.pace.set(pace);
        Ok(())
    }

    /// Bands of at most `samples` camera samples instead of the measured pace (tests: the
    /// image must not depend on how a frame is cut).
    #[doc(hidden)]
    pub fn set_band_samples(&mut self, samples: Option<u64>) {
        self.fixed_band = samples;
    }

    /// The time each submission aims at from now on (`VKRAY_SUBMISSION_MS` otherwise); tests
    /// take the measured pace through many bands this way.
    #[doc(hidden)]
    pub fn set_submission_target(&mut self, target: std::time::Duration) {
        self.pace.set(super::band::Pace::new(target));
    }

    /// Rows a tile holds (the frame's height where its targets fit the device's target limit).
    pub fn tile_rows(&self) -> u32 {
        self.tile
    }

    /// The time each submission aims at (tests: VKRAY_SUBMISSION_MS reaches the renderer).
    #[doc(hidden)]
    pub fn submission_target(&self) -> std::time::Duration {
        self.pace.get().target
    }

    /// Submissions made since the renderer was built.
    pub fn submissions(&self) -> u64 {
        self.submissions.get()
    }

    /// Points the camera: `camera` is a basis for this renderer's size. The GLOBALS buffer is
    /// rewritten, nothing else.
    pub fn set_camera(&mut self, camera: &crate::scene::CameraBasis) -> Result<()> {
        super::pack::aim(&mut self.globals, camera);
        let bytes = crate::layout::GpuGlobals::bytes(std::slice::from_ref(&self.globals));
        self.scene.rewrite(crate::layout::binding::GLOBALS, &bytes)?;
        if let Some(kept) = &self.data {
            kept.lock().unwrap_or_else(|e| e.into_inner()).set_camera(camera);
        }
        Ok(())
    }

    /// How many pixels of the last frame the loop cap stopped and the reference finished.
    pub fn finished_on_cpu(&self) -> usize {
        self.finished_on_cpu.get()
    }
}

impl<R: KernelReal> crate::render::frame_renderer::FrameRenderer for Renderer<R> {
    fn size(&self) -> (u32, u32) {
        (self.width, self.height)
    }

    fn outputs(&self) -> Outputs {
        self.outputs
    }

    fn set_camera(&mut self, camera: &crate::scene::CameraBasis) -> Result<()> {
        Renderer::set_camera(self, camera)
    }

    fn render_rows(&mut self, frame_number: u32, frame: &mut Frame, rows: u32) -> Result<bool> {
        Renderer::render_rows(self, frame_number, frame, rows)
    }

    fn finish(&mut self, frame_number: u32, frame: &mut Frame) -> Result<usize> {
        Renderer::finish(self, frame_number, frame)?;
        Ok(self.finished_on_cpu())
    }
}

/// Renders animation frame `data.frame` once (a renderer made and dropped; the pipeline stays
/// cached in the context).
pub fn render_gpu<R: KernelReal>(ctx: &Arc<Context>, data: &SceneData<R>) -> Result<Frame> {
    Renderer::new(ctx, data)?.render(data.frame)
}
