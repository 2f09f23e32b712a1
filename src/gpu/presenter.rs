//! Presentation: the renderer's RGBA8 frame into the window's swapchain, on the renderer's own
//! device and queue.
//!
//! The path: the frame's bytes (already on the host, in `Frame.rgba8`: the same bytes `s` saves
//! and `vkray render` writes) go into a host-visible staging buffer, swizzled when the swapchain is
//! BGRA; `vkCmdCopyBufferToImage` puts them into an image of the frame's size and the swapchain's
//! format; `vkCmdBlitImage` scales that into the acquired swapchain image, aspect kept, the rest
//! cleared. The blit filters LINEAR where the format allows it, else NEAREST; at the window's own
//! size it is a plain copy. On lavapipe every memory is host memory, so the host hop costs one
//! memcpy; it keeps the renderer untouched (no second renderer, no second kernel path).
//!
//! One frame in flight: a fence guards the command buffer and staging memory; the acquire
//! semaphore is waited on by the copy, and a semaphore per swapchain image orders the present
//! after it. Out-of-date or suboptimal swapchains (a resize) are made again.
//!
//! In gpu/ beside the context that makes the window's surface (issue 34). About 500 lines, over
//! the 400 the project keeps to: the swapchain, the upload image and the present's fence and
//! semaphores are made, remade on a resize and destroyed together, and split apart each would
//! need the others' handles.

use crate::frame::Frame;
use crate::gpu::buffer::Buffer;
use crate::gpu::Context;
use anyhow::{anyhow, bail, Context as _, Result};
use ash::vk;
use std::sync::Arc;

/// The swapchain and what belongs to each of its images.
struct Chain {
    handle: vk::SwapchainKHR,
    images: Vec<vk::Image>,
    /// Signalled by the copy into image i, waited on by its present.
    copied: Vec<vk::Semaphore>,
    extent: vk::Extent2D,
}

/// The frame on its way: a staging buffer and an image of the frame's size.
struct Upload {
    buffer: Buffer,
    image: vk::Image,
    memory: vk::DeviceMemory,
    width: u32,
    height: u32,
}

pub struct Presenter {
    ctx: Arc<Context>,
    loader: ash::khr::swapchain::Device,
    format: vk::SurfaceFormatKHR,
    /// Whether the swapchain's bytes are BGRA (the renderer's are RGBA).
    bgra: bool,
    filter: vk::Filter,
    chain: Option<Chain>,
    upload: Option<Upload>,
    pool: vk::CommandPool,
    commands: vk::CommandBuffer,
    acquired: vk::Semaphore,
    /// Signalled when the last submission finished (created signalled).
    idle: vk::Fence,
    /// Set when the swapchain no longer matches the window (resize, suboptimal).
    stale: bool,
}

/// Formats whose bytes are the frame's bytes, in some channel order; UNORM first: the frame's
/// bytes are display values already (the PNG has no gamma), so no sRGB conversion may touch them.
const FORMATS: [(vk::Format, bool); 4] = [
    (vk::Format::B8G8R8A8_UNORM, true),
    (vk::Format::R8G8B8A8_UNORM, false),
    (vk::Format::B8G8R8A8_SRGB, true),
    (vk::Format::R8G8B8A8_SRGB, false),
];

fn subresource() -> vk::ImageSubresourceRange {
    vk::ImageSubresourceRange::default().aspect_mask(vk::ImageAspectFlags::COLOR).level_count(1).layer_count(1)
}

fn layers() -> vk::ImageSubresourceLayers {
    vk::ImageSubresourceLayers::default().aspect_mask(vk::ImageAspectFlags::COLOR).layer_count(1)
}

struct Transition {
    image: vk::Image,
    from: (vk::ImageLayout, vk::PipelineStageFlags, vk::AccessFlags),
    to: (vk::ImageLayout, vk::PipelineStageFlags, vk::AccessFlags),
}

