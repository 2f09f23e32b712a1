//! The CPU backend as a renderer that lives across frames: the flattened scene (its BVH built
//! once) and the thread pool it renders on.

use crate::flat::SceneData;
use crate::frame::{Frame, Outputs};
use crate::real::Real;
use crate::reference;
use crate::render::frame_renderer::FrameRenderer;
use crate::scene::CameraBasis;
use anyhow::Result;

pub struct CpuRenderer<R: Real> {
    data: SceneData<R>,
    pool: rayon::ThreadPool,
    outputs: Outputs,
}

impl<R: Real> CpuRenderer<R> {
    pub fn new(data: SceneData<R>, pool: rayon::ThreadPool, outputs: Outputs) -> Self {
        CpuRenderer { data, pool, outputs }
    }
}

impl<R: Real> FrameRenderer for CpuRenderer<R> {
    fn size(&self) -> (u32, u32) {
        (self.data.width, self.data.height)
    }

    fn outputs(&self) -> Outputs {
        self.outputs
    }

    fn set_camera(&mut self, camera: &CameraBasis) -> Result<()> {
        self.data.set_camera(camera);
        Ok(())
    }

    fn render_rows(&mut self, frame_number: u32, frame: &mut Frame, rows: u32) -> Result<bool> {
        self.data.frame = frame_number;
        let (data, pool, outputs) = (&self.data, &self.pool, self.outputs);
        pool.install(|| reference::render_rows(data, outputs, frame, rows));
        Ok(frame.height == data.height)
    }

    fn finish(&mut self, _frame_number: u32, _frame: &mut Frame) -> Result<usize> {
        Ok(0)
    }
}
