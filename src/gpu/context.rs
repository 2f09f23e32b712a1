//! The Vulkan device context: the instance (gpu/instance.rs) with its optional validation
//! messenger, the device chosen among their descriptions (gpu/device_info.rs), one compute queue
//! with its command pool and submission lock, the pipelines and their cache, the lost-device
//! state and, for `vkray view`, the window's surface (its queue can also present to it). It owns
//! its handles and destroys them in `Drop`; buffers, pipelines and swapchains hold an `Arc` to it
//! so they are always released first.

pub use super::error::{DeviceLost, NoDevice};
use anyhow::{anyhow, bail, Context as _, Result};
use ash::vk;
use std::ffi::c_void;
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::Arc;

use super::device_info::{describe, rank};
pub use super::device_info::{device_matches, preferred_device, DeviceInfo, MIN_API, TARGET_CEILING};
pub use super::instance::list_devices;
use super::instance::{create_instance, load_entry, on_message};
use super::pipeline::{Pipeline, PipelineDesc, PipelineKey};
use super::pipeline_cache::PipelineCache;

/// How long one submission may run before the device counts as hung (VKRAY_GPU_TIMEOUT_MS
/// overrides). A band of 2²⁰ camera samples takes milliseconds on a GPU and a fraction of a
/// second on lavapipe, but a band is at least one workgroup row (8 rows), which at 16384 pixels wide with
/// --spp 4096 and soft shadows can run for many minutes on a CPU driver: there the bound is an hour.
const DEFAULT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(300);
const DEFAULT_TIMEOUT_CPU: std::time::Duration = std::time::Duration::from_secs(3600);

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
    /// chosen is a CPU driver such as lavapipe (`--backend auto`'s rule, crate::auto_backend).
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

/// The window's surface, owned by the context (destroyed after the device, before the instance).
pub struct Surface {
    pub loader: ash::khr::surface::Instance,
    pub handle: vk::SurfaceKHR,
}

pub struct Context {
    _entry: ash::Entry,
    pub instance: ash::Instance,
    debug: Option<(ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT)>,
    /// Validation errors reported so far (boxed: the callback holds its address).
    errors: Box<AtomicU32>,
    pub physical: vk::PhysicalDevice,
    pub info: DeviceInfo,
    pub memory: vk::PhysicalDeviceMemoryProperties,
    pub device: ash::Device,
    /// The queue and the command pool need external synchronisation (Vulkan's rules for
    /// vkQueueSubmit and for a pool's command buffers), so they are only reachable through
    /// `submission`, which a job holds from allocating its command buffer to freeing it.
    queue: vk::Queue,
    pub queue_family: u32,
    command_pool: vk::CommandPool,
    submit_lock: std::sync::Mutex<()>,
    /// Pipelines by kernel and specialisation, made once per process (each is a SPIR-V→NIR→LLVM
    /// compile on lavapipe, the bulk of start-up: docs/kernel-speed.md) and destroyed with the
    /// context.
    pipelines: std::sync::Mutex<std::collections::HashMap<PipelineKey, Arc<Pipeline>>>,
    /// The driver's pipeline cache, loaded from and saved to disk (gpu/pipeline_cache.rs).
    pipeline_cache: PipelineCache,
    /// Set once the device is lost or hung: every later submission fails with it.
    lost: std::sync::Mutex<Option<DeviceLost>>,
    /// Fences of submissions abandoned on a timeout, still pending: destroyed after the device
    /// is idle (their command buffers go with the pool).
    pub(crate) abandoned: std::sync::Mutex<Vec<vk::Fence>>,
    /// Whether `settle` has waited for them.
    settled: std::sync::atomic::AtomicBool,
    /// The longest a submission may take.
    pub timeout: std::time::Duration,
    pub force_staging: bool,
    /// What a submission aims at, where the environment says (else band::target).
    pub submission_target: Option<std::time::Duration>,
    /// The environment's pixels a lane, as given (gpu/lane_work.rs checks it).
    pub pixels_per_lane: Option<String>,
    /// VKRAY_TEST_SIMULATE_HANG=1: every submission's wait times out at once, as on a hung
    /// device (tests of the timeout's handling that no fast GPU can pass by finishing in time).
    pub(crate) simulate_hang: bool,
    /// ContextOptions::max_target_bytes, if given.
    max_target_bytes: Option<u64>,
    /// The window's surface, when made with `ContextOptions::present`.
    pub surface: Option<Surface>,
    /// The acceleration-structure functions, when made with `ContextOptions::ray_query`.
    pub accel: Option<ash::khr::acceleration_structure::Device>,
    /// VK_KHR_pipeline_executable_properties, where `ContextOptions::kernel_statistics` asked for
    /// it and the device offers it.
    pub(crate) executable_properties: Option<ash::khr::pipeline_executable_properties::Device>,
    /// Whether anything was ever submitted (`submission`).
    queue_used: std::sync::atomic::AtomicBool,
}

