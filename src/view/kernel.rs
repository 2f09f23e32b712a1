//! The renderers the viewer draws with: `vkray render`'s GPU renderer (the same kernel, the same
//! scene data), once at the full size and once at the preview size shown while the camera moves.

use crate::backend::Precision;
use crate::flat::SceneData;
use crate::frame::{Frame, Outputs};
use crate::gpu::upload::KernelReal;
use crate::gpu::{Context, Renderer};
use crate::scene::{CameraSpec, Scene};
use anyhow::Result;
use std::sync::Arc;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quality {
    /// Half the width and height (a quarter of the pixels): while the camera moves.
    Preview,
    Full,
}

/// The preview's size for a full size: half each side, at least one pixel.
pub fn preview_size(width: u32, height: u32) -> (u32, u32) {
    ((width / 2).max(1), (height / 2).max(1))
}

/// A renderer of one size and the scene data its camera is set from.
struct Sized<R: KernelReal> {
    renderer: Renderer<R>,
    data: SceneData<R>,
}

impl<R: KernelReal> Sized<R> {
    fn new(ctx: &Arc<Context>, data: SceneData<R>) -> Result<Self> {
        Ok(Sized { renderer: Renderer::with_outputs(ctx, &data, Outputs::IMAGE)?, data })
    }

    fn render(&mut self, camera: &CameraSpec, frame: u32) -> Result<Frame> {
        // As `vkray render` sets a frame's camera (backend::scene_data): the basis at this size.
        self.data.set_camera(&camera.basis(self.data.width, self.data.height));
        self.renderer.set_camera(&self.data)?;
        self.renderer.render(frame)
    }
}

struct Pair<R: KernelReal> {
    full: Sized<R>,
    preview: Sized<R>,
}

impl<R: KernelReal> Pair<R> {
    fn new(ctx: &Arc<Context>, scene: &Scene) -> Result<Self> {
        let (w, h) = (scene.settings.width, scene.settings.height);
        let full = SceneData::<R>::new(scene, w, h);
        // Only the camera depends on the size (SceneData::new), and it is set at each render.
        let mut preview = full.clone();
        (preview.width, preview.height) = preview_size(w, h);
        Ok(Pair { preview: Sized::new(ctx, preview)?, full: Sized::new(ctx, full)? })
    }

    fn render(&mut self, quality: Quality, camera: &CameraSpec, frame: u32) -> Result<Frame> {
        match quality {
            Quality::Full => self.full.render(camera, frame),
            Quality::Preview => self.preview.render(camera, frame),
        }
    }
}

enum Pairs {
    F32(Box<Pair<f32>>),
    F64(Box<Pair<f64>>),
}

/// One scene's renderers in one precision.
pub struct Kernels {
    pairs: Pairs,
}

impl Kernels {
    /// Flattens `scene` (its settings final: size, soft shadows) and uploads it twice.
    pub fn new(ctx: &Arc<Context>, scene: &Scene, precision: Precision) -> Result<Kernels> {
        let pairs = match precision {
            Precision::F32 => Pairs::F32(Box::new(Pair::new(ctx, scene)?)),
            Precision::F64 => Pairs::F64(Box::new(Pair::new(ctx, scene)?)),
        };
        Ok(Kernels { pairs })
    }

    pub fn render(&mut self, quality: Quality, camera: &CameraSpec, frame: u32) -> Result<Frame> {
        match &mut self.pairs {
            Pairs::F32(p) => p.render(quality, camera, frame),
            Pairs::F64(p) => p.render(quality, camera, frame),
        }
    }
}
