//! The validation layers' messenger: it counts their errors (gpu/instance.rs `on_message` prints
//! each) into a counter the context owns, so a test can fail on any.

use super::instance::on_message;
use anyhow::{Context as _, Result};
use ash::vk;
use std::ffi::c_void;
use std::sync::atomic::AtomicU32;

pub type Messenger = (ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT);

/// A messenger for errors, warnings and performance notes, counting into `errors` (which must
/// outlive it: the context boxes it).
pub fn create(entry: &ash::Entry, instance: &ash::Instance, errors: &AtomicU32) -> Result<Messenger> {
    let loader = ash::ext::debug_utils::Instance::new(entry, instance);
    let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
        .message_severity(vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING)
        .message_type(
            vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                | vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
        )
        .pfn_user_callback(Some(on_message))
        .user_data(errors as *const AtomicU32 as *mut c_void);
    let messenger =
        unsafe { loader.create_debug_utils_messenger(&info, None) }.context("vkCreateDebugUtilsMessengerEXT")?;
    Ok((loader, messenger))
}
