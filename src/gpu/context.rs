//! The Vulkan device context: the instance (gpu/instance.rs) with its optional validation
//! messenger, the device chosen among their descriptions (gpu/device_info.rs), one compute queue
//! with its command pool and submission lock, the pipelines and their cache, the lost-device
//! state and, for `vkray view`, the window's surface (its queue can also present to it). It owns
//! its handles and destroys them in `Drop`; buffers, pipelines and swapchains hold an `Arc` to it
//! so they are always released first.
//!
//! A device that hung or was lost is abandoned (`mark_lost`): work it was given may still be
//! running and may run forever (a GPU without a watchdog), so from then on nothing waits for it
//! and nothing made on it is destroyed (destroying what pending work uses is undefined
//! behaviour): every handle is leaked, said once on stderr (`may_destroy`), and the caller goes
//! on without the device.

pub use super::error::{DeviceLost, NoDevice};
use anyhow::{bail, Context as _, Result};
use ash::vk;
use std::sync::atomic::{AtomicBool, AtomicU32, Ordering};
use std::sync::Arc;

use super::device_info::describe;
pub use super::device_info::{device_matches, preferred_device, DeviceInfo, MIN_API, TARGET_CEILING};
pub use super::instance::list_devices;
use super::instance::{create_instance, load_entry};
use super::pipeline::{Pipeline, PipelineDesc, PipelineKey};
use super::pipeline_cache::PipelineCache;

/// How long one submission may run before the device counts as hung (VKRAY_GPU_TIMEOUT_MS
/// overrides). A band of 2²⁰ camera samples takes milliseconds on a GPU and a fraction of a
/// second on lavapipe, but a band is at least one workgroup row (8 rows), which at 16384 pixels wide with
/// --spp 4096 and soft shadows can run for many minutes on a CPU driver: there the bound is an hour.
const DEFAULT_TIMEOUT: std::time::Duration = std::time::Duration::from_secs(300);
const DEFAULT_TIMEOUT_CPU: std::time::Duration = std::time::Duration::from_secs(3600);

pub use super::context_options::{ContextOptions, PresentTarget};

/// The window's surface, owned by the context (destroyed after the device, before the instance).
pub struct Surface {
    pub loader: ash::khr::surface::Instance,
    pub handle: vk::SurfaceKHR,
}

