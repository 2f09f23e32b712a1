//! The Vulkan loader and instance: the instance vkray makes (Vulkan 1.2, the portability
//! enumeration where the loader offers it, the validation layer with synchronisation validation
//! where asked), its messenger's callback (each validation error counted and printed), and the
//! device list `vkray info` prints, read without opening a device.

use super::device_info::{describe, DeviceInfo};
use super::error::NoDevice;
use anyhow::{bail, Context as _, Result};
use ash::vk;
use std::ffi::{c_void, CStr};
use std::sync::atomic::{AtomicU32, Ordering};

const VALIDATION_LAYER: &CStr = c"VK_LAYER_KHRONOS_validation";

/// The messenger's callback: `user` is the context's error counter.
pub(crate) unsafe extern "system" fn on_message(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    user: *mut c_void,
) -> vk::Bool32 {
    if severity.contains(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR) {
        let counter = unsafe { &*(user as *const AtomicU32) };
        counter.fetch_add(1, Ordering::SeqCst);
        let msg = unsafe { data.as_ref() }
            .and_then(|d| unsafe { d.message_as_c_str() })
            .map(|m| m.to_string_lossy().into_owned())
            .unwrap_or_default();
        eprintln!("vulkan validation error: {msg}");
    }
    vk::FALSE
}

pub(crate) fn load_entry() -> Result<ash::Entry, NoDevice> {
    super::portability::load_entry().map_err(NoDevice::NoLoader)
}

/// `surface_extensions`: what `ash_window::enumerate_required_extensions` asks for (none when not
/// presenting).
pub(crate) fn create_instance(
    entry: &ash::Entry,
    validation: bool,
    surface_extensions: &[*const std::ffi::c_char],
) -> Result<ash::Instance> {
    let app = vk::ApplicationInfo::default()
        .application_name(c"vkray")
        .engine_name(c"vkray")
        // 1.2 is the most any kernel uses (the ray-query path's buffer device addresses); the
        // device's own version still decides what is used (MIN_API for the rest).
        .api_version(vk::API_VERSION_1_2);
    let mut layers = vec![];
    let mut extensions = surface_extensions.to_vec();
    let mut flags = vk::InstanceCreateFlags::empty();
    let offered = unsafe { entry.enumerate_instance_extension_properties(None) }.unwrap_or_default();
    if super::portability::enumeration_offered(&offered) {
        extensions.push(ash::khr::portability_enumeration::NAME.as_ptr());
        flags |= vk::InstanceCreateFlags::ENUMERATE_PORTABILITY_KHR;
    }
    if validation {
        let available =
            unsafe { entry.enumerate_instance_layer_properties() }.context("vkEnumerateInstanceLayerProperties")?;
        if !available.iter().any(|l| l.layer_name_as_c_str() == Ok(VALIDATION_LAYER)) {
            bail!("validation requested but VK_LAYER_KHRONOS_validation is not installed (apt-get install vulkan-validationlayers)");
        }
        layers.push(VALIDATION_LAYER.as_ptr());
        extensions.push(ash::ext::debug_utils::NAME.as_ptr());
        // Synchronisation validation too: a missing or wrong barrier is an error like any other.
        let layer_extensions = unsafe { entry.enumerate_instance_extension_properties(Some(VALIDATION_LAYER)) }
            .context("vkEnumerateInstanceExtensionProperties")?;
        if !layer_extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(ash::ext::validation_features::NAME)) {
            bail!("the validation layer lacks VK_EXT_validation_features, needed for synchronisation validation");
        }
        extensions.push(ash::ext::validation_features::NAME.as_ptr());
    }
    let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
    let mut features = vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
    let mut info = vk::InstanceCreateInfo::default()
        .flags(flags)
        .application_info(&app)
        .enabled_layer_names(&layers)
        .enabled_extension_names(&extensions);
    if validation {
        info = info.push_next(&mut features);
    }
    match unsafe { entry.create_instance(&info, None) } {
        // The loader found no driver at all: the same situation as a machine without devices.
        Err(vk::Result::ERROR_INCOMPATIBLE_DRIVER) => Err(NoDevice::NoDevice.into()),
        r => r.context("vkCreateInstance"),
    }
}

/// Lists the devices the loader sees, without creating a logical device.
pub fn list_devices() -> Result<Vec<DeviceInfo>> {
    let entry = load_entry()?;
    let instance = create_instance(&entry, false, &[])?;
    let result = unsafe { instance.enumerate_physical_devices() }
        .context("vkEnumeratePhysicalDevices")
        .map(|pds| pds.iter().enumerate().map(|(i, pd)| describe(&instance, i, *pd)).collect());
    unsafe { instance.destroy_instance(None) };
    result
}
