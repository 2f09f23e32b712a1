//! What a device's own compiler made of a kernel, read through
//! VK_KHR_pipeline_executable_properties: the pipeline is created with
//! CAPTURE_STATISTICS_KHR and each of its executables reports named statistics (NVIDIA a register
//! count; AMD's drivers VGPRs, SGPRs, spills and scratch; RADV also waves a SIMD and code size).
//! `vkray info --kernels` prints them and tests/gpu_compilers.rs holds the kernel to its register
//! bars on RADV's null devices (docs/real-gpus.md).

use super::context::Context;
use super::pipeline::{Pipeline, PipelineDesc, PipelineKey};
use anyhow::{bail, Context as _, Result};
use ash::vk;

/// One statistic's value, in the type the driver gave it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StatValue {
    Bool(bool),
    Int(i64),
    Uint(u64),
    Float(f64),
}

impl std::fmt::Display for StatValue {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StatValue::Bool(b) => write!(f, "{b}"),
            StatValue::Int(i) => write!(f, "{i}"),
            StatValue::Uint(u) => write!(f, "{u}"),
            StatValue::Float(x) => write!(f, "{x}"),
        }
    }
}

impl StatValue {
    /// The value as a number (a boolean as 0 or 1), for bars and JSON.
    pub fn as_f64(self) -> f64 {
        match self {
            StatValue::Bool(b) => f64::from(u8::from(b)),
            StatValue::Int(i) => i as f64,
            StatValue::Uint(u) => u as f64,
            StatValue::Float(x) => x,
        }
    }
}

/// One executable of a pipeline (a compute pipeline has one on every driver seen) and its
/// statistics by the driver's names, in the driver's order.
#[derive(Debug, Clone)]
pub struct Executable {
    pub name: String,
    pub description: String,
    /// The subgroup size it was compiled for (0 where the driver does not say).
    pub subgroup_size: u32,
    pub statistics: Vec<(String, StatValue)>,
}

impl Executable {
    /// The statistic named `name` (the driver's spelling, case ignored).
    pub fn get(&self, name: &str) -> Option<StatValue> {
        self.statistics.iter().find(|(n, _)| n.eq_ignore_ascii_case(name)).map(|(_, v)| *v)
    }
}

fn text(chars: &[std::ffi::c_char]) -> String {
    let bytes: Vec<u8> = chars.iter().take_while(|&&c| c != 0).map(|&c| c as u8).collect();
    String::from_utf8_lossy(&bytes).trim().to_string()
}

impl Context {
    /// Compiles `key.kernel` (SPIR-V `spv`, as `Context::pipeline` would, float controls
    /// included) with CAPTURE_STATISTICS_KHR and returns what the driver reports for each of its
    /// executables. The pipeline is made for this and destroyed, never cached. An error on a
    /// context made without `ContextOptions::kernel_statistics`.
    pub fn kernel_statistics(
        &self,
        key: &PipelineKey,
        spv: &[u8],
        sets: &[&[&[(u32, crate::layout::BindingKind)]]],
        push_size: u32,
    ) -> Result<Vec<Executable>> {
        let Some(loader) = &self.executable_properties else {
            bail!(
                "{} does not report kernel statistics (no VK_KHR_pipeline_executable_properties, or the context was made without it)",
                self.info.name
            );
        };
        let spirv = ash::util::read_spv(&mut std::io::Cursor::new(spv)).context("embedded SPIR-V")?;
        let spirv = super::float_controls::apply(&spirv, &self.info.float_controls);
        let desc = PipelineDesc {
            spirv: &spirv,
            sets,
            push_size,
            spec: &key.spec,
            flags: vk::PipelineCreateFlags::CAPTURE_STATISTICS_KHR,
        };
        // No pipeline cache: a cached binary may come back without statistics.
        let pipeline = Pipeline::new(&self.device, vk::PipelineCache::null(), &desc)
            .with_context(|| format!("compiling {} on {}", key.kernel, self.info.name))?;
        let result = read(loader, pipeline.pipeline);
        pipeline.destroy(&self.device);
        result.with_context(|| format!("reading the statistics of {} on {}", key.kernel, self.info.name))
    }
}

fn read(loader: &ash::khr::pipeline_executable_properties::Device, pipeline: vk::Pipeline) -> Result<Vec<Executable>> {
    let info = vk::PipelineInfoKHR::default().pipeline(pipeline);
    let properties =
        unsafe { loader.get_pipeline_executable_properties(&info) }.context("vkGetPipelineExecutablePropertiesKHR")?;
    let mut executables = vec![];
    for (index, p) in properties.iter().enumerate() {
        let which = vk::PipelineExecutableInfoKHR::default().pipeline(pipeline).executable_index(index as u32);
        let stats = unsafe { loader.get_pipeline_executable_statistics(&which) }
            .context("vkGetPipelineExecutableStatisticsKHR")?;
        let statistics = stats
            .iter()
            .map(|s| {
                let value = unsafe {
                    match s.format {
                        vk::PipelineExecutableStatisticFormatKHR::BOOL32 => StatValue::Bool(s.value.b32 == vk::TRUE),
                        vk::PipelineExecutableStatisticFormatKHR::INT64 => StatValue::Int(s.value.i64),
                        vk::PipelineExecutableStatisticFormatKHR::UINT64 => StatValue::Uint(s.value.u64),
                        _ => StatValue::Float(s.value.f64),
                    }
                };
                (text(&s.name), value)
            })
            .collect();
        executables.push(Executable {
            name: text(&p.name),
            description: text(&p.description),
            subgroup_size: p.subgroup_size,
            statistics,
        });
    }
    Ok(executables)
}