fn transition(device: &ash::Device, cmd: vk::CommandBuffer, t: Transition) {
    let barrier = vk::ImageMemoryBarrier::default()
        .image(t.image)
        .subresource_range(subresource())
        .old_layout(t.from.0)
        .new_layout(t.to.0)
        .src_access_mask(t.from.2)
        .dst_access_mask(t.to.2)
        .src_queue_family_index(vk::QUEUE_FAMILY_IGNORED)
        .dst_queue_family_index(vk::QUEUE_FAMILY_IGNORED);
    unsafe { device.cmd_pipeline_barrier(cmd, t.from.1, t.to.1, vk::DependencyFlags::empty(), &[], &[], &[barrier]) };
}

/// The largest rectangle of the frame's aspect centred in the window: (offset, extent).
fn fit(frame: (u32, u32), window: vk::Extent2D) -> ([i32; 2], [i32; 2]) {
    let (fw, fh) = (frame.0 as u64, frame.1 as u64);
    let (ww, wh) = (window.width as u64, window.height as u64);
    let (w, h) = if ww * fh <= wh * fw { (ww, (ww * fh / fw).max(1)) } else { ((wh * fw / fh).max(1), wh) };
    let (x, y) = ((ww - w) / 2, (wh - h) / 2);
    ([x as i32, y as i32], [w as i32, h as i32])
}

impl Presenter {
    pub fn new(ctx: &Arc<Context>) -> Result<Presenter> {
        let surface = ctx.surface.as_ref().context("the device context was made without a window surface")?;
        let formats = unsafe { surface.loader.get_physical_device_surface_formats(ctx.physical, surface.handle) }
            .context("vkGetPhysicalDeviceSurfaceFormatsKHR")?;
        let (format, bgra) = FORMATS
            .iter()
            .find_map(|&(f, bgra)| formats.iter().find(|s| s.format == f).map(|s| (*s, bgra)))
            .ok_or_else(|| {
                anyhow!("the window offers no 8-bit RGBA or BGRA swapchain format (it offers {formats:?})")
            })?;
        let props = unsafe { ctx.instance.get_physical_device_format_properties(ctx.physical, format.format) };
        let features = props.optimal_tiling_features;
        if !features.contains(vk::FormatFeatureFlags::BLIT_SRC | vk::FormatFeatureFlags::BLIT_DST) {
            bail!("{} cannot blit {:?} images, which the viewer needs to scale frames", ctx.info.name, format.format);
        }
        let filter = if features.contains(vk::FormatFeatureFlags::SAMPLED_IMAGE_FILTER_LINEAR) {
            vk::Filter::LINEAR
        } else {
            vk::Filter::NEAREST
        };
        let device = &ctx.device;
        let loader = ash::khr::swapchain::Device::new(&ctx.instance, device);
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(ctx.queue_family)
            .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
        // Each handle is owned by `this` as soon as it exists, so an error drops what was made.
        let mut this = Presenter {
            ctx: ctx.clone(),
            loader,
            format,
            bgra,
            filter,
            chain: None,
            upload: None,
            pool: vk::CommandPool::null(),
            commands: vk::CommandBuffer::null(),
            acquired: vk::Semaphore::null(),
            idle: vk::Fence::null(),
            stale: true,
        };
        this.pool = unsafe { device.create_command_pool(&pool_info, None) }.context("vkCreateCommandPool")?;
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(this.pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        this.commands = unsafe { device.allocate_command_buffers(&alloc) }.context("vkAllocateCommandBuffers")?[0];
        this.acquired = unsafe { device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) }
            .context("vkCreateSemaphore")?;
        let signalled = vk::FenceCreateInfo::default().flags(vk::FenceCreateFlags::SIGNALED);
        this.idle = unsafe { device.create_fence(&signalled, None) }.context("vkCreateFence")?;
        Ok(this)
    }

    /// The window changed size: the swapchain is made again before the next present.
    pub fn resized(&mut self) {
        self.stale = true;
    }

