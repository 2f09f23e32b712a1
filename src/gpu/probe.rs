//! Probe kernels: the renderer's own texture functions at given points, its refraction for
//! given directions, and its closest-hit search for given rays.

use super::context::Context;
use super::descriptor::DescriptorSet;
use super::device_scene::scene_set;
use super::pack::{perm_table, spec_constants, KernelReal};
use super::pipeline::PipelineKey;
use super::submit::{submit, Stage};
use super::transfer::{upload, Output};
use super::traversal::Traversal;
use crate::flat::SceneData;
use crate::layout::{
    probe_binding, ray_binding, set, BindingKind, GpuProbeHit, GpuProbePush, GpuProbeRay, GpuPush,
    OPTICS_PROBE_BINDINGS, PROBE_WORKGROUP, RAY_PROBE_BINDINGS, TEXTURE_PROBE_BINDINGS,
};
use anyhow::Result;
use std::sync::Arc;

static TEXTURE_PROBE_SPV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/texture_probe.spv"));
/// The optics probe kernel (public for the job tests).
pub static OPTICS_PROBE_SPV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/optics_probe.spv"));

/// Runs a vec4-in, vec4-out probe kernel (its INPUT and OUTPUT bindings, then `extra` inputs by
/// binding number), one set.
fn vec4_probe(
    ctx: &Arc<Context>,
    kernel: &'static str,
    spv: &[u8],
    bindings: &[(u32, BindingKind)],
    inputs: &[[f32; 4]],
    extra: &[(u32, &[u8])],
) -> Result<Vec<[f32; 4]>> {
    let push_size = std::mem::size_of::<GpuProbePush>() as u32;
    let pipeline = ctx.pipeline(PipelineKey { kernel, spec: vec![] }, spv, &[&[bindings]], push_size)?;
    let mut given: Vec<(u32, &[u8], &str)> = vec![(probe_binding::INPUT, bytemuck::cast_slice(inputs), "probe inputs")];
    given.extend(extra.iter().map(|(n, b)| (*n, *b, "probe table")));
    let mut buffers = upload(ctx, &given)?;
    let (out_buf, out) = Output::new(ctx, std::mem::size_of_val(inputs) as u64, "probe results")?;
    buffers.push((probe_binding::OUTPUT, out_buf));
    let io = DescriptorSet::new(ctx, &pipeline, 0, buffers)?;
    let count = inputs.len() as u32;
    let out_buf = io.buffer(probe_binding::OUTPUT);
    submit(ctx, |rec| {
        rec.bind(&pipeline, &[io.set]);
        for (first, groups) in dispatches(count, PROBE_WORKGROUP, ctx.info.max_workgroup_count[0]) {
            let push = GpuProbePush { count, first };
            rec.push_and_dispatch(&pipeline, bytemuck::bytes_of(&push), [groups, 1, 1]);
        }
        rec.barrier(Stage::Shader, Stage::Transfer);
        out.record_readback(rec, out_buf, out.size);
        rec.barrier(Stage::Transfer, Stage::Host);
    })?;
    Ok(bytemuck::pod_collect_to_vec(&out.read(out_buf, out.size)))
}

/// Per point (x, y, z, fractal frequency): [perlin_noise, perlin_factor with 4 octaves,
/// 3-D checker_factor with tile 1, 0].
pub fn probe_textures(ctx: &Arc<Context>, points: &[[f32; 4]]) -> Result<Vec<[f32; 4]>> {
    let perm = perm_table();
    let extra = [(probe_binding::PERM_TABLE, bytemuck::cast_slice(&perm))];
    vec4_probe(ctx, "texture_probe.spv", TEXTURE_PROBE_SPV, TEXTURE_PROBE_BINDINGS, points, &extra)
}

/// The renderer's refract_dir for incident directions (x, y, z, eta) against the normal +z:
/// [refracted x, y, z, 1 if total internal reflection else 0].
pub fn probe_refraction(ctx: &Arc<Context>, inputs: &[[f32; 4]]) -> Result<Vec<[f32; 4]>> {
    vec4_probe(ctx, "optics_probe.spv", OPTICS_PROBE_SPV, OPTICS_PROBE_BINDINGS, inputs, &[])
}

static RAY_PROBE_SPV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/ray_probe.spv"));
static RAY_PROBE_RQ_SPV: &[u8] = include_bytes!(concat!(env!("OUT_DIR"), "/ray_probe_rq.spv"));

/// Closest hits of `rays` through the renderer's intersect_scene, with t_min = `scene.eps`.
pub fn probe_rays(ctx: &Arc<Context>, scene: &SceneData<f32>, rays: &[GpuProbeRay]) -> Result<Vec<GpuProbeHit>> {
    ray_probe(ctx, scene, rays, None, Traversal::for_device(&ctx.info))
}

