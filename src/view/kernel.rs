//! The renderers the viewer draws with: `vkray render`'s GPU renderer (the same kernel, the same
//! scene data), once at the full size and once at the preview size shown while the camera moves.

use crate::choices::Precision;
use crate::flat::SceneData;
use crate::frame::{Frame, Outputs};
use crate::gpu::open::{open_gpu, MakeRenderer};
use crate::gpu::Context;
use crate::render::frame_renderer::FrameRenderer;
use crate::scene::{CameraSpec, Scene};
use anyhow::Result;
use std::sync::Arc;
use std::time::{Duration, Instant};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quality {
    /// A reduced size (half the width and height, smaller where that is slow): while the camera
    /// moves.
    Preview,
    Full,
}

/// A preview slower than this is made smaller next time (to a quarter, then an eighth of each
/// side), one much faster larger again (up to half): a drag should get several frames a second.
const PREVIEW_BUDGET: Duration = Duration::from_millis(60);
const SMALLEST_PREVIEW: u32 = 8;

/// How long one step of a refine may take: the full frame is rendered a band of rows per turn of
/// the event loop, so input that arrives meanwhile waits at most one step, never a whole frame.
pub const REFINE_STEP: Duration = Duration::from_millis(40);

/// The rows of the next refine step after `rows` took `took`: as many as fit REFINE_STEP at that
/// pace, whole workgroup rows (8), at least 8.
fn next_step_rows(rows: u32, took: Duration, height: u32) -> u32 {
    let pace = took.as_secs_f64().max(1e-6) / rows as f64;
    let fit = (REFINE_STEP.as_secs_f64() / pace) as u32 / 8 * 8;
    fit.clamp(8, height.max(8))
}

/// A full frame being refined: its rows so far, the animation frame they are of, their time and
/// the size of the next step.
struct Refine {
    image: Frame,
    frame: u32,
    took: Duration,
    rows: u32,
}

/// The preview's size for a full size and a divisor: at least one pixel a side.
pub fn preview_size(width: u32, height: u32, divisor: u32) -> (u32, u32) {
    ((width / divisor).max(1), (height / divisor).max(1))
}

/// The divisor after a preview that took `took` at `divisor`.
fn next_divisor(divisor: u32, took: Duration) -> u32 {
    if took > PREVIEW_BUDGET && divisor < SMALLEST_PREVIEW {
        divisor * 2
    } else if took * 5 < PREVIEW_BUDGET && divisor > 2 {
        divisor / 2
    } else {
        divisor
    }
}

/// As `vkray render` sets a frame's camera (backend::Source::render): the basis at its size.
fn aim(renderer: &mut dyn FrameRenderer, camera: &CameraSpec) -> Result<()> {
    let (w, h) = renderer.size();
    renderer.set_camera(&camera.basis(w, h))
}

/// One scene's renderers: at the full size and at the preview's.
pub struct Kernels {
    make: MakeRenderer,
    full: Box<dyn FrameRenderer>,
    preview: Box<dyn FrameRenderer>,
    divisor: u32,
    refining: Option<Refine>,
}

impl Kernels {
    /// Flattens `scene` (its settings final: size, soft shadows) and uploads it once for both.
    pub fn new(ctx: &Arc<Context>, scene: &Scene, precision: Precision) -> Result<Kernels> {
        // As `vkray render` opens it (gpu::open_gpu): flattened and on the device once.
        let (w, h) = (scene.settings.width, scene.settings.height);
        let make = match precision {
            Precision::F32 => open_gpu(ctx, SceneData::<f32>::new(scene, w, h), Outputs::IMAGE)?,
            Precision::F64 => open_gpu(ctx, SceneData::<f64>::new(scene, w, h), Outputs::IMAGE)?,
        };
        let full = make(w, h)?;
        let (pw, ph) = preview_size(w, h, 2);
        let preview = make(pw, ph)?;
        Ok(Kernels { make, full, preview, divisor: 2, refining: None })
    }

    pub fn render(&mut self, quality: Quality, camera: &CameraSpec, frame: u32) -> Result<Frame> {
        // A whole frame now replaces any refine under way (its camera may be another).
        self.refining = None;
        match quality {
            Quality::Full => {
                aim(&mut *self.full, camera)?;
                Ok(self.full.render(frame)?.0)
            }
            Quality::Preview => {
                let start = Instant::now();
                aim(&mut *self.preview, camera)?;
                let image = self.preview.render(frame)?.0;
                let divisor = next_divisor(self.divisor, start.elapsed());
                if divisor != self.divisor {
                    let (w, h) = self.full.size();
                    let (pw, ph) = preview_size(w, h, divisor);
                    self.preview = (self.make)(pw, ph)?;
                    self.divisor = divisor;
                }
                Ok(image)
            }
        }
    }

    /// One step (about REFINE_STEP) of refining the full frame; `Some` with the frame and its
    /// time once it is complete. The camera is read when a refine starts: a caller whose camera
    /// changes calls `cancel_refine` (or `render`) first.
    pub fn refine(&mut self, camera: &CameraSpec, frame: u32) -> Result<Option<(Frame, Duration)>> {
        let (w, h) = self.full.size();
        let mut r = match self.refining.take() {
            Some(r) if r.frame == frame => r,
            _ => {
                aim(&mut *self.full, camera)?;
                Refine {
                    image: Frame::with_room(w, h, Outputs::IMAGE),
                    frame,
                    took: Duration::ZERO,
                    rows: (h / 8).max(8),
                }
            }
        };
        let start = Instant::now();
        let complete = self.full.render_rows(frame, &mut r.image, r.rows)?;
        if complete {
            self.full.finish(frame, &mut r.image)?;
        }
        let took = start.elapsed();
        r.took += took;
        if complete {
            return Ok(Some((r.image, r.took)));
        }
        r.rows = next_step_rows(r.rows, took, h);
        self.refining = Some(r);
        Ok(None)
    }

    pub fn refining(&self) -> bool {
        self.refining.is_some()
    }

    pub fn cancel_refine(&mut self) {
        self.refining = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_refine_step_takes_what_fits_its_time() {
        let ms = Duration::from_millis;
        assert_eq!(next_step_rows(80, ms(80), 600), 40, "half the rows at twice the time");
        assert_eq!(next_step_rows(80, ms(10), 600), 320);
        assert_eq!(next_step_rows(80, ms(10), 100), 100, "never more than the frame");
        assert_eq!(next_step_rows(8, ms(500), 600), 8, "at least a workgroup row");
        assert_eq!(next_step_rows(64, ms(30), 600) % 8, 0, "whole workgroup rows");
    }

    #[test]
    fn a_slow_preview_gets_smaller_and_a_fast_one_larger() {
        let ms = Duration::from_millis;
        assert_eq!(next_divisor(2, ms(100)), 4);
        assert_eq!(next_divisor(8, ms(100)), 8, "an eighth of each side at most");
        assert_eq!(next_divisor(4, ms(30)), 4);
        assert_eq!(next_divisor(4, ms(5)), 2);
        assert_eq!(next_divisor(2, ms(1)), 2, "half of each side at least");
        assert_eq!(preview_size(801, 601, 8), (100, 75));
        assert_eq!(preview_size(3, 1, 2), (1, 1));
    }
}