/// The queue and command pool, lent to one job at a time.
pub(crate) struct Submission<'a> {
    _guard: std::sync::MutexGuard<'a, ()>,
    pub queue: vk::Queue,
    pub command_pool: vk::CommandPool,
}

/// A compute queue family of `pd`; with a surface, one that can also present to it and do
/// graphics work (the viewer blits its frame into the swapchain image: vkCmdBlitImage needs a
/// graphics queue), only on a device with VK_KHR_swapchain, so that one queue does all.
fn compute_family(instance: &ash::Instance, pd: vk::PhysicalDevice, surface: Option<&Surface>) -> Option<u32> {
    let families = unsafe { instance.get_physical_device_queue_family_properties(pd) };
    if surface.is_some() {
        let extensions = unsafe { instance.enumerate_device_extension_properties(pd) }.ok()?;
        if !extensions.iter().any(|e| e.extension_name_as_c_str() == Ok(ash::khr::swapchain::NAME)) {
            return None;
        }
    }
    let presents = |i: usize| match surface {
        Some(s) => unsafe { s.loader.get_physical_device_surface_support(pd, i as u32, s.handle) }.unwrap_or(false),
        None => true,
    };
    (0..families.len())
        .find(|&i| {
            let flags = families[i].queue_flags;
            let graphics = surface.is_none() || flags.contains(vk::QueueFlags::GRAPHICS);
            flags.contains(vk::QueueFlags::COMPUTE) && graphics && presents(i)
        })
        .map(|i| i as u32)
}

