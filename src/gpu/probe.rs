//! The texture probe kernel: the renderer's own texture functions evaluated at given points.

use super::context::Context;
use super::job::Job;
use super::pipeline::ComputePipeline;
use super::upload::perm_table;
use crate::layout::{GpuProbePush, PROBE_WORKGROUP, TEXTURE_PROBE_BINDINGS};
use anyhow::{Context as _, Result};
use std::sync::Arc;

static TEXTURE_PROBE_SPV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/texture_probe.spv"));

/// Per point (x, y, z, fractal frequency): [perlin_noise, perlin_factor with 4 octaves,
/// 3-D checker_factor with tile 1, 0].
pub fn probe_textures(ctx: &Arc<Context>, points: &[[f32; 4]]) -> Result<Vec<[f32; 4]>> {
    let mut job = Job::new(ctx);
    job.input(bytemuck::cast_slice(points), "probe points")?;
    job.output(points.len() as u64 * 16, "probe results")?;
    job.input(bytemuck::cast_slice(&perm_table()), "the permutation table")?;
    let spirv = ash::util::read_spv(&mut std::io::Cursor::new(TEXTURE_PROBE_SPV)).context("embedded SPIR-V")?;
    let push_size = std::mem::size_of::<GpuProbePush>() as u32;
    let pipeline = ComputePipeline::new(ctx, &spirv, TEXTURE_PROBE_BINDINGS.len() as u32, push_size, &[])?;
    let count = points.len() as u32;
    let out = job.run(&pipeline, |rec| {
        let push = GpuProbePush { count };
        rec.push_and_dispatch(bytemuck::bytes_of(&push), [count.div_ceil(PROBE_WORKGROUP), 1, 1]);
    })?;
    Ok(bytemuck::pod_collect_to_vec(&out[0]))
}
