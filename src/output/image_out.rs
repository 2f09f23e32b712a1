//! Files written atomically: into a temporary file beside the target, then renamed over it, so an
//! error (or an interrupted run) never leaves a partial file or clobbers an old one.

use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// A file being written: a hidden temporary beside `path` until `commit` renames it into place.
/// Dropped without `commit`, the temporary is removed.
pub struct AtomicFile {
    tmp: tempfile::NamedTempFile,
    path: PathBuf,
    _registered: Pending,
}

impl AtomicFile {
    /// `suffix` ends the temporary's name (ffmpeg chooses its muxer by the extension). A symbolic
    /// link is written through: the temporary goes beside its target and replaces that, so the
    /// link stays a link.
    pub fn new(path: &Path, suffix: &str) -> Result<AtomicFile> {
        let path = &write_target(path);
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        let tmp = tempfile::Builder::new()
            .prefix(".vkray-")
            .suffix(suffix)
            .tempfile_in(dir)
            .with_context(|| format!("cannot create a temporary file in {}", dir.display()))?;
        pending().push(tmp.path().to_path_buf());
        let registered = Pending(tmp.path().to_path_buf());
        Ok(AtomicFile { tmp, path: path.to_path_buf(), _registered: registered })
    }

    pub fn file(&mut self) -> &mut std::fs::File {
        self.tmp.as_file_mut()
    }

    /// The temporary's path (for a program that writes it, such as ffmpeg).
    pub fn temp_path(&self) -> &Path {
        self.tmp.path()
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes the data to disk and renames the file into place.
    pub fn commit(self) -> Result<()> {
        let path = self.path;
        self.tmp.as_file().sync_all().with_context(|| format!("cannot write {}", path.display()))?;
        // tempfile creates 0600 files; an image gets what a newly created file would (0666 less
        // the umask), or keeps the permissions of the file it replaces.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let fresh = 0o666 & !umask();
            let mode = std::fs::metadata(&path).map(|m| m.permissions().mode() & 0o777).unwrap_or(fresh);
            self.tmp
                .as_file()
                .set_permissions(std::fs::Permissions::from_mode(mode))
                .with_context(|| format!("cannot set the permissions of {}", path.display()))?;
        }
        // The owner of a replaced file stays its owner where vkray may say so (root, or the
        // owner itself); elsewhere the new file is the writer's, as any editor's would be.
        #[cfg(unix)]
        if let Ok(old) = std::fs::metadata(&path) {
            use std::os::unix::fs::MetadataExt;
            let _ = std::os::unix::fs::fchown(self.tmp.as_file(), Some(old.uid()), Some(old.gid()));
        }
        // A failed rename hands the temporary back inside the error, which drops it here: removed.
        self.tmp
            .persist(rename_target(&path))
            .map_err(|e| e.error)
            .with_context(|| format!("cannot write {}", path.display()))?;
        Ok(())
    }
}

/// Where the rename of a commit to `path` goes: `path` itself, except under the test hook
/// `VKRAY_TEST_FAIL_RENAME=NAME`, where a target whose file name is NAME is asked for as `NAME/`,
/// which the kernel refuses (ENOTDIR: a file is no folder). The tests of a failed rename thus
/// reach the real rename and what follows it, with the old file in place.
fn rename_target(path: &Path) -> PathBuf {
    match crate::test_hooks::var("VKRAY_TEST_FAIL_RENAME") {
        Some(name) if path.file_name().is_some_and(|n| n == name.as_str()) => {
            let mut refused = path.as_os_str().to_os_string();
            refused.push("/");
            PathBuf::from(refused)
        }
        _ => path.to_path_buf(),
    }
}

/// A temporary's place in `pending` for as long as its AtomicFile lives (the file itself goes
/// with the NamedTempFile, or is renamed into place).
struct Pending(PathBuf);

impl Drop for Pending {
    fn drop(&mut self) {
        pending().retain(|p| *p != self.0);
    }
}

