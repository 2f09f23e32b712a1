//! Finding the Vulkan loader and the devices that only implement Vulkan's portability subset
//! (MoltenVK on macOS, issue 23 item 2).
//!
//! Since loader 1.3.216 a portability driver is listed only when the instance asks for
//! VK_KHR_portability_enumeration with ENUMERATE_PORTABILITY_KHR; without it vkray would see no
//! GPU on a Mac and silently render on the CPU. A device that advertises VK_KHR_portability_subset
//! must have it enabled (the spec requires it). Not tested here (no Mac): the code paths run on
//! Linux wherever the loader offers the enumeration extension (Debian 12's does).

use ash::vk;
use std::ffi::CStr;

/// The names and paths the loader is looked for under, in order: `VKRAY_VULKAN_LIBRARY` if set,
/// then the platform's usual name, then (macOS) where the Vulkan SDK and Homebrew install it
/// (dlopen's default search has neither /opt/homebrew/lib nor the SDK), then MoltenVK itself,
/// which is a Vulkan implementation a program may load without a loader.
pub fn loader_candidates(macos: bool, env: impl Fn(&str) -> Option<String>) -> Vec<String> {
    let mut v: Vec<String> = env("VKRAY_VULKAN_LIBRARY").into_iter().filter(|p| !p.is_empty()).collect();
    if macos {
        v.push("libvulkan.dylib".into());
        v.push("libvulkan.1.dylib".into());
        if let Some(sdk) = env("VULKAN_SDK").filter(|p| !p.is_empty()) {
            v.push(format!("{sdk}/lib/libvulkan.dylib"));
        }
        v.push("/opt/homebrew/lib/libvulkan.dylib".into());
        v.push("/usr/local/lib/libvulkan.dylib".into());
        v.push("libMoltenVK.dylib".into());
        v.push("/opt/homebrew/lib/libMoltenVK.dylib".into());
    } else if cfg!(windows) {
        v.push("vulkan-1.dll".into());
    } else {
        v.push("libvulkan.so.1".into());
        v.push("libvulkan.so".into());
    }
    v
}

/// The first loader that loads, or what each attempt said.
pub fn load_entry() -> Result<ash::Entry, String> {
    let mut tried = vec![];
    let mut candidates = loader_candidates(cfg!(target_os = "macos"), |k| std::env::var(k).ok());
    // VKRAY_TEST_NO_SYSTEM_LOADER=1: only VKRAY_VULKAN_LIBRARY's loader, as on a machine without
    // one (the GPU bundle's fallback to its own, tests/gpu_bundle.rs).
    if crate::test_hooks::flag("VKRAY_TEST_NO_SYSTEM_LOADER") {
        let named = std::env::var("VKRAY_VULKAN_LIBRARY").is_ok_and(|p| !p.is_empty());
        candidates.truncate(usize::from(named));
    }
    for path in candidates {
        // SAFETY: loading a Vulkan loader runs its initialisers, as ash::Entry::load does.
        match unsafe { ash::Entry::load_from(&path) } {
            Ok(e) => return Ok(e),
            Err(e) => tried.push(format!("{path}: {e}")),
        }
    }
    Err(tried.join("; "))
}

/// Whether the instance should ask for portability drivers: when the loader offers the
/// extension (older loaders list every driver anyway).
pub fn enumeration_offered(instance_extensions: &[vk::ExtensionProperties]) -> bool {
    has(instance_extensions, ash::khr::portability_enumeration::NAME)
}

/// Whether a device implements only the portability subset, so VK_KHR_portability_subset must be
/// enabled on it.
pub fn subset_advertised(device_extensions: &[vk::ExtensionProperties]) -> bool {
    has(device_extensions, ash::khr::portability_subset::NAME)
}

fn has(extensions: &[vk::ExtensionProperties], name: &CStr) -> bool {
    extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(name))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_override_comes_first_and_macos_looks_where_the_sdk_and_homebrew_install() {
        let env = |k: &str| match k {
            "VKRAY_VULKAN_LIBRARY" => Some("/x/libvulkan.so.1".to_string()),
            "VULKAN_SDK" => Some("/sdk".to_string()),
            _ => None,
        };
        let mac = loader_candidates(true, env);
        assert_eq!(mac[0], "/x/libvulkan.so.1");
        assert!(mac.contains(&"/sdk/lib/libvulkan.dylib".to_string()));
        assert!(mac.contains(&"/opt/homebrew/lib/libvulkan.dylib".to_string()));
        let plain = loader_candidates(true, |_| None);
        assert_eq!(plain[0], "libvulkan.dylib");
        assert_eq!(plain.last().unwrap(), "/opt/homebrew/lib/libMoltenVK.dylib");
        if cfg!(target_os = "linux") {
            assert_eq!(loader_candidates(false, |_| None)[0], "libvulkan.so.1");
        }
    }

    #[test]
    fn extensions_are_found_by_name() {
        let mut e = vk::ExtensionProperties::default();
        for (dst, src) in e.extension_name.iter_mut().zip(c"VK_KHR_portability_subset".to_bytes()) {
            *dst = *src as std::ffi::c_char;
        }
        assert!(subset_advertised(&[e]));
        assert!(!enumeration_offered(&[e]));
    }
}
