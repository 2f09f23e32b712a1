//! A pixel's samples made the frame's pixel, as glsl/render.comp's store_pixel makes it: shared
//! by render_pixel and the packets (src/reference/packet.rs).

use super::output;
use super::trace::Primary;
use crate::frame::Pixel;
use crate::real::{Real, Vector};

/// The pixel of `spp` samples whose colours sum to `color`, sample 0's primary ray having met
/// `first`.
pub fn finish_pixel<R: Real>(color: R::V, spp: u32, first: &Primary<R>) -> Pixel {
    // x / 1 is x to the bit (IEEE division is exact there), so one sample a pixel skips the
    // division that glsl/render.comp's store_pixel makes.
    let c = (if spp == 1 { color } else { color / R::from_u32(spp) }).to_dvec3();
    let n = first.normal.to_dvec3();
    let color = [c.x as f32, c.y as f32, c.z as f32];
    Pixel {
        color,
        rgba8: output::pack_rgba8(color, false),
        object: first.object,
        depth: first.t.to_f64() as f32,
        normal: [n.x as f32, n.y as f32, n.z as f32],
    }
}
