//! `vkray compare`: how far two images are apart.

use crate::output::image_out::write_png_atomic;
use anyhow::{Context as _, Result};
use clap::Args;
use std::path::PathBuf;

#[derive(Args)]
pub struct CompareArgs {
    /// The first image (PNG or JPEG).
    a: PathBuf,
    /// The second image, of the same size.
    b: PathBuf,
    /// Write |a - b| amplified 16x here.
    #[arg(long)]
    diff: Option<PathBuf>,
}

pub fn run(a: CompareArgs) -> Result<()> {
    let CompareArgs { a, b, diff } = a;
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
    crate::cli::stdout::say(format_args!(
        "RMSE {:.4}/255, PSNR {:.2} dB, max abs {}/255, >1/255 {:.4}%, >2/255 {:.4}% of {} px",
        s.rmse,
        s.psnr(),
        s.max_abs,
        100.0 * s.share_over_1(),
        100.0 * s.share_over_2(),
        s.pixels
    ))?;
    if let Some(d) = diff {
        write_png_atomic(&crate::output::compare::diff_images(&ia, &ib), &d)?;
    }
    Ok(())
}
