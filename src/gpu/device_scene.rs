//! A scene on the device, uploaded once and shared by every renderer of it (issue 34): its
//! buffers but GLOBALS (which holds a renderer's camera at the renderer's size) and, for the
//! ray-query kernel, its acceleration structures. The viewer's full-size and preview renderers
//! and every preview size after a resize use one; each renderer's scene set points at these
//! buffers and at a GLOBALS buffer of its own.

use super::accel::{SceneAccel, TriangleMode};
use super::buffer::Buffer;
use super::context::Context;
use super::descriptor::DescriptorSet;
use super::pack::{globals, scene_buffers, KernelReal};
use super::pipeline::Pipeline;
use super::transfer::upload;
use crate::flat::SceneData;
use crate::layout::{binding, set, GpuGlobals};
use anyhow::Result;
use std::rc::Rc;
use std::sync::Arc;

pub struct DeviceScene {
    ctx: Arc<Context>,
    /// (binding number, buffer) of every scene binding but GLOBALS.
    buffers: Vec<(u32, Rc<Buffer>)>,
    /// With ray queries: the scene's acceleration structures.
    pub(crate) accel: Option<SceneAccel>,
}

impl DeviceScene {
    /// Uploads `data` (any size: only GLOBALS depends on it) in R's layout; with `ray_query`, builds
    /// its acceleration structures too.
    pub fn upload<R: KernelReal>(ctx: &Arc<Context>, data: &SceneData<R>, ray_query: bool) -> Result<Rc<DeviceScene>> {
        let bytes: Vec<(u32, Vec<u8>)> =
            scene_buffers(data).into_iter().filter(|(n, _)| *n != binding::GLOBALS).collect();
        let names: Vec<String> = bytes.iter().map(|(n, _)| scene_buffer_name::<R>(*n)).collect();
        let inputs: Vec<(u32, &[u8], &str)> =
            bytes.iter().zip(&names).map(|((n, b), what)| (*n, b.as_slice(), what.as_str())).collect();
        let buffers = upload(ctx, &inputs)?.into_iter().map(|(n, b)| (n, Rc::new(b))).collect();
        let accel = if ray_query {
            let mode = match data.accel {
                crate::scene::Accel::HwExact => TriangleMode::Exact,
                _ => TriangleMode::Hardware,
            };
            Some(super::accel::build(ctx, data, mode)?)
        } else {
            None
        };
        Ok(Rc::new(DeviceScene { ctx: ctx.clone(), buffers, accel }))
    }

    /// The scene set of `pipeline` for a renderer whose camera is `globals`: these buffers and
    /// a GLOBALS buffer of its own (`DescriptorSet::rewrite` moves its camera).
    pub fn scene_set<R: KernelReal>(&self, pipeline: &Pipeline, globals: &GpuGlobals<R>) -> Result<DescriptorSet> {
        let bytes = GpuGlobals::bytes(std::slice::from_ref(globals));
        let name = scene_buffer_name::<R>(binding::GLOBALS);
        let own = upload(&self.ctx, &[(binding::GLOBALS, bytes.as_slice(), name.as_str())])?;
        let mut all: Vec<(u32, Rc<Buffer>)> = own.into_iter().map(|(n, b)| (n, Rc::new(b))).collect();
        all.extend(self.buffers.iter().map(|(n, b)| (*n, b.clone())));
        DescriptorSet::with_shared(&self.ctx, pipeline, set::SCENE_SET, all)
    }
}

/// The scene's descriptor set for `pipeline` alone (the probe kernels): `data` uploaded, its
/// camera its own.
pub(crate) fn scene_set<R: KernelReal>(
    ctx: &Arc<Context>,
    pipeline: &Pipeline,
    data: &SceneData<R>,
) -> Result<DescriptorSet> {
    DeviceScene::upload(ctx, data, false)?.scene_set(pipeline, &globals(data))
}

/// What a scene binding holds, for messages: "the f32 kernel's TRIANGLES buffer".
fn scene_buffer_name<R: KernelReal>(n: u32) -> String {
    let kind = crate::layout::ShapeKind::ALL.into_iter().find(|k| k.binding() == n);
    let name = match kind {
        Some(k) => k.list().to_uppercase(),
        None => binding::ALL.iter().find(|(_, b)| *b == n).map_or("?", |(name, _)| name).to_string(),
    };
    format!("the {} kernel's {name} buffer", R::NAME)
}
