//! `vkray compare`: how far two images are apart.

use crate::frame::{Frame, Outputs};
use crate::output::image_format::{ImageFormat, ImageTarget};
use anyhow::{Context as _, Result};
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct CompareArgs {
    /// The first image (PNG, JPEG, or an EXR of vkray's linear colour, compared as its PNG).
    a: PathBuf,
    /// The second image, of the same size.
    b: PathBuf,
    /// Write |a - b| amplified 16x here: .png, .jpg/.jpeg, or - (a PNG on standard output; the
    /// statistics then go to stderr).
    #[arg(long)]
    diff: Option<PathBuf>,
}

pub fn run(a: CompareArgs) -> Result<()> {
    let CompareArgs { a, b, diff } = a;
    // The diff's target is checked before anything is read: by its name, as `render -o` is.
    let diff = diff.map(|d| -> Result<ImageTarget> {
        let target = ImageTarget::from_path(&d, None).context("--diff")?;
        if let ImageTarget::File(p, ImageFormat::Exr) = &target {
            anyhow::bail!(
                "--diff {}: the diff is an 8-bit picture; name a .png or .jpg (or - for a PNG on standard output)",
                p.display()
            );
        }
        Ok(target)
    });
    let diff = diff.transpose()?;
    let open = |p: &PathBuf| -> Result<image::RgbaImage> {
        crate::output::image_out::read_rgba8(p).with_context(|| format!("{}: cannot read image", p.display()))
    };
    let (ia, ib) = (open(&a)?, open(&b)?);
    anyhow::ensure!(
        ia.dimensions() == ib.dimensions(),
        "{} is {}x{} but {} is {}x{}",
        a.display(),
        ia.width(),
        ia.height(),
        b.display(),
        ib.width(),
        ib.height()
    );
    let s = crate::output::compare::compare_images(&ia, &ib);
    let line = format!(
        "RMSE {:.4}/255, PSNR {:.2} dB, max abs {}/255, >1/255 {:.4}%, >2/255 {:.4}% of {} px",
        s.rmse,
        s.psnr(),
        s.max_abs,
        100.0 * s.share_over_1(),
        100.0 * s.share_over_2(),
        s.pixels
    );
    let Some(target) = diff else { return Ok(crate::cli::stdout::say(line)?) };
    let img = crate::output::compare::diff_images(&ia, &ib);
    let mut frame = Frame::empty(img.width(), img.height(), Outputs::IMAGE);
    frame.rgba8 = img.into_raw();
    match target {
        // Standard output holds the diff itself.
        ImageTarget::Stdout => {
            eprintln!("{line}");
            crate::output::image_format::write_stdout_png(&frame)
        }
        ImageTarget::File(path, format) => {
            crate::output::image_format::encode(&frame, format, &path)?.commit()?;
            Ok(crate::cli::stdout::say(line)?)
        }
    }
}
