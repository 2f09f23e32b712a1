//! Recording and submitting work: one command buffer per submission, recorded while holding the
//! context's submission lock (`submit` waits for it before it returns; a `Stream` keeps several
//! in flight under one hold of the lock), so the queue, the pool and every descriptor set it uses
//! are the caller's alone. Moving data to and from the device is
//! `gpu/transfer.rs`.

use super::buffer::Buffer;
use super::context::{Context, Submission};
use super::pipeline::Pipeline;
use anyhow::{anyhow, bail, Context as _, Result};
use ash::vk;
use std::sync::Arc;

/// What a submission's closure may record.
pub struct Recorder<'a> {
    device: &'a ash::Device,
    cmd: vk::CommandBuffer,
}

#[derive(Clone, Copy)]
pub enum Stage {
    Transfer,
    Shader,
    Host,
    /// An acceleration-structure build, which reads its geometry and instance inputs as shader
    /// reads (the Vulkan spec's access for build inputs).
    AccelBuild,
}

impl Stage {
    fn flags(self, write: bool) -> (vk::PipelineStageFlags, vk::AccessFlags) {
        match (self, write) {
            (Stage::Transfer, true) => (vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_WRITE),
            (Stage::Transfer, false) => (vk::PipelineStageFlags::TRANSFER, vk::AccessFlags::TRANSFER_READ),
            (Stage::Shader, true) => (vk::PipelineStageFlags::COMPUTE_SHADER, vk::AccessFlags::SHADER_WRITE),
            (Stage::Shader, false) => (vk::PipelineStageFlags::COMPUTE_SHADER, vk::AccessFlags::SHADER_READ),
            (Stage::Host, _) => (vk::PipelineStageFlags::HOST, vk::AccessFlags::HOST_READ),
            (Stage::AccelBuild, true) => (
                vk::PipelineStageFlags::ACCELERATION_STRUCTURE_BUILD_KHR,
                vk::AccessFlags::ACCELERATION_STRUCTURE_WRITE_KHR,
            ),
            (Stage::AccelBuild, false) => {
                (vk::PipelineStageFlags::ACCELERATION_STRUCTURE_BUILD_KHR, vk::AccessFlags::SHADER_READ)
            }
        }
    }
}

