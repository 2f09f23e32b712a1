//! Whether a device can trace through Vulkan ray queries (issue 22's `--accel hw`): the
//! extensions, features and the one limit the acceleration-structure build needs, read once when
//! the device is described. `vkray info` prints it; a device that lacks any of them is named with
//! what it lacks.

use ash::vk;
use std::ffi::CStr;

/// The device extensions a ray-query kernel needs (VK_KHR_acceleration_structure requires
/// VK_KHR_deferred_host_operations).
pub const EXTENSIONS: [&CStr; 3] =
    [ash::khr::acceleration_structure::NAME, ash::khr::ray_query::NAME, ash::khr::deferred_host_operations::NAME];

#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct RayQuerySupport {
    /// What the device lacks (extensions, features, its Vulkan version); empty: ray queries work.
    pub missing: Vec<String>,
    /// minAccelerationStructureScratchOffsetAlignment: where a build's scratch may start.
    pub scratch_alignment: u32,
    /// maxPrimitiveCount: the most triangles or boxes one bottom-level structure holds.
    pub max_primitives: u64,
}

impl RayQuerySupport {
    pub fn supported(&self) -> bool {
        self.missing.is_empty()
    }

    /// One line for `vkray info`.
    pub fn describe(&self) -> String {
        if self.supported() {
            format!(
                "ray queries yes (scratch alignment {} B, up to {} primitives a bottom-level structure)",
                self.scratch_alignment, self.max_primitives
            )
        } else {
            format!("ray queries no (missing {})", self.missing.join(", "))
        }
    }
}

/// What `pd` (of Vulkan version `api`) offers for ray queries.
pub fn query(instance: &ash::Instance, pd: vk::PhysicalDevice, api: u32) -> RayQuerySupport {
    let mut missing = vec![];
    // SPIR-V 1.4 (the ray-query kernel's) and buffer device addresses are core in Vulkan 1.2.
    if api < vk::API_VERSION_1_2 {
        missing.push("Vulkan 1.2".to_string());
        return RayQuerySupport { missing, ..Default::default() };
    }
    let available = unsafe { instance.enumerate_device_extension_properties(pd) }.unwrap_or_default();
    for want in EXTENSIONS {
        if !available.iter().any(|e| e.extension_name_as_c_str() == Ok(want)) {
            missing.push(want.to_string_lossy().into_owned());
        }
    }
    if !missing.is_empty() {
        return RayQuerySupport { missing, ..Default::default() };
    }
    let mut accel = vk::PhysicalDeviceAccelerationStructureFeaturesKHR::default();
    let mut query = vk::PhysicalDeviceRayQueryFeaturesKHR::default();
    let mut v12 = vk::PhysicalDeviceVulkan12Features::default();
    let mut features =
        vk::PhysicalDeviceFeatures2::default().push_next(&mut accel).push_next(&mut query).push_next(&mut v12);
    unsafe { instance.get_physical_device_features2(pd, &mut features) };
    for (on, name) in [
        (accel.acceleration_structure, "the accelerationStructure feature"),
        (query.ray_query, "the rayQuery feature"),
        (v12.buffer_device_address, "the bufferDeviceAddress feature"),
    ] {
        if on != vk::TRUE {
            missing.push(name.to_string());
        }
    }
    let mut limits = vk::PhysicalDeviceAccelerationStructurePropertiesKHR::default();
    let mut props = vk::PhysicalDeviceProperties2::default().push_next(&mut limits);
    unsafe { instance.get_physical_device_properties2(pd, &mut props) };
    RayQuerySupport {
        missing,
        scratch_alignment: limits.min_acceleration_structure_scratch_offset_alignment,
        max_primitives: limits.max_primitive_count,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_device_without_ray_queries_is_named_with_what_it_lacks() {
        let none = RayQuerySupport {
            missing: vec!["VK_KHR_ray_query".into(), "the rayQuery feature".into()],
            ..Default::default()
        };
        assert!(!none.supported());
        assert_eq!(none.describe(), "ray queries no (missing VK_KHR_ray_query, the rayQuery feature)");
        let some = RayQuerySupport { missing: vec![], scratch_alignment: 128, max_primitives: 1 << 29 };
        assert!(some.supported());
        assert!(some.describe().starts_with("ray queries yes (scratch alignment 128 B"));
    }
}
