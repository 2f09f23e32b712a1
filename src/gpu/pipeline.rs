//! A compute pipeline: its shader module, one descriptor-set layout per set (from the kernel's
//! binding tables in src/layout.rs), its pipeline layout and the pipeline, specialised with
//! constants by id. Pipelines are made and cached by the context (`Context::pipeline`), which
//! destroys them before the device; descriptor sets belong to whoever owns the buffers
//! (gpu/descriptor.rs), so one pipeline serves any number of scenes and targets.

use crate::layout::BindingKind;
use anyhow::{Context as _, Result};
use ash::vk;

pub struct Pipeline {
    module: vk::ShaderModule,
    /// Per set: its layout and its binding numbers, ascending.
    pub(crate) set_layouts: Vec<(vk::DescriptorSetLayout, Vec<u32>)>,
    pub layout: vk::PipelineLayout,
    pub pipeline: vk::Pipeline,
}

/// Which pipeline: the kernel (its SPIR-V's name) and its specialisation values.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    pub kernel: &'static str,
    pub spec: Vec<(u32, u32)>,
}

/// What a pipeline is made from.
pub(crate) struct PipelineDesc<'a> {
    pub spirv: &'a [u32],
    /// `sets[i]`: the binding tables of set i.
    pub sets: &'a [&'a [&'a [(u32, BindingKind)]]],
    pub push_size: u32,
    /// (constant id, 32-bit value).
    pub spec: &'a [(u32, u32)],
    /// CAPTURE_STATISTICS_KHR where the compiler's statistics are wanted (gpu/kernel_stats.rs).
    pub flags: vk::PipelineCreateFlags,
}

/// The descriptor type of a binding of `kind`.
pub(crate) fn descriptor_type(kind: &BindingKind) -> vk::DescriptorType {
    match kind {
        BindingKind::Single(_) | BindingKind::Array(..) => vk::DescriptorType::STORAGE_BUFFER,
        BindingKind::AccelerationStructure => vk::DescriptorType::ACCELERATION_STRUCTURE_KHR,
    }
}

impl Pipeline {
    pub(crate) fn new(device: &ash::Device, cache: vk::PipelineCache, desc: &PipelineDesc) -> Result<Self> {
        // Created empty and filled step by step, so `destroy` releases whatever a failure left.
        let mut this = Pipeline {
            module: vk::ShaderModule::null(),
            set_layouts: vec![],
            layout: vk::PipelineLayout::null(),
            pipeline: vk::Pipeline::null(),
        };
        let result = this.build(device, cache, desc);
        if let Err(e) = result {
            this.destroy(device);
            return Err(e);
        }
        Ok(this)
    }

    fn build(&mut self, device: &ash::Device, cache: vk::PipelineCache, desc: &PipelineDesc) -> Result<()> {
        let PipelineDesc { spirv, sets, push_size, spec, flags } = *desc;
        self.module = unsafe { device.create_shader_module(&vk::ShaderModuleCreateInfo::default().code(spirv), None) }
            .context("vkCreateShaderModule")?;
        for tables in sets {
            let mut entries: Vec<&(u32, BindingKind)> = tables.iter().flat_map(|t| t.iter()).collect();
            entries.sort_unstable_by_key(|(b, _)| *b);
            let numbers: Vec<u32> = entries.iter().map(|(b, _)| *b).collect();
            let bindings: Vec<_> = entries
                .iter()
                .map(|(b, kind)| {
                    vk::DescriptorSetLayoutBinding::default()
                        .binding(*b)
                        .descriptor_type(descriptor_type(kind))
                        .descriptor_count(1)
                        .stage_flags(vk::ShaderStageFlags::COMPUTE)
                })
                .collect();
            let layout = unsafe {
                device.create_descriptor_set_layout(
                    &vk::DescriptorSetLayoutCreateInfo::default().bindings(&bindings),
                    None,
                )
            }
            .context("vkCreateDescriptorSetLayout")?;
            self.set_layouts.push((layout, numbers));
        }
        let ranges =
            [vk::PushConstantRange::default().stage_flags(vk::ShaderStageFlags::COMPUTE).offset(0).size(push_size)];
        let handles: Vec<_> = self.set_layouts.iter().map(|(l, _)| *l).collect();
        self.layout = unsafe {
            device.create_pipeline_layout(
                &vk::PipelineLayoutCreateInfo::default().set_layouts(&handles).push_constant_ranges(&ranges),
                None,
            )
        }
        .context("vkCreatePipelineLayout")?;
        let entries: Vec<_> = (0..spec.len() as u32)
            .map(|i| vk::SpecializationMapEntry::default().constant_id(spec[i as usize].0).offset(i * 4).size(4))
            .collect();
        let values: Vec<u32> = spec.iter().map(|(_, v)| *v).collect();
        let spec_info = vk::SpecializationInfo::default().map_entries(&entries).data(bytemuck::cast_slice(&values));
        let stage = vk::PipelineShaderStageCreateInfo::default()
            .stage(vk::ShaderStageFlags::COMPUTE)
            .module(self.module)
            .name(c"main")
            .specialization_info(&spec_info);
        let info = vk::ComputePipelineCreateInfo::default().flags(flags).stage(stage).layout(self.layout);
        self.pipeline = unsafe { device.create_compute_pipelines(cache, &[info], None) }
            .map_err(|(_, e)| e)
            .context("vkCreateComputePipelines")?[0];
        Ok(())
    }

    /// Releases the handles (the context calls it before destroying the device).
    pub(crate) fn destroy(&self, device: &ash::Device) {
        unsafe {
            device.destroy_pipeline(self.pipeline, None);
            device.destroy_pipeline_layout(self.layout, None);
            for (l, _) in &self.set_layouts {
                device.destroy_descriptor_set_layout(*l, None);
            }
            device.destroy_shader_module(self.module, None);
        }
    }
}
