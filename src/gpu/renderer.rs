//! The renderer: one scene on the device (uploaded once, its own descriptor set), the render
//! pipeline specialised to it (from the context's cache) and targets for its resolution. Each
//! frame only the push constant changes, so an animation pays for the upload and the pipeline
//! once.

use super::context::Context;
use super::descriptor::DescriptorSet;
use super::pipeline::{Pipeline, PipelineKey};
use super::submit::{submit, upload, Output, Stage};
use super::upload::{spec_constants, KernelReal};
use crate::flat::SceneData;
use crate::frame::Frame;
use crate::layout::{code, set, target_binding, GpuPush, RENDER_TARGET_BINDINGS, WORKGROUP};
use anyhow::{bail, Result};
use rayon::prelude::*;
use std::sync::Arc;

/// Rows per dispatch: keeps each dispatch short on GPUs that have a watchdog.
const BAND_ROWS: u32 = 256;

pub struct Renderer<R: KernelReal> {
    ctx: Arc<Context>,
    /// The scene as uploaded, kept only where the loop cap can stop a pixel (a truncating
    /// lavapipe): the reference finishes those pixels. Behind a lock so a frame sets its animation
    /// frame in place instead of copying the scene.
    data: Option<std::sync::Mutex<SceneData<R>>>,
    /// Pixels the reference finished in the last frame.
    finished_on_cpu: std::cell::Cell<usize>,
    pipeline: Arc<Pipeline>,
    scene: DescriptorSet,
    targets: DescriptorSet,
    color: Output,
    object: Output,
    width: u32,
    height: u32,
}

impl<R: KernelReal> Renderer<R> {
    /// Uploads `data` (at its resolution: the camera basis depends on it) for the kernel of
    /// precision R (f64 needs shaderFloat64).
    pub fn new(ctx: &Arc<Context>, data: &SceneData<R>) -> Result<Self> {
        Self::with_loop_cap(ctx, data, super::loop_budget::loop_cap(&ctx.info))
    }

    /// As `new` with the kernel's loop cap given: u32::MAX on a truncating driver gives wrong
    /// images. Only the test that shows the limit is real uses it.
    #[doc(hidden)]
    pub fn with_loop_cap(ctx: &Arc<Context>, data: &SceneData<R>, loop_cap: u32) -> Result<Self> {
        if R::NAME == "f64" && !ctx.info.float64 {
            bail!(
                "{} has no shaderFloat64, so the f64 kernel cannot run on it; use --precision f32 or --backend cpu",
                ctx.info.name
            );
        }
        let (w, h) = (data.width, data.height);
        let key = PipelineKey { kernel: R::RENDER_KERNEL, spec: spec_constants(data, loop_cap) };
        let push_size = std::mem::size_of::<GpuPush>() as u32;
        let pipeline =
            ctx.pipeline(key, R::RENDER_SPV, &[&[R::SCENE_BINDINGS], &[RENDER_TARGET_BINDINGS]], push_size)?;
        let scene = scene_set::<R>(ctx, &pipeline, data)?;
        let pixels = w as u64 * h as u64;
        let (color_buf, color) = Output::new(ctx, pixels * 16, &format!("a {w}x{h} colour buffer"))?;
        let (object_buf, object) = Output::new(ctx, pixels * 4, &format!("a {w}x{h} object buffer"))?;
        let targets = DescriptorSet::new(
            ctx,
            &pipeline,
            set::IO_SET,
            vec![(target_binding::COLOR_OUT, color_buf), (target_binding::OBJECT_OUT, object_buf)],
        )?;
        Ok(Renderer {
            ctx: ctx.clone(),
            data: (loop_cap != u32::MAX).then(|| std::sync::Mutex::new(data.clone())),
            finished_on_cpu: Default::default(),
            pipeline,
            scene,
            targets,
            color,
            object,
            width: w,
            height: h,
        })
    }

