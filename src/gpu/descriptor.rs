//! A descriptor set of storage buffers, allocated for one set of a pipeline's layout from a pool
//! of its own, and the buffers it points at, which it holds: its own, or buffers shared with other
//! sets (a scene's, gpu/device_scene.rs, shared by every renderer of it). Released on drop.

use super::buffer::Buffer;
use super::context::Context;
use super::pipeline::Pipeline;
use anyhow::{bail, Context as _, Result};
use ash::vk;
use std::rc::Rc;
use std::sync::Arc;

pub struct DescriptorSet {
    ctx: Arc<Context>,
    pool: vk::DescriptorPool,
    pub(crate) set: vk::DescriptorSet,
    /// (binding number, buffer), one per binding of the layout.
    buffers: Vec<(u32, Rc<Buffer>)>,
    /// The staging buffer `rewrite` copies through where device memory is not host-visible, kept
    /// for the next rewrite (a camera move rewrites GLOBALS every frame the viewer draws).
    staging: Option<Buffer>,
}

impl DescriptorSet {
    /// A set for `pipeline`'s set `index`, pointing binding n at each (n, buffer); every binding of
    /// the layout must be given exactly once (a missing one would be read unbound).
    pub fn new(ctx: &Arc<Context>, pipeline: &Pipeline, index: u32, buffers: Vec<(u32, Buffer)>) -> Result<Self> {
        Self::with_structure(ctx, pipeline, index, buffers, None)
    }

    /// As `new`, some of the buffers shared with other sets (only a set's own buffer can be
    /// rewritten).
    pub fn with_shared(
        ctx: &Arc<Context>,
        pipeline: &Pipeline,
        index: u32,
        buffers: Vec<(u32, Rc<Buffer>)>,
    ) -> Result<Self> {
        Self::make(ctx, pipeline, index, buffers, None)
    }

    /// As `new`, with binding `structure.0` pointing at the acceleration structure `structure.1`
    /// (the ray-query kernels' ACCEL_SET; its owner keeps it alive as long as this set).
    pub fn with_structure(
        ctx: &Arc<Context>,
        pipeline: &Pipeline,
        index: u32,
        buffers: Vec<(u32, Buffer)>,
        structure: Option<(u32, vk::AccelerationStructureKHR)>,
    ) -> Result<Self> {
        Self::make(ctx, pipeline, index, buffers.into_iter().map(|(n, b)| (n, Rc::new(b))).collect(), structure)
    }

    fn make(
        ctx: &Arc<Context>,
        pipeline: &Pipeline,
        index: u32,
        mut buffers: Vec<(u32, Rc<Buffer>)>,
        structure: Option<(u32, vk::AccelerationStructureKHR)>,
    ) -> Result<Self> {
        let (layout, numbers) = &pipeline.set_layouts[index as usize];
        buffers.sort_by_key(|(n, _)| *n);
        let mut given: Vec<u32> = buffers.iter().map(|(n, _)| *n).chain(structure.map(|s| s.0)).collect();
        given.sort_unstable();
        if &given != numbers {
            bail!("set {index} is given bindings {given:?} but the kernel's layout has {numbers:?}");
        }
        let device = &ctx.device;
        let mut sizes = vec![vk::DescriptorPoolSize::default()
            .ty(vk::DescriptorType::STORAGE_BUFFER)
            .descriptor_count(buffers.len().max(1) as u32)];
        if structure.is_some() {
            sizes.push(
                vk::DescriptorPoolSize::default()
                    .ty(vk::DescriptorType::ACCELERATION_STRUCTURE_KHR)
                    .descriptor_count(1),
            );
        }
        let pool = unsafe {
            device.create_descriptor_pool(&vk::DescriptorPoolCreateInfo::default().max_sets(1).pool_sizes(&sizes), None)
        }
        .context("vkCreateDescriptorPool")?;
        let mut this = DescriptorSet { ctx: ctx.clone(), pool, set: vk::DescriptorSet::null(), buffers, staging: None };
        let layouts = [*layout];
        this.set = unsafe {
            device.allocate_descriptor_sets(
                &vk::DescriptorSetAllocateInfo::default().descriptor_pool(pool).set_layouts(&layouts),
            )
        }
        .context("vkAllocateDescriptorSets")?[0];
        let infos: Vec<(u32, [vk::DescriptorBufferInfo; 1])> = this
            .buffers
            .iter()
            .map(|(n, b)| {
                (*n, [vk::DescriptorBufferInfo::default().buffer(b.handle()).offset(0).range(vk::WHOLE_SIZE)])
            })
            .collect();
        let writes: Vec<_> = infos
            .iter()
            .map(|(n, info)| {
                vk::WriteDescriptorSet::default()
                    .dst_set(this.set)
                    .dst_binding(*n)
                    .descriptor_type(vk::DescriptorType::STORAGE_BUFFER)
                    .buffer_info(info)
            })
            .collect();
        unsafe { device.update_descriptor_sets(&writes, &[]) };
        if let Some((n, handle)) = structure {
            let handles = [handle];
            let mut info = vk::WriteDescriptorSetAccelerationStructureKHR::default().acceleration_structures(&handles);
            let write = vk::WriteDescriptorSet::default()
                .dst_set(this.set)
                .dst_binding(n)
                .descriptor_type(vk::DescriptorType::ACCELERATION_STRUCTURE_KHR)
                .descriptor_count(1)
                .push_next(&mut info);
            unsafe { device.update_descriptor_sets(&[write], &[]) };
        }
        Ok(this)
    }

    /// Overwrites the whole buffer at binding `n` (no submission may be using it: every
    /// submission here has finished when `submit` returns, but one abandoned on a lost or hung
    /// device may still read it, so that is refused).
    pub fn rewrite(&mut self, n: u32, bytes: &[u8]) -> Result<()> {
        let ctx = self.ctx.clone();
        if let Some(lost) = ctx.lost() {
            return Err(lost.into());
        }
        let shared = &mut self.buffers.iter_mut().find(|(b, _)| *b == n).expect("a binding of this set").1;
        let Some(buf) = Rc::get_mut(shared) else { bail!("binding {n} is shared with another set: not rewritten") };
        if bytes.len() as u64 > buf.size() {
            bail!("binding {n} holds {} bytes, not {}", buf.size(), bytes.len());
        }
        if buf.is_mapped() {
            buf.write(bytes);
            return Ok(());
        }
        if self.staging.as_ref().is_none_or(|s| s.size() < bytes.len() as u64) {
            self.staging = Some(Buffer::new(&ctx, bytes.len() as u64, vk::BufferUsageFlags::TRANSFER_SRC, true)?);
        }
        let staging = self.staging.as_mut().expect("made above");
        staging.write(bytes);
        let staging = &*staging;
        let buf = &self.buffers.iter().find(|(b, _)| *b == n).expect("a binding of this set").1;
        super::submit::submit(&ctx, |rec| {
            rec.barrier(super::submit::Stage::Shader, super::submit::Stage::Transfer);
            rec.copy(staging, buf, bytes.len() as u64);
            rec.barrier(super::submit::Stage::Transfer, super::submit::Stage::Shader);
        })
    }

    /// The buffer at binding `n`.
    pub fn buffer(&self, n: u32) -> &Buffer {
        &self.buffers.iter().find(|(b, _)| *b == n).expect("a binding of this set").1
    }
}

impl Drop for DescriptorSet {
    fn drop(&mut self) {
        if !self.ctx.may_destroy() {
            return;
        }
        unsafe { self.ctx.device.destroy_descriptor_pool(self.pool, None) };
    }
}
