//! `vkray render`: one frame to a PNG (and AOVs beside it).

use super::render_flags::RenderFlags;
use crate::backend::{self, RenderOptions};
use crate::scene::load_scene_warning;
use anyhow::{Context as _, Result};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (COS 426 JSON).
    scene: PathBuf,
    /// Output PNG (written atomically).
    #[arg(short, long)]
    output: PathBuf,
    /// Animation frame number.
    #[arg(long, default_value_t = 0)]
    frame: u32,
    /// Per-pixel debug outputs written beside the image as OpenEXR (OUTPUT.object.exr,
    /// .depth.exr, .normal.exr): what the primary ray met, the same on both backends.
    #[arg(long, value_enum, value_delimiter = ',', value_name = "object,depth,normal")]
    aov: Vec<crate::aov::Aov>,
    #[command(flatten)]
    flags: RenderFlags,
}

pub fn run(a: RenderArgs) -> Result<()> {
    let RenderArgs { scene, output, frame, aov, flags } = a;
    let load = Instant::now();
    let mut s = load_scene_warning(&scene)?;
    let load = load.elapsed();
    flags.apply(&mut s)?;
    let opts = RenderOptions { outputs: crate::aov::outputs(&aov), ..flags.options(frame) };
    let start = Instant::now();
    let spinner = crate::progress::spinner(flags.quiet);
    spinner.set_message(format!("rendering {} at {}x{}", scene.display(), s.settings.width, s.settings.height));
    let rendered = backend::render(&s, &opts);
    spinner.finish_and_clear();
    let rendered = rendered?;
    let elapsed = start.elapsed();
    if let Some(why) = &rendered.fallback {
        eprintln!("vkray: {why}");
        eprintln!("vkray: falling back to the CPU backend");
    }
    if let (Some(why), false) = (&rendered.chosen, flags.quiet) {
        eprintln!("vkray: {why}");
    }
    if rendered.finished_on_cpu > 0 {
        eprintln!(
            "vkray: {} pixels passed this driver's loop limit (lavapipe before Mesa 25) and were finished on the CPU",
            rendered.finished_on_cpu
        );
    }
    let write = Instant::now();
    write_outputs(rendered.frame, &aov, &output)?;
    if flags.timings {
        let bvh = match rendered.bvh {
            Some(b) => {
                format!("; BVH {} nodes, {:.1} MiB, depth {}", b.nodes, b.bytes as f64 / (1 << 20) as f64, b.depth)
            }
            None => "; no BVH".into(),
        };
        eprintln!(
            "vkray: timings: load {:.3} s, {}, write {:.3} s{bvh}",
            load.as_secs_f64(),
            rendered.phases,
            write.elapsed().as_secs_f64()
        );
    }
    println!(
        "{}: {}x{} on {} in {:.3} s -> {}",
        scene.display(),
        s.settings.width,
        s.settings.height,
        rendered.device,
        elapsed.as_secs_f64(),
        output.display()
    );
    Ok(())
}

/// The image and its AOVs, each encoded on a thread of its own, then all committed (or none).
fn write_outputs(frame: crate::frame::Frame, aovs: &[crate::aov::Aov], output: &std::path::Path) -> Result<()> {
    let files = std::thread::scope(|scope| {
        let frame = &frame;
        let aov_jobs: Vec<_> =
            aovs.iter().map(|&a| scope.spawn(move || crate::aov::encode(frame, a, output))).collect();
        let image = crate::image_out::encode_png(&frame.rgba8, frame.width, frame.height, output);
        let mut files = vec![image];
        files.extend(aov_jobs.into_iter().map(|j| j.join().expect("an AOV encoder panicked")));
        files.into_iter().collect::<Result<Vec<_>>>()
    })
    .with_context(|| format!("writing {}", output.display()))?;
    crate::image_out::commit_all(files)
}