    /// Renders animation frame `frame_number`.
    pub fn render(&self, frame_number: u32) -> Result<Frame> {
        let (w, h) = (self.width, self.height);
        let color_buf = self.targets.buffer(target_binding::COLOR_OUT);
        let object_buf = self.targets.buffer(target_binding::OBJECT_OUT);
        submit(&self.ctx, |rec| {
            rec.bind(&self.pipeline, &[&self.scene, &self.targets]);
            let mut row = 0;
            while row < h {
                let rows = BAND_ROWS.min(h - row);
                let push = GpuPush { frame: frame_number, width: w, height: h, row_offset: row };
                let groups = [w.div_ceil(WORKGROUP.0), rows.div_ceil(WORKGROUP.1), 1];
                rec.push_and_dispatch(&self.pipeline, bytemuck::bytes_of(&push), groups);
                row += rows;
            }
            if self.color.needs_copy() || self.object.needs_copy() {
                rec.barrier(Stage::Shader, Stage::Transfer);
                self.color.record_readback(rec, color_buf);
                self.object.record_readback(rec, object_buf);
                rec.barrier(Stage::Transfer, Stage::Host);
            } else {
                rec.barrier(Stage::Shader, Stage::Host);
            }
        })?;
        let mut frame = Frame {
            width: w,
            height: h,
            color: bytemuck::pod_collect_to_vec(&self.color.read(color_buf)),
            object: bytemuck::pod_collect_to_vec(&self.object.read(object_buf)),
        };
        // Pixels the loop cap stopped: the reference twin finishes them.
        let cut: Vec<usize> = (0..frame.object.len()).filter(|&i| frame.object[i] == code::LOOP_CUT).collect();
        if !cut.is_empty() {
            let lock = self.data.as_ref().expect("pixels are cut only under a loop cap, which keeps the scene");
            let mut data = lock.lock().unwrap_or_else(|e| e.into_inner());
            data.frame = frame_number;
            let data = &*data;
            let done: Vec<([f32; 4], u32)> =
                cut.par_iter().map(|&i| crate::reference::render_pixel(data, i as u32 % w, i as u32 / w)).collect();
            for (&i, (c, o)) in cut.iter().zip(done) {
                frame.color[i] = c;
                frame.object[i] = o;
            }
        }
        self.finished_on_cpu.set(cut.len());
        Ok(frame)
    }

    /// Moves the camera to `data`'s (the rest of `data` must be the scene this renderer holds):
    /// the GLOBALS buffer is rewritten, nothing else.
    pub fn set_camera(&mut self, data: &SceneData<R>) -> Result<()> {
        self.scene.rewrite(crate::layout::binding::GLOBALS, &R::globals(data))?;
        if let Some(kept) = &self.data {
            let mut kept = kept.lock().unwrap_or_else(|e| e.into_inner());
            (kept.eye, kept.forward, kept.right, kept.up) = (data.eye, data.forward, data.right, data.up);
        }
        Ok(())
    }

    /// How many pixels of the last frame the loop cap stopped and the reference finished.
    pub fn finished_on_cpu(&self) -> usize {
        self.finished_on_cpu.get()
    }
}

/// The scene's descriptor set for `pipeline`: the buffers of `data`, uploaded.
pub(crate) fn scene_set<R: KernelReal>(
    ctx: &Arc<Context>,
    pipeline: &Pipeline,
    data: &SceneData<R>,
) -> Result<DescriptorSet> {
    let bytes = R::scene_buffers(data);
    let names: Vec<String> = bytes.iter().map(|(n, _)| scene_buffer_name::<R>(*n)).collect();
    let inputs: Vec<(u32, &[u8], &str)> =
        bytes.iter().zip(&names).map(|((n, b), what)| (*n, b.as_slice(), what.as_str())).collect();
    DescriptorSet::new(ctx, pipeline, set::SCENE_SET, upload(ctx, &inputs)?)
}

/// What a scene binding holds, for messages: "the f32 kernel's TRIANGLES buffer".
fn scene_buffer_name<R: KernelReal>(binding: u32) -> String {
    let name = crate::layout::binding::ALL.iter().find(|(_, n)| *n == binding).map_or("?", |(name, _)| name);
    format!("the {} kernel's {name} buffer", R::NAME)
}

/// Renders animation frame `data.frame` once (a renderer made and dropped; the pipeline stays
/// cached in the context).
pub fn render_gpu<R: KernelReal>(ctx: &Arc<Context>, data: &SceneData<R>) -> Result<Frame> {
    Renderer::new(ctx, data)?.render(data.frame)
}
