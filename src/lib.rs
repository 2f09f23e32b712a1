//! vkray: a Whitted-style ray tracer for COS 426 scenes. The renderer is a Vulkan compute kernel
//! (glsl/, driven through `ash` in `gpu`); `reference` is a scalar Rust twin used to check it. Both
//! render the flattened scene of `flat` into a `frame::Frame`.

// First, so that every module below sees the table of material parameters.
#[macro_use]
mod material_params;
#[macro_use]
mod shape_table;

pub mod animate;
pub mod aov;
pub mod auto_backend;
pub mod backend;
pub mod bench;
pub mod bvh;
pub mod choices;
pub mod cli;
pub mod compare;
pub mod cpu_renderer;
pub mod flat;
pub mod frame;
pub mod frame_renderer;
pub mod fuzzing;
pub mod gpu;
pub mod hardcases;
pub mod host_memory;
pub mod image_format;
pub mod image_out;
pub mod invariants;
pub mod layout;
pub mod probe;
pub mod progress;
pub mod real;
pub mod reference;
pub mod scene;
pub mod scene_data;
pub mod settings;
pub mod shape_kind;
pub mod shapes;
pub mod test_hooks;
pub mod view;
