//! The renderer a command gets: the backend chosen once (`backend::Source`: the GPU kernel or
//! the CPU reference, `auto_backend`'s rule, the host-memory check), the one interface of a
//! renderer that lives across frames (`frame_renderer`) and the CPU one (`cpu_renderer`).

pub mod auto_backend;
pub mod backend;
pub mod cpu_renderer;
pub mod frame_renderer;
pub mod host_memory;
