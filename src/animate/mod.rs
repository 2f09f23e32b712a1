//! `vkray animate`: a frame range of one scene rendered by one persistent renderer and written to
//! a video, GIF, APNG or PNG files, with rendering of frame n+1 overlapping the encoding of frame
//! n; interruptible, resumable and shardable (frames A+I, A+I+N, ... for a batch engine).

pub mod output;
pub mod sink;
pub mod video;

use crate::render::backend::{RenderOptions, Source};
use crate::scene::Scene;
use anyhow::{bail, Context, Result};
use output::{output_kind, ranges, FramePattern, OutputKind};
use sink::{Apng, FrameSink, Gif, PngSequence, SinglePng};
use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};
use video::{Video, VideoOptions};

/// Frames a bounded channel holds between the renderer and the encoder: enough to keep the
/// device busy while a slow frame is encoded, few enough to bound memory.
const QUEUED_FRAMES: usize = 2;

pub struct Job<'a> {
    pub scene: &'a Scene,
    pub out: PathBuf,
    pub frames: Range<u32>,
    pub fps: f64,
    /// (I, N): this shard renders frames A+I, A+I+N, ...
    pub shard: Option<(u32, u32)>,
    pub resume: bool,
    pub render: RenderOptions,
    pub video: VideoOptions,
    pub quiet: bool,
}

/// What a run did.
#[derive(Debug)]
pub struct Report {
    pub device: String,
    pub fallback: Option<String>,
    pub rendered: u32,
    /// Frames skipped by --resume because their files were complete.
    pub skipped: u32,
    pub interrupted: bool,
    pub wall: Duration,
    /// Start-up: loading the device, uploading the scene, making the pipeline, opening the output.
    pub setup: Duration,
    /// Time spent rendering (the device busy, or the CPU backend's threads).
    pub busy: Duration,
    pub finished_on_cpu: usize,
    /// What an interrupted output holds.
    pub note: String,
}

/// Parses a half-open frame range "A..B".
pub fn parse_range(text: &str) -> Result<Range<u32>, String> {
    let (a, b) = text.split_once("..").ok_or_else(|| format!("expected A..B (half-open, e.g. 0..40), got {text:?}"))?;
    let num = |s: &str| s.trim().parse::<u32>().map_err(|_| format!("{s:?} is not a frame number (in {text:?})"));
    let (a, b) = (num(a)?, num(b)?);
    if b <= a {
        return Err(format!("{text}: the range is empty (A..B renders A up to B - 1)"));
    }
    Ok(a..b)
}

/// Parses a shard "I/N" (0 ≤ I < N).
pub fn parse_shard(text: &str) -> Result<(u32, u32), String> {
    let (i, n) = text.split_once('/').ok_or_else(|| format!("expected I/N, e.g. 0/4, got {text:?}"))?;
    let (i, n) = (i.parse::<u32>(), n.parse::<u32>());
    match (i, n) {
        (Ok(i), Ok(n)) if i < n => Ok((i, n)),
        _ => Err(format!("{text}: a shard is I/N with 0 <= I < N")),
    }
}

/// Whether `path` is a complete PNG of the given size (frames are written atomically, so a file
/// that exists is normally complete; this also catches one written by something else).
fn complete_png(path: &Path, width: u32, height: u32) -> bool {
    crate::output::image_out::read_rgba8(path).is_ok_and(|img| img.width() == width && img.height() == height)
}

fn open_sink(
    kind: &OutputKind,
    w: u32,
    h: u32,
    frames: u32,
    fps: f64,
    video: &VideoOptions,
) -> Result<Box<dyn FrameSink>> {
    Ok(match kind {
        OutputKind::Video(path, c) => Box::new(Video::new(path, c, w, h, fps, video)?),
        OutputKind::Gif(path) => Box::new(Gif::new(path, w, h, fps)?),
        OutputKind::Apng(path) => Box::new(Apng::new(path, w, h, frames, fps)?),
        OutputKind::Png(path) => Box::new(SinglePng { path: path.clone() }),
        OutputKind::Sequence(pattern) => {
            let dir = pattern.dir();
            std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
            Box::new(PngSequence { pattern: pattern.clone() })
        }
    })
}

