//! `vkray render`: one frame to an image named by its extension (src/output/image_format.rs), and AOVs
//! beside it.

use super::render_flags::RenderFlags;
use crate::output::image_format::{ImageFormat, ImageTarget};
use crate::render::backend::{self, RenderOptions};
use crate::scene::load_scene_warning;
use anyhow::{bail, Context as _, Result};
use clap::Args;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Args)]
pub struct RenderArgs {
    /// Scene file (COS 426 JSON).
    scene: PathBuf,
    /// Output image, its kind from its extension: .png, .jpg/.jpeg (8-bit), .exr (linear colour,
    /// f32), or - for a PNG on standard output. Written atomically.
    #[arg(short, long)]
    output: PathBuf,
    /// JPEG quality, 1-100 (default 90); .jpg/.jpeg outputs only.
    #[arg(long, value_parser = clap::value_parser!(u8).range(1..=100))]
    quality: Option<u8>,
    /// Animation frame number.
    #[arg(long, default_value_t = 0)]
    frame: u32,
    /// Per-pixel debug outputs written beside the image as OpenEXR (OUTPUT.object.exr,
    /// .depth.exr, .normal.exr): what the primary ray met, the same on both backends.
    #[arg(long, value_enum, value_delimiter = ',', value_name = "object,depth,normal")]
    aov: Vec<crate::output::aov::Aov>,
    #[command(flatten)]
    flags: RenderFlags,
}

pub fn run(a: RenderArgs, env: &crate::settings::EnvSettings) -> Result<()> {
    let RenderArgs { scene, output, quality, frame, aov, flags } = a;
    // Refused before the scene is read or anything renders.
    let target = ImageTarget::from_path(&output, quality)?;
    if target == ImageTarget::Stdout && !aov.is_empty() {
        bail!("--aov writes files beside the image (OUTPUT.depth.exr, …), so it needs -o FILE, not -o -");
    }
    let load = Instant::now();
    let mut s = load_scene_warning(&scene)?;
    let load = load.elapsed();
    flags.apply(&mut s)?;
    // A frame outside the animation renders (the motion is defined for every frame), said so.
    if !flags.quiet {
        match s.settings.animation {
            Some(an) if an.frames > 0 && frame >= an.frames => eprintln!(
                "vkray: --frame {frame} is past the scene's {} frames (vkray.animation.frames); it renders as the motion goes on",
                an.frames
            ),
            None if frame > 0 && s.camera_motion.is_none() => {
                eprintln!("vkray: --frame {frame}: the scene has no vkray.animation, so every frame is the same")
            }
            _ => {}
        }
    }
    let outputs = crate::output::aov::outputs(&aov).with(target.outputs());
    let opts = RenderOptions { outputs, ..flags.options(frame, env) };
    let start = Instant::now();
    let spinner = crate::progress::spinner(flags.quiet);
    spinner.set_message(format!("rendering {} at {}x{}", scene.display(), s.settings.width, s.settings.height));
    let rendered = backend::render(&s, &opts);
    spinner.finish_and_clear();
    let rendered = rendered?;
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
    match &target {
        ImageTarget::File(path, format) => write_outputs(rendered.frame, *format, &aov, path)?,
        ImageTarget::Stdout => crate::output::image_format::write_stdout_png(&rendered.frame)?,
    }
    // Wall time to the image in place, as docs/usage.md says: writing included.
    let elapsed = start.elapsed();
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
    let summary = format!(
        "{}: {}x{} on {} in {:.3} s -> {}",
        scene.display(),
        s.settings.width,
        s.settings.height,
        rendered.device,
        elapsed.as_secs_f64(),
        target.describe()
    );
    // Standard output holds the image itself under `-o -`.
    match target {
        ImageTarget::Stdout => eprintln!("{summary}"),
        ImageTarget::File(..) => crate::cli::stdout::say(&summary)?,
    }
    Ok(())
}

/// The image and its AOVs, each encoded on a thread of its own, then all committed (or none).
fn write_outputs(
    frame: crate::frame::Frame,
    format: ImageFormat,
    aovs: &[crate::output::aov::Aov],
    output: &std::path::Path,
) -> Result<()> {
    let files = std::thread::scope(|scope| {
        let frame = &frame;
        let aov_jobs: Vec<_> =
            aovs.iter().map(|&a| scope.spawn(move || crate::output::aov::encode(frame, a, output))).collect();
        let image = crate::output::image_format::encode(frame, format, output);
        let mut files = vec![image];
        files.extend(aov_jobs.into_iter().map(|j| j.join().expect("an AOV encoder panicked")));
        files.into_iter().collect::<Result<Vec<_>>>()
    })
    .with_context(|| format!("writing {}", output.display()))?;
    crate::output::image_out::commit_all(files)
}
