//! Image comparison: the statistics the parity tests and `vkray compare` report.

use crate::frame::Frame;
use image::RgbaImage;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub pixels: usize,
    /// Pixels with some channel off by more than 1/255 and 2/255.
    pub over_1: usize,
    pub over_2: usize,
    pub max_abs: u8,
    /// Root mean square error over all RGB channels, in 1/255 units.
    pub rmse: f64,
    /// Pixels whose primary object differs (0 when comparing plain images).
    pub object_mismatch: usize,
}

impl Stats {
    pub fn share_over_1(&self) -> f64 {
        self.over_1 as f64 / self.pixels as f64
    }

    pub fn share_over_2(&self) -> f64 {
        self.over_2 as f64 / self.pixels as f64
    }

    /// Peak signal-to-noise ratio in dB (infinite for identical images).
    pub fn psnr(&self) -> f64 {
        20.0 * (255.0 / self.rmse).log10()
    }
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} px: >1/255 {:.3}%, >2/255 {:.3}%, max {}/255, RMSE {:.3}/255, primary object differs {:.3}%",
            self.pixels,
            100.0 * self.share_over_1(),
            100.0 * self.share_over_2(),
            self.max_abs,
            self.rmse,
            100.0 * self.object_mismatch as f64 / self.pixels as f64
        )
    }
}

/// Per-pixel RGB statistics of two images of the same size (alpha ignored).
pub fn compare_images(a: &RgbaImage, b: &RgbaImage) -> Stats {
    assert_eq!(a.dimensions(), b.dimensions(), "images differ in size");
    let mut s = Stats {
        pixels: (a.width() * a.height()) as usize,
        over_1: 0,
        over_2: 0,
        max_abs: 0,
        rmse: 0.0,
        object_mismatch: 0,
    };
    let mut sq = 0.0;
    for (pa, pb) in a.pixels().zip(b.pixels()) {
        let mut d = 0;
        for i in 0..3 {
            let e = pa.0[i].abs_diff(pb.0[i]);
            d = d.max(e);
            sq += (e as f64) * (e as f64);
        }
        s.max_abs = s.max_abs.max(d);
        s.over_1 += usize::from(d > 1);
        s.over_2 += usize::from(d > 2);
    }
    s.rmse = (sq / (3.0 * s.pixels as f64)).sqrt();
    s
}

/// As `compare_images` on the quantised frames, plus the primary-object disagreement.
/// Both frames must hold the object output (`Outputs::object`).
pub fn compare_frames(a: &Frame, b: &Frame) -> Stats {
    assert!(
        a.object.len() == a.rgba8.len() / 4 && b.object.len() == b.rgba8.len() / 4,
        "compare_frames needs the object output of both frames"
    );
    let mut s = compare_images(&a.to_rgba8(), &b.to_rgba8());
    s.object_mismatch = a.object.iter().zip(&b.object).filter(|(x, y)| x != y).count();
    s
}

/// |a - b| per channel, amplified 16x, so small differences are visible.
pub fn diff_images(a: &RgbaImage, b: &RgbaImage) -> RgbaImage {
    let mut out = RgbaImage::new(a.width(), a.height());
    for ((pa, pb), po) in a.pixels().zip(b.pixels()).zip(out.pixels_mut()) {
        for i in 0..3 {
            po.0[i] = pa.0[i].abs_diff(pb.0[i]).saturating_mul(16);
        }
        po.0[3] = 255;
    }
    out
}

pub fn diff_image(a: &Frame, b: &Frame) -> RgbaImage {
    diff_images(&a.to_rgba8(), &b.to_rgba8())
}
