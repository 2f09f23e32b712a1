//! What `--backend auto` renders on: the GPU kernel on a GPU, the CPU backend where the only
//! Vulkan device is a CPU driver (`VK_PHYSICAL_DEVICE_TYPE_CPU`: lavapipe, SwiftShader).
//!
//! Why (docs/auto-backend.md has the measurements): a one-frame `vkray render` on a CPU driver
//! pays the Vulkan device, pipeline creation and its first dispatch's compile before the kernel
//! runs, which the CPU backend does not, and in a running renderer the kernel's frame there is
//! level with the CPU backend's, not ahead; so the rule does not split by command. Revisit when
//! the kernel's frame on a CPU driver pulls clearly ahead.
//!
//! Where a GPU device node exists (below), deciding costs what opening any Vulkan device costs
//! first, the instance and the device list, and nothing after: the context declines the CPU
//! driver before making a logical device. A GPU machine pays no extra, as the same instance goes
//! on to open the GPU.
//!
//! On Linux a GPU's Vulkan driver reaches it through a device node: DRM's `/dev/dri` (Mesa's
//! drivers, virtio-gpu, and most others), NVIDIA's `/dev/nvidia*`, WSL's `/dev/dxg`. Where none
//! exists, every Vulkan device there could be is a CPU driver, so auto renders on the CPU
//! backend without asking Vulkan at all (`no_gpu_here`): the loader would otherwise load every
//! installed ICD (Debian's six Mesa ones) to find no GPU, most of what auto added to a small
//! render. `VKRAY_AUTO_PROBE_VULKAN=1` asks Vulkan anyway (for tests of the rule above).
//!
//! A named `--device` is used as asked, and so is `--backend gpu`.

use crate::gpu::DeviceInfo;
use ash::vk;
use std::path::Path;

/// Whether `dev` (the system's /dev) holds a node through which a GPU's driver could reach it.
pub fn has_gpu_nodes(dev: &Path) -> bool {
    let non_empty = |d: &Path| std::fs::read_dir(d).is_ok_and(|mut entries| entries.next().is_some());
    non_empty(&dev.join("dri")) || ["nvidiactl", "nvidia0", "dxg"].iter().any(|n| dev.join(n).exists())
}

/// Where auto can decide without Vulkan (Linux, no GPU device node, no device named, no
/// `probe_anyway`: EnvSettings::auto_probe_vulkan): the line that says why it renders on the CPU
/// backend.
pub fn no_gpu_here(named_device: Option<&str>, probe_anyway: bool, threads: usize) -> Option<String> {
    if named_device.is_some() || probe_anyway || !cfg!(target_os = "linux") || has_gpu_nodes(Path::new("/dev")) {
        return None;
    }
    Some(format!(
        "auto: no GPU on this machine (no /dev/dri, /dev/nvidia* or /dev/dxg), so any Vulkan device is a CPU driver; rendering on the CPU backend ({threads} threads; --backend gpu uses a CPU Vulkan driver such as lavapipe)"
    ))
}

/// Whether auto declines a CPU Vulkan driver (`gpu::ContextOptions::decline_cpu_driver`): unless
/// a device was named.
pub fn declines_cpu_driver(named_device: Option<&str>) -> bool {
    named_device.is_none()
}

/// The stderr line that says why auto renders on the CPU backend instead of `device`.
pub fn why_cpu(device: &str, threads: usize) -> String {
    format!(
        "auto: the only Vulkan device, {device}, is a CPU driver, and the CPU backend renders faster there; rendering on the CPU backend ({threads} threads; --backend gpu uses {device})"
    )
}

/// Where auto renders.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum AutoPick {
    /// The GPU kernel on the device the context prefers (or the fallback if none opens).
    Gpu,
    /// The CPU backend; the line that says why.
    Cpu(String),
}

/// The rule over a list of devices (what the context decides as it opens one; `vkray bench`
/// reports it from the list). No device: `Gpu`, whose start reports there is none and falls back.
pub fn pick(devices: &[DeviceInfo], threads: usize) -> AutoPick {
    match crate::gpu::preferred_device(devices) {
        Some(d) if d.kind == vk::PhysicalDeviceType::CPU => AutoPick::Cpu(why_cpu(&d.name, threads)),
        _ => AutoPick::Gpu,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gpu_nodes_are_dri_entries_nvidia_or_dxg() {
        let dev = tempfile::tempdir().unwrap();
        assert!(!has_gpu_nodes(dev.path()), "an empty /dev");
        std::fs::create_dir(dev.path().join("dri")).unwrap();
        assert!(!has_gpu_nodes(dev.path()), "an empty /dev/dri has no GPU");
        std::fs::write(dev.path().join("dri/renderD128"), "").unwrap();
        assert!(has_gpu_nodes(dev.path()));
        for node in ["nvidiactl", "nvidia0", "dxg"] {
            let dev = tempfile::tempdir().unwrap();
            std::fs::write(dev.path().join(node), "").unwrap();
            assert!(has_gpu_nodes(dev.path()), "{node}");
        }
    }

    #[test]
    fn a_cpu_driver_alone_renders_on_the_cpu_backend() {
        let lavapipe = DeviceInfo::for_tests(0, "llvmpipe", vk::PhysicalDeviceType::CPU, true);
        match pick(std::slice::from_ref(&lavapipe), 2) {
            AutoPick::Cpu(why) => assert!(why.contains("llvmpipe") && why.contains("2 threads"), "{why}"),
            AutoPick::Gpu => panic!("lavapipe alone must give the CPU backend"),
        }
    }

    /// A GPU beside the CPU driver is what the context prefers, whatever the order; a GPU too old
    /// for vkray is not.
    #[test]
    fn a_gpu_beside_a_cpu_driver_renders_on_the_gpu() {
        let lavapipe = DeviceInfo::for_tests(0, "llvmpipe", vk::PhysicalDeviceType::CPU, true);
        let gpu = DeviceInfo::for_tests(1, "a GPU", vk::PhysicalDeviceType::INTEGRATED_GPU, true);
        assert_eq!(pick(&[lavapipe.clone(), gpu.clone()], 2), AutoPick::Gpu);
        assert_eq!(pick(&[gpu, lavapipe.clone()], 2), AutoPick::Gpu);
        let old = DeviceInfo::for_tests(1, "an old GPU", vk::PhysicalDeviceType::DISCRETE_GPU, false);
        assert!(matches!(pick(&[old, lavapipe], 2), AutoPick::Cpu(_)));
        assert_eq!(pick(&[], 2), AutoPick::Gpu, "no device: the GPU path reports it and falls back");
    }
}
