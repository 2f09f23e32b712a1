//! Per-pixel debug outputs (`vkray render --aov object,depth,normal`): what the primary ray met,
//! written beside the image as OpenEXR, so both backends' values are kept exactly and can be
//! compared bit for bit. EXR rather than 16-bit PNG: depth is unbounded and normals are signed,
//! which a PNG could hold only through a chosen range and rounding, and object ids may pass 65,535.
//!
//! - `NAME.object.exr`: one u32 channel `object`, the scene object's index (4294967295 where the
//!   primary ray hit nothing).
//! - `NAME.depth.exr`: one f32 channel `Z` (the EXR name for depth), the distance from the eye
//!   along the pixel's (unit) camera ray; +inf where it hit nothing.
//! - `NAME.normal.exr`: f32 channels `R`, `G`, `B` = the normal's x, y, z in world space, turned
//!   towards the camera; 0 where the ray hit nothing.
//!
//! With `--spp` above 1 they are sample 0's. All are written atomically with the image: a failure
//! leaves none of them.

use crate::frame::{Frame, Outputs};
use crate::output::image_out::AtomicFile;
use anyhow::{Context as _, Result};
use exr::prelude::*;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Aov {
    Object,
    Depth,
    Normal,
}

impl Aov {
    pub fn name(self) -> &'static str {
        match self {
            Aov::Object => "object",
            Aov::Depth => "depth",
            Aov::Normal => "normal",
        }
    }

    /// Where it goes beside `image`: `out.png` → `out.depth.exr`.
    pub fn path(self, image: &Path) -> PathBuf {
        image.with_extension(format!("{}.exr", self.name()))
    }
}

/// The outputs a render must keep for `aovs`.
pub fn outputs(aovs: &[Aov]) -> Outputs {
    Outputs {
        object: aovs.contains(&Aov::Object),
        depth: aovs.contains(&Aov::Depth),
        normal: aovs.contains(&Aov::Normal),
        ..Outputs::IMAGE
    }
}

/// Encodes `aov` of `frame` into a temporary beside its path; `commit` puts it in place.
pub fn encode(frame: &Frame, aov: Aov, image: &Path) -> Result<AtomicFile> {
    let path = aov.path(image);
    let (w, h) = (frame.width as usize, frame.height as usize);
    let at = |p: Vec2<usize>| p.y() * w + p.x();
    let mut file = AtomicFile::new(&path, ".exr.tmp")?;
    let out = std::io::BufWriter::new(file.file());
    let written = match aov {
        Aov::Object => {
            let object = &frame.object;
            anyhow::ensure!(object.len() == w * h, "the render kept no object output");
            let channels = SpecificChannels::build().with_channel("object").with_pixel_fn(|p| (object[at(p)],));
            Image::from_encoded_channels((w, h), Encoding::FAST_LOSSLESS, channels).write().to_buffered(out)
        }
        Aov::Depth => {
            let depth = &frame.depth;
            anyhow::ensure!(depth.len() == w * h, "the render kept no depth output");
            // The kernel's "no hit" distance is its INF, large but finite; the file says +inf.
            let none = crate::layout::real_constant("INF") as f32;
            let z = |p| {
                let d: f32 = depth[at(p)];
                (if d >= none { f32::INFINITY } else { d },)
            };
            let channels = SpecificChannels::build().with_channel("Z").with_pixel_fn(z);
            Image::from_encoded_channels((w, h), Encoding::FAST_LOSSLESS, channels).write().to_buffered(out)
        }
        Aov::Normal => {
            let normal = &frame.normal;
            anyhow::ensure!(normal.len() == w * h, "the render kept no normal output");
            let channels = SpecificChannels::rgb(|p: Vec2<usize>| {
                let [x, y, z] = normal[at(p)];
                (x, y, z)
            });
            Image::from_encoded_channels((w, h), Encoding::FAST_LOSSLESS, channels).write().to_buffered(out)
        }
    };
    written.with_context(|| format!("cannot write {}", path.display()))?;
    Ok(file)
}