/// The temporaries of files not yet committed or dropped, for a process that quits without
/// running destructors (a second Ctrl-C).
fn pending() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    static PENDING: std::sync::Mutex<Vec<PathBuf>> = std::sync::Mutex::new(Vec::new());
    PENDING.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Removes every temporary still pending (their targets stay as they were).
pub fn remove_temporaries() {
    for p in pending().drain(..) {
        let _ = std::fs::remove_file(p);
    }
}

/// The process's umask, read without changing it (`umask(2)` can only set it, which would race
/// with other threads creating files): Linux reports it in /proc/self/status since 4.7. Elsewhere
/// the common 022.
#[cfg(unix)]
pub fn umask() -> u32 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| s.lines().find_map(|l| l.strip_prefix("Umask:").map(|v| v.trim().to_string())))
        .and_then(|v| u32::from_str_radix(&v, 8).ok())
        .unwrap_or(0o022)
}

/// The file a write to `path` replaces: `path` itself, or the file a symbolic link at `path`
/// points to (followed to the end, also when that file does not exist yet).
pub fn write_target(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    // A bounded walk: a loop of links is left to the write to report.
    for _ in 0..40 {
        match std::fs::read_link(&p) {
            Ok(to) => p = if to.is_absolute() { to } else { p.parent().unwrap_or(Path::new(".")).join(to) },
            Err(_) => return p,
        }
    }
    p
}

/// Commits several files together: all of them or none. A rename within one directory fails
/// mostly where the target is a directory (the temporaries already prove the directory
/// writable), so that is checked for all before the first rename; for any other failure the
/// files already renamed are put back: each file that was there is kept under a hard link
/// beside it until all are in place, and renamed back if a later one fails (a new file is
/// removed). Where a link cannot be made (a filesystem without them) that file is not restored.
pub fn commit_all(files: Vec<AtomicFile>) -> Result<()> {
    for f in &files {
        if f.path().is_dir() {
            anyhow::bail!("cannot write {}: it is a directory", f.path().display());
        }
    }
    let before: Vec<Before> = files.iter().map(|f| Before::keep(f.path())).collect();
    let mut done: Vec<(PathBuf, Before)> = vec![];
    for (f, before) in files.into_iter().zip(before) {
        let path = f.path().to_path_buf();
        if let Err(e) = f.commit() {
            for (path, before) in done.into_iter().rev() {
                before.restore(&path);
            }
            return Err(e);
        }
        done.push((path, before));
    }
    Ok(())
}

/// What was at a target before a commit_all: nothing, or the old file under a hidden hard link
/// (removed when dropped), or an old file no link could keep.
enum Before {
    Absent,
    Kept(tempfile::NamedTempFile<()>, Pending),
    Unkept,
}

impl Before {
    fn keep(path: &Path) -> Before {
        if std::fs::symlink_metadata(path).is_err() {
            return Before::Absent;
        }
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        match tempfile::Builder::new().prefix(".vkray-").suffix(".kept").make_in(dir, |p| std::fs::hard_link(path, p)) {
            Ok(link) => {
                pending().push(link.path().to_path_buf());
                let registered = Pending(link.path().to_path_buf());
                Before::Kept(link, registered)
            }
            Err(_) => Before::Unkept,
        }
    }

    /// Puts the old state of `path` back after its new file was renamed into place.
    fn restore(self, path: &Path) {
        match self {
            Before::Absent => {
                let _ = std::fs::remove_file(path);
            }
            // Should the rename back fail too, the old file stays under its hidden name rather
            // than go with the link.
            Before::Kept(link, _registered) => {
                if let Err(e) = link.persist(path) {
                    let _ = e.file.keep();
                }
            }
            Before::Unkept => {}
        }
    }
}

/// Encodes `img` as PNG into `path` atomically.
pub fn write_png_atomic(img: &image::RgbaImage, path: &Path) -> Result<()> {
    encode_png(img.as_raw(), img.width(), img.height(), path)?.commit()
}

