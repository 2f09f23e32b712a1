//! Renders a `SceneData<f32>` with the compute kernel: upload, one dispatch per band of rows
//! (one invocation per pixel), read back colours and primary-object ids.

use super::buffer::Buffer;
use super::context::Context;
use super::pipeline::ComputePipeline;
use super::upload::{scene_buffers, spec_constants};
use crate::image_out::Frame;
use crate::layout::{GpuPush, RENDER_BINDINGS, WORKGROUP};
use crate::reference::textures::PERM;
use crate::reference::SceneData;
use anyhow::{bail, Context as _, Result};
use ash::vk;
use std::sync::Arc;

static RENDER_SPV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/render.spv"));

/// Rows per dispatch: keeps each dispatch short on GPUs that have a watchdog.
const BAND_ROWS: u32 = 256;

/// Renders animation frame `scene.frame`.
pub fn render_gpu(ctx: &Arc<Context>, scene: &SceneData<f32>) -> Result<Frame> {
    let frame = scene.frame;
    let (w, h) = (scene.width, scene.height);
    let pixels = w as u64 * h as u64;
    let limit = ctx.info.max_storage_buffer_range as u64;
    let mut data = scene_buffers(scene);
    let color_bytes = pixels * 16;
    for (i, bytes) in data.iter().enumerate() {
        if bytes.len() as u64 > limit {
            bail!(
                "scene buffer {i} is {} bytes, over this device's maxStorageBufferRange of {limit}",
                bytes.len()
            );
        }
    }
    if color_bytes > limit {
        bail!("{w}x{h} needs a {color_bytes}-byte output buffer, over this device's maxStorageBufferRange of {limit}");
    }

    let device = &ctx.device;
    let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
    let mut staging = vec![];
    let inputs = data
        .drain(..)
        .map(|bytes| upload(ctx, &bytes, &mut staging))
        .collect::<Result<Vec<_>>>()?;
    let out_usage = storage | vk::BufferUsageFlags::TRANSFER_SRC;
    let out_color = Buffer::new(ctx, color_bytes, out_usage, false)?;
    let out_object = Buffer::new(ctx, pixels * 4, out_usage, false)?;
    let readback = if out_color.is_mapped() && out_object.is_mapped() {
        None
    } else {
        let dst = vk::BufferUsageFlags::TRANSFER_DST;
        Some((
            Buffer::new(ctx, color_bytes, dst, true)?,
            Buffer::new(ctx, pixels * 4, dst, true)?,
        ))
    };

    let perm_words: Vec<u32> = PERM.iter().map(|&p| p as u32).collect();
    let perm = upload(ctx, bytemuck::cast_slice(&perm_words), &mut staging)?;
    let spirv =
        ash::util::read_spv(&mut std::io::Cursor::new(RENDER_SPV)).context("embedded SPIR-V")?;
    let pipeline = ComputePipeline::new(
        ctx,
        &spirv,
        RENDER_BINDINGS.len() as u32,
        std::mem::size_of::<GpuPush>() as u32,
        &spec_constants(scene),
    )?;
    let mut all: Vec<&Buffer> = inputs.iter().collect();
    all.push(&out_color);
    all.push(&out_object);
    all.push(&perm);
    pipeline.bind(&all);

    let cmd_info = vk::CommandBufferAllocateInfo::default()
        .command_pool(ctx.command_pool)
        .level(vk::CommandBufferLevel::PRIMARY)
        .command_buffer_count(1);
    let cmd = unsafe { device.allocate_command_buffers(&cmd_info) }
        .context("vkAllocateCommandBuffers")?[0];
    let fence = unsafe { device.create_fence(&vk::FenceCreateInfo::default(), None) };
    let result = (|| -> Result<()> {
        let fence = fence.context("vkCreateFence")?;
        unsafe {
            device
                .begin_command_buffer(
                    cmd,
                    &vk::CommandBufferBeginInfo::default()
                        .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT),
                )
                .context("vkBeginCommandBuffer")?;
            for (st, dst, size) in &staging {
                device.cmd_copy_buffer(
                    cmd,
                    st.buffer,
                    *dst,
                    &[vk::BufferCopy::default().size(*size)],
                );
            }
            if !staging.is_empty() {
                barrier(
                    device,
                    cmd,
                    vk::AccessFlags::TRANSFER_WRITE,
                    vk::AccessFlags::SHADER_READ,
                    vk::PipelineStageFlags::TRANSFER,
                    vk::PipelineStageFlags::COMPUTE_SHADER,
                );
            }
            device.cmd_bind_pipeline(cmd, vk::PipelineBindPoint::COMPUTE, pipeline.pipeline);
            device.cmd_bind_descriptor_sets(
                cmd,
                vk::PipelineBindPoint::COMPUTE,
                pipeline.layout,
                0,
                &[pipeline.set],
                &[],
            );
            let mut row = 0;
            while row < h {
                let rows = BAND_ROWS.min(h - row);
                let push = GpuPush {
                    frame,
                    width: w,
                    height: h,
                    row_offset: row,
                };
                device.cmd_push_constants(
                    cmd,
                    pipeline.layout,
                    vk::ShaderStageFlags::COMPUTE,
                    0,
                    bytemuck::bytes_of(&push),
                );
                device.cmd_dispatch(cmd, w.div_ceil(WORKGROUP.0), rows.div_ceil(WORKGROUP.1), 1);
                row += rows;
            }
            if let Some((rc, ro)) = &readback {
                barrier(
                    device,
                    cmd,
                    vk::AccessFlags::SHADER_WRITE,
                    vk::AccessFlags::TRANSFER_READ,
                    vk::PipelineStageFlags::COMPUTE_SHADER,
                    vk::PipelineStageFlags::TRANSFER,
                );
                device.cmd_copy_buffer(
                    cmd,
                    out_color.buffer,
                    rc.buffer,
                    &[vk::BufferCopy::default().size(color_bytes)],
                );
                device.cmd_copy_buffer(
                    cmd,
                    out_object.buffer,
                    ro.buffer,
                    &[vk::BufferCopy::default().size(pixels * 4)],
                );
                barrier(
                    device,
                    cmd,
                    vk::AccessFlags::TRANSFER_WRITE,
                    vk::AccessFlags::HOST_READ,
                    vk::PipelineStageFlags::TRANSFER,
                    vk::PipelineStageFlags::HOST,
                );
            } else {
                barrier(
                    device,
                    cmd,
                    vk::AccessFlags::SHADER_WRITE,
                    vk::AccessFlags::HOST_READ,
                    vk::PipelineStageFlags::COMPUTE_SHADER,
                    vk::PipelineStageFlags::HOST,
                );
            }
            device
                .end_command_buffer(cmd)
                .context("vkEndCommandBuffer")?;
            let cmds = [cmd];
            let submit = vk::SubmitInfo::default().command_buffers(&cmds);
            device
                .queue_submit(ctx.queue, &[submit], fence)
                .context("vkQueueSubmit")?;
            device
                .wait_for_fences(&[fence], true, u64::MAX)
                .context("vkWaitForFences")?;
        }
        Ok(())
    })();
    unsafe {
        if let Ok(f) = fence {
            device.destroy_fence(f, None);
        }
        device.free_command_buffers(ctx.command_pool, &[cmd]);
    }
    result?;

    let (colors, objects) = match &readback {
        Some((rc, ro)) => (rc.read(color_bytes as usize), ro.read(pixels as usize * 4)),
        None => (
            out_color.read(color_bytes as usize),
            out_object.read(pixels as usize * 4),
        ),
    };
    let errors = ctx.validation_errors();
    if errors > 0 {
        bail!("{errors} Vulkan validation error(s) during the render (printed above)");
    }
    Ok(Frame {
        width: w,
        height: h,
        color: bytemuck::pod_collect_to_vec(&colors),
        object: bytemuck::pod_collect_to_vec(&objects),
    })
}

