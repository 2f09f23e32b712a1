//! What a context is asked for (the record the command line fills and `Context::new` reads; kept
//! below the context and the parts that read it: gpu/device_choice.rs, gpu/logical_device.rs).

#[derive(Debug, Clone, Default)]
pub struct ContextOptions {
    /// Enable VK_LAYER_KHRONOS_validation and count its errors (also on with `env.validation`).
    pub validation: bool,
    /// What the environment asks of the device and its renderers (src/settings.rs), read by the
    /// command line; a library user's default asks nothing.
    pub env: crate::settings::EnvSettings,
    /// Device index from `vkray info`, or a case-insensitive part of its name.
    pub device: Option<String>,
    /// Take the discrete-GPU path (device buffers filled and read through staging copies) even
    /// where device-local memory is host-visible, so that path is tested on lavapipe too
    /// (also on with `env.force_staging`).
    pub force_staging: bool,
    /// A window to present to (`vkray view`): the instance then also enables the surface
    /// extensions it needs, the device VK_KHR_swapchain, and the queue family chosen can present to
    /// it. None (the default): no surface extensions at all.
    pub present: Option<PresentTarget>,
    /// Refuse with `NoDevice::OnlyCpuDriver`, before making a logical device, when the device
    /// chosen is a CPU driver such as lavapipe (`--backend auto`'s rule, crate::render::auto_backend).
    pub decline_cpu_driver: bool,
    /// Enable what tracing through ray queries needs (gpu/ray_query.rs: the acceleration-structure
    /// and ray-query extensions, buffer device addresses); an error naming what is missing on a
    /// device without them.
    pub ray_query: bool,
    /// The render will run the f64 kernel: without a named device, prefer one with shaderFloat64.
    pub float64: bool,
    /// Enable VK_KHR_pipeline_executable_properties where the device offers it, so
    /// `Context::kernel_statistics` can read what its compiler made of a kernel.
    pub kernel_statistics: bool,
    /// A lower limit for one render target's bytes than the device's (DeviceInfo::target_limit):
    /// tests render in tiles on lavapipe this way.
    #[doc(hidden)]
    pub max_target_bytes: Option<u64>,
}

/// The native display and window `vkray view` presents to.
#[derive(Debug, Clone, Copy)]
pub struct PresentTarget {
    pub display: raw_window_handle::RawDisplayHandle,
    pub window: raw_window_handle::RawWindowHandle,
}

// SAFETY: the handles are identifiers of a display connection and a window, only read to create
// the surface (in `Context::new`); the viewer keeps the window alive for as long as the context.
unsafe impl Send for PresentTarget {}
unsafe impl Sync for PresentTarget {}
