//! Image comparison: the statistics the parity tests and `vkray compare` report.

use crate::image_out::{quantize, Frame};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    pub pixels: usize,
    /// Pixels with some channel off by more than 1/255 and 2/255 (after quantisation).
    pub over_1: usize,
    pub over_2: usize,
    pub max_abs: u8,
    pub rmse: f64,
    /// Pixels whose primary object differs.
    pub object_mismatch: usize,
}

impl Stats {
    pub fn share_over_2(&self) -> f64 {
        self.over_2 as f64 / self.pixels as f64
    }
}

impl std::fmt::Display for Stats {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} px: >1/255 {:.3}%, >2/255 {:.3}%, max {}/255, RMSE {:.3}/255, primary object differs {:.3}%",
            self.pixels,
            100.0 * self.over_1 as f64 / self.pixels as f64,
            100.0 * self.share_over_2(),
            self.max_abs,
            self.rmse,
            100.0 * self.object_mismatch as f64 / self.pixels as f64
        )
    }
}

pub fn compare_frames(a: &Frame, b: &Frame) -> Stats {
    assert_eq!((a.width, a.height), (b.width, b.height), "frames differ in size");
    let mut s = Stats { pixels: a.color.len(), over_1: 0, over_2: 0, max_abs: 0, rmse: 0.0, object_mismatch: 0 };
    let mut sq = 0.0;
    for (ca, cb) in a.color.iter().zip(&b.color) {
        let d = (0..3).map(|i| quantize(ca[i]).abs_diff(quantize(cb[i]))).max().unwrap_or(0);
        for i in 0..3 {
            let e = quantize(ca[i]) as f64 - quantize(cb[i]) as f64;
            sq += e * e;
        }
        s.max_abs = s.max_abs.max(d);
        s.over_1 += usize::from(d > 1);
        s.over_2 += usize::from(d > 2);
    }
    s.rmse = (sq / (3.0 * s.pixels as f64)).sqrt();
    s.object_mismatch = a.object.iter().zip(&b.object).filter(|(x, y)| x != y).count();
    s
}

/// |a - b| per channel, amplified 16x, so small differences are visible.
pub fn diff_image(a: &Frame, b: &Frame) -> image::RgbaImage {
    let (ia, ib) = (a.to_rgba8(), b.to_rgba8());
    let mut out = image::RgbaImage::new(a.width, a.height);
    for ((pa, pb), po) in ia.pixels().zip(ib.pixels()).zip(out.pixels_mut()) {
        for i in 0..3 {
            po.0[i] = pa.0[i].abs_diff(pb.0[i]).saturating_mul(16);
        }
        po.0[3] = 255;
    }
    out
}