/// Feeds frames to `sink` on a thread of its own while `produce` makes them; returns the sink, so
/// that the caller finishes it, and whether `produce` stopped early.
fn pipeline<F>(mut sink: Box<dyn FrameSink>, produce: F) -> Result<Box<dyn FrameSink>>
where
    F: FnOnce(&std::sync::mpsc::SyncSender<(u32, image::RgbaImage)>) -> Result<()>,
{
    let (tx, rx) = std::sync::mpsc::sync_channel::<(u32, image::RgbaImage)>(QUEUED_FRAMES);
    let encoder = std::thread::spawn(move || {
        for (n, img) in rx {
            if let Err(e) = sink.push(n, &img) {
                return (sink, Err(e.context(format!("writing frame {n}"))));
            }
        }
        (sink, Ok(()))
    });
    let produced = produce(&tx);
    drop(tx);
    let (sink, encoded) = encoder.join().map_err(|_| anyhow::anyhow!("the encoder thread panicked"))?;
    encoded?; // an encoder error first: it is why `produce` could not send
    produced?;
    Ok(sink)
}

/// `VKRAY_TEST_HOLD_AFTER_FRAMES=N`: after N frames the render loop waits for Ctrl-C (at most a
/// minute), so a test interrupts it at a known frame instead of racing a sleep against the
/// renderer's speed.
fn hold_after() -> Option<u32> {
    crate::test_hooks::var("VKRAY_TEST_HOLD_AFTER_FRAMES").and_then(|v| v.parse().ok())
}

fn wait_for_stop(stop: &AtomicBool) {
    let deadline = Instant::now() + Duration::from_secs(60);
    while !stop.load(Ordering::SeqCst) && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    // VKRAY_TEST_HOLD_PAST_STOP=1: still busy after the first Ctrl-C (as a long frame would be),
    // so a test can send the second, which quits at once.
    if crate::test_hooks::flag("VKRAY_TEST_HOLD_PAST_STOP") {
        std::thread::sleep(deadline.saturating_duration_since(Instant::now()));
    }
}

