//! The scalar reference renderer: plain Rust, generic over f32 and f64, mirroring the GLSL kernel
//! function for function (same names, same order of operations) so a difference between the two
//! can be traced to one function.

pub mod animation;
pub mod optics;
pub mod random;
pub mod scene_hit;
pub mod shading;
pub mod shadows;
pub mod shapes;
pub mod spawn;
pub mod textures;
pub mod trace;

use crate::flat::SceneData;
use crate::frame::Frame;
use crate::real::{Real, Vector};
use rayon::prelude::*;

/// One pixel as the kernel's main does it: its colour (linear RGBA) and primary object.
pub fn render_pixel<R: Real>(scene: &SceneData<R>, x: u32, y: u32) -> ([f32; 4], u32) {
    let (w, h) = (scene.width, scene.height);
    let index = y * w + x;
    let spp = scene.spp.max(1);
    let mut color = R::V::splat(R::ZERO);
    let mut primary = crate::layout::NO_OBJECT;
    for s in 0..spp {
        let (ox, oy) = trace::pixel_sample::<R>(index, scene.frame, s, spp, scene.spp_columns);
        let ray = trace::camera_ray(scene.eye, scene.forward, scene.right, scene.up, x, y, w, h, ox, oy);
        let (c, object) = trace::trace_ray(scene, ray, index.wrapping_add(s.wrapping_mul(w.wrapping_mul(h))));
        color += c;
        if s == 0 {
            primary = object;
        }
    }
    let c = (color / R::from_u32(spp)).to_dvec3();
    ([c.x as f32, c.y as f32, c.z as f32, 1.0], primary)
}

/// Renders every pixel (rows in parallel on the current rayon pool).
pub fn render<R: Real>(scene: &SceneData<R>) -> Frame {
    let (w, h) = (scene.width, scene.height);
    let rows: Vec<(Vec<[f32; 4]>, Vec<u32>)> = (0..h)
        .into_par_iter()
        .map(|y| {
            let mut colors = Vec::with_capacity(w as usize);
            let mut objects = Vec::with_capacity(w as usize);
            for x in 0..w {
                let (c, obj) = render_pixel(scene, x, y);
                colors.push(c);
                objects.push(obj);
            }
            (colors, objects)
        })
        .collect();
    let mut frame = Frame { width: w, height: h, color: Vec::new(), object: Vec::new() };
    for (c, o) in rows {
        frame.color.extend(c);
        frame.object.extend(o);
    }
    frame
}
