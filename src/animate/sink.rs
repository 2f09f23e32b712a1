//! The encoders an animation's frames go to: PNG files, a GIF, an animated PNG, or a video (see
//! video.rs). Every output is written atomically; `finish` says whether the run was complete.

use super::output::FramePattern;
use crate::output::image_out::{write_png_atomic, AtomicFile};
use anyhow::{Context, Result};
use image::RgbaImage;
use std::io::{BufWriter, Write};

pub trait FrameSink: Send {
    fn push(&mut self, n: u32, img: &RgbaImage) -> Result<()>;
    /// Ends the output. `complete` is false after an interrupt: what the sink keeps then is
    /// described by the returned sentence.
    fn finish(self: Box<Self>, complete: bool) -> Result<String>;
}

/// One PNG per frame, each written atomically.
pub struct PngSequence {
    pub pattern: FramePattern,
}

impl FrameSink for PngSequence {
    fn push(&mut self, n: u32, img: &RgbaImage) -> Result<()> {
        write_png_atomic(img, &self.pattern.path(n))
    }

    fn finish(self: Box<Self>, _complete: bool) -> Result<String> {
        Ok("the frames written so far are complete; --resume renders the rest".into())
    }
}

/// A single frame as a plain PNG.
pub struct SinglePng {
    pub path: std::path::PathBuf,
}

impl FrameSink for SinglePng {
    fn push(&mut self, _n: u32, img: &RgbaImage) -> Result<()> {
        write_png_atomic(img, &self.path)
    }

    fn finish(self: Box<Self>, _complete: bool) -> Result<String> {
        Ok(String::new())
    }
}

/// Frame delays in units of 1/`unit` s for `fps`, accumulated so the total stays exact (a GIF
/// counts in centiseconds: 30 fps is 3, 3, 4, 3, 3, 4, ...).
pub fn delay(n: u64, fps: f64, unit: f64) -> u16 {
    let at = |k: u64| (k as f64 * unit / fps).round() as u64;
    (at(n + 1) - at(n)).max(1) as u16
}

/// A looping GIF, one palette per frame (NeuQuant, from the gif crate).
pub struct Gif {
    out: Option<AtomicFile>,
    encoder: Option<gif::Encoder<BufWriter<std::fs::File>>>,
    fps: f64,
    written: u64,
}

impl Gif {
    pub fn new(path: &std::path::Path, width: u32, height: u32, fps: f64) -> Result<Gif> {
        let (w, h) = (u16::try_from(width), u16::try_from(height));
        let (Ok(w), Ok(h)) = (w, h) else {
            anyhow::bail!("{}: a GIF is at most 65535 pixels on a side, not {width}x{height}", path.display())
        };
        let mut out = AtomicFile::new(path, ".gif.tmp")?;
        let file = out.file().try_clone()?;
        let mut encoder = gif::Encoder::new(BufWriter::new(file), w, h, &[])?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        Ok(Gif { out: Some(out), encoder: Some(encoder), fps, written: 0 })
    }
}

impl FrameSink for Gif {
    fn push(&mut self, _n: u32, img: &RgbaImage) -> Result<()> {
        let mut pixels = img.as_raw().clone();
        // Speed 10: gif's default trade between palette quality and time.
        let mut frame = gif::Frame::from_rgba_speed(img.width() as u16, img.height() as u16, &mut pixels, 10);
        frame.delay = delay(self.written, self.fps, 100.0);
        self.encoder.as_mut().expect("open until finish").write_frame(&frame)?;
        self.written += 1;
        Ok(())
    }

    fn finish(mut self: Box<Self>, complete: bool) -> Result<String> {
        let out = self.out.take().expect("finished once");
        let mut w = self.encoder.take().expect("finished once").into_inner()?;
        w.flush()?;
        drop(w);
        let path = out.path().display().to_string();
        out.commit()?;
        Ok(if complete {
            String::new()
        } else {
            format!("{path} holds the {} done", crate::progress::counted(self.written, "frame"))
        })
    }
}

/// An animated PNG (lossless). Its frame count is written first, so an interrupted APNG is removed.
pub struct Apng {
    out: Option<AtomicFile>,
    writer: Option<png::Writer<std::fs::File>>,
}

impl Apng {
    pub fn new(path: &std::path::Path, width: u32, height: u32, frames: u32, fps: f64) -> Result<Apng> {
        let mut out = AtomicFile::new(path, ".png.tmp")?;
        let file = out.file().try_clone()?;
        // Unbuffered: png writes whole chunks, and `finish` then reports every write error.
        let mut encoder = png::Encoder::new(file, width, height);
        encoder.set_color(png::ColorType::Rgba);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_animated(frames, 0)?;
        // The delay as a fraction of a second: 1/fps exactly for whole rates.
        let (num, den) = if fps.fract() == 0.0 && fps <= 65535.0 {
            (1, fps as u16)
        } else {
            (100, (fps * 100.0).round().clamp(1.0, 65535.0) as u16)
        };
        encoder.set_frame_delay(num, den)?;
        let writer = encoder.write_header().with_context(|| format!("cannot write {}", path.display()))?;
        Ok(Apng { out: Some(out), writer: Some(writer) })
    }
}

impl FrameSink for Apng {
    fn push(&mut self, _n: u32, img: &RgbaImage) -> Result<()> {
        self.writer.as_mut().expect("open until finish").write_image_data(img.as_raw())?;
        Ok(())
    }

    fn finish(mut self: Box<Self>, complete: bool) -> Result<String> {
        let out = self.out.take().expect("finished once");
        let writer = self.writer.take().expect("finished once");
        if !complete {
            // The header promised every frame; the temporary is removed with `out`.
            return Ok(format!("{} was not written (an APNG declares its frame count first)", out.path().display()));
        }
        writer.finish().with_context(|| format!("cannot write {}", out.path().display()))?;
        out.commit()?;
        Ok(String::new())
    }
}

#[cfg(test)]
mod tests {
    use super::delay;

    #[test]
    fn delays_add_up_to_the_duration() {
        for fps in [24.0, 25.0, 29.97, 30.0, 60.0] {
            let total: u64 = (0..300).map(|n| delay(n, fps, 100.0) as u64).sum();
            assert_eq!(total, (300.0 * 100.0 / fps).round() as u64, "{fps} fps");
        }
        assert_eq!((0..3).map(|n| delay(n, 30.0, 100.0)).collect::<Vec<_>>(), [3, 4, 3]);
    }
}