pub fn animate(job: &Job, stop: &AtomicBool) -> Result<Report> {
    let start = Instant::now();
    let (w, h) = (job.scene.settings.width, job.scene.settings.height);
    let all: Vec<u32> = match job.shard {
        Some((i, n)) => job.frames.clone().skip(i as usize).step_by(n as usize).collect(),
        None => job.frames.clone().collect(),
    };
    let kind = output_kind(&job.out, job.frames.len() as u32)?;
    check_options(&kind, job.fps, &job.video)?;
    let sequence = matches!(kind, OutputKind::Sequence(_));
    if (job.shard.is_some() || job.resume) && !sequence {
        bail!(
            "{}: --shard and --resume write one PNG per frame: give a folder (frames/) or a pattern (frames/f_%04d.png), \
             then `vkray animate --from-frames` makes the video",
            job.out.display()
        );
    }
    let todo: Vec<u32> = match &kind {
        OutputKind::Sequence(p) if job.resume => {
            all.iter().copied().filter(|&n| !complete_png(&p.path(n), w, h)).collect()
        }
        _ => all.clone(),
    };
    let skipped = (all.len() - todo.len()) as u32;
    let sink = open_sink(&kind, w, h, todo.len() as u32, job.fps, &job.video)?;
    let mut source = Source::new(job.scene, &job.render)?;
    if let Some(why) = &source.fallback {
        eprintln!("vkray: {why}");
        eprintln!("vkray: falling back to the CPU backend");
    }
    if let (Some(why), false) = (&source.chosen, job.quiet) {
        eprintln!("vkray: {why}");
    }
    let setup = start.elapsed();
    let bar = crate::progress::bar(todo.len() as u64, "frames", job.quiet);
    let (mut busy, mut rendered, mut interrupted, mut cut) = (Duration::ZERO, 0u32, false, 0usize);
    let sink = pipeline(sink, |tx| {
        for &n in &todo {
            if stop.load(Ordering::SeqCst) {
                interrupted = true;
                break;
            }
            let t = Instant::now();
            let gpu_before = source.fallback.is_none();
            let (frame, finished) = source
                .render_or_fall_back(job.scene, &job.render, n)
                .with_context(|| format!("rendering frame {n}"))?;
            if gpu_before {
                if let Some(why) = &source.fallback {
                    bar.suspend(|| eprintln!("vkray: {why}\nvkray: falling back to the CPU backend from frame {n}"));
                }
            }
            busy += t.elapsed();
            cut += finished;
            if tx.send((n, frame.to_rgba8())).is_err() {
                break; // the encoder failed; pipeline() reports why
            }
            rendered += 1;
            bar.inc(1);
            if hold_after() == Some(rendered) {
                bar.suspend(|| {
                    eprintln!("vkray: holding after {rendered} frames until Ctrl-C (VKRAY_TEST_HOLD_AFTER_FRAMES)")
                });
                wait_for_stop(stop);
            }
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    let note = sink.finish(!interrupted)?;
    Ok(Report {
        device: source.device,
        fallback: source.fallback,
        rendered,
        skipped,
        interrupted,
        wall: start.elapsed(),
        setup,
        busy,
        finished_on_cpu: cut,
        note,
    })
}

/// `vkray animate --from-frames`: muxes a folder (or pattern) of finished frames into `out`.
/// Every frame of `frames` (default: the first to the last found) must be there.
pub fn mux(
    from: &Path,
    out: &Path,
    frames: Option<Range<u32>>,
    fps: f64,
    video: &VideoOptions,
    quiet: bool,
    stop: &AtomicBool,
) -> Result<Report> {
    let start = Instant::now();
    let text = from.to_string_lossy();
    let pattern = if text.contains('%') { FramePattern::parse(&text)? } else { FramePattern::in_folder(from) };
    let found = pattern.existing()?;
    let Some((&first, &last)) = found.first().zip(found.last()) else {
        bail!("{}: no frames found (expected files named like {})", from.display(), pattern.path(0).display());
    };
    let range = frames.unwrap_or(first..last + 1);
    let missing: Vec<u32> = range.clone().filter(|n| found.binary_search(n).is_err()).collect();
    if !missing.is_empty() {
        bail!("{}: frames {} of {}..{} are missing", from.display(), ranges(&missing), range.start, range.end);
    }
    let kind = output_kind(out, range.len() as u32)?;
    if matches!(kind, OutputKind::Sequence(_) | OutputKind::Png(_)) {
        bail!("{}: --from-frames makes a video, a .gif or an .apng", out.display());
    }
    check_options(&kind, fps, video)?;
    let read = |n: u32| -> Result<image::RgbaImage> {
        let p = pattern.path(n);
        crate::output::image_out::read_rgba8(&p).with_context(|| format!("{}: cannot read frame {n}", p.display()))
    };
    let first_img = read(range.start)?;
    let (w, h) = first_img.dimensions();
    let sink = open_sink(&kind, w, h, range.len() as u32, fps, video)?;
    let bar = crate::progress::bar(range.len() as u64, "frames", quiet);
    let (mut done, mut interrupted) = (0u32, false);
    let sink = pipeline(sink, |tx| {
        let mut next = Some(first_img);
        for n in range.clone() {
            if stop.load(Ordering::SeqCst) {
                interrupted = true;
                break;
            }
            let img = match next.take() {
                Some(img) => img,
                None => read(n)?,
            };
            if img.dimensions() != (w, h) {
                bail!(
                    "{}: frame {n} is {}x{}, the first frame {w}x{h}",
                    pattern.path(n).display(),
                    img.width(),
                    img.height()
                );
            }
            if tx.send((n, img)).is_err() {
                break;
            }
            done += 1;
            bar.inc(1);
        }
        Ok(())
    })?;
    bar.finish_and_clear();
    let note = sink.finish(!interrupted)?;
    let wall = start.elapsed();
    Ok(Report {
        device: "the frames on disk".into(),
        fallback: None,
        rendered: done,
        skipped: 0,
        interrupted,
        wall,
        setup: Duration::ZERO,
        busy: Duration::ZERO,
        finished_on_cpu: 0,
        note,
    })
}

/// The options an output kind cannot honour, refused before any frame: ffmpeg's `--crf` and
/// `--codec` on anything but a video, and a GIF faster than 50 fps (its delays are in hundredths
/// of a second, and players show delays under 2/100 s at 1/10 s: 1,000 fps would play at 10).
fn check_options(kind: &OutputKind, fps: f64, video: &VideoOptions) -> Result<()> {
    if !matches!(kind, OutputKind::Video(..)) {
        for (flag, given) in [("--crf", video.crf.is_some()), ("--codec", video.codec.is_some())] {
            if given {
                bail!("{flag} applies to video outputs (.mp4, .mkv, .webm), which ffmpeg encodes");
            }
        }
    }
    if let OutputKind::Gif(path) = kind {
        if fps > 50.0 {
            bail!(
                "{}: --fps {fps}: a GIF's frame delay is in hundredths of a second and players show delays under 2/100 s at 1/10 s; a GIF plays at most 50 fps (an .apng or a video has no such limit)",
                path.display()
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_shards_parse_or_say_why() {
        assert_eq!(parse_range("0..40"), Ok(0..40));
        assert!(parse_range("5..5").unwrap_err().contains("empty"));
        assert!(parse_range("a..3").is_err() && parse_range("3").is_err());
        assert_eq!(parse_shard("1/4"), Ok((1, 4)));
        assert!(parse_shard("4/4").is_err() && parse_shard("x").is_err());
    }
}
