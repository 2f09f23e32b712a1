//! The Vulkan backend: a small device context (with its pipeline cache and submission lock),
//! buffers, descriptor sets, submissions, the renderer and the probe kernels.

pub mod accel;
pub mod band;
pub mod buffer;
pub mod context;
pub mod context_options;
pub mod descriptor;
pub mod device_choice;
pub mod device_info;
pub mod device_scene;
pub mod error;
pub mod executable_properties;
pub mod float_controls;
pub mod instance;
pub mod kernel_stats;
pub mod lane_work;
pub mod logical_device;
pub mod loop_budget;
pub mod memory;
pub mod messenger;
pub mod open;
pub mod pack;
pub mod pipeline;
pub mod pipeline_cache;
pub mod portability;
pub mod presenter;
pub mod probe;
pub mod ray_query;
pub mod renderer;
pub mod shader_cores;
pub mod submit;
pub mod transfer;
pub mod traversal;

pub use context::{list_devices, preferred_device, Context, ContextOptions, DeviceInfo, DeviceLost, NoDevice};
pub use device_scene::DeviceScene;
pub use renderer::{render_gpu, RenderKernel, Renderer};