impl Context {
    pub fn new(options: &ContextOptions) -> Result<Arc<Context>> {
        let validation = options.validation || options.env.validation;
        let entry = load_entry()?;
        let surface_extensions = match &options.present {
            Some(t) => ash_window::enumerate_required_extensions(t.display)
                .context("this display has no Vulkan surface support")?,
            None => &[],
        };
        let instance = create_instance(&entry, validation, surface_extensions)?;
        // From here on, `Partial` destroys what exists if a later step fails.
        let mut partial = Partial { instance: Some(instance.clone()), debug: None, surface: None };
        let errors = Box::new(AtomicU32::new(0));
        if validation {
            let loader = ash::ext::debug_utils::Instance::new(&entry, &instance);
            let info = vk::DebugUtilsMessengerCreateInfoEXT::default()
                .message_severity(
                    vk::DebugUtilsMessageSeverityFlagsEXT::ERROR | vk::DebugUtilsMessageSeverityFlagsEXT::WARNING,
                )
                .message_type(
                    vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                        | vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                        | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
                )
                .pfn_user_callback(Some(on_message))
                .user_data(&*errors as *const AtomicU32 as *mut c_void);
            let messenger = unsafe { loader.create_debug_utils_messenger(&info, None) }
                .context("vkCreateDebugUtilsMessengerEXT")?;
            partial.debug = Some((loader, messenger));
        }
        if let Some(t) = &options.present {
            // SAFETY: the viewer's window outlives the context (PresentTarget).
            let handle = unsafe { ash_window::create_surface(&entry, &instance, t.display, t.window, None) }
                .context("cannot create a Vulkan surface for the window")?;
            partial.surface = Some(Surface { loader: ash::khr::surface::Instance::new(&entry, &instance), handle });
        }
        let pds = unsafe { instance.enumerate_physical_devices() }.context("vkEnumeratePhysicalDevices")?;
        let surface = partial.surface.as_ref();
        let mut candidates: Vec<(DeviceInfo, vk::PhysicalDevice, u32)> = pds
            .iter()
            .enumerate()
            .filter_map(|(i, pd)| {
                compute_family(&instance, *pd, surface).map(|q| (describe(&instance, i, *pd), *pd, q))
            })
            .collect();
        if surface.is_some() && candidates.is_empty() && !pds.is_empty() {
            let names: Vec<String> = pds.iter().enumerate().map(|(i, pd)| describe(&instance, i, *pd).name).collect();
            bail!(
                "no Vulkan device can present to this window (none of [{}] has a graphics and compute queue that presents to its surface); use `vkray render SCENE -o OUT.png` instead",
                names.join(", ")
            );
        }
        if let Some(want) = &options.device {
            let all: Vec<String> = candidates.iter().map(|c| format!("{}: {}", c.0.index, c.0.name)).collect();
            candidates.retain(|(info, _, _)| device_matches(want, info.index, &info.name));
            if candidates.is_empty() {
                bail!("no Vulkan device matches --device {want:?}; devices: [{}]", all.join(", "));
            }
        }
        if let Some((old, _, _)) = candidates.first().filter(|_| candidates.iter().all(|c| !c.0.supported)) {
            return Err(NoDevice::TooOld(old.name.clone(), old.api.clone()).into());
        }
        candidates.retain(|c| c.0.supported);
        if !options.kernel_statistics {
            let null = candidates.iter().find(|c| c.0.is_null_device()).map(|c| c.0.name.clone());
            candidates.retain(|c| !c.0.is_null_device());
            if let (Some(name), true) = (null, candidates.is_empty()) {
                return Err(NoDevice::NullDevice(name).into());
            }
        }
        // An f64 render prefers a device with shaderFloat64 (an Intel Arc has none) over a more
        // preferred kind without it; a named device is taken as named.
        candidates.sort_by_key(|c| rank(&c.0, options.float64));
        let (info, physical, queue_family) = candidates.into_iter().next().ok_or(NoDevice::NoDevice)?;
        if options.decline_cpu_driver && info.kind == vk::PhysicalDeviceType::CPU {
            return Err(NoDevice::OnlyCpuDriver(info.name).into());
        }

        let priorities = [1.0f32];
        let queues =
            [vk::DeviceQueueCreateInfo::default().queue_family_index(queue_family).queue_priorities(&priorities)];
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
        let statistics = options.kernel_statistics && info.kernel_statistics;
        if statistics {
            device_extensions.push(ash::khr::pipeline_executable_properties::NAME.as_ptr());
        }
        let mut executable_info =
            vk::PhysicalDevicePipelineExecutablePropertiesFeaturesKHR::default().pipeline_executable_info(true);
        let mut v12 = vk::PhysicalDeviceVulkan12Features::default().buffer_device_address(true);
        let mut accel = vk::PhysicalDeviceAccelerationStructureFeaturesKHR::default().acceleration_structure(true);
        let mut query = vk::PhysicalDeviceRayQueryFeaturesKHR::default().ray_query(true);
        let mut device_info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queues)
            .enabled_features(&features)
            .enabled_extension_names(&device_extensions);
        if options.ray_query {
            device_info = device_info.push_next(&mut v12).push_next(&mut accel).push_next(&mut query);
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
        let pipeline_cache =
            match PipelineCache::open(&device, &info.pipeline_cache_uuid, options.env.cache_dir.as_deref()) {
                Ok(c) => c,
                Err(e) => {
                    unsafe {
                        device.destroy_command_pool(command_pool, None);
                        device.destroy_device(None);
                    }
                    return Err(e);
                }
            };
        let memory = unsafe { instance.get_physical_device_memory_properties(physical) };
        let accel = options.ray_query.then(|| ash::khr::acceleration_structure::Device::new(&instance, &device));
        let executable_properties =
            statistics.then(|| ash::khr::pipeline_executable_properties::Device::new(&instance, &device));
        let cpu_driver = info.kind == vk::PhysicalDeviceType::CPU;
        let (instance, debug, surface) = partial.release();
        Ok(Arc::new(Context {
            _entry: entry,
            instance,
            debug,
            errors,
            physical,
            info,
            memory,
            device,
            queue,
            queue_family,
            command_pool,
            submit_lock: std::sync::Mutex::new(()),
            pipelines: Default::default(),
            pipeline_cache,
            lost: Default::default(),
            abandoned: Default::default(),
            settled: Default::default(),
            timeout: options.env.gpu_timeout.unwrap_or(if cpu_driver { DEFAULT_TIMEOUT_CPU } else { DEFAULT_TIMEOUT }),
            force_staging: options.force_staging || options.env.force_staging,
            submission_target: options.env.submission_target,
            pixels_per_lane: options.env.pixels_per_lane.clone(),
            max_target_bytes: options.max_target_bytes,
            simulate_hang: crate::test_hooks::flag("VKRAY_TEST_SIMULATE_HANG"),
            surface,
            accel,
            executable_properties,
            queue_used: Default::default(),
        }))
    }

