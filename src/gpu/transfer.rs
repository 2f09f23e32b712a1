//! The two kinds of buffer data crosses to and from the device in: inputs uploaded once (written
//! in place where device memory is host-visible, otherwise through staging copies in one
//! submission) and outputs read back (likewise). Each is checked against the device's storage
//! buffer range and allocation limit first, so a scene or frame too large says so (`TooLarge`) instead of failing in
//! the driver.

use super::buffer::Buffer;
use super::context::Context;
pub use super::error::TooLarge;
use super::submit::{submit, Recorder, Stage};
use anyhow::Result;
use ash::vk;
use std::sync::Arc;

fn check_size(ctx: &Context, size: u64, what: &str, hint: &'static str) -> Result<()> {
    let limit = ctx.info.buffer_limit();
    if size > limit {
        let device = ctx.info.name.clone();
        return Err(TooLarge { what: what.into(), size, limit, device, hint }.into());
    }
    Ok(())
}

/// Storage buffers holding `inputs` (binding, bytes, what), in one submission for all the staging
/// copies there are (none where device memory is host-visible).
pub fn upload(ctx: &Arc<Context>, inputs: &[(u32, &[u8], &str)]) -> Result<Vec<(u32, Buffer)>> {
    let mut out = vec![];
    let mut staged = vec![];
    for (n, bytes, what) in inputs {
        let size = bytes.len() as u64;
        check_size(ctx, size, what, "; render it with --backend cpu")?;
        let usage = vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::TRANSFER_DST;
        let mut buf = Buffer::new(ctx, size, usage, false)?;
        if size > 0 {
            if buf.is_mapped() {
                buf.write(bytes);
            } else {
                let mut st = Buffer::new(ctx, size, vk::BufferUsageFlags::TRANSFER_SRC, true)?;
                st.write(bytes);
                staged.push((st, out.len(), size));
            }
        }
        out.push((*n, buf));
    }
    if !staged.is_empty() {
        submit(ctx, |rec| {
            for (st, i, size) in &staged {
                rec.copy(st, &out[*i].1, *size);
            }
            rec.barrier(Stage::Transfer, Stage::Shader);
        })?;
    }
    Ok(out)
}

/// A storage buffer the kernel writes and the host reads back: mapped where device memory is
/// host-visible, else copied into a host buffer by `record_readback`.
pub struct Output {
    pub size: u64,
    readback: Option<Buffer>,
}

impl Output {
    /// The device buffer (to bind) and its readback, `size` bytes.
    pub fn new(ctx: &Arc<Context>, size: u64, what: &str) -> Result<(Buffer, Output)> {
        check_size(ctx, size, what, "; render smaller, or with --backend cpu")?;
        let usage = vk::BufferUsageFlags::STORAGE_BUFFER
            | vk::BufferUsageFlags::TRANSFER_SRC
            | vk::BufferUsageFlags::TRANSFER_DST;
        let buf = Buffer::new(ctx, size, usage, false)?;
        // Read in place only from cached memory; uncached (write-combined) memory is copied out.
        let readback = if buf.is_mapped() && buf.is_cached() {
            None
        } else {
            Some(Buffer::new(ctx, size, vk::BufferUsageFlags::TRANSFER_DST, true)?)
        };
        Ok((buf, Output { size, readback }))
    }

    pub fn needs_copy(&self) -> bool {
        self.readback.is_some() && self.size > 0
    }

    /// Records the copy of the first `len` bytes from `device` (after a Shader → Transfer barrier).
    pub fn record_readback(&self, rec: &Recorder, device: &Buffer, len: u64) {
        if let Some(rb) = &self.readback {
            rec.copy(device, rb, len.min(self.size));
        }
    }

    /// The first `len` bytes, after the submission that wrote (and copied) them.
    pub fn read(&self, device: &Buffer, len: u64) -> Vec<u8> {
        self.bytes(device, len).to_vec()
    }

    /// As `read`, in place.
    pub fn bytes<'a>(&'a self, device: &'a Buffer, len: u64) -> &'a [u8] {
        self.readback.as_ref().unwrap_or(device).bytes(len.min(self.size) as usize)
    }
}
