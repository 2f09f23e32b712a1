//! What `vkray view` was asked for: the record the command line fills and the viewer reads.

use crate::render::backend::Precision;
use crate::scene::Scene;
use anyhow::Result;
use std::path::PathBuf;

/// Applies the command line's render flags to a freshly loaded scene, with a soft-shadow K (keys
/// 1-4; None: as the flags and the scene say) as `--soft-shadows K` would.
pub type ApplyFlags = Box<dyn Fn(&mut Scene, Option<u32>) -> Result<()>>;

/// What `vkray view` was asked for.
pub struct ViewOptions {
    pub scene: PathBuf,
    pub apply: ApplyFlags,
    pub precision: Precision,
    /// Vulkan device: an index from `vkray info` or part of its name.
    pub device: Option<String>,
    pub script: Option<PathBuf>,
    /// Where `s` saves view-NNNN.png.
    pub save_dir: PathBuf,
    /// The animation frame shown first.
    pub frame: u32,
    /// The environment's settings (src/settings.rs), for the device.
    pub env: crate::settings::EnvSettings,
}
