//! A scene's acceleration structures for tracing through Vulkan ray queries (issue 22): one
//! bottom-level structure of every triangle (opaque), one of the boxes of the other bounded
//! primitives (spheres with their animation's whole swept box, cuboids, cylinders, cones:
//! `FlatShape::bounds` rounded outward as the BVH rounds them), and a top-level structure of the
//! two. Planes stay in their own loop. In the exact mode triangles are boxes too, so every
//! primitive is resolved by vkray's own intersectors. Built on the device (bottom levels, then the
//! top level, each build behind a barrier), compacted, and kept for every frame like the rest of
//! the scene data.

use super::buffer::Buffer;
use super::context::Context;
use super::descriptor::DescriptorSet;
use super::submit::submit;
use super::transfer::upload;
use crate::flat::SceneData;
use crate::layout::code;
use crate::real::{Real, Vector};
use crate::shape_kind::ShapeKind;
use anyhow::{bail, Context as _, Result};
use ash::vk;
use std::sync::Arc;

/// How triangle candidates are resolved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TriangleMode {
    /// By the device's triangle test on opaque triangles (a triangle bottom-level structure):
    /// the device keeps the nearest itself, as RT cores do without returning to the kernel.
    Hardware,
    /// By vkray's own triangle test on box candidates (triangles among the boxes).
    Exact,
}

/// One acceleration structure and the buffer that holds it.
pub struct AccelStructure {
    ctx: Arc<Context>,
    pub handle: vk::AccelerationStructureKHR,
    _buffer: Buffer,
    /// Its device address (what an instance refers to it by).
    pub address: vk::DeviceAddress,
    /// Bytes it occupies (after compaction).
    pub bytes: u64,
}

impl Drop for AccelStructure {
    fn drop(&mut self) {
        if !self.ctx.may_destroy() {
            return;
        }
        if let Some(loader) = &self.ctx.accel {
            unsafe { loader.destroy_acceleration_structure(self.handle, None) };
        }
    }
}

/// What a build made, for `--timings` and the bench.
#[derive(Debug, Clone, Copy, Default)]
pub struct AccelStats {
    /// Bytes of the structures as built, and after compaction.
    pub built_bytes: u64,
    pub bytes: u64,
}

/// The scene's structures: the top level the kernel traces, the bottom levels it refers to, and
/// for the box structure each box's primitive (SHAPE_* << BVH_KIND_SHIFT | index, as in the BVH).
pub struct SceneAccel {
    pub top: AccelStructure,
    pub triangles: Option<AccelStructure>,
    pub boxes: Option<AccelStructure>,
    pub box_refs: Vec<u32>,
    pub stats: AccelStats,
}

/// The instance custom index of the triangle structure's instance and of the box structure's.
pub const TRIANGLE_INSTANCE: u32 = 0;
pub const BOX_INSTANCE: u32 = 1;

fn loader(ctx: &Context) -> Result<&ash::khr::acceleration_structure::Device> {
    ctx.accel.as_ref().context("the context was made without ray queries (ContextOptions::ray_query)")
}

/// A buffer of `bytes` that acceleration-structure builds read by device address.
fn build_input(ctx: &Arc<Context>, bytes: &[u8]) -> Result<Buffer> {
    let usage = vk::BufferUsageFlags::ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_KHR
        | vk::BufferUsageFlags::SHADER_DEVICE_ADDRESS
        | vk::BufferUsageFlags::TRANSFER_DST;
    let mut buf = Buffer::new(ctx, bytes.len() as u64, usage, false)?;
    if buf.is_mapped() {
        buf.write(bytes);
    } else {
        let mut staging = Buffer::new(ctx, bytes.len() as u64, vk::BufferUsageFlags::TRANSFER_SRC, true)?;
        staging.write(bytes);
        submit(ctx, |rec| {
            rec.copy(&staging, &buf, bytes.len() as u64);
            // The build reads its inputs in its own stage, as shader reads: the copy's writes
            // are made visible there (a transfer-to-transfer barrier reached no build).
            rec.barrier(super::submit::Stage::Transfer, super::submit::Stage::AccelBuild);
        })?;
    }
    Ok(buf)
}

