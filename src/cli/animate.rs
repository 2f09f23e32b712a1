//! `vkray animate`: the command line of src/animate.

use super::render_flags::RenderFlags;
use crate::animate::{self, parse_range, parse_shard, video::VideoOptions, Job};
use crate::scene::load_scene_warning;
use anyhow::{bail, Result};
use clap::Args;
use std::ops::Range;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Debug, Args)]
pub struct AnimateArgs {
    /// Scene file (COS 426 JSON); omitted with --from-frames.
    #[arg(required_unless_present = "from_frames")]
    scene: Option<PathBuf>,
    /// .mp4 / .mkv / .webm (through ffmpeg), .gif, .apng (or .png), a folder (frames/) or a
    /// pattern (frames/f_%04d.png).
    #[arg(short, long)]
    output: PathBuf,
    /// Frames A..B, half-open (default: 0..vkray.animation.frames).
    #[arg(long, value_name = "A..B", value_parser = parse_range)]
    frames: Option<Range<u32>>,
    /// Frames per second (default: vkray.animation.fps, else 30).
    #[arg(long)]
    fps: Option<f64>,
    /// Render only frames A+I, A+I+N, ... (a folder or pattern output), for a batch engine.
    #[arg(long, value_name = "I/N", value_parser = parse_shard)]
    shard: Option<(u32, u32)>,
    /// Skip frames whose PNG already exists and is complete (a folder or pattern output).
    #[arg(long)]
    resume: bool,
    /// Mux a folder (or pattern) of finished frames into OUTPUT instead of rendering.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["scene", "shard", "resume"])]
    from_frames: Option<PathBuf>,
    /// ffmpeg's -crf (default 18 for H.264, 32 for VP9).
    #[arg(long)]
    crf: Option<u32>,
    /// ffmpeg's video codec (default libx264; libvpx-vp9 for .webm).
    #[arg(long)]
    codec: Option<String>,
    #[command(flatten)]
    flags: RenderFlags,
}

/// A run stopped by Ctrl-C (or SIGTERM): exit status 130.
#[derive(Debug, thiserror::Error)]
#[error("interrupted: {0}")]
pub struct Interrupted(pub String);

static STOP: AtomicBool = AtomicBool::new(false);

/// The first Ctrl-C stops after the frame being rendered (outputs finished cleanly); a second
/// one quits at once.
fn install_stop_handler() {
    ctrlc::set_handler(|| {
        if STOP.swap(true, Ordering::SeqCst) {
            // Quitting at once skips every destructor: the outputs' temporaries go here.
            crate::output::image_out::remove_temporaries();
            std::process::exit(130);
        }
        // The new line ends a progress bar's line, which only a terminal has.
        let end_bar = if std::io::IsTerminal::is_terminal(&std::io::stderr()) { "\n" } else { "" };
        eprintln!("{end_bar}vkray: stopping after the current frame (Ctrl-C again to quit at once)");
    })
    .ok();
}

pub fn run(a: AnimateArgs, env: &crate::settings::EnvSettings) -> Result<()> {
    let fps_flag = a.fps;
    if let Some(f) = fps_flag {
        anyhow::ensure!(f.is_finite() && f > 0.0 && f <= 1000.0, "--fps must be in (0, 1000], got {f}");
    }
    let video = VideoOptions { codec: a.codec.clone(), crf: a.crf };
    install_stop_handler();
    if a.from_frames.is_some() {
        let given = a.flags.given();
        anyhow::ensure!(
            given.is_empty(),
            "--from-frames muxes finished frames and renders none: {} would change nothing; leave {} out",
            given.join(", "),
            if given.len() == 1 { "it" } else { "them" }
        );
    }
    let report = if let Some(from) = &a.from_frames {
        animate::mux(from, &a.output, a.frames.clone(), fps_flag.unwrap_or(30.0), &video, a.flags.quiet, &STOP)?
    } else {
        let path = a.scene.as_ref().expect("clap requires a scene without --from-frames");
        let mut scene = load_scene_warning(path)?;
        a.flags.apply(&mut scene)?;
        let anim = scene.settings.animation;
        let frames = match (&a.frames, anim) {
            (Some(r), _) => r.clone(),
            (None, Some(an)) if an.frames > 0 => 0..an.frames,
            _ => bail!("{}: the scene has no vkray.animation.frames; give --frames A..B", path.display()),
        };
        let fps = fps_flag.or(anim.map(|an| an.fps)).unwrap_or(30.0);
        let job = Job {
            scene: &scene,
            out: a.output.clone(),
            frames,
            fps,
            shard: a.shard,
            resume: a.resume,
            render: a.flags.options(0, env),
            video,
            quiet: a.flags.quiet,
        };
        let r = animate::animate(&job, &STOP)?;
        if r.finished_on_cpu > 0 {
            eprintln!(
                "vkray: {} pixels passed this driver's loop limit (lavapipe before Mesa 25) and were finished on the CPU",
                r.finished_on_cpu
            );
        }
        let (w, h) = (scene.settings.width, scene.settings.height);
        let looped = (r.wall - r.setup).as_secs_f64();
        let skipped = if r.skipped > 0 { format!(", {} already complete", r.skipped) } else { String::new() };
        // An interrupted run says what it left on stderr (below), not a summary of an output
        // that may not exist (an APNG is not written at all).
        if !r.interrupted {
            crate::cli::stdout::say(format_args!(
            "{}: {} ({w}x{h}) on {} in {:.2} s (start-up {:.2} s, then {:.2} frames/s, rendering {:.0} % of the time){skipped} -> {}",
            path.display(),
            crate::progress::counted(r.rendered, "frame"),
            r.device,
            r.wall.as_secs_f64(),
            r.setup.as_secs_f64(),
            r.rendered as f64 / looped,
            100.0 * r.busy.as_secs_f64() / looped,
            a.output.display()
        ))?;
        }
        r
    };
    if report.interrupted {
        return Err(Interrupted(format!(
            "{} done; {}",
            crate::progress::counted(report.rendered, "frame"),
            report.note
        ))
        .into());
    }
    if a.from_frames.is_some() {
        crate::cli::stdout::say(format_args!(
            "{} -> {} in {:.2} s",
            crate::progress::counted(report.rendered, "frame"),
            a.output.display(),
            report.wall.as_secs_f64()
        ))?;
    }
    Ok(())
}
