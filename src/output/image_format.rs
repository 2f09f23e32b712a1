//! What `vkray render -o` writes, from the name it is given (issue 24): `.png` (the 8-bit image),
//! `.jpg`/`.jpeg` (the same 8 bits, lossy, `--quality`), `.exr` (the linear colour before
//! quantisation, RGB f32, unclamped), or `-` (the PNG on standard output, for pipes). Anything
//! else is refused before the scene renders, with the list; so is an output folder that does not
//! exist. Every file is written atomically (image_out.rs).

use crate::frame::{Frame, Outputs};
use crate::output::image_out::AtomicFile;
use anyhow::{bail, Context as _, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The JPEG quality when `--quality` is not given: the image crate's and libjpeg's usual default
/// gives visible blocking on the checkerboards; 90 does not, at about a fifth of the PNG's size.
pub const DEFAULT_JPEG_QUALITY: u8 = 90;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ImageFormat {
    Png,
    Jpeg { quality: u8 },
    Exr,
}

/// Where a render's image goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ImageTarget {
    File(PathBuf, ImageFormat),
    /// `-o -`: a PNG on standard output.
    Stdout,
}

impl ImageTarget {
    /// The target `-o out` names; `quality` is `--quality` (JPEG only).
    pub fn from_path(out: &Path, quality: Option<u8>) -> Result<ImageTarget> {
        if out.as_os_str() == "-" {
            if quality.is_some() {
                bail!("--quality applies to .jpg/.jpeg outputs; `-o -` writes a PNG");
            }
            // PNG bytes on a terminal are noise (and may set it into odd modes): refused as
            // gzip and others refuse.
            if std::io::IsTerminal::is_terminal(&std::io::stdout()) {
                bail!("-: standard output is a terminal; pipe the PNG into a program (| display -) or name a file");
            }
            return Ok(ImageTarget::Stdout);
        }
        let ext = out.extension().map(|e| e.to_string_lossy().to_ascii_lowercase());
        let format = match ext.as_deref() {
            Some("png") => ImageFormat::Png,
            Some("jpg" | "jpeg") => ImageFormat::Jpeg { quality: quality.unwrap_or(DEFAULT_JPEG_QUALITY) },
            Some("exr") => ImageFormat::Exr,
            other => {
                let what = other.map_or("no extension".to_string(), |e| format!("unknown image kind .{e}"));
                bail!(
                    "{}: {what}; expected .png, .jpg or .jpeg (8-bit, --quality), .exr (linear colour, f32) or - (PNG to standard output)",
                    out.display()
                );
            }
        };
        if quality.is_some() && !matches!(format, ImageFormat::Jpeg { .. }) {
            bail!("{}: --quality applies to .jpg/.jpeg outputs only", out.display());
        }
        check_folder(out)?;
        Ok(ImageTarget::File(out.to_path_buf(), format))
    }

    /// What the render must keep for this target: the linear colour for EXR.
    pub fn outputs(&self) -> Outputs {
        match self {
            ImageTarget::File(_, ImageFormat::Exr) => Outputs { linear: true, ..Outputs::IMAGE },
            _ => Outputs::IMAGE,
        }
    }

    /// How messages name it.
    pub fn describe(&self) -> String {
        match self {
            ImageTarget::File(p, _) => p.display().to_string(),
            ImageTarget::Stdout => "standard output".into(),
        }
    }
}

/// `out`'s folder (its target's, for a symbolic link) must exist, be a folder and take a new file:
/// said before anything renders, not after. Writability is tried (a hidden file made and removed),
/// not read from the mode bits, which ACLs, read-only mounts and root do not follow.
pub fn check_folder(out: &Path) -> Result<()> {
    let target = crate::output::image_out::write_target(out);
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        let problem = if dir.exists() { "is not a folder" } else { "does not exist" };
        bail!("{}: the folder {} {problem}; create it or choose another output", out.display(), dir.display());
    }
    if let Err(e) = tempfile::Builder::new().prefix(".vkray-").tempfile_in(dir) {
        bail!("{}: cannot write in the folder {} ({e}); choose another output", out.display(), dir.display());
    }
    Ok(())
}