pub struct Context {
    /// The loader, unloaded last, and never under an abandoned device's threads.
    entry: std::mem::ManuallyDrop<ash::Entry>,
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
    /// Set with `lost`: the device is abandoned, its handles leaked (the module's notes).
    abandoned: AtomicBool,
    /// Whether the leak has been said on stderr.
    leak_said: AtomicBool,
    /// The longest a submission may take.
    pub timeout: std::time::Duration,
    pub force_staging: bool,
    /// What a submission aims at, where the environment says (else band::target).
    pub submission_target: Option<std::time::Duration>,
    /// The environment's pixels a lane, as given (gpu/lane_work.rs checks it).
    pub pixels_per_lane: Option<String>,
    /// VKRAY_TEST_SIMULATE_HANG=1: a timeline semaphore nothing signals, which every submission
    /// waits on before it starts, so it stays pending for good, as on a hung device without a
    /// watchdog: its fence wait times out for real and so would any unbounded wait after it
    /// (tests of the timeout's handling that no device can pass by finishing in time).
    pub(crate) simulated_hang: Option<vk::Semaphore>,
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
    queue_used: AtomicBool,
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
            partial.debug = Some(super::messenger::create(&entry, &instance, &errors)?);
        }
        if let Some(t) = &options.present {
            // SAFETY: the viewer's window outlives the context (PresentTarget).
            let handle = unsafe { ash_window::create_surface(&entry, &instance, t.display, t.window, None) }
                .context("cannot create a Vulkan surface for the window")?;
            partial.surface = Some(Surface { loader: ash::khr::surface::Instance::new(&entry, &instance), handle });
        }
        let pds = unsafe { instance.enumerate_physical_devices() }.context("vkEnumeratePhysicalDevices")?;
        let surface = partial.surface.as_ref();
        let candidates: Vec<(DeviceInfo, vk::PhysicalDevice, u32)> = pds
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
        let (info, physical, queue_family) = super::device_choice::choose(candidates, options)?;

        let statistics = options.kernel_statistics && info.kernel_statistics;
        let hang = crate::test_hooks::flag("VKRAY_TEST_SIMULATE_HANG");
        let (device, queue, command_pool) =
            super::logical_device::create(&instance, physical, &info, queue_family, options, statistics, hang)?;
        let simulated_hang = hang.then(|| {
            let mut timeline =
                vk::SemaphoreTypeCreateInfo::default().semaphore_type(vk::SemaphoreType::TIMELINE).initial_value(0);
            let info = vk::SemaphoreCreateInfo::default().push_next(&mut timeline);
            unsafe { device.create_semaphore(&info, None) }.expect("a timeline semaphore for the simulated hang")
        });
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
            entry: std::mem::ManuallyDrop::new(entry),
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
            leak_said: Default::default(),
            timeout: options.env.gpu_timeout.unwrap_or(if cpu_driver { DEFAULT_TIMEOUT_CPU } else { DEFAULT_TIMEOUT }),
            force_staging: options.force_staging || options.env.force_staging,
            submission_target: options.env.submission_target,
            pixels_per_lane: options.env.pixels_per_lane.clone(),
            max_target_bytes: options.max_target_bytes,
            simulated_hang,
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

    /// Records that the device can no longer be used (the first reason stays) and returns it;
    /// the device is abandoned from here on (the module's notes).
    pub(crate) fn mark_lost(&self, why: String) -> DeviceLost {
        let mut lost = self.lost.lock().unwrap_or_else(|e| e.into_inner());
        self.abandoned.store(true, Ordering::SeqCst);
        lost.get_or_insert(DeviceLost { device: self.info.name.clone(), why }).clone()
    }

    /// Whether the device is abandoned: nothing may wait for it any more.
    pub(crate) fn abandoned(&self) -> bool {
        self.abandoned.load(Ordering::SeqCst)
    }

    /// Whether a handle made on this device may be destroyed now: not once the device is
    /// abandoned, where pending work may still use it and waiting for that work could last
    /// forever; the handle is then leaked, and the first leak says so on stderr.
    pub(crate) fn may_destroy(&self) -> bool {
        if !self.abandoned() {
            return true;
        }
        if !self.leak_said.swap(true, Ordering::SeqCst) {
            let why = self.lost().map_or_else(|| "was abandoned".into(), |l| l.why);
            eprintln!(
                "vkray: {} {why}: its work may still be running, so its Vulkan objects are leaked, not destroyed, and nothing more waits for it or runs on it",
                self.info.name
            );
        }
        false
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
        super::memory::pick_memory_type(
            &self.memory.memory_types[..self.memory.memory_type_count as usize],
            bits,
            required,
            preferred,
        )
    }
}

use super::messenger::Messenger;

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
        if !self.may_destroy() {
            // The messenger's callback may still be called with the error counter's address.
            Box::leak(std::mem::replace(&mut self.errors, Box::new(AtomicU32::new(0))));
            return;
        }
        unsafe {
            // A context that never used its queue has nothing to wait for (and RADV's null
            // devices, which only compile, crash in the wait: docs/real-gpus.md).
            if *self.queue_used.get_mut() {
                let _ = self.device.device_wait_idle();
            }
            if !self.pipelines.get_mut().unwrap_or_else(|e| e.into_inner()).is_empty() {
                self.pipeline_cache.save(&self.device);
            }
            self.pipeline_cache.destroy(&self.device);
            for p in self.pipelines.get_mut().unwrap_or_else(|e| e.into_inner()).values() {
                p.destroy(&self.device);
            }
            if let Some(s) = self.simulated_hang {
                self.device.destroy_semaphore(s, None);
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
            std::mem::ManuallyDrop::drop(&mut self.entry);
        }
    }
}
