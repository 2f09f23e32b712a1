//! A `VkPipelineCache` kept on disk between runs, one file per device (named by its
//! pipelineCacheUUID, which changes with the driver build). Pipeline creation dominates start-up;
//! drivers that compile ahead (NVIDIA, AMD, Intel) return their machine code through it. lavapipe
//! returns only the 32-byte header (measured on Mesa 22.3.6 and 25.0.7), relying on Mesa's own
//! disk cache instead, so there it costs a few file operations and saves nothing.
//!
//! Where: `EnvSettings::cache_dir` (src/settings.rs: `$VKRAY_CACHE_DIR`, else
//! `$XDG_CACHE_HOME/vkray`, else `~/.cache/vkray`); none (`VKRAY_CACHE_DIR=off`, no home, or a
//! library user's default) keeps it in memory only. The driver validates the data
//! (header, UUID); data it rejects is dropped and the cache starts empty. A failed save is a
//! warning, never an error: the render is already done.

use anyhow::{Context as _, Result};
use ash::vk;
use std::path::{Path, PathBuf};

pub struct PipelineCache {
    pub handle: vk::PipelineCache,
    /// The file it was loaded from and is saved to, and its bytes as loaded.
    file: Option<(PathBuf, Vec<u8>)>,
}

/// The file of the device whose pipelineCacheUUID is `uuid`.
pub fn cache_file(dir: &Path, uuid: &[u8; 16]) -> PathBuf {
    let hex: String = uuid.iter().map(|b| format!("{b:02x}")).collect();
    dir.join(format!("pipelines-{hex}.bin"))
}

impl PipelineCache {
    pub fn open(device: &ash::Device, uuid: &[u8; 16], dir: Option<&Path>) -> Result<PipelineCache> {
        let path = dir.map(|d| cache_file(d, uuid));
        // Bigger than any real cache: a file this large is not ours.
        const MOST: u64 = 256 << 20;
        let initial = path
            .as_ref()
            .filter(|p| std::fs::metadata(p).is_ok_and(|m| m.len() <= MOST))
            .and_then(|p| std::fs::read(p).ok())
            .unwrap_or_default();
        let create = |data: &[u8]| unsafe {
            device.create_pipeline_cache(&vk::PipelineCacheCreateInfo::default().initial_data(data), None)
        };
        // Data the driver refuses outright (it may also ignore it silently): start empty.
        let handle = create(&initial).or_else(|_| create(&[])).context("vkCreatePipelineCache")?;
        Ok(PipelineCache { handle, file: path.map(|p| (p, initial)) })
    }

    /// Writes the cache to its file if it changed (atomically; a failure is only reported).
    pub fn save(&self, device: &ash::Device) {
        let Some((path, initial)) = &self.file else { return };
        let Ok(data) = (unsafe { device.get_pipeline_cache_data(self.handle) }) else { return };
        if data.is_empty() || &data == initial {
            return;
        }
        let write = || -> Result<()> {
            if let Some(dir) = path.parent() {
                std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
            }
            let mut f = crate::output::image_out::AtomicFile::new(path, ".tmp")?;
            std::io::Write::write_all(f.file(), &data).with_context(|| format!("cannot write {}", path.display()))?;
            f.commit()
        };
        if let Err(e) = write() {
            eprintln!("vkray: warning: pipeline cache not saved: {e:#}");
        }
    }

    pub fn destroy(&self, device: &ash::Device) {
        unsafe { device.destroy_pipeline_cache(self.handle, None) };
    }
}