/// As `probe_rays` with the BVH traversal given, whatever the device would take (tests hold the
/// two traversals to one hit on any device).
#[doc(hidden)]
pub fn probe_rays_traversal(
    ctx: &Arc<Context>,
    scene: &SceneData<f32>,
    rays: &[GpuProbeRay],
    traversal: Traversal,
) -> Result<Vec<GpuProbeHit>> {
    ray_probe(ctx, scene, rays, None, traversal)
}

/// As `probe_rays`, through the device's acceleration structures (`accel`, built from `scene` on
/// a context made with `ContextOptions::ray_query`): glsl/ray_query.glsl's find_hit.
pub fn probe_rays_rq(
    ctx: &Arc<Context>,
    scene: &SceneData<f32>,
    accel: &super::accel::SceneAccel,
    rays: &[GpuProbeRay],
) -> Result<Vec<GpuProbeHit>> {
    ray_probe(ctx, scene, rays, Some(accel), Traversal::for_device(&ctx.info))
}

/// The ray probe, through the BVH or (with `accel`) through ray queries.
fn ray_probe(
    ctx: &Arc<Context>,
    scene: &SceneData<f32>,
    rays: &[GpuProbeRay],
    accel: Option<&super::accel::SceneAccel>,
    traversal: Traversal,
) -> Result<Vec<GpuProbeHit>> {
    let push_size = std::mem::size_of::<GpuPush>() as u32;
    let (kernel, spv, loop_cap) = match accel {
        None => ("ray_probe.spv", RAY_PROBE_SPV, super::loop_budget::loop_cap(&ctx.info)),
        // Only drivers without the loop limit have ray queries (Mesa 25 on).
        Some(_) => ("ray_probe_rq.spv", RAY_PROBE_RQ_SPV, u32::MAX),
    };
    let key = PipelineKey { kernel, spec: spec_constants(scene, loop_cap, 1, crate::frame::Outputs::IMAGE, traversal) };
    let sets: &[&[&[(u32, crate::layout::BindingKind)]]] = match accel {
        None => &[&[f32::SCENE_BINDINGS], &[RAY_PROBE_BINDINGS]],
        Some(_) => &[&[f32::SCENE_BINDINGS], &[RAY_PROBE_BINDINGS], &[crate::layout::ACCEL_BINDINGS]],
    };
    let pipeline = ctx.pipeline(key, spv, sets, push_size)?;
    let scene_set = scene_set::<f32>(ctx, &pipeline, scene)?;
    let mut buffers = upload(ctx, &[(ray_binding::RAYS, bytemuck::cast_slice(rays), "probe rays")])?;
    let (hits_buf, hits) = Output::new(ctx, (rays.len() * std::mem::size_of::<GpuProbeHit>()) as u64, "probe hits")?;
    buffers.push((ray_binding::HITS, hits_buf));
    let io = DescriptorSet::new(ctx, &pipeline, set::IO_SET, buffers)?;
    let accel_set = accel.map(|a| a.descriptor_set(ctx, &pipeline)).transpose()?;
    let mut handles = vec![scene_set.set, io.set];
    handles.extend(accel_set.as_ref().map(|s| s.set));
    let hits_buf = io.buffer(ray_binding::HITS);
    let count = rays.len() as u32;
    submit(ctx, |rec| {
        rec.bind(&pipeline, &handles);
        for (first, groups) in dispatches(count, PROBE_WORKGROUP, ctx.info.max_workgroup_count[0]) {
            let push = GpuPush {
                frame: scene.frame,
                width: count,
                height: 1,
                row_offset: first,
                ..bytemuck::Zeroable::zeroed()
            };
            rec.push_and_dispatch(&pipeline, bytemuck::bytes_of(&push), [groups, 1, 1]);
        }
        rec.barrier(Stage::Shader, Stage::Transfer);
        hits.record_readback(rec, hits_buf, hits.size);
        rec.barrier(Stage::Transfer, Stage::Host);
    })?;
    Ok(bytemuck::pod_collect_to_vec(&hits.read(hits_buf, hits.size)))
}

/// `count` invocations in workgroups of `size` as dispatches of at most `max_groups` groups:
/// (first invocation, groups) each.
fn dispatches(count: u32, size: u32, max_groups: u32) -> Vec<(u32, u32)> {
    let per = max_groups as u64 * size as u64;
    (0..count as u64)
        .step_by(per as usize)
        .map(|first| (first as u32, ((count as u64 - first).min(per) as u32).div_ceil(size)))
        .collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn dispatches_stay_within_the_group_limit_and_cover_every_ray() {
        use super::dispatches;
        assert_eq!(dispatches(100, 64, 65535), [(0, 2)]);
        assert_eq!(dispatches(0, 64, 65535), []);
        let d = dispatches(10_000_001, 64, 65535);
        assert!(d.iter().all(|&(_, g)| g <= 65535));
        assert_eq!(d[1].0, 65535 * 64);
        assert!(d.iter().map(|&(_, g)| g as u64 * 64).sum::<u64>() >= 10_000_001);
        assert_eq!(dispatches(129, 64, 2), [(0, 2), (128, 1)]);
    }
}