impl Recorder<'_> {
    /// A whole-buffer-prefix copy; nothing for 0 bytes (Vulkan forbids empty copies).
    pub fn copy(&self, src: &Buffer, dst: &Buffer, size: u64) {
        if size > 0 {
            let region = [vk::BufferCopy::default().size(size)];
            unsafe { self.device.cmd_copy_buffer(self.cmd, src.handle(), dst.handle(), &region) };
        }
    }

    /// Makes the writes of stage `from` visible to the reads of stage `to` (and, for the shader,
    /// orders them before its writes).
    pub fn barrier(&self, from: Stage, to: Stage) {
        let (src_stage, src) = from.flags(true);
        let (dst_stage, mut dst) = to.flags(false);
        if let Stage::Shader = to {
            dst |= vk::AccessFlags::SHADER_WRITE;
        }
        self.memory_barrier((src_stage, src), (dst_stage, dst));
    }

    /// Zeroes the first `size` bytes of `buf` (a multiple of 4; nothing for 0) after the shader
    /// work of earlier submissions and before the shader work recorded next, which may read and
    /// write them.
    pub fn fill_zero(&self, buf: &Buffer, size: u64) {
        if size == 0 {
            return;
        }
        let (shader, transfer) = (vk::PipelineStageFlags::COMPUTE_SHADER, vk::PipelineStageFlags::TRANSFER);
        self.memory_barrier((shader, vk::AccessFlags::SHADER_WRITE), (transfer, vk::AccessFlags::TRANSFER_WRITE));
        unsafe { self.device.cmd_fill_buffer(self.cmd, buf.handle(), 0, size, 0) };
        let read_write = vk::AccessFlags::SHADER_READ | vk::AccessFlags::SHADER_WRITE;
        self.memory_barrier((transfer, vk::AccessFlags::TRANSFER_WRITE), (shader, read_write));
    }

    fn memory_barrier(
        &self,
        (src_stage, src): (vk::PipelineStageFlags, vk::AccessFlags),
        (dst_stage, dst): (vk::PipelineStageFlags, vk::AccessFlags),
    ) {
        let mb = [vk::MemoryBarrier::default().src_access_mask(src).dst_access_mask(dst)];
        unsafe {
            self.device.cmd_pipeline_barrier(
                self.cmd,
                src_stage,
                dst_stage,
                vk::DependencyFlags::empty(),
                &mb,
                &[],
                &[],
            )
        };
    }

    /// The command buffer being recorded, for commands this recorder has no method for (the
    /// acceleration-structure builds of gpu/accel.rs).
    pub(crate) fn command_buffer(&self) -> vk::CommandBuffer {
        self.cmd
    }

    /// Binds `pipeline` and its descriptor sets, set i = sets[i] (`DescriptorSet::set`).
    pub fn bind(&self, pipeline: &Pipeline, handles: &[vk::DescriptorSet]) {
        unsafe {
            self.device.cmd_bind_pipeline(self.cmd, vk::PipelineBindPoint::COMPUTE, pipeline.pipeline);
            self.device.cmd_bind_descriptor_sets(
                self.cmd,
                vk::PipelineBindPoint::COMPUTE,
                pipeline.layout,
                0,
                handles,
                &[],
            );
        }
    }

    pub fn push_and_dispatch(&self, pipeline: &Pipeline, push: &[u8], groups: [u32; 3]) {
        unsafe {
            self.device.cmd_push_constants(self.cmd, pipeline.layout, vk::ShaderStageFlags::COMPUTE, 0, push);
            self.device.cmd_dispatch(self.cmd, groups[0], groups[1], groups[2]);
        }
    }
}

/// Records `record` into one command buffer, submits it and waits. Fails on the validation
/// errors reported meanwhile (an earlier submission's errors do not fail this one).
pub fn submit(ctx: &Arc<Context>, record: impl FnOnce(&Recorder)) -> Result<()> {
    let mut stream = Stream::new(ctx)?;
    stream.submit(record)?;
    stream.finish()
}

/// Submissions one after another on the queue, up to as many in flight as the caller lets wait
/// (the renderer's bands, two at a time: the device starts a band while the host records the
/// next). Holds the context's submission lock throughout, so the queue and the pool are its
/// alone; later submissions follow earlier ones in submission order (a barrier in a later one
/// orders it after the earlier ones' work). Dropped unfinished, it waits for what it submitted.
pub struct Stream<'a> {
    ctx: &'a Arc<Context>,
    submission: Submission<'a>,
    errors_before: u32,
    /// Submitted and not yet waited for, oldest first.
    pending: std::collections::VecDeque<(vk::CommandBuffer, vk::Fence)>,
}

