//! The Vulkan backend: a small device context, buffers, compute pipelines and jobs, the render
//! kernel and the texture probe.

pub mod buffer;
pub mod context;
pub mod job;
pub mod pipeline;
pub mod probe;
pub mod render;
pub mod upload;

pub use context::{list_devices, Context, ContextOptions, DeviceInfo, NoDevice};
pub use render::render_gpu;
