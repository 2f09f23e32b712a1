//! How many invocations a GPU holds at once, where its driver says: the floor under a band's size
//! (gpu/band.rs), so a dispatch fills the device. AMD's drivers say it through
//! VK_AMD_shader_core_properties (compute units, SIMDs, waves a SIMD, wave size), NVIDIA's
//! through VK_NV_shader_sm_builtins (multiprocessors, warps each); others do not say.

use ash::vk;

/// Invocations resident at full occupancy, or None where the device's driver does not say.
pub fn resident_lanes(instance: &ash::Instance, pd: vk::PhysicalDevice, api: u32) -> Option<u64> {
    if api < vk::API_VERSION_1_1 {
        return None;
    }
    let extensions = unsafe { instance.enumerate_device_extension_properties(pd) }.unwrap_or_default();
    let has = |name: &std::ffi::CStr| extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(name));
    let (amd, nv) = (has(ash::amd::shader_core_properties::NAME), has(ash::nv::shader_sm_builtins::NAME));
    if !amd && !nv {
        return None;
    }
    let mut cores = vk::PhysicalDeviceShaderCorePropertiesAMD::default();
    let mut sms = vk::PhysicalDeviceShaderSMBuiltinsPropertiesNV::default();
    let mut props = vk::PhysicalDeviceProperties2::default();
    if amd {
        props = props.push_next(&mut cores);
    }
    if nv {
        props = props.push_next(&mut sms);
    }
    unsafe { instance.get_physical_device_properties2(pd, &mut props) };
    let lanes = if amd {
        [
            cores.shader_engine_count,
            cores.shader_arrays_per_engine_count,
            cores.compute_units_per_shader_array,
            cores.simd_per_compute_unit,
            cores.wavefronts_per_simd,
            cores.wavefront_size,
        ]
        .iter()
        .map(|&n| n as u64)
        .product::<u64>()
    } else {
        sms.shader_sm_count as u64 * sms.shader_warps_per_sm as u64 * 32
    };
    (lanes > 0).then_some(lanes)
}