/// Encodes `rgba` (8-bit RGBA, `width` x `height`) as PNG into a temporary beside `path`; `commit`
/// puts it in place (so several files can be written, then committed only if all succeeded).
/// Rows stream into the file in IDAT chunks as they are compressed, so a 16384 x 16384 frame is
/// held once (the frame), not again as its compressed image.
pub fn encode_png(rgba: &[u8], width: u32, height: u32, path: &Path) -> Result<AtomicFile> {
    let mut out = AtomicFile::new(path, ".png.tmp")?;
    let mut buf = std::io::BufWriter::new(out.file());
    write_png(&mut buf, rgba, width, height)
        .and_then(|()| buf.flush().map_err(Into::into))
        .with_context(|| format!("cannot write {}", path.display()))?;
    drop(buf);
    Ok(out)
}

/// `rgba` as a PNG into `w`, streamed (a file's or standard output's writer).
pub fn write_png(w: &mut impl Write, rgba: &[u8], width: u32, height: u32) -> Result<()> {
    let mut encoder = png::Encoder::new(w, width, height);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Eight);
    // What image's PngEncoder chooses by default (fdeflate): zlib's level 6 was several times
    // slower for files about half the size (docs/kernel-speed.md has the figures).
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header().map_err(png_error)?;
    let mut stream = writer.stream_writer().map_err(png_error)?;
    stream.write_all(rgba)?;
    stream.finish().map_err(png_error)?;
    writer.finish().map_err(png_error)?;
    Ok(())
}

/// The png crate's error, with a failed write kept as the io::Error it is (so that a closed pipe
/// is seen as one: `cli::main` stops quietly on it).
fn png_error(e: png::EncodingError) -> anyhow::Error {
    match e {
        png::EncodingError::IoError(io) => io.into(),
        other => other.into(),
    }
}

/// Reads an image as 8-bit RGBA, however large: the image crate's default decoding limit (512
/// MiB) would refuse a 16384 x 16384 frame vkray itself wrote. What the host cannot hold is
/// refused before decoding, with the memory it would need.
pub fn read_rgba8(path: &Path) -> Result<image::RgbaImage> {
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("exr")) {
        return read_exr_rgba8(path);
    }
    let mut reader = image::ImageReader::open(path)?.with_guessed_format()?;
    let (w, h) = reader.into_dimensions()?;
    crate::render::host_memory::check_host_memory(
        w,
        h,
        crate::frame::Outputs::IMAGE,
        crate::render::host_memory::available(),
    )?;
    reader = image::ImageReader::open(path)?.with_guessed_format()?;
    reader.no_limits();
    Ok(reader.decode()?.into_rgba8())
}

/// An EXR (vkray's linear colour) as the 8-bit image vkray's PNG of it holds: each channel
/// quantised as the renderer quantises (`reference::output::pack_rgba8`), so `compare` of a PNG
/// and the EXR of one render finds them equal.
fn read_exr_rgba8(path: &Path) -> Result<image::RgbaImage> {
    use exr::prelude::*;
    let meta = exr::meta::MetaData::read_from_file(path, false)
        .with_context(|| format!("cannot read {} as EXR", path.display()))?;
    let size = meta.headers.first().map(|h| h.layer_size).context("an EXR without a layer")?;
    crate::render::host_memory::check_host_memory(
        size.width() as u32,
        size.height() as u32,
        crate::frame::Outputs { linear: true, ..crate::frame::Outputs::IMAGE },
        crate::render::host_memory::available(),
    )?;
    let read = read_first_rgba_layer_from_file(
        path,
        |size: Vec2<usize>, _: &RgbaChannels| (size.width(), vec![0u8; size.width() * size.height() * 4]),
        |(w, px): &mut (usize, Vec<u8>), at: Vec2<usize>, (r, g, b, _a): (f32, f32, f32, f32)| {
            let i = (at.y() * *w + at.x()) * 4;
            px[i..i + 4].copy_from_slice(&crate::reference::output::pack_rgba8([r, g, b], false));
        },
    )
    .with_context(|| format!("cannot read {} as EXR", path.display()))?;
    let size = read.layer_data.size;
    let (_, px) = read.layer_data.channel_data.pixels;
    image::RgbaImage::from_raw(size.width() as u32, size.height() as u32, px).context("an EXR of the size it says")
}
