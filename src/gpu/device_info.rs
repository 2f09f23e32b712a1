//! What vkray knows of a Vulkan device before it opens one, and how it chooses among them: the
//! description (`DeviceInfo`, read once from the physical device: limits, features, extensions)
//! and the ranking (`preferred_device`, `rank`), pure functions of descriptions, so the rules
//! are tested here without a device. The context (gpu/context.rs) opens the device chosen.

use ash::vk;

/// What `vkray info` prints about one device.
#[derive(Debug, Clone)]
pub struct DeviceInfo {
    pub index: usize,
    pub name: String,
    pub kind: vk::PhysicalDeviceType,
    pub api: String,
    pub driver: String,
    pub float64: bool,
    pub subgroup_size: u32,
    pub max_storage_buffer_range: u32,
    pub max_push_constants: u32,
    pub max_workgroup_invocations: u32,
    pub max_workgroup_count: [u32; 3],
    pub host_visible_device_local: bool,
    /// Names the device's pipeline-cache data (its file on disk).
    pub pipeline_cache_uuid: [u8; 16],
    /// Vulkan 1.1 or later (MIN_API): the only devices vkray renders on.
    pub supported: bool,
    /// Whether it can trace through Vulkan ray queries, or what it lacks for them.
    pub ray_query: super::ray_query::RayQuerySupport,
    /// Whether the kernels can be told to keep infinity and NaN (gpu/float_controls.rs).
    pub float_controls: super::float_controls::FloatControls,
    /// Whether its compiler reports kernel statistics (VK_KHR_pipeline_executable_properties).
    pub kernel_statistics: bool,
    /// maxMemoryAllocationSize: the largest single allocation (a buffer is one).
    pub max_allocation: u64,
    /// The largest device-local heap, or what VK_EXT_memory_budget says this process may still
    /// use of it where the device has that extension.
    pub device_memory: u64,
    /// Invocations it holds at once where its driver says (gpu/shader_cores.rs): the floor under
    /// a band on a GPU.
    pub resident_lanes: Option<u64>,
}

/// The most bytes one render target (and its readback) may hold, whatever the device allows: at
/// 16K with every AOV, five targets and five host readbacks of this size.
pub const TARGET_CEILING: u64 = 256 << 20;

impl DeviceInfo {
    /// The most bytes of one render target: the storage-buffer range, the allocation limit, a
    /// sixteenth of the device's memory (five targets, their readbacks and the scene share it)
    /// and TARGET_CEILING, the least of them. A frame whose targets are larger renders in tiles.
    pub fn target_limit(&self) -> u64 {
        (self.max_storage_buffer_range as u64).min(self.max_allocation).min(self.device_memory / 16).min(TARGET_CEILING)
    }

    /// Whether this is a null device: RADV, when RADV_FORCE_FAMILY names an AMD family, makes a
    /// device of that family with no hardware behind it. Pipelines compile for it (what
    /// tests/gpu_compilers.rs reads); a submission crashes. Only `vkray info --kernels` opens one.
    pub fn is_null_device(&self) -> bool {
        self.name.contains("RADV") && std::env::var_os("RADV_FORCE_FAMILY").is_some_and(|f| !f.is_empty())
    }

    /// The most bytes of one scene buffer: the storage-buffer range and the allocation limit.
    pub fn buffer_limit(&self) -> u64 {
        (self.max_storage_buffer_range as u64).min(self.max_allocation)
    }
}

#[cfg(test)]
impl DeviceInfo {
    /// A device described by hand, for unit tests of the rules that read DeviceInfo.
    pub(crate) fn for_tests(index: usize, name: &str, kind: vk::PhysicalDeviceType, supported: bool) -> DeviceInfo {
        DeviceInfo {
            index,
            name: name.into(),
            kind,
            api: "1.3".into(),
            driver: "a driver".into(),
            float64: true,
            subgroup_size: 8,
            max_storage_buffer_range: 1 << 27,
            max_push_constants: 128,
            max_workgroup_invocations: 1024,
            max_workgroup_count: [65535; 3],
            host_visible_device_local: true,
            pipeline_cache_uuid: [0; 16],
            supported,
            ray_query: Default::default(),
            float_controls: Default::default(),
            kernel_statistics: false,
            max_allocation: 1 << 30,
            device_memory: 8 << 30,
            resident_lanes: None,
        }
    }
}

