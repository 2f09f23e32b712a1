//! Issue 22: the acceleration structures' build time and size on the device against vkray's own
//! BVH build (obvhs + collapse), for one scene: medians of 3 after a warm-up, both triangle modes.
//!
//!     cargo run --release --example accel_build -- SCENE.json

use anyhow::{Context as _, Result};
use std::time::Instant;
use vkray::flat::SceneData;
use vkray::gpu::accel::{build, TriangleMode};
use vkray::gpu::{Context, ContextOptions};

fn median(mut f: impl FnMut() -> Result<()>) -> Result<f64> {
    f()?;
    let mut t = vec![];
    for _ in 0..3 {
        let start = Instant::now();
        f()?;
        t.push(start.elapsed().as_secs_f64());
    }
    t.sort_by(f64::total_cmp);
    Ok(t[1])
}

fn main() -> Result<()> {
    let path = std::env::args().nth(1).context("usage: accel_build SCENE.json")?;
    let scene = vkray::scene::load_scene(std::path::Path::new(&path))?;
    let data = SceneData::<f32>::new(&scene, 64, 64);
    let bvh_time = median(|| {
        vkray::flat::bvh::build(&data);
        Ok(())
    })?;
    let ctx = Context::new(&ContextOptions { ray_query: true, ..Default::default() })?;
    print!(
        "{path}: {} triangles; BVH build {bvh_time:.3} s, {:.1} MiB",
        data.prims.triangles.len(),
        data.bvh.bytes() as f64 / (1 << 20) as f64
    );
    for mode in [TriangleMode::Hardware, TriangleMode::Exact] {
        let time = median(|| build(&ctx, &data, mode).map(drop))?;
        let s = build(&ctx, &data, mode)?.stats;
        print!(
            "; {mode:?} structures {time:.3} s, {:.1} MiB built, {:.1} MiB compacted",
            s.built_bytes as f64 / (1 << 20) as f64,
            s.bytes as f64 / (1 << 20) as f64
        );
    }
    println!();
    Ok(())
}
