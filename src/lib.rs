//! vkray: a Whitted-style ray tracer for COS 426 scenes. The renderer is a Vulkan compute kernel
//! (glsl/, driven through `ash` in `gpu`); `reference` is a scalar Rust twin used to check it. Both
//! render the flattened scene of `flat` into a `frame::Frame`.

// First, so that every module below sees the table of material parameters.
#[macro_use]
mod material_params;
#[macro_use]
mod shape_table;

// The ground floor: plain kinds, records, tables and settings every layer names.
pub mod choices;
pub mod frame;
pub mod huge_pages;
pub mod layout;
pub mod progress;
pub mod real;
pub mod settings;
pub mod shape_kind;
pub mod test_hooks;

// The scene: its model and loader, each kind's host code, the flattened scene and its BVH.
pub mod flat;
pub mod scene;
pub mod shapes;

// Rendering: the scalar reference, the GPU backend, and the renderer a command gets.
pub mod gpu;
pub mod probe;
pub mod reference;
pub mod render;

// Outputs, and the commands.
pub mod animate;
pub mod bench;
pub mod cli;
pub mod output;
pub mod view;

/// Lab code (the numerical hard cases, the fuzz targets' helpers): for the tests, examples and
/// fuzz targets only (the `lab` feature), never in a user's build.
#[cfg(feature = "lab")]
pub mod lab;