/// Whether `--device want` selects the device at `index` named `name`: a number is an index
/// (`vkray info` lists them) and nothing else, so "1" does not pick llvmpipe for its "15.0.6";
/// anything else is a case-insensitive part of the name.
pub fn device_matches(want: &str, index: usize, name: &str) -> bool {
    match want.trim().parse::<usize>() {
        Ok(i) => i == index,
        Err(_) => name.to_lowercase().contains(&want.to_lowercase()),
    }
}

/// The kernels are SPIR-V 1.3, which needs Vulkan 1.1.
pub const MIN_API: u32 = vk::API_VERSION_1_1;

pub(crate) fn describe(instance: &ash::Instance, index: usize, pd: vk::PhysicalDevice) -> DeviceInfo {
    let mut p = unsafe { instance.get_physical_device_properties(pd) };
    let mut subgroup = vk::PhysicalDeviceSubgroupProperties::default();
    let mut maintenance3 = vk::PhysicalDeviceMaintenance3Properties::default();
    let mut driver = vk::PhysicalDeviceDriverProperties::default();
    // Each properties struct only where the device's version defines it: subgroup properties are
    // Vulkan 1.1, driver properties 1.2 (the query itself is 1.1).
    if p.api_version >= MIN_API {
        let mut props2 = vk::PhysicalDeviceProperties2::default().push_next(&mut subgroup).push_next(&mut maintenance3);
        if p.api_version >= vk::API_VERSION_1_2 {
            props2 = props2.push_next(&mut driver);
        }
        unsafe { instance.get_physical_device_properties2(pd, &mut props2) };
        p = props2.properties;
    }
    let features = unsafe { instance.get_physical_device_features(pd) };
    let mem = unsafe { instance.get_physical_device_memory_properties(pd) };
    let device_memory = device_memory(instance, pd, p.api_version, &mem);
    let both = vk::MemoryPropertyFlags::DEVICE_LOCAL | vk::MemoryPropertyFlags::HOST_VISIBLE;
    let host_visible_device_local =
        mem.memory_types[..mem.memory_type_count as usize].iter().any(|t| t.property_flags.contains(both));
    // VKRAY_TEST_DEVICE_API=1.0: every device described as that version (tests of the refusal
    // of a device older than MIN_API on a machine that has none).
    let described = crate::test_hooks::var("VKRAY_TEST_DEVICE_API").and_then(|v| {
        let (major, minor) = v.split_once('.')?;
        Some(vk::make_api_version(0, major.parse().ok()?, minor.parse().ok()?, 0))
    });
    let version = described.unwrap_or(p.api_version);
    let api = format!(
        "{}.{}.{}",
        vk::api_version_major(version),
        vk::api_version_minor(version),
        vk::api_version_patch(version)
    );
    let driver_name = driver.driver_info_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    let driver_name = if driver_name.is_empty() { format!("version {:#x}", p.driver_version) } else { driver_name };
    DeviceInfo {
        index,
        name: p.device_name_as_c_str().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        kind: p.device_type,
        api,
        driver: driver_name,
        float64: features.shader_float64 == vk::TRUE,
        subgroup_size: subgroup.subgroup_size,
        max_storage_buffer_range: p.limits.max_storage_buffer_range,
        max_push_constants: p.limits.max_push_constants_size,
        max_workgroup_invocations: p.limits.max_compute_work_group_invocations,
        max_workgroup_count: p.limits.max_compute_work_group_count,
        host_visible_device_local,
        pipeline_cache_uuid: p.pipeline_cache_uuid,
        supported: version >= MIN_API,
        ray_query: super::ray_query::query(instance, pd, p.api_version),
        max_allocation: if maintenance3.max_memory_allocation_size > 0 {
            maintenance3.max_memory_allocation_size
        } else {
            u64::MAX
        },
        device_memory,
        float_controls: super::float_controls::query(instance, pd, p.api_version),
        kernel_statistics: super::executable_properties::offered(instance, pd, p.api_version),
        resident_lanes: super::shader_cores::resident_lanes(instance, pd, p.api_version),
    }
}

