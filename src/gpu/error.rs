//! The GPU backend's errors that the caller can act on, in one place, and the one question the
//! backend choice asks of them: may the CPU backend take over (`--backend auto`)?

use ash::vk;

/// Why no GPU could be used; the CLI falls back to the CPU backend on these.
#[derive(Debug, thiserror::Error)]
pub enum NoDevice {
    #[error("no Vulkan loader (libvulkan.so.1) found: {0}; install `libvulkan1`, and `mesa-vulkan-drivers` for the CPU Vulkan driver lavapipe")]
    NoLoader(String),
    #[error(
        "no Vulkan device with a compute queue found; install `mesa-vulkan-drivers` for lavapipe, a CPU Vulkan driver"
    )]
    NoDevice,
    /// Every device there is predates Vulkan 1.1 (the kernels are SPIR-V 1.3): the first, its
    /// version.
    #[error("{0} supports Vulkan {1} only; vkray's kernels need Vulkan 1.1 (update the driver, or render with --backend cpu)")]
    TooOld(String, String),
    /// `ContextOptions::decline_cpu_driver` was set and the device preferred is a CPU driver.
    #[error("the only Vulkan device, {0}, is a CPU driver")]
    OnlyCpuDriver(String),
    /// The only device is a compiler without hardware (`DeviceInfo::is_null_device`).
    #[error("the only Vulkan device, {0}, is a null device RADV makes because RADV_FORCE_FAMILY is set: it compiles kernels (vkray info --kernels) but cannot run them; unset RADV_FORCE_FAMILY to render")]
    NullDevice(String),
}

/// The device can no longer run work: it was lost (a driver crash or reset) or a submission did
/// not finish within the timeout. Every later submission on the context fails with this too;
/// `--backend auto` renders on the CPU instead.
#[derive(Debug, Clone, thiserror::Error)]
#[error(
    "the Vulkan device {device} {why}; no further work can run on it (render with --backend cpu, or check the driver)"
)]
pub struct DeviceLost {
    pub device: String,
    pub why: String,
}

/// The device had no memory left for a buffer: `--backend auto` renders on the CPU instead.
#[derive(Debug, thiserror::Error)]
#[error("{device} has no memory left for a {size}-byte buffer ({:.1} MiB; its heap holds {:.1} MiB): {code}; render smaller, or with --backend cpu", *size as f64 / 1048576.0, *heap_size as f64 / 1048576.0)]
pub struct OutOfMemory {
    pub size: u64,
    pub heap_size: u64,
    pub device: String,
    pub code: vk::Result,
}

/// A buffer over the device's `maxStorageBufferRange`: the scene or frame does not fit this
/// device (the CPU backend has no such limit). `auto` falls back to the CPU on it.
#[derive(Debug, thiserror::Error)]
#[error("{what} needs {size} bytes ({:.1} MiB), over {device}'s maxStorageBufferRange of {limit} bytes ({:.1} MiB){hint}", *size as f64 / 1048576.0, *limit as f64 / 1048576.0)]
pub struct TooLarge {
    pub what: String,
    pub size: u64,
    pub limit: u64,
    pub device: String,
    pub hint: &'static str,
}

/// Whether `e` is one of the errors above, after which the CPU backend renders the same image
/// (`--backend auto` falls back on these; `--backend gpu` reports them).
pub fn cpu_may_take_over(e: &anyhow::Error) -> bool {
    e.downcast_ref::<NoDevice>().is_some()
        || e.downcast_ref::<DeviceLost>().is_some()
        || e.downcast_ref::<OutOfMemory>().is_some()
        || e.downcast_ref::<TooLarge>().is_some()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_the_backend_errors_let_the_cpu_take_over() {
        let large = TooLarge { what: "a frame".into(), size: 2, limit: 1, device: "d".into(), hint: "" };
        assert!(cpu_may_take_over(&anyhow::Error::from(large).context("rendering")));
        let lost = DeviceLost { device: "d".into(), why: "was lost".into() };
        assert!(cpu_may_take_over(&lost.into()));
        assert!(cpu_may_take_over(&NoDevice::NoDevice.into()));
        assert!(
            !cpu_may_take_over(&anyhow::anyhow!("a scene error")),
            "a scene error is the scene's, not the device's"
        );
    }
}