    /// The pipeline of `key.kernel` (its SPIR-V `spv`, binding tables per set, push-constant size)
    /// specialised with `key.spec`, from the cache or made now.
    pub fn pipeline(
        &self,
        key: PipelineKey,
        spv: &[u8],
        sets: &[&[&[(u32, crate::layout::BindingKind)]]],
        push_size: u32,
    ) -> Result<Arc<Pipeline>> {
        let mut cache = self.pipelines.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = cache.get(&key) {
            return Ok(p.clone());
        }
        let spirv = ash::util::read_spv(&mut std::io::Cursor::new(spv)).context("embedded SPIR-V")?;
        let spirv = super::float_controls::apply(&spirv, &self.info.float_controls);
        let desc =
            PipelineDesc { spirv: &spirv, sets, push_size, spec: &key.spec, flags: vk::PipelineCreateFlags::empty() };
        let p = Arc::new(Pipeline::new(&self.device, self.pipeline_cache.handle, &desc)?);
        cache.insert(key, p.clone());
        Ok(p)
    }

    /// The most bytes one render target may hold on this context (DeviceInfo::target_limit, or
    /// the lower limit the options gave).
    pub fn target_limit(&self) -> u64 {
        let device = self.info.target_limit();
        self.max_target_bytes.map_or(device, |m| m.min(device))
    }

    /// How many pipelines the cache holds.
    pub fn cached_pipelines(&self) -> usize {
        self.pipelines.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    /// Exclusive use of the queue and the command pool until the guard is dropped.
    pub(crate) fn submission(&self) -> Submission<'_> {
        // A panic while holding it leaves no Vulkan state half-changed that the next job relies on.
        let guard = self.submit_lock.lock().unwrap_or_else(|e| e.into_inner());
        self.queue_used.store(true, Ordering::SeqCst);
        Submission { _guard: guard, queue: self.queue, command_pool: self.command_pool }
    }

