//! What a renderer that lives across frames does, whichever backend and precision it is: the GPU
//! kernel (`gpu::Renderer<f32 | f64>`) or the CPU reference (`cpu_renderer::CpuRenderer<f32 |
//! f64>`). The backend and precision are chosen once, where one is made (`backend::Source`,
//! `view::kernel`); `render`, `animate`, `bench` and `view` drive it through this trait alone
//! (kajiya's habit: one renderer object per scene that every front end drives).

use crate::frame::{Frame, Outputs};
use crate::scene::CameraBasis;
use anyhow::Result;

pub trait FrameRenderer {
    /// The image size it renders (the camera's basis depends on it).
    fn size(&self) -> (u32, u32);

    /// The outputs each frame holds beside its 8-bit colour.
    fn outputs(&self) -> Outputs;

    /// Points the camera: `camera` is a basis for this renderer's size (`CameraSpec::basis`).
    fn set_camera(&mut self, camera: &CameraBasis) -> Result<()>;

    /// The next `rows` rows (at most the rest) of animation frame `frame_number` into `frame`, a
    /// frame of this renderer's size and outputs being built top to bottom. Returns whether the
    /// frame has all its rows; then `finish` completes it.
    fn render_rows(&mut self, frame_number: u32, frame: &mut Frame, rows: u32) -> Result<bool>;

    /// Completes a frame `render_rows` filled; returns how many pixels the CPU finished for a
    /// device that left them (a truncating lavapipe's loop cap), or an error where a device left
    /// pixels unwritten that nothing can finish.
    fn finish(&mut self, frame_number: u32, frame: &mut Frame) -> Result<usize>;

    /// A whole frame, and how many of its pixels the CPU finished.
    fn render(&mut self, frame_number: u32) -> Result<(Frame, usize)> {
        let (w, h) = self.size();
        let mut frame = Frame::with_room(w, h, self.outputs());
        self.render_rows(frame_number, &mut frame, h)?;
        let finished = self.finish(frame_number, &mut frame)?;
        Ok((frame, finished))
    }
}
