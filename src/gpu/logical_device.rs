//! The logical device a context opens on the chosen physical device: its extensions and
//! features (the swapchain for a window, the portability subset where advertised, float controls,
//! ray queries with buffer device addresses, executable properties for kernel statistics,
//! shaderFloat64 wherever offered, timeline semaphores for the hung-device test hook), its one
//! queue and a command pool for it.

use super::context_options::ContextOptions;
use super::device_info::DeviceInfo;
use anyhow::{anyhow, bail, Context as _, Result};
use ash::vk;

/// The device, its queue and its command pool (destroyed again if the pool fails).
pub fn create(
    instance: &ash::Instance,
    physical: vk::PhysicalDevice,
    info: &DeviceInfo,
    queue_family: u32,
    options: &ContextOptions,
    statistics: bool,
    simulated_hang: bool,
) -> Result<(ash::Device, vk::Queue, vk::CommandPool)> {
    let priorities = [1.0f32];
    let queues = [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
    // shaderFloat64 must be enabled to be legal in an f64 kernel; enable it wherever offered.
    let features = vk::PhysicalDeviceFeatures::default().shader_float64(info.float64);
    let mut device_extensions = match options.present {
        Some(_) => vec![ash::khr::swapchain::NAME.as_ptr()],
        None => vec![],
    };
    let offered = unsafe { instance.enumerate_device_extension_properties(physical) }.unwrap_or_default();
    if super::portability::subset_advertised(&offered) {
        device_extensions.push(ash::khr::portability_subset::NAME.as_ptr());
    }
    if info.float_controls.needs_extension {
        device_extensions.push(ash::khr::shader_float_controls::NAME.as_ptr());
    }
    if options.ray_query {
        if !info.ray_query.supported() {
            bail!(
                "{} cannot trace through ray queries: it lacks {}; use --accel bvh",
                info.name,
                info.ray_query.missing.join(", ")
            );
        }
        device_extensions.extend(super::ray_query::EXTENSIONS.map(|e| e.as_ptr()));
    }
    if statistics {
        device_extensions.push(ash::khr::pipeline_executable_properties::NAME.as_ptr());
    }
    let mut executable_info =
        vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR::default().pipeline_executable_info(true);
    let mut v12 = vk::PhysicalDeviceVulkan12Features::default()
        .buffer_device_address(options.ray_query)
        .timeline_semaphore(simulated_hang);
    let mut accel = vk::PhysicalDeviceAccelerationStructureFeaturesKHR::default().acceleration_structure(true);
    let mut query = vk::PhysicalDeviceRayQueryFeaturesKHR::default().ray_query(true);
    let mut device_info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_features(&features)
        .enabled_extension_names(&device_extensions);
    if options.ray_query || simulated_hang {
        device_info = device_info.push_next(&mut v12);
    }
    if options.ray_query {
        device_info = device_info.push_next(&mut accel).push_next(&mut query);
    }
    if statistics {
        device_info = device_info.push_next(&mut executable_info);
    }
    let device = unsafe { instance.create_device(physical, &device_info, None) }.context("vkCreateDevice")?;
    let queue = unsafe { device.get_device_queue(queue_family, 0) };
    let pool_info = vk::CommandPoolCreateInfo::default()
        .queue_family_index(queue_family)
        .flags(vk::CommandPoolCreateFlags::RESET_COMMAND_BUFFER);
    let command_pool = match unsafe { device.create_command_pool(&pool_info, None) } {
        Ok(p) => p,
        Err(e) => {
            unsafe { device.destroy_device(None) };
            return Err(anyhow!(e).context("vkCreateCommandPool"));
        }
    };
    Ok((device, queue, command_pool))
}