/// An empty structure of `size` bytes and `ty`.
fn create(ctx: &Arc<Context>, ty: vk::AccelerationStructureTypeKHR, size: u64) -> Result<AccelStructure> {
    let loader = loader(ctx)?;
    let usage = vk::BufferUsageFlags::ACCELERATION_STRUCTURE_STORAGE_KHR | vk::BufferUsageFlags::SHADER_DEVICE_ADDRESS;
    let buffer = Buffer::new(ctx, size, usage, false)?;
    let info = vk::AccelerationStructureCreateInfoKHR::default().buffer(buffer.handle()).size(size).ty(ty);
    let handle =
        unsafe { loader.create_acceleration_structure(&info, None) }.context("vkCreateAccelerationStructureKHR")?;
    let address = unsafe {
        loader.get_acceleration_structure_device_address(
            &vk::AccelerationStructureDeviceAddressInfoKHR::default().acceleration_structure(handle),
        )
    };
    Ok(AccelStructure { ctx: ctx.clone(), handle, _buffer: buffer, address, bytes: size })
}

/// Builds one structure of `ty` from `geometry` (one geometry of `count` primitives) on the
/// device, then compacts it.
fn build_one(
    ctx: &Arc<Context>,
    ty: vk::AccelerationStructureTypeKHR,
    geometry: vk::AccelerationStructureGeometryKHR,
    count: u32,
) -> Result<(AccelStructure, u64)> {
    let loader = loader(ctx)?;
    let geometries = [geometry];
    let flags = vk::BuildAccelerationStructureFlagsKHR::PREFER_FAST_TRACE
        | vk::BuildAccelerationStructureFlagsKHR::ALLOW_COMPACTION;
    let mut info = vk::AccelerationStructureBuildGeometryInfoKHR::default()
        .ty(ty)
        .flags(flags)
        .mode(vk::BuildAccelerationStructureModeKHR::BUILD)
        .geometries(&geometries);
    let mut sizes = vk::AccelerationStructureBuildSizesInfoKHR::default();
    unsafe {
        loader.get_acceleration_structure_build_sizes(
            vk::AccelerationStructureBuildTypeKHR::DEVICE,
            &info,
            &[count],
            &mut sizes,
        )
    };
    let built = create(ctx, ty, sizes.acceleration_structure_size)?;
    // Scratch starts at the device's alignment: the buffer is over-allocated by it and the build
    // is given the first aligned address inside.
    let align = ctx.info.ray_query.scratch_alignment.max(1) as u64;
    let scratch = Buffer::new(
        ctx,
        sizes.build_scratch_size + align,
        vk::BufferUsageFlags::STORAGE_BUFFER | vk::BufferUsageFlags::SHADER_DEVICE_ADDRESS,
        false,
    )?;
    let scratch_address = scratch.device_address().div_ceil(align) * align;
    info = info
        .dst_acceleration_structure(built.handle)
        .scratch_data(vk::DeviceOrHostAddressKHR { device_address: scratch_address });
    let range = [vk::AccelerationStructureBuildRangeInfoKHR::default().primitive_count(count)];
    let pool_info = vk::QueryPoolCreateInfo::default()
        .query_type(vk::QueryType::ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR)
        .query_count(1);
    let pool = unsafe { ctx.device.create_query_pool(&pool_info, None) }.context("vkCreateQueryPool")?;
    let result = (|| -> Result<(AccelStructure, u64)> {
        submit(ctx, |rec| unsafe {
            let cmd = rec.command_buffer();
            ctx.device.cmd_reset_query_pool(cmd, pool, 0, 1);
            loader.cmd_build_acceleration_structures(cmd, std::slice::from_ref(&info), &[&range]);
            // The compacted size is read after the build has written the structure.
            as_barrier(&ctx.device, cmd);
            loader.cmd_write_acceleration_structures_properties(
                cmd,
                &[built.handle],
                vk::QueryType::ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR,
                pool,
                0,
            );
        })?;
        // The build's submission finished (`submit` waited for its fence), so WAIT waits for
        // nothing.
        let mut compacted = [0u64];
        unsafe {
            ctx.device.get_query_pool_results(
                pool,
                0,
                &mut compacted,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .context("vkGetQueryPoolResults")?;
        let size = compacted[0];
        if size == 0 || size > sizes.acceleration_structure_size {
            bail!(
                "the driver reported a compacted size of {size} bytes for a {}-byte structure",
                sizes.acceleration_structure_size
            );
        }
        let small = create(ctx, ty, size)?;
        submit(ctx, |rec| unsafe {
            let cmd = rec.command_buffer();
            let copy = vk::CopyAccelerationStructureInfoKHR::default()
                .src(built.handle)
                .dst(small.handle)
                .mode(vk::CopyAccelerationStructureModeKHR::COMPACT);
            loader.cmd_copy_acceleration_structure(cmd, &copy);
            as_barrier(&ctx.device, cmd);
        })?;
        Ok((small, sizes.acceleration_structure_size))
    })();
    // A build that timed out may still be writing the query.
    if ctx.may_destroy() {
        unsafe { ctx.device.destroy_query_pool(pool, None) };
    }
    result
}

/// Acceleration-structure writes before every later read: builds, copies, queries and shaders.
fn as_barrier(device: &ash::Device, cmd: vk::CommandBuffer) {
    let mb = [vk::MemoryBarrier::default()
        .src_access_mask(vk::AccessFlags::ACCELERATION_STRUCTURE_WRITE_KHR)
        .dst_access_mask(vk::AccessFlags::ACCELERATION_STRUCTURE_READ_KHR | vk::AccessFlags::SHADER_READ)];
    unsafe {
        device.cmd_pipeline_barrier(
            cmd,
            vk::PipelineStageFlags::ACCELERATION_STRUCTURE_BUILD_KHR,
            vk::PipelineStageFlags::ACCELERATION_STRUCTURE_BUILD_KHR | vk::PipelineStageFlags::COMPUTE_SHADER,
            vk::DependencyFlags::empty(),
            &mb,
            &[],
            &[],
        )
    };
}

/// The boxes of `data`'s bounded primitives that `mode` leaves to vkray's intersectors, in kind
/// order, each as the BVH rounds it, and their references.
fn boxes<R: Real>(data: &SceneData<R>, mode: TriangleMode) -> (Vec<vk::AabbPositionsKHR>, Vec<u32>) {
    let (mut aabbs, mut refs) = (vec![], vec![]);
    for kind in ShapeKind::BOUNDED {
        if kind == ShapeKind::Triangle && mode == TriangleMode::Hardware {
            continue;
        }
        let list = data.shapes(kind);
        for i in 0..list.len() {
            let (lo, hi) = list.shape(i).bounds().expect("a bounded kind's shapes have bounds");
            let (lo, hi) = crate::flat::bvh::outward(lo, hi);
            aabbs.push(vk::AabbPositionsKHR {
                min_x: lo.x,
                min_y: lo.y,
                min_z: lo.z,
                max_x: hi.x,
                max_y: hi.y,
                max_z: hi.z,
            });
            refs.push(kind.code() << code::BVH_KIND_SHIFT | i as u32);
        }
    }
    (aabbs, refs)
}

/// The raw bytes of a slice of plain Vulkan structs.
fn bytes_of<T: Copy>(v: &[T]) -> &[u8] {
    // SAFETY: T is a repr(C) Vulkan struct of plain numbers (no padding is read as a value).
    unsafe { std::slice::from_raw_parts(v.as_ptr() as *const u8, std::mem::size_of_val(v)) }
}

/// Builds `data`'s structures on `ctx` (made with `ContextOptions::ray_query`). Structures are
/// f32 whatever R: only the f32 kernel traces them.
pub fn build<R: Real>(ctx: &Arc<Context>, data: &SceneData<R>, mode: TriangleMode) -> Result<SceneAccel> {
    loader(ctx)?;
    let max = ctx.info.ray_query.max_primitives;
    let mut stats = AccelStats::default();
    let mut instances = vec![];
    let mut keep = |s: &AccelStructure, built: u64, custom: u32, opaque: bool, stats: &mut AccelStats| {
        stats.built_bytes += built;
        stats.bytes += s.bytes;
        // Opaque triangles stay in the device's traversal (the kernel meets the nearest after it:
        // glsl/ray_query.glsl); boxes are non-opaque, their candidates resolved by the kernel.
        let flags = vk::GeometryInstanceFlagsKHR::TRIANGLE_FACING_CULL_DISABLE
            | if opaque {
                vk::GeometryInstanceFlagsKHR::FORCE_OPAQUE
            } else {
                vk::GeometryInstanceFlagsKHR::FORCE_NO_OPAQUE
            };
        instances.push(vk::AccelerationStructureInstanceKHR {
            transform: vk::TransformMatrixKHR { matrix: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0] },
            instance_custom_index_and_mask: vk::Packed24_8::new(custom, 0xff),
            instance_shader_binding_table_record_offset_and_flags: vk::Packed24_8::new(0, flags.as_raw() as u8),
            acceleration_structure_reference: vk::AccelerationStructureReferenceKHR { device_handle: s.address },
        });
    };
    let bottom = vk::AccelerationStructureTypeKHR::BOTTOM_LEVEL;
    let mut triangles = None;
    let tri_count = data.prims.triangles.len();
    if mode == TriangleMode::Hardware && tri_count > 0 {
        if tri_count as u64 > max {
            bail!(
                "{tri_count} triangles are more than {} holds in one structure ({max}); use --accel bvh",
                ctx.info.name
            );
        }
        let vertices: Vec<[f32; 3]> = data
            .prims
            .triangles
            .iter()
            .flat_map(|t| [t.geom.v0, t.geom.v1, t.geom.v2].map(|v| v.to_dvec3().as_vec3().to_array()))
            .collect();
        let input = build_input(ctx, bytemuck::cast_slice(&vertices))?;
        let tri = vk::AccelerationStructureGeometryTrianglesDataKHR::default()
            .vertex_format(vk::Format::R32G32B32_SFLOAT)
            .vertex_data(vk::DeviceOrHostAddressConstKHR { device_address: input.device_address() })
            .vertex_stride(12)
            .max_vertex(vertices.len() as u32 - 1)
            .index_type(vk::IndexType::NONE_KHR);
        let geometry = vk::AccelerationStructureGeometryKHR::default()
            .geometry_type(vk::GeometryTypeKHR::TRIANGLES)
            .flags(vk::GeometryFlagsKHR::OPAQUE)
            .geometry(vk::AccelerationStructureGeometryDataKHR { triangles: tri });
        let (s, built) = build_one(ctx, bottom, geometry, tri_count as u32)?;
        keep(&s, built, TRIANGLE_INSTANCE, true, &mut stats);
        triangles = Some(s);
    }
    let (aabbs, box_refs) = boxes(data, mode);
    let mut boxes = None;
    if !aabbs.is_empty() {
        if aabbs.len() as u64 > max {
            bail!(
                "{} boxes are more than {} holds in one structure ({max}); use --accel bvh",
                aabbs.len(),
                ctx.info.name
            );
        }
        let input = build_input(ctx, bytes_of(&aabbs))?;
        let data = vk::AccelerationStructureGeometryAabbsDataKHR::default()
            .data(vk::DeviceOrHostAddressConstKHR { device_address: input.device_address() })
            .stride(std::mem::size_of::<vk::AabbPositionsKHR>() as u64);
        let geometry = vk::AccelerationStructureGeometryKHR::default()
            .geometry_type(vk::GeometryTypeKHR::AABBS)
            .geometry(vk::AccelerationStructureGeometryDataKHR { aabbs: data });
        let (s, built) = build_one(ctx, bottom, geometry, aabbs.len() as u32)?;
        keep(&s, built, BOX_INSTANCE, false, &mut stats);
        boxes = Some(s);
    }
    // A top level even of no instances: the kernel binds one whatever the scene holds.
    let count = instances.len() as u32;
    let input =
        build_input(ctx, bytes_of(&instances).iter().copied().chain([0u8; 64]).collect::<Vec<u8>>().as_slice())?;
    let inst = vk::AccelerationStructureGeometryInstancesDataKHR::default()
        .array_of_pointers(false)
        .data(vk::DeviceOrHostAddressConstKHR { device_address: input.device_address() });
    let geometry = vk::AccelerationStructureGeometryKHR::default()
        .geometry_type(vk::GeometryTypeKHR::INSTANCES)
        .geometry(vk::AccelerationStructureGeometryDataKHR { instances: inst });
    let (top, built) = build_one(ctx, vk::AccelerationStructureTypeKHR::TOP_LEVEL, geometry, count)?;
    stats.built_bytes += built;
    stats.bytes += top.bytes;
    Ok(SceneAccel { top, triangles, boxes, box_refs, stats })
}

impl SceneAccel {
    /// The ACCEL_SET of `pipeline` (a ray-query kernel's) pointing at these structures, with the
    /// box references uploaded; the set must not outlive `self`.
    pub fn descriptor_set(&self, ctx: &Arc<Context>, pipeline: &super::pipeline::Pipeline) -> Result<DescriptorSet> {
        use crate::layout::{accel_binding, set};
        let refs = upload(ctx, &[(accel_binding::BOX_REFS, bytemuck::cast_slice(&self.box_refs), "box references")])?;
        DescriptorSet::with_structure(ctx, pipeline, set::ACCEL_SET, refs, Some((accel_binding::TLAS, self.top.handle)))
    }
}
