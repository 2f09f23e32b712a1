//! Where an animation goes, decided by the output path: a video through ffmpeg, a GIF, an animated
//! PNG, or one PNG per frame (a folder, or a printf-style pattern such as `frames/f_%04d.png`).

use anyhow::{bail, Result};
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Container {
    Mp4,
    Mkv,
    Webm,
}

#[derive(Debug, Clone, PartialEq, Eq)]
pub enum OutputKind {
    Video(PathBuf, Container),
    Gif(PathBuf),
    Apng(PathBuf),
    /// A single frame's PNG.
    Png(PathBuf),
    /// One PNG per frame, named by frame number.
    Sequence(FramePattern),
}

/// One PNG per frame: `prefix` + the frame number (zero-padded to `width` digits) + `suffix`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FramePattern {
    pub prefix: String,
    pub width: usize,
    pub suffix: String,
}

impl FramePattern {
    /// Folder outputs name frames `frame_0000.png`.
    pub fn in_folder(dir: &Path) -> FramePattern {
        FramePattern { prefix: dir.join("frame_").to_string_lossy().into_owned(), width: 4, suffix: ".png".into() }
    }

    /// A pattern with one `%d` or `%0Nd` (`frames/f_%04d.png`).
    pub fn parse(text: &str) -> Result<FramePattern> {
        let Some(at) = text.find('%') else { bail!("{text}: a frame pattern needs %d or %0Nd") };
        let rest = &text[at + 1..];
        let digits: String = rest.chars().take_while(|c| c.is_ascii_digit()).collect();
        if !rest[digits.len()..].starts_with('d') {
            bail!("{text}: the only pattern supported is %d or %0Nd (e.g. f_%04d.png)");
        }
        let suffix = &rest[digits.len() + 1..];
        if suffix.contains('%') {
            bail!("{text}: a frame pattern takes one %d");
        }
        if !suffix.to_ascii_lowercase().ends_with(".png") {
            bail!("{text}: frame files are PNG, so the pattern must end in .png");
        }
        let width = if digits.is_empty() { 0 } else { digits.parse().unwrap_or(0) };
        Ok(FramePattern { prefix: text[..at].into(), width, suffix: suffix.into() })
    }

    pub fn path(&self, n: u32) -> PathBuf {
        PathBuf::from(format!("{}{:0w$}{}", self.prefix, n, self.suffix, w = self.width))
    }

    pub fn dir(&self) -> PathBuf {
        match self.path(0).parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        }
    }

    /// The frame numbers of the files in the folder that match the pattern.
    pub fn existing(&self) -> Result<Vec<u32>> {
        let dir = self.dir();
        let (prefix, suffix) = (self.path(0), self.suffix.as_str());
        let name_prefix = prefix.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        let name_prefix = &name_prefix[..name_prefix.len() - self.width.max(1) - suffix.len()];
        let mut out = vec![];
        let entries = std::fs::read_dir(&dir)
            .map_err(|e| anyhow::anyhow!("{}: cannot read the frames folder: {e}", dir.display()))?;
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if let Some(digits) = name.strip_prefix(name_prefix).and_then(|r| r.strip_suffix(suffix)) {
                if !digits.is_empty() && digits.chars().all(|c| c.is_ascii_digit()) {
                    if let Ok(n) = digits.parse::<u32>() {
                        if self.path(n).file_name() == Some(std::ffi::OsStr::new(&name)) {
                            out.push(n);
                        }
                    }
                }
            }
        }
        out.sort_unstable();
        Ok(out)
    }
}

/// The kind of `out` for an animation of `frames` frames.
pub fn output_kind(out: &Path, frames: u32) -> Result<OutputKind> {
    let text = out.to_string_lossy();
    if text == "-" {
        bail!("-o -: an animation is files (a video, .gif, .apng or frames/), not a stream: name a file or a folder");
    }
    if text.contains('%') {
        return Ok(OutputKind::Sequence(FramePattern::parse(&text)?));
    }
    if text.ends_with('/') || out.is_dir() {
        return Ok(OutputKind::Sequence(FramePattern::in_folder(out)));
    }
    let ext = out.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
    if ext.is_some() {
        // A file's folder must exist (said before any frame renders); a frame folder is made.
        crate::output::image_format::check_folder(out)?;
    }
    Ok(match ext.as_deref() {
        Some("mp4") => OutputKind::Video(out.into(), Container::Mp4),
        Some("mkv") => OutputKind::Video(out.into(), Container::Mkv),
        Some("webm") => OutputKind::Video(out.into(), Container::Webm),
        Some("gif") => OutputKind::Gif(out.into()),
        Some("apng") => OutputKind::Apng(out.into()),
        Some("png") if frames > 1 => OutputKind::Apng(out.into()),
        Some("png") => OutputKind::Png(out.into()),
        None => OutputKind::Sequence(FramePattern::in_folder(out)),
        Some(e) => bail!(
            "{}: unknown output kind .{e}; expected .mp4, .mkv, .webm, .gif, .apng, .png, a folder (frames/) or a pattern (frames/f_%04d.png)",
            out.display()
        ),
    })
}

/// "3, 7..=9": frame numbers as short ranges, for messages.
pub fn ranges(frames: &[u32]) -> String {
    let mut parts = vec![];
    let mut i = 0;
    while i < frames.len() {
        let mut j = i;
        while j + 1 < frames.len() && frames[j + 1] == frames[j] + 1 {
            j += 1;
        }
        parts.push(if j > i { format!("{}..={}", frames[i], frames[j]) } else { frames[i].to_string() });
        i = j + 1;
    }
    parts.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_kinds_follow_the_path() {
        let k = |p: &str, n| output_kind(Path::new(p), n).unwrap();
        assert_eq!(k("a.mp4", 3), OutputKind::Video("a.mp4".into(), Container::Mp4));
        assert_eq!(k("a.WEBM", 3), OutputKind::Video("a.WEBM".into(), Container::Webm));
        assert_eq!(k("a.gif", 3), OutputKind::Gif("a.gif".into()));
        assert_eq!(k("a.png", 3), OutputKind::Apng("a.png".into()));
        assert_eq!(k("f/x_%03d.png", 3).clone(), OutputKind::Sequence(FramePattern::parse("f/x_%03d.png").unwrap()));
        let OutputKind::Sequence(p) = k("frames/", 3) else { panic!() };
        assert_eq!(p.path(7), PathBuf::from("frames/frame_0007.png"));
        assert!(output_kind(Path::new("a.avi"), 3).unwrap_err().to_string().contains("unknown output kind .avi"));
    }

    #[test]
    fn patterns_name_and_find_frames() {
        let p = FramePattern::parse("out/f_%04d.png").unwrap();
        assert_eq!(p.path(12), PathBuf::from("out/f_0012.png"));
        assert_eq!(FramePattern::parse("f%d.png").unwrap().path(12), PathBuf::from("f12.png"));
        for bad in ["f.png", "f_%s.png", "f_%d_%d.png", "f_%04d.jpg"] {
            assert!(FramePattern::parse(bad).is_err(), "{bad}");
        }
        let dir = tempfile::tempdir().unwrap();
        let p = FramePattern::parse(&format!("{}/f_%03d.png", dir.path().display())).unwrap();
        for name in ["f_001.png", "f_010.png", "f_7.png", "f_002.png.tmp", "g_003.png", "f_0004.png"] {
            std::fs::write(dir.path().join(name), b"").unwrap();
        }
        assert_eq!(p.existing().unwrap(), vec![1, 10]);
        assert_eq!(ranges(&[1, 2, 3, 5, 7, 8]), "1..=3, 5, 7..=8");
    }
}
