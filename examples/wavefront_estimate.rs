//! What a wavefront split (issue 19, item 3: camera rays, then shadow rays from a queue, in
//! separate dispatches) could gain on this device, before building one: the megakernel's steady
//! frame against two waves of the very queries it makes, each one dispatch of the ray-probe
//! kernel (the renderer's own intersect_scene), in one process and warm. The probe answers
//! closest hits, so its shadow wave bounds an any-hit wave from above; shading and the queues'
//! own traffic are not in the waves, so their sum is what a wavefront would have to beat the
//! megakernel by. Hard shadows, one camera sample (what the scene asks for otherwise is ignored).
//!
//!     cargo run --release --example wavefront_estimate -- scenes/bunny.json 1280 720

use anyhow::{Context as _, Result};
use std::path::Path;
use std::time::Instant;
use vkray::flat::SceneData;
use vkray::gpu::probe::probe_rays;
use vkray::gpu::renderer::Renderer;
use vkray::gpu::{Context, ContextOptions};
use vkray::layout::{GpuProbeRay, NO_OBJECT};
use vkray::reference::scene_hit::intersect_scene;
use vkray::reference::shadows::{shadow_origin, shadow_query};
use vkray::reference::spawn::spawn_t_min;
use vkray::reference::trace::{camera_ray, surface_facing, Camera};

fn ray(origin: glam::Vec3A, dir: glam::Vec3A) -> GpuProbeRay {
    GpuProbeRay { origin: origin.to_array(), _pad0: 0, dir: dir.to_array(), _pad1: 0 }
}

/// Median wall time of `f` over `n` runs after one warm-up.
fn median(n: usize, mut f: impl FnMut() -> Result<()>) -> Result<f64> {
    f()?;
    let mut t = vec![];
    for _ in 0..n {
        let start = Instant::now();
        f()?;
        t.push(start.elapsed().as_secs_f64());
    }
    t.sort_by(f64::total_cmp);
    Ok(t[n / 2])
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = args.first().context("usage: wavefront_estimate SCENE.json [WIDTH HEIGHT]")?;
    let w: u32 = args.get(1).map_or(Ok(1280), |a| a.parse())?;
    let h: u32 = args.get(2).map_or(Ok(720), |a| a.parse())?;
    let mut scene = vkray::scene::load_scene(Path::new(path))?;
    scene.settings.soft_shadows = None;
    scene.settings.spp = 1;
    let data = SceneData::<f32>::new(&scene, w, h);
    let ctx = Context::new(&ContextOptions::default())?;

    // The queries the megakernel makes for each pixel's first segment, from the twin.
    let cam = Camera { eye: data.eye, forward: data.forward, right: data.right, up: data.up };
    let t_min = spawn_t_min(data.eps, data.numerics.spawn_offset);
    let mut camera_rays = vec![];
    let mut shadow_rays = vec![];
    for y in 0..h {
        for x in 0..w {
            let r = camera_ray(&cam, [x, y], [w, h], 0.5, 0.5);
            camera_rays.push(ray(r.origin, r.dir));
            let hit = intersect_scene(&data, &r, data.eps, f32::INFINITY);
            if hit.object == NO_OBJECT {
                continue;
            }
            let s = surface_facing(&data, &r, &hit);
            for light in &data.lights {
                if (light.pos - s.point).length() == 0.0 {
                    continue;
                }
                if let Some(q) = shadow_query(shadow_origin(&data, &s, light.pos), light.pos, t_min) {
                    shadow_rays.push(ray(q.ray.origin, q.ray.dir));
                }
            }
        }
    }

    let renderer = Renderer::new(&ctx, &data)?;
    let frame = median(5, || renderer.render(0).map(drop))?;
    // A wave in dispatches of at most 2^20 rays (the probe's hit buffer stays under lavapipe's
    // 128 MiB storage-buffer range); what the probe spends besides intersecting (uploading rays,
    // reading hits back) is the same waves against a scene with nothing in it.
    let wave = |data: &SceneData<f32>, rays: &[GpuProbeRay]| {
        median(5, || rays.chunks(1 << 20).try_for_each(|c| probe_rays(&ctx, data, c).map(drop)))
    };
    let mut nothing = scene.clone();
    nothing.objects.clear();
    let empty = SceneData::<f32>::new(&nothing, w, h);
    let (camera_wave, shadow_wave) = (wave(&data, &camera_rays)?, wave(&data, &shadow_rays)?);
    let overhead = wave(&empty, &camera_rays)? + wave(&empty, &shadow_rays)?;
    let intersecting = camera_wave + shadow_wave - overhead;
    println!(
        "{path} {w}x{h} on {} ({}): megakernel frame {:.1} ms; waves through the probe kernel: {} camera rays {:.1} ms + {} shadow rays {:.1} ms, of which {:.1} ms upload and readback (the same rays, empty scene): {:.1} ms intersecting, {:.2}x the frame",
        ctx.info.name,
        ctx.info.driver,
        frame * 1e3,
        camera_rays.len(),
        camera_wave * 1e3,
        shadow_rays.len(),
        shadow_wave * 1e3,
        overhead * 1e3,
        intersecting * 1e3,
        intersecting / frame
    );
    Ok(())
}