/// Encodes `frame` as `format` into a temporary beside `path`; `commit` puts it in place.
pub fn encode(frame: &Frame, format: ImageFormat, path: &Path) -> Result<AtomicFile> {
    match format {
        ImageFormat::Png => crate::output::image_out::encode_png(&frame.rgba8, frame.width, frame.height, path),
        ImageFormat::Jpeg { quality } => encode_jpeg(frame, quality, path),
        ImageFormat::Exr => encode_exr(frame, path),
    }
}

fn encode_jpeg(frame: &Frame, quality: u8, path: &Path) -> Result<AtomicFile> {
    let mut file = AtomicFile::new(path, ".jpg.tmp")?;
    // JPEG has no alpha; vkray's is always opaque by now (Renderer::finish).
    let rgb: Vec<u8> = frame.rgba8.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect();
    let mut out = std::io::BufWriter::new(file.file());
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut out, quality)
        .encode(&rgb, frame.width, frame.height, image::ExtendedColorType::Rgb8)
        .and_then(|()| out.flush().map_err(image::ImageError::IoError))
        .with_context(|| format!("cannot write {}", path.display()))?;
    drop(out);
    Ok(file)
}

/// The linear colour as RGB f32 channels `R`, `G`, `B` (alpha is 1 everywhere, so none), written
/// like the AOV files.
fn encode_exr(frame: &Frame, path: &Path) -> Result<AtomicFile> {
    use exr::prelude::*;
    let (w, h) = (frame.width as usize, frame.height as usize);
    anyhow::ensure!(frame.color.len() == w * h, "the render kept no linear colour");
    let mut file = AtomicFile::new(path, ".exr.tmp")?;
    let out = std::io::BufWriter::new(file.file());
    let color = &frame.color;
    let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
        let [r, g, b, _] = color[p.y() * w + p.x()];
        (r, g, b)
    });
    Image::from_encoded_channels((w, h), Encoding::FAST_LOSSLESS, channels)
        .write()
        .to_buffered(out)
        .with_context(|| format!("cannot write {}", path.display()))?;
    Ok(file)
}

/// The frame's PNG on standard output, whole or not at all as far as vkray can tell (a closed
/// pipe is an error).
pub fn write_stdout_png(frame: &Frame) -> Result<()> {
    let stdout = std::io::stdout();
    let mut lock = std::io::BufWriter::new(stdout.lock());
    crate::output::image_out::write_png(&mut lock, &frame.rgba8, frame.width, frame.height)
        .and_then(|()| lock.flush().map_err(Into::into))
        .context("cannot write the PNG to standard output")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn targets_follow_the_name_and_unknown_ones_are_refused_with_the_list() {
        let t = |s: &str, q| ImageTarget::from_path(Path::new(s), q);
        assert_eq!(t("a.png", None).unwrap(), ImageTarget::File("a.png".into(), ImageFormat::Png));
        assert_eq!(t("a.JPG", None).unwrap(), ImageTarget::File("a.JPG".into(), ImageFormat::Jpeg { quality: 90 }));
        assert_eq!(
            t("a.jpeg", Some(40)).unwrap(),
            ImageTarget::File("a.jpeg".into(), ImageFormat::Jpeg { quality: 40 })
        );
        assert_eq!(t("a.exr", None).unwrap().outputs(), Outputs { linear: true, ..Outputs::IMAGE });
        assert_eq!(t("-", None).unwrap(), ImageTarget::Stdout);
        for bad in ["a.tiff", "a", "a.png.bak"] {
            let e = t(bad, None).unwrap_err().to_string();
            assert!(e.starts_with(bad) && e.contains(".png, .jpg or .jpeg") && e.contains(".exr"), "{e}");
        }
        assert!(t("a.png", Some(50)).unwrap_err().to_string().contains("--quality"));
        assert!(t("-", Some(50)).is_err());
        let e = t("/nonexistent-vkray/a.png", None).unwrap_err().to_string();
        assert!(e.contains("the folder /nonexistent-vkray does not exist"), "{e}");
    }
}
