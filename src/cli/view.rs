//! `vkray view`: the command line of src/view.

use super::render_flags::RenderFlags;
use crate::render::backend::BackendChoice;
use anyhow::{bail, Result};
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ViewArgs {
    /// Scene file (COS 426 JSON), watched: an edit (of it or its OBJ files) re-renders.
    scene: PathBuf,
    /// Folder where `s` saves view-NNNN.png (the first unused number).
    #[arg(long, default_value = ".")]
    save_dir: PathBuf,
    /// Requests to run, one a line (orbit DX DY, pan DX DY, zoom STEPS, frame N, key K,
    /// wait-reload, wait-frame N, sleep MS, quit); the viewer quits after the last.
    #[arg(long)]
    script: Option<PathBuf>,
    /// Animation frame shown first.
    #[arg(long, default_value_t = 0)]
    frame: u32,
    #[command(flatten)]
    flags: RenderFlags,
}

pub fn run(a: ViewArgs, env: &crate::settings::EnvSettings) -> Result<()> {
    if a.flags.backend == Some(BackendChoice::Cpu) {
        bail!("vkray view draws with the GPU kernel (lavapipe, a CPU Vulkan driver, counts); --backend cpu is for render and animate");
    }
    let flags = a.flags.clone();
    let apply = move |s: &mut crate::scene::Scene, shadows: Option<u32>| {
        let mut f = flags.clone();
        if let Some(k) = shadows {
            f.soft_shadows = Some((k, None));
        }
        f.apply(s)
    };
    crate::view::run(crate::view::ViewOptions {
        scene: a.scene,
        apply: Box::new(apply),
        precision: a.flags.precision.unwrap_or(crate::render::backend::Precision::F32),
        device: a.flags.device.clone(),
        script: a.script,
        save_dir: a.save_dir,
        frame: a.frame,
        env: env.clone(),
    })
}