    /// vkDeviceWaitIdle, holding the queue (which it needs to own, as the renderer may use it);
    /// only on a device not abandoned, where every submission was waited for within the timeout
    /// and only presents can be left.
    fn device_wait_idle(&self) -> Result<()> {
        let _queue = self.ctx.submission();
        if let Some(lost) = self.ctx.lost() {
            return Err(lost.into());
        }
        unsafe { self.ctx.device.device_wait_idle() }.context("vkDeviceWaitIdle")
    }

    /// Waits for the last present copy, as long as a submission may take (gpu/context.rs).
    fn wait_idle(&self) -> Result<()> {
        if let Some(lost) = self.ctx.lost() {
            return Err(lost.into());
        }
        let timeout = self.ctx.timeout.as_nanos().min(u64::MAX as u128) as u64;
        match unsafe { self.ctx.device.wait_for_fences(&[self.idle], true, timeout) } {
            Ok(()) => Ok(()),
            Err(vk::Result::TIMEOUT) => {
                let why = format!(
                    "did not finish presenting a frame within {:.3} s (VKRAY_GPU_TIMEOUT_MS)",
                    self.ctx.timeout.as_secs_f64()
                );
                Err(self.ctx.mark_lost(why).into())
            }
            Err(vk::Result::ERROR_DEVICE_LOST) => {
                Err(self.ctx.mark_lost("was lost (VK_ERROR_DEVICE_LOST)".into()).into())
            }
            Err(e) => Err(self.ctx.mark_lost(format!("could not be waited for (vkWaitForFences: {e})")).into()),
        }
    }

    /// (Re)makes the swapchain for a window of `window` pixels; false when the window has no area
    /// (minimised), when nothing can be shown.
    fn ensure_chain(&mut self, window: (u32, u32)) -> Result<bool> {
        if !self.stale && self.chain.is_some() {
            return Ok(true);
        }
        let surface = self.ctx.surface.as_ref().expect("checked in new");
        let caps =
            unsafe { surface.loader.get_physical_device_surface_capabilities(self.ctx.physical, surface.handle) }
                .context("vkGetPhysicalDeviceSurfaceCapabilitiesKHR")?;
        let extent = if caps.current_extent.width == u32::MAX {
            vk::Extent2D {
                width: window.0.clamp(caps.min_image_extent.width, caps.max_image_extent.width),
                height: window.1.clamp(caps.min_image_extent.height, caps.max_image_extent.height),
            }
        } else {
            caps.current_extent
        };
        if extent.width == 0 || extent.height == 0 {
            return Ok(false);
        }
        if !caps.supported_usage_flags.contains(vk::ImageUsageFlags::TRANSFER_DST) {
            bail!("the window's swapchain images cannot be copied into (no TRANSFER_DST usage)");
        }
        let count = match caps.max_image_count {
            0 => caps.min_image_count + 1,
            max => (caps.min_image_count + 1).min(max),
        };
        let alpha = [
            vk::CompositeAlphaFlagsKHR::OPAQUE,
            vk::CompositeAlphaFlagsKHR::INHERIT,
            vk::CompositeAlphaFlagsKHR::PRE_MULTIPLIED,
            vk::CompositeAlphaFlagsKHR::POST_MULTIPLIED,
        ]
        .into_iter()
        .find(|a| caps.supported_composite_alpha.contains(*a))
        .unwrap_or(vk::CompositeAlphaFlagsKHR::OPAQUE);
        // The old swapchain's images may still be in use by the last submission and present.
        self.wait_idle()?;
        self.device_wait_idle()?;
        let old = self.chain.take();
        let info = vk::SwapchainCreateInfoKHR::default()
            .surface(surface.handle)
            .min_image_count(count)
            .image_format(self.format.format)
            .image_color_space(self.format.color_space)
            .image_extent(extent)
            .image_array_layers(1)
            .image_usage(vk::ImageUsageFlags::TRANSFER_DST)
            .image_sharing_mode(vk::SharingMode::EXCLUSIVE)
            .pre_transform(caps.current_transform)
            .composite_alpha(alpha)
            // FIFO: the one mode every driver has; frames here are slower than the display anyway.
            .present_mode(vk::PresentModeKHR::FIFO)
            .clipped(true)
            .old_swapchain(old.as_ref().map_or(vk::SwapchainKHR::null(), |c| c.handle));
        let made = unsafe { self.loader.create_swapchain(&info, None) };
        if let Some(old) = old {
            self.destroy_chain(old);
        }
        let handle = made.context("vkCreateSwapchainKHR")?;
        let mut chain = Chain { handle, images: vec![], copied: vec![], extent };
        let images = unsafe { self.loader.get_swapchain_images(handle) };
        let images = match images {
            Ok(i) => i,
            Err(e) => {
                self.destroy_chain(chain);
                return Err(anyhow!(e).context("vkGetSwapchainImagesKHR"));
            }
        };
        for _ in &images {
            match unsafe { self.ctx.device.create_semaphore(&vk::SemaphoreCreateInfo::default(), None) } {
                Ok(s) => chain.copied.push(s),
                Err(e) => {
                    self.destroy_chain(chain);
                    return Err(anyhow!(e).context("vkCreateSemaphore"));
                }
            }
        }
        chain.images = images;
        self.chain = Some(chain);
        self.stale = false;
        Ok(true)
    }

