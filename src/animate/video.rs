//! Video through the `ffmpeg` program: raw RGBA frames on its stdin, H.264 (mp4, mkv) or VP9
//! (webm) out, into a temporary file renamed into place when ffmpeg succeeds.

use super::output::Container;
use super::sink::FrameSink;
use crate::output::image_out::AtomicFile;
use anyhow::{bail, Context, Result};
use image::RgbaImage;
use std::io::{Read, Write};
use std::path::Path;
use std::process::{Child, Command, Stdio};

/// Codec and quality for ffmpeg (`--codec`, `--crf`; ffmpeg's names).
#[derive(Debug, Clone, Default)]
pub struct VideoOptions {
    pub codec: Option<String>,
    pub crf: Option<u32>,
}

/// Fails, before anything is rendered, when ffmpeg cannot be run.
pub fn check_ffmpeg(out: &Path) -> Result<()> {
    match Command::new("ffmpeg").arg("-version").stdout(Stdio::null()).stderr(Stdio::null()).status() {
        Ok(s) if s.success() => Ok(()),
        _ => bail!(
            "{}: video output needs the ffmpeg program, which is not on PATH; install it (Debian/Ubuntu: \
             `apt-get install ffmpeg`), or write a .gif, an .apng or a folder of PNGs (frames/) instead",
            out.display()
        ),
    }
}

pub struct Video {
    out: Option<AtomicFile>,
    child: Option<Child>,
    stderr: Option<std::thread::JoinHandle<String>>,
    written: u32,
}

impl Video {
    pub fn new(
        path: &Path,
        container: &Container,
        width: u32,
        height: u32,
        fps: f64,
        opts: &VideoOptions,
    ) -> Result<Video> {
        check_ffmpeg(path)?;
        let ext = match container {
            Container::Mp4 => ".tmp.mp4",
            Container::Mkv => ".tmp.mkv",
            Container::Webm => ".tmp.webm",
        };
        let out = AtomicFile::new(path, ext)?;
        let (codec, crf) = match container {
            Container::Webm => ("libvpx-vp9", 32),
            _ => ("libx264", 18),
        };
        let codec = opts.codec.as_deref().unwrap_or(codec);
        let crf = opts.crf.unwrap_or(crf).to_string();
        let mut cmd = Command::new("ffmpeg");
        cmd.args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y", "-f", "rawvideo", "-pix_fmt", "rgba"])
            .args(["-s", &format!("{width}x{height}"), "-r", &fps.to_string(), "-i", "-"])
            // yuv420p (what players expect) needs even sides: an odd side gets one black row or column.
            .args(["-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", codec, "-pix_fmt", "yuv420p", "-crf", &crf]);
        if codec == "libvpx-vp9" {
            cmd.args(["-b:v", "0", "-row-mt", "1"]);
        }
        if *container == Container::Mp4 {
            cmd.args(["-movflags", "+faststart"]);
        }
        cmd.arg(out.temp_path()).stdin(Stdio::piped()).stdout(Stdio::null()).stderr(Stdio::piped());
        // Its own process group: a Ctrl-C reaches vkray, which then ends the video cleanly.
        #[cfg(unix)]
        std::os::unix::process::CommandExt::process_group(&mut cmd, 0);
        let mut child = cmd.spawn().context("cannot start ffmpeg")?;
        let mut err = child.stderr.take().expect("piped");
        let stderr = std::thread::spawn(move || {
            let mut s = String::new();
            err.read_to_string(&mut s).ok();
            s
        });
        Ok(Video { out: Some(out), child: Some(child), stderr: Some(stderr), written: 0 })
    }

    fn wait(&mut self) -> Result<()> {
        let mut child = self.child.take().expect("waited once");
        drop(child.stdin.take());
        let status = child.wait().context("waiting for ffmpeg")?;
        let text = self.stderr.take().map(|h| h.join().unwrap_or_default()).unwrap_or_default();
        if !status.success() {
            bail!("ffmpeg failed ({status}): {}", text.trim());
        }
        Ok(())
    }
}

impl FrameSink for Video {
    fn push(&mut self, _n: u32, img: &RgbaImage) -> Result<()> {
        let stdin = self.child.as_mut().and_then(|c| c.stdin.as_mut()).expect("open until finish");
        if stdin.write_all(img.as_raw()).is_err() {
            // ffmpeg stopped reading: its own message says why.
            return self.wait().and(Err(anyhow::anyhow!("ffmpeg stopped reading frames")));
        }
        self.written += 1;
        Ok(())
    }

    fn finish(mut self: Box<Self>, complete: bool) -> Result<String> {
        self.wait()?;
        let out = self.out.take().expect("finished once");
        let path = out.path().display().to_string();
        if self.written == 0 {
            return Ok(format!("{path} was not written (no frames)"));
        }
        out.commit()?;
        Ok(if complete {
            String::new()
        } else {
            format!("{path} holds the {} done", crate::progress::counted(self.written, "frame"))
        })
    }
}

impl Drop for Video {
    fn drop(&mut self) {
        if let Some(mut c) = self.child.take() {
            c.kill().ok();
            c.wait().ok();
        }
    }
}