impl<'a> Stream<'a> {
    pub fn new(ctx: &'a Arc<Context>) -> Result<Stream<'a>> {
        let submission = ctx.submission();
        if let Some(lost) = ctx.lost() {
            return Err(lost.into());
        }
        Ok(Stream { ctx, submission, errors_before: ctx.validation_errors(), pending: Default::default() })
    }

    /// Submissions not yet waited for.
    pub fn in_flight(&self) -> usize {
        self.pending.len()
    }

    /// Records `record` into a command buffer of its own and submits it, not waiting.
    pub fn submit(&mut self, record: impl FnOnce(&Recorder)) -> Result<()> {
        let device = &self.ctx.device;
        let pool = self.submission.command_pool;
        let cmd_info = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        let cmd = unsafe { device.allocate_command_buffers(&cmd_info) }.context("vkAllocateCommandBuffers")?[0];
        let fence = match unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) } {
            Ok(f) => f,
            Err(e) => {
                unsafe { device.free_command_buffers(pool, &[cmd]) };
                return Err(anyhow!("vkCreateFence: {e}"));
            }
        };
        let submitted = (|| -> Result<()> {
            unsafe {
                let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
                device.begin_command_buffer(cmd, &begin).context("vkBeginCommandBuffer")?;
                record(&Recorder { device, cmd });
                device.end_command_buffer(cmd).context("vkEndCommandBuffer")?;
                let cmds = [cmd];
                let mut info = vk::SubmitInfo::default().command_buffers(&cmds);
                let (never, stage, one) =
                    (self.ctx.simulated_hang.map(|s| [s]), [vk::PipelineStageFlags::ALL_COMMANDS], [1u64]);
                let mut timeline = vk::TimelineSemaphoreSubmitInfo::default().wait_semaphore_values(&one);
                if let Some(never) = &never {
                    info = info.wait_semaphores(never).wait_dst_stage_mask(&stage).push_next(&mut timeline);
                }
                match device.queue_submit(self.submission.queue, &[info], fence) {
                    Err(vk::Result::ERROR_DEVICE_LOST) => {
                        Err(self.ctx.mark_lost("was lost (VK_ERROR_DEVICE_LOST at submission)".into()).into())
                    }
                    r => r.context("vkQueueSubmit"),
                }
            }
        })();
        match submitted {
            Ok(()) => {
                self.pending.push_back((cmd, fence));
                Ok(())
            }
            Err(e) => {
                unsafe {
                    device.destroy_fence(fence, None);
                    device.free_command_buffers(pool, &[cmd]);
                }
                Err(e)
            }
        }
    }

    /// Waits for the oldest submission in flight (none: returns at once).
    pub fn wait_oldest(&mut self) -> Result<()> {
        let Some(&(cmd, fence)) = self.pending.front() else { return Ok(()) };
        let device = &self.ctx.device;
        let timeout = self.ctx.timeout.as_nanos().min(u64::MAX as u128) as u64;
        let waited = unsafe { device.wait_for_fences(&[fence], true, timeout) };
        match waited {
            Ok(()) => {
                self.pending.pop_front();
                unsafe {
                    device.destroy_fence(fence, None);
                    device.free_command_buffers(self.submission.command_pool, &[cmd]);
                }
                Ok(())
            }
            Err(vk::Result::TIMEOUT) => {
                self.abandon();
                let why = format!(
                    "did not finish a submission within {:.3} s (VKRAY_GPU_TIMEOUT_MS)",
                    self.ctx.timeout.as_secs_f64()
                );
                Err(self.ctx.mark_lost(why).into())
            }
            Err(vk::Result::ERROR_DEVICE_LOST) => {
                self.abandon();
                Err(self.ctx.mark_lost("was lost (VK_ERROR_DEVICE_LOST)".into()).into())
            }
            Err(e) => {
                // Whether the work finished is unknown: as after a timeout, it may still run.
                self.abandon();
                Err(self.ctx.mark_lost(format!("could not be waited for (vkWaitForFences: {e})")).into())
            }
        }
    }

    /// Waits for every submission, then fails on the validation errors reported since the stream
    /// began.
    pub fn finish(mut self) -> Result<()> {
        while !self.pending.is_empty() {
            self.wait_oldest()?;
        }
        let errors = self.ctx.validation_errors() - self.errors_before;
        if errors > 0 {
            bail!("{errors} Vulkan validation error(s) in this submission (printed above)");
        }
        Ok(())
    }

    /// Gives up on the submissions in flight: a pending command buffer may not be freed, nor its
    /// fence destroyed, and the device may never finish them, so they are leaked with the rest of
    /// the abandoned device (gpu/context.rs).
    fn abandon(&mut self) {
        self.pending.clear();
    }
}

impl Drop for Stream<'_> {
    fn drop(&mut self) {
        // An error between submissions (or a panic) leaves work in flight that uses the caller's
        // buffers: wait for it (each wait bounded by the timeout) before they can go.
        while !self.pending.is_empty() {
            if self.wait_oldest().is_err() {
                break;
            }
        }
    }
}