    /// The loss already recorded, if any.
    pub fn lost(&self) -> Option<DeviceLost> {
        self.lost.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// Records that the device can no longer be used (the first reason stays) and returns it.
    pub(crate) fn mark_lost(&self, why: String) -> DeviceLost {
        let mut lost = self.lost.lock().unwrap_or_else(|e| e.into_inner());
        lost.get_or_insert(DeviceLost { device: self.info.name.clone(), why }).clone()
    }

    /// Before a resource is destroyed: where a submission was abandoned still pending (a
    /// timeout), waits once for the device to finish it, since nothing it uses may be destroyed
    /// while it runs (on a truly hung device the driver ends the wait with VK_ERROR_DEVICE_LOST).
    pub(crate) fn settle(&self) {
        let abandoned = !self.abandoned.lock().unwrap_or_else(|e| e.into_inner()).is_empty();
        if abandoned && !self.settled.swap(true, Ordering::SeqCst) {
            let _ = unsafe { self.device.device_wait_idle() };
        }
    }

    /// Validation errors reported since the context was created (0 without validation).
    pub fn validation_errors(&self) -> u32 {
        self.errors.load(Ordering::SeqCst)
    }

    pub fn validation_enabled(&self) -> bool {
        self.debug.is_some()
    }

    /// A memory type allowed by `bits` with all `required` flags, preferring ones with `preferred`.
    pub fn memory_type(
        &self,
        bits: u32,
        required: vk::MemoryPropertyFlags,
        preferred: vk::MemoryPropertyFlags,
    ) -> Option<u32> {
        pick_memory_type(&self.memory.memory_types[..self.memory.memory_type_count as usize], bits, required, preferred)
    }
}

/// The first of `types` allowed by `bits` with `required | preferred`, else with `required`;
/// never protected memory (a plain queue cannot use it) nor AMD's device-coherent or uncached
/// types (slow, and only for what asks for them by name).
fn pick_memory_type(
    types: &[vk::MemoryType],
    bits: u32,
    required: vk::MemoryPropertyFlags,
    preferred: vk::MemoryPropertyFlags,
) -> Option<u32> {
    let shunned = vk::MemoryPropertyFlags::PROTECTED
        | vk::MemoryPropertyFlags::DEVICE_COHERENT_AMD
        | vk::MemoryPropertyFlags::DEVICE_UNCACHED_AMD;
    let ok = |i: usize, f: vk::MemoryPropertyFlags| {
        bits & (1 << i) != 0 && types[i].property_flags.contains(f) && !types[i].property_flags.intersects(shunned)
    };
    (0..types.len())
        .find(|&i| ok(i, required | preferred))
        .or_else(|| (0..types.len()).find(|&i| ok(i, required)))
        .map(|i| i as u32)
}

type Messenger = (ash::ext::debug_utils::Instance, vk::DebugUtilsMessengerEXT);

/// The instance, messenger and surface while `Context::new` is still failing-prone.
struct Partial {
    instance: Option<ash::Instance>,
    debug: Option<Messenger>,
    surface: Option<Surface>,
}

impl Partial {
    fn release(&mut self) -> (ash::Instance, Option<Messenger>, Option<Surface>) {
        (self.instance.take().expect("instance present"), self.debug.take(), self.surface.take())
    }
}

impl Drop for Partial {
    fn drop(&mut self) {
        unsafe {
            if let Some(s) = self.surface.take() {
                s.loader.destroy_surface(s.handle, None);
            }
            if let Some((loader, m)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(m, None);
            }
            if let Some(i) = self.instance.take() {
                i.destroy_instance(None);
            }
        }
    }
}

impl Drop for Context {
    fn drop(&mut self) {
        unsafe {
            // A context that never used its queue has nothing to wait for (and RADV's null
            // devices, which only compile, crash in the wait: docs/real-gpus.md).
            if *self.queue_used.get_mut() {
                let _ = self.device.device_wait_idle();
            }
            for f in self.abandoned.get_mut().unwrap_or_else(|e| e.into_inner()).drain(..) {
                self.device.destroy_fence(f, None);
            }
            let lost = self.lost.get_mut().unwrap_or_else(|e| e.into_inner()).is_some();
            if !lost && !self.pipelines.get_mut().unwrap_or_else(|e| e.into_inner()).is_empty() {
                self.pipeline_cache.save(&self.device);
            }
            self.pipeline_cache.destroy(&self.device);
            for p in self.pipelines.get_mut().unwrap_or_else(|e| e.into_inner()).values() {
                p.destroy(&self.device);
            }
            self.device.destroy_command_pool(self.command_pool, None);
            self.device.destroy_device(None);
            if let Some(s) = self.surface.take() {
                s.loader.destroy_surface(s.handle, None);
            }
            if let Some((loader, m)) = self.debug.take() {
                loader.destroy_debug_utils_messenger(m, None);
            }
            self.instance.destroy_instance(None);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn protected_and_device_coherent_types_are_never_picked() {
        let t = |f: vk::MemoryPropertyFlags| vk::MemoryType { property_flags: f, heap_index: 0 };
        let local = vk::MemoryPropertyFlags::DEVICE_LOCAL;
        let types = [
            t(local | vk::MemoryPropertyFlags::PROTECTED),
            t(local | vk::MemoryPropertyFlags::DEVICE_COHERENT_AMD),
            t(vk::MemoryPropertyFlags::HOST_VISIBLE),
            t(local),
        ];
        let none = vk::MemoryPropertyFlags::empty();
        assert_eq!(pick_memory_type(&types, 0b1111, none, local), Some(3));
        assert_eq!(pick_memory_type(&types, 0b0111, none, local), Some(2), "the plain host type, not a shunned one");
        assert_eq!(pick_memory_type(&types, 0b0011, none, local), None);
    }
}
