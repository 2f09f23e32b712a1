//! The Vulkan backend: a small device context, buffers, a compute pipeline and the render pass.

pub mod buffer;
pub mod context;
pub mod pipeline;
pub mod render;
pub mod upload;

pub use context::{list_devices, Context, ContextOptions, DeviceInfo, NoDevice};
pub use render::render_gpu;