    fn destroy_chain(&self, chain: Chain) {
        unsafe {
            for s in chain.copied {
                self.ctx.device.destroy_semaphore(s, None);
            }
            self.loader.destroy_swapchain(chain.handle, None);
        }
    }

    /// A staging buffer and image for a `width` x `height` frame (kept while the size stays).
    fn ensure_upload(&mut self, width: u32, height: u32) -> Result<()> {
        if self.upload.as_ref().is_some_and(|u| (u.width, u.height) == (width, height)) {
            return Ok(());
        }
        if let Some(old) = self.upload.take() {
            self.destroy_upload(old);
        }
        let device = &self.ctx.device;
        let bytes = width as u64 * height as u64 * 4;
        let buffer = Buffer::new(&self.ctx, bytes, vk::BufferUsageFlags::TRANSFER_SRC, true)?;
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(self.format.format)
            .extent(vk::Extent3D { width, height, depth: 1 })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(vk::ImageUsageFlags::TRANSFER_DST | vk::ImageUsageFlags::TRANSFER_SRC)
            .sharing_mode(vk::SharingMode::EXCLUSIVE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        let image = unsafe { device.create_image(&info, None) }.context("vkCreateImage")?;
        let req = unsafe { device.get_image_memory_requirements(image) };
        let Some(type_index) = self.ctx.memory_type(
            req.memory_type_bits,
            vk::MemoryPropertyFlags::empty(),
            vk::MemoryPropertyFlags::DEVICE_LOCAL,
        ) else {
            unsafe { device.destroy_image(image, None) };
            bail!("no memory type for a {width}x{height} image");
        };
        let alloc = vk::MemoryAllocateInfo::default().allocation_size(req.size).memory_type_index(type_index);
        let memory = match unsafe { device.allocate_memory(&alloc, None) } {
            Ok(m) => m,
            Err(e) => {
                unsafe { device.destroy_image(image, None) };
                return Err(anyhow!(e).context("vkAllocateMemory (the frame's image)"));
            }
        };
        let upload = Upload { buffer, image, memory, width, height };
        if let Err(e) = unsafe { device.bind_image_memory(image, memory, 0) } {
            self.destroy_upload(upload);
            return Err(anyhow!(e).context("vkBindImageMemory"));
        }
        self.upload = Some(upload);
        Ok(())
    }

    fn destroy_upload(&self, upload: Upload) {
        unsafe {
            self.ctx.device.destroy_image(upload.image, None);
            self.ctx.device.free_memory(upload.memory, None);
        }
        drop(upload.buffer);
    }

    /// Shows `frame` in a window of `window` pixels (scaled to fit, aspect kept).
    pub fn present(&mut self, frame: &Frame, window: (u32, u32)) -> Result<()> {
        for _ in 0..3 {
            if !self.ensure_chain(window)? {
                return Ok(());
            }
            if self.try_present(frame)? {
                return Ok(());
            }
            self.stale = true;
        }
        bail!("the window's swapchain stayed out of date after being made again three times")
    }

    /// One acquire, copy and present; false when the swapchain was out of date before anything was
    /// submitted (the caller makes it again and retries).
    fn try_present(&mut self, frame: &Frame) -> Result<bool> {
        self.wait_idle()?;
        self.ensure_upload(frame.width, frame.height)?;
        let chain = self.chain.as_ref().expect("ensured");
        // Unbounded: the previous frame's copy finished (wait_idle), so only the presentation
        // engine holds images back, as a hidden window's may for as long as it is hidden.
        let acquired =
            unsafe { self.loader.acquire_next_image(chain.handle, u64::MAX, self.acquired, vk::Fence::null()) };
        let index = match acquired {
            Ok((i, suboptimal)) => {
                self.stale |= suboptimal;
                i
            }
            Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => return Ok(false),
            Err(e) => return Err(anyhow!(e).context("vkAcquireNextImageKHR")),
        };
        let upload = self.upload.as_mut().expect("ensured");
        if self.bgra {
            let mut swizzled = frame.rgba8.clone();
            for p in swizzled.chunks_exact_mut(4) {
                p.swap(0, 2);
            }
            upload.buffer.write(&swizzled);
        } else {
            upload.buffer.write(&frame.rgba8);
        }
        let upload = self.upload.as_ref().expect("ensured");
        let target = chain.images[index as usize];
        let device = &self.ctx.device;
        let cmd = self.commands;
        unsafe {
            device.reset_command_buffer(cmd, vk::CommandBufferResetFlags::empty()).context("vkResetCommandBuffer")?;
            let begin = vk::CommandBufferBeginInfo::default().flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device.begin_command_buffer(cmd, &begin).context("vkBeginCommandBuffer")?;
        }
        let transfer = vk::PipelineStageFlags::TRANSFER;
        let write = vk::AccessFlags::TRANSFER_WRITE;
        let dst = vk::ImageLayout::TRANSFER_DST_OPTIMAL;
        // The frame's image: its old contents are not needed.
        transition(
            device,
            cmd,
            Transition {
                image: upload.image,
                from: (vk::ImageLayout::UNDEFINED, vk::PipelineStageFlags::TOP_OF_PIPE, vk::AccessFlags::empty()),
                to: (dst, transfer, write),
            },
        );
        let region = vk::BufferImageCopy::default().image_subresource(layers()).image_extent(vk::Extent3D {
            width: frame.width,
            height: frame.height,
            depth: 1,
        });
        unsafe { device.cmd_copy_buffer_to_image(cmd, upload.buffer.handle(), upload.image, dst, &[region]) };
        transition(
            device,
            cmd,
            Transition {
                image: upload.image,
                from: (dst, transfer, write),
                to: (vk::ImageLayout::TRANSFER_SRC_OPTIMAL, transfer, vk::AccessFlags::TRANSFER_READ),
            },
        );
        // The swapchain image: the acquire semaphore is waited on at the transfer stage.
        transition(
            device,
            cmd,
            Transition {
                image: target,
                from: (vk::ImageLayout::UNDEFINED, transfer, vk::AccessFlags::empty()),
                to: (dst, transfer, write),
            },
        );
        let (offset, size) = fit((frame.width, frame.height), chain.extent);
        let covers = offset == [0, 0] && size == [chain.extent.width as i32, chain.extent.height as i32];
        if !covers {
            let grey = vk::ClearColorValue { float32: [0.12, 0.12, 0.12, 1.0] };
            unsafe { device.cmd_clear_color_image(cmd, target, dst, &grey, &[subresource()]) };
            // The blit writes over part of what the clear wrote.
            transition(
                device,
                cmd,
                Transition { image: target, from: (dst, transfer, write), to: (dst, transfer, write) },
            );
        }
        let blit = vk::ImageBlit::default()
            .src_subresource(layers())
            .src_offsets([
                vk::Offset3D::default(),
                vk::Offset3D { x: frame.width as i32, y: frame.height as i32, z: 1 },
            ])
            .dst_subresource(layers())
            .dst_offsets([
                vk::Offset3D { x: offset[0], y: offset[1], z: 0 },
                vk::Offset3D { x: offset[0] + size[0], y: offset[1] + size[1], z: 1 },
            ]);
        unsafe {
            device.cmd_blit_image(
                cmd,
                upload.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                target,
                dst,
                &[blit],
                self.filter,
            )
        };
        transition(
            device,
            cmd,
            Transition {
                image: target,
                from: (dst, transfer, write),
                to: (
                    vk::ImageLayout::PRESENT_SRC_KHR,
                    vk::PipelineStageFlags::BOTTOM_OF_PIPE,
                    vk::AccessFlags::empty(),
                ),
            },
        );
        unsafe { device.end_command_buffer(cmd) }.context("vkEndCommandBuffer")?;
        let copied = [chain.copied[index as usize]];
        let waits = [self.acquired];
        let stages = [transfer];
        let cmds = [cmd];
        let submit = vk::SubmitInfo::default()
            .wait_semaphores(&waits)
            .wait_dst_stage_mask(&stages)
            .command_buffers(&cmds)
            .signal_semaphores(&copied);
        let swapchains = [chain.handle];
        let indices = [index];
        let present =
            vk::PresentInfoKHR::default().wait_semaphores(&copied).swapchains(&swapchains).image_indices(&indices);
        let queue = self.ctx.submission();
        unsafe {
            device.reset_fences(&[self.idle]).context("vkResetFences")?;
            if let Err(e) = device.queue_submit(queue.queue, &[submit], self.idle) {
                if e == vk::Result::ERROR_DEVICE_LOST {
                    return Err(self.ctx.mark_lost("was lost (VK_ERROR_DEVICE_LOST at a present)".into()).into());
                }
                // Nothing will signal the fence now; leave it signalled for the next wait.
                let _ = device.queue_submit(queue.queue, &[], self.idle);
                return Err(anyhow!(e).context("vkQueueSubmit (present copy)"));
            }
            match self.loader.queue_present(queue.queue, &present) {
                Ok(suboptimal) => self.stale |= suboptimal,
                Err(vk::Result::ERROR_OUT_OF_DATE_KHR) => self.stale = true,
                Err(vk::Result::ERROR_DEVICE_LOST) => {
                    return Err(self.ctx.mark_lost("was lost (VK_ERROR_DEVICE_LOST at a present)".into()).into())
                }
                Err(e) => return Err(anyhow!(e).context("vkQueuePresentKHR")),
            }
        }
        Ok(true)
    }
}

impl Drop for Presenter {
    fn drop(&mut self) {
        if !self.ctx.may_destroy() {
            return;
        }
        let _ = self.device_wait_idle();
        if let Some(c) = self.chain.take() {
            self.destroy_chain(c);
        }
        if let Some(u) = self.upload.take() {
            self.destroy_upload(u);
        }
        unsafe {
            let device = &self.ctx.device;
            device.destroy_fence(self.idle, None);
            device.destroy_semaphore(self.acquired, None);
            // Freed with the pool.
            device.destroy_command_pool(self.pool, None);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_fit_the_window_with_their_aspect() {
        let window = |w, h| vk::Extent2D { width: w, height: h };
        assert_eq!(fit((160, 120), window(160, 120)), ([0, 0], [160, 120]));
        assert_eq!(fit((80, 60), window(160, 120)), ([0, 0], [160, 120]));
        assert_eq!(fit((160, 120), window(320, 120)), ([80, 0], [160, 120]));
        assert_eq!(fit((160, 120), window(160, 240)), ([0, 60], [160, 120]));
    }
}