/// A storage buffer holding `bytes`: written in place where its memory is host-visible, else
/// through a staging buffer whose copy is recorded later (kept in `staging` until then).
fn upload(
    ctx: &Arc<Context>,
    bytes: &[u8],
    staging: &mut Vec<(Buffer, vk::Buffer, u64)>,
) -> Result<Buffer> {
    let size = bytes.len() as u64;
    let usage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
    let mut buf = Buffer::new(ctx, size, usage, false)?;
    if size == 0 {
        // An empty list still needs a (16-byte) buffer to bind; Vulkan forbids empty copies.
        return Ok(buf);
    }
    if buf.is_mapped() {
        buf.write(bytes);
    } else {
        let mut st = Buffer::new(ctx, size, vk::BufferUsageFlags::TRANSFER_SRC, true)?;
        st.write(bytes);
        staging.push((st, buf.buffer, size));
    }
    Ok(buf)
}

fn barrier(
    device: &ash::Device,
    cmd: vk::CommandBuffer,
    src: vk::AccessFlags,
    dst: vk::AccessFlags,
    src_stage: vk::PipelineStageFlags,
    dst_stage: vk::PipelineStageFlags,
) {
    let mb = [vk::MemoryBarrier::default()
        .src_access_mask(src)
        .dst_access_mask(dst)];
    unsafe {
        device.cmd_pipeline_barrier(
            cmd,
            src_stage,
            dst_stage,
            vk::DependencyFlags::empty(),
            &mb,
            &[],
            &[],
        )
    };
}
