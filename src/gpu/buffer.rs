//! Storage buffers and their memory, released on drop. Works with lavapipe's single
//! host-visible device-local memory type (mapped directly) and with GPUs whose device-local memory
//! is not host-visible (staging copies, recorded by the caller's command buffer).

use super::context::Context;
pub use super::error::OutOfMemory;
use anyhow::{anyhow, Context as _, Result};
use ash::vk;
use std::sync::Arc;

/// Its handle and size are read-only to safe code: `write` and `read` check lengths against the
/// size the memory was allocated with, so no safe call reaches past the mapping.
pub struct Buffer {
    ctx: Arc<Context>,
    buffer: vk::Buffer,
    memory: vk::DeviceMemory,
    size: u64,
    /// Host pointer when the memory is host-visible (kept mapped for the buffer's life).
    mapped: Option<*mut u8>,
    cached: bool,
}

// The mapped pointer is only used through &mut self / &self accessors below.
unsafe impl Send for Buffer {}

impl Buffer {
    /// A buffer of `size` bytes (at least 16: Vulkan has no empty buffers). With `host` the memory
    /// must be host-visible and coherent; otherwise device-local is preferred and mapping is used
    /// only when that memory happens to be host-visible and staging is not forced.
    pub fn new(ctx: &Arc<Context>, size: u64, usage: vk::BufferUsageFlags, host: bool) -> Result<Buffer> {
        let size = size.max(16);
        // A buffer whose device address is asked for needs memory allocated with that flag.
        let addressed = usage.contains(vk::BufferUsageFlags::SHADER_DEVICE_ADDRESS);
        let device = &ctx.device;
        let info = vk::BufferCreateInfo::default().size(size).usage(usage).sharing_mode(vk::SharingMode::EXCLUSIVE);
        let out_of_memory = |code: vk::Result, heap: Option<u32>| {
            let heaps = &ctx.memory.memory_heaps[..ctx.memory.memory_heap_count as usize];
            let heap_size =
                heap.map_or_else(|| heaps.iter().map(|h| h.size).max().unwrap_or(0), |i| heaps[i as usize].size);
            anyhow::Error::from(OutOfMemory { size, heap_size, device: ctx.info.name.clone(), code })
        };
        let is_oom =
            |e: vk::Result| matches!(e, vk::Result::ERROR_OUT_OF_DEVICE_MEMORY | vk::Result::ERROR_OUT_OF_HOST_MEMORY);
        let buffer = match unsafe { device.create_buffer(&info, None) } {
            Ok(b) => b,
            Err(e) if is_oom(e) => return Err(out_of_memory(e, None)),
            Err(e) => return Err(anyhow!(e).context("vkCreateBuffer")),
        };
        let req = unsafe { device.get_buffer_memory_requirements(buffer) };
        let hv = vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
        let (required, preferred) = if host {
            (hv, vk::MemoryPropertyFlags::HOST_CACHED)
        } else {
            (vk::MemoryPropertyFlags::empty(), vk::MemoryPropertyFlags::DEVICE_LOCAL)
        };
        let Some(type_index) = ctx.memory_type(req.memory_type_bits, required, preferred) else {
            unsafe { device.destroy_buffer(buffer, None) };
            return Err(anyhow!("no memory type for a {size}-byte buffer ({required:?})"));
        };
        let mut flags_info = vk::MemoryAllocateFlagsInfo::default().flags(vk::MemoryAllocateFlags::DEVICE_ADDRESS);
        let mut alloc = vk::MemoryAllocateInfo::default().allocation_size(req.size).memory_type_index(type_index);
        if addressed {
            alloc = alloc.push_next(&mut flags_info);
        }
        let memory = match unsafe { device.allocate_memory(&alloc, None) } {
            Ok(m) => m,
            Err(e) => {
                unsafe { device.destroy_buffer(buffer, None) };
                if is_oom(e) {
                    return Err(out_of_memory(e, Some(ctx.memory.memory_types[type_index as usize].heap_index)));
                }
                return Err(anyhow!(e).context(format!("vkAllocateMemory ({size} bytes)")));
            }
        };
        let flags = ctx.memory.memory_types[type_index as usize].property_flags;
        let cached = flags.contains(vk::MemoryPropertyFlags::HOST_CACHED);
        let mut this = Buffer { ctx: ctx.clone(), buffer, memory, size, mapped: None, cached };
        unsafe { device.bind_buffer_memory(buffer, memory, 0) }.context("vkBindBufferMemory")?;
        if flags.contains(hv) && (host || !ctx.force_staging) {
            let ptr = unsafe { device.map_memory(memory, 0, vk::WHOLE_SIZE, vk::MemoryMapFlags::empty()) }
                .context("vkMapMemory")?;
            this.mapped = Some(ptr as *mut u8);
        }
        Ok(this)
    }

    /// Whether its memory is host-cached: reads from uncached mapped memory (device-local memory
    /// on APUs and through resizable BAR) are slow, so readback maps only cached memory.
    pub fn is_cached(&self) -> bool {
        self.cached
    }

    pub fn handle(&self) -> vk::Buffer {
        self.buffer
    }

    /// Its device address (made with `SHADER_DEVICE_ADDRESS` usage on a ray-query context).
    pub fn device_address(&self) -> vk::DeviceAddress {
        let info = vk::BufferDeviceAddressInfo::default().buffer(self.buffer);
        unsafe { self.ctx.device.get_buffer_device_address(&info) }
    }

    /// Bytes allocated (at least 16).
    pub fn size(&self) -> u64 {
        self.size
    }

    pub fn is_mapped(&self) -> bool {
        self.mapped.is_some()
    }

    pub fn write(&mut self, bytes: &[u8]) {
        let ptr = self.mapped.expect("write to a mapped buffer");
        assert!(bytes.len() as u64 <= self.size);
        unsafe { std::ptr::copy_nonoverlapping(bytes.as_ptr(), ptr, bytes.len()) };
    }

    pub fn read(&self, len: usize) -> Vec<u8> {
        self.bytes(len).to_vec()
    }

    /// The first `len` mapped bytes, in place (valid until the next submission writes them).
    pub fn bytes(&self, len: usize) -> &[u8] {
        let ptr = self.mapped.expect("read from a mapped buffer");
        assert!(len as u64 <= self.size);
        unsafe { std::slice::from_raw_parts(ptr, len) }
    }
}

impl Drop for Buffer {
    fn drop(&mut self) {
        if !self.ctx.may_destroy() {
            return;
        }
        unsafe {
            if self.mapped.is_some() {
                self.ctx.device.unmap_memory(self.memory);
            }
            self.ctx.device.destroy_buffer(self.buffer, None);
            self.ctx.device.free_memory(self.memory, None);
        }
    }
}
