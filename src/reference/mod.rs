//! The scalar reference renderer: plain Rust, generic over f32 and f64, mirroring the GLSL kernel
//! function for function (same names, same order of operations) so a difference between the two
//! can be traced to one function.

pub mod animation;
pub mod optics;
pub mod output;
pub mod packet;
pub mod packet_planes;
pub mod pixel;
pub mod random;
pub mod scene_hit;
pub mod shading;
pub mod shadows;
pub mod shape_hit;
pub mod shapes;
pub mod spawn;
pub mod textures;
pub mod trace;
pub mod types;

use crate::flat::SceneData;
pub use crate::frame::Pixel;
use crate::frame::{Frame, Outputs};
use crate::real::{Real, Vector};
use rayon::prelude::*;

/// One pixel as the kernel's main does it: its colour (linear, as the kernel stores it) and what
/// sample 0's primary ray met.
pub fn render_pixel<R: Real>(scene: &SceneData<R>, x: u32, y: u32) -> Pixel {
    let (w, h) = (scene.width, scene.height);
    let index = y * w + x;
    let spp = scene.spp.max(1);
    let mut color = R::V::splat(R::ZERO);
    let mut first = trace::Primary::<R>::none();
    let cam = trace::Camera { eye: scene.eye, forward: scene.forward, right: scene.right, up: scene.up };
    for s in 0..spp {
        let (ox, oy) = trace::pixel_sample::<R>(index, scene.frame, s, spp, scene.spp_columns);
        let ray = trace::camera_ray(&cam, [x, y], [w, h], ox, oy);
        let (c, primary) = trace::trace_ray(scene, ray, index.wrapping_add(s.wrapping_mul(w.wrapping_mul(h))));
        color += c;
        if s == 0 {
            first = primary;
        }
    }
    pixel::finish_pixel(color, spp, &first)
}

/// Renders every pixel with every output (rows in parallel on the current rayon pool).
pub fn render<R: Real>(scene: &SceneData<R>) -> Frame {
    render_outputs(scene, Outputs::ALL)
}

/// Renders every pixel (rows in parallel on the current rayon pool), keeping the outputs asked for.
pub fn render_outputs<R: Real>(scene: &SceneData<R>, outputs: Outputs) -> Frame {
    let mut frame = Frame::with_room(scene.width, scene.height, outputs);
    render_rows(scene, outputs, &mut frame, scene.height);
    frame
}

/// The next `rows` rows (at most the rest) of `frame`, a frame of the scene's size and `outputs`
/// being built top to bottom. Rows go into the frame in bands, each cut into strips of TILE rows
/// rendered in parallel straight into the frame, each tile by tile (TILE x TILE pixels), so that
/// neighbouring rays, which meet the same nodes and primitives, run one after another, or with
/// `CpuPath::Packet` eight at a time (src/reference/packet.rs).
pub fn render_rows<R: Real>(scene: &SceneData<R>, outputs: Outputs, frame: &mut Frame, rows: u32) {
    const TILE: u32 = 8;
    let (w, h) = (scene.width, scene.height);
    let end = (frame.height + rows).min(h);
    let packets = packet::uses_packets(scene);
    // Enough strips a band to keep every thread busy, and bands of at least 2^21 pixels: each
    // band waits for its slowest strip.
    let busy = TILE * (4 * rayon::current_num_threads() as u32).max(8);
    let band_rows = busy.max(((1u32 << 21) / w.max(1)).next_multiple_of(TILE));
    for band in (frame.height..end).step_by(band_rows as usize) {
        let band_end = (band + band_rows).min(end);
        // Strips render straight into the frame's new rows: no strip is allocated or copied.
        let strips = frame.grow_strips(band_end - band, TILE, outputs);
        strips.into_par_iter().enumerate().for_each(|(i, mut strip)| {
            let y0 = band + i as u32 * TILE;
            let y1 = (y0 + TILE).min(band_end);
            for x0 in (0..w).step_by(TILE as usize) {
                let x1 = (x0 + TILE).min(w);
                if packets {
                    let tile = (y0..y1).flat_map(|y| (x0..x1).map(move |x| (x, y)));
                    packet::render_tile(scene, tile, |x, y, p| strip.set(((y - y0) * w + x) as usize, p));
                    continue;
                }
                for y in y0..y1 {
                    for x in x0..x1 {
                        strip.set(((y - y0) * w + x) as usize, &render_pixel(scene, x, y));
                    }
                }
            }
        });
    }
}