/// The largest device-local heap's size, or its budget where VK_EXT_memory_budget is there.
fn device_memory(
    instance: &ash::Instance,
    pd: vk::PhysicalDevice,
    api: u32,
    mem: &vk::PhysicalDeviceMemoryProperties,
) -> u64 {
    let heaps = &mem.memory_heaps[..mem.memory_heap_count as usize];
    let local = |i: usize| heaps[i].flags.contains(vk::MemoryHeapFlags::DEVICE_LOCAL);
    let largest = (0..heaps.len()).filter(|&i| local(i)).max_by_key(|&i| heaps[i].size);
    let Some(largest) = largest else { return heaps.iter().map(|h| h.size).max().unwrap_or(0) };
    let extensions = unsafe { instance.enumerate_device_extension_properties(pd) }.unwrap_or_default();
    let budgeted = extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(ash::ext::memory_budget::NAME));
    if api >= MIN_API && budgeted {
        let mut budget = vk::PhysicalDeviceMemoryBudgetPropertiesEXT::default();
        let mut props = vk::PhysicalDeviceMemoryProperties2::default().push_next(&mut budget);
        unsafe { instance.get_physical_device_memory_properties2(pd, &mut props) };
        if budget.heap_budget[largest] > 0 {
            return budget.heap_budget[largest].min(heaps[largest].size);
        }
    }
    heaps[largest].size
}

/// Discrete, then integrated, then virtual GPUs, then CPU drivers such as lavapipe.
fn preference(kind: vk::PhysicalDeviceType) -> u32 {
    match kind {
        vk::PhysicalDeviceType::DISCRETE_GPU => 0,
        vk::PhysicalDeviceType::INTEGRATED_GPU => 1,
        vk::PhysicalDeviceType::VIRTUAL_GPU => 2,
        vk::PhysicalDeviceType::CPU => 3,
        _ => 4,
    }
}

/// The device `Context::new` takes from `devices` when none is named: the supported one of the
/// most preferred kind (`preference`), the lowest index first.
pub fn preferred_device(devices: &[DeviceInfo]) -> Option<&DeviceInfo> {
    devices.iter().filter(|d| d.supported).min_by_key(|d| rank(d, false))
}

/// The order devices are chosen in: with `float64` (an f64 render) one with shaderFloat64 before
/// any without (an Intel Arc has none), then by kind (`preference`), the lowest index first.
pub(crate) fn rank(d: &DeviceInfo, float64: bool) -> (bool, u32, usize) {
    (float64 && !d.float64, preference(d.kind), d.index)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_f64_render_prefers_a_device_with_float64() {
        let mut arc = DeviceInfo::for_tests(0, "Intel Arc", vk::PhysicalDeviceType::DISCRETE_GPU, true);
        arc.float64 = false;
        let igpu = DeviceInfo::for_tests(1, "integrated", vk::PhysicalDeviceType::INTEGRATED_GPU, true);
        let mut both = [arc.clone(), igpu.clone()];
        both.sort_by_key(|d| rank(d, true));
        assert_eq!(both[0].name, "integrated");
        both.sort_by_key(|d| rank(d, false));
        assert_eq!(both[0].name, "Intel Arc");
    }

    #[test]
    fn a_device_number_is_an_index_only() {
        let llvmpipe = "llvmpipe (LLVM 15.0.6, 256 bits)";
        assert!(!device_matches("1", 0, llvmpipe), "\"1\" must not match a name containing a 1");
        assert!(device_matches("0", 0, llvmpipe));
        assert!(device_matches(" 1 ", 1, "NVIDIA H100"));
        assert!(device_matches("LLVM", 0, llvmpipe));
        assert!(!device_matches("nvidia", 0, llvmpipe));
    }
}
