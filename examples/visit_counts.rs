//! `cargo run --release --features lab --example visit_counts -- [--size WxH] SCENE...`: per camera
//! ray and per hard shadow ray of a frame, the CPU backend's wide-tree nodes tested, leaves opened
//! and primitives tested (docs/cpu-speed.md), as a Markdown table.

use std::path::Path;
use vkray::lab::visit_counts::visit_counts;

fn main() -> anyhow::Result<()> {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let (mut w, mut h) = (1280, 720);
    if let Some(i) = args.iter().position(|a| a == "--size") {
        let size = args.get(i + 1).ok_or_else(|| anyhow::anyhow!("--size wants WxH"))?.clone();
        let (a, b) = size.split_once('x').ok_or_else(|| anyhow::anyhow!("--size wants WxH, not {size}"))?;
        (w, h) = (a.parse()?, b.parse()?);
        args.drain(i..i + 2);
    }
    println!("| scene | primitives | wide nodes | camera ray: nodes, leaves, primitives | shadow ray: nodes, leaves, primitives |");
    println!("| --- | ---: | ---: | --- | --- |");
    for path in args {
        let mut scene = vkray::scene::load_scene(Path::new(&path))?;
        (scene.settings.width, scene.settings.height) = (w, h);
        let data = vkray::render::backend::scene_data::<f32>(&scene, 0).with_wide_tree();
        let nodes = data.wide.as_ref().map_or(0, |t| t.nodes.len());
        let (camera, shadow) = visit_counts(&data);
        let (c, s) = (camera.per_ray(), shadow.per_ray());
        println!(
            "| `{path}` | {} | {nodes} | {:.1}, {:.1}, {:.1} | {:.1}, {:.1}, {:.1} |",
            data.bvh.refs.len(),
            c.0,
            c.1,
            c.2,
            s.0,
            s.1,
            s.2
        );
    }
    Ok(())
}
