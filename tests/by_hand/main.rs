//! Rendering semantics against values worked out by hand (issues 25 and 38), not against the
//! kernel's twin: a mistake both twins shared would pass every parity test, and fails here. Each
//! test's comment derives its expected values from ../shared/scene-format.md (§1 "Camera", §2);
//! the scenes are small enough that the geometry is exact. One test binary for all of them (a
//! binary more is a link more in CI):
//!
//! - shading.rs: the light model (Lambert, Phong, BASIC, a blocked light, a mirror, glass);
//! - camera.rs: the fixed camera's M = Rx·Ry·Rz, its 0.8 and pixel centres, the look-at camera;
//! - soft_shadows.rs: visibility fractions, each pattern's sample placement, uniformity;
//! - bounces.rs: reflectivity multiplied along a path, the default maxDepth, reflectivity < EPS;
//! - outputs.rs: the depth, normal and object outputs of the primary hit, through a reflection.
//!
//! Where the kernel can be reached (a frame; the camera's, the shadows', the bounces' and the
//! outputs' values show in a 1×1 or 4×2 frame), the f32 kernel is held to the same hand values as
//! the reference.

#[path = "../common/mod.rs"]
mod common;

mod bounces;
mod camera;
mod outputs;
mod shading;
mod soft_shadows;

use std::path::Path;
use std::sync::{Arc, OnceLock};
use vkray::frame::Frame;
use vkray::gpu::Context;
use vkray::render::backend::scene_data;
use vkray::scene::Scene;

/// The scene `text` (a whole scene file's JSON).
pub fn scene(text: &str) -> Scene {
    vkray::scene::parse_scene(text, Path::new("by-hand.json")).unwrap_or_else(|e| panic!("{e}\n{text}"))
}

/// One backend's frame, and whether it computed in f32 (else f64).
pub struct Rendered {
    pub backend: &'static str,
    pub frame: Frame,
    pub f32: bool,
}

/// A frame's outputs are f32 whatever the working precision, so an f64 render of a value is that
/// value rounded to f32: within 2⁻²⁴ = 5.96e-8 of it, relative, to which 6e-8 adds room for the
/// f64 arithmetic's own error (about 1e-15).
pub const OUTPUT_ROUNDING: f64 = 6e-8;

/// The validated GPU context, made once for the binary (None, a skip, where there is none
/// outside CI; under CI a missing device fails).
fn gpu() -> Option<&'static Arc<Context>> {
    static GPU: OnceLock<Option<Arc<Context>>> = OnceLock::new();
    GPU.get_or_init(common::gpu).as_ref()
}

/// `scene`'s frame 0 on the CPU reference in f64 and f32, and on the f32 kernel where a device
/// is at hand; every output.
pub fn every_backend(scene: &Scene) -> Vec<Rendered> {
    let mut out = vec![
        Rendered { backend: "cpu f64", frame: vkray::reference::render(&scene_data::<f64>(scene, 0)), f32: false },
        Rendered { backend: "cpu f32", frame: vkray::reference::render(&scene_data::<f32>(scene, 0)), f32: true },
    ];
    if let Some(ctx) = gpu() {
        let before = ctx.validation_errors();
        let frame = common::render_with_context(ctx, scene, 0).expect("the kernel renders");
        assert_eq!(ctx.validation_errors(), before, "validation errors in the kernel's render");
        out.push(Rendered { backend: "gpu f32", frame, f32: true });
    }
    out
}
