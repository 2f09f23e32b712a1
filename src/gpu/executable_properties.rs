//! Whether a device's compiler can report what it made of a kernel
//! (VK_KHR_pipeline_executable_properties): asked while describing a device, below the context;
//! reading the statistics is gpu/kernel_stats.rs, above it.

use ash::vk;

/// Whether `pd` offers VK_KHR_pipeline_executable_properties with its pipelineExecutableInfo
/// feature.
pub fn offered(instance: &ash::Instance, pd: vk::PhysicalDevice, api: u32) -> bool {
    let name = ash::khr::pipeline_executable_properties::NAME;
    let extensions = unsafe { instance.enumerate_device_extension_properties(pd) }.unwrap_or_default();
    if api < vk::API_VERSION_1_1 || !extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(name)) {
        return false;
    }
    let mut feature = vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR::default();
    let mut features = vk::PhysicalDeviceFeatures2::default().push_next(&mut feature);
    unsafe { instance.get_physical_device_features2(pd, &mut features) };
    feature.pipeline_executable_info == vk::TRUE
}
