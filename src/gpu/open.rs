//! The one way a scene is opened on the GPU (issue 34).

use super::context::Context;
use super::device_scene::DeviceScene;
use super::pack::KernelReal;
use super::renderer::Renderer;
use crate::flat::SceneData;
use crate::frame::Outputs;
use crate::render::frame_renderer::FrameRenderer;
use anyhow::Result;
use std::sync::Arc;

/// Makes renderers of one scene at any size (`open_gpu`).
pub type MakeRenderer = Box<dyn Fn(u32, u32) -> Result<Box<dyn FrameRenderer>>>;

/// The one way a scene is opened on the GPU, for `render`, `animate` and `bench` (through
/// `backend::Source`) and the viewer (`view::kernel`, at its full and preview sizes): the flattened scene
/// is put on the device once (DeviceScene: its buffers and acceleration structures), and each
/// renderer made of it holds only its camera and targets at its size.
pub fn open_gpu<R: KernelReal>(ctx: &Arc<Context>, data: SceneData<R>, outputs: Outputs) -> Result<MakeRenderer> {
    let on_device = DeviceScene::upload(ctx, &data, Renderer::<R>::traces_ray_queries(&data))?;
    let ctx = ctx.clone();
    Ok(Box::new(move |width, height| {
        // Only the size differs between the renderers (the camera is set at each render).
        let resized;
        let at_size = if (width, height) == (data.width, data.height) {
            &data
        } else {
            resized = SceneData { width, height, ..data.clone() };
            &resized
        };
        let renderer = Renderer::with_scene(&ctx, &on_device, at_size, outputs)?;
        Ok(Box::new(renderer) as Box<dyn FrameRenderer>)
    }))
}
