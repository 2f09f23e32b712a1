//! Shared test helpers: the GPU context (validation on), CI rules, scene discovery.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::sync::Arc;
use vkray::gpu::{Context, ContextOptions, NoDevice};

pub fn in_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true")
}

/// A validated GPU context; None (a skip, with the reason) when no Vulkan device exists outside CI.
/// Under CI=true a missing device fails the test instead.
pub fn gpu() -> Option<Arc<Context>> {
    gpu_with(false)
}

/// As `gpu`, optionally forcing staging copies (the discrete-GPU memory path).
pub fn gpu_with(force_staging: bool) -> Option<Arc<Context>> {
    let opts = ContextOptions { validation: true, device: std::env::var("VKRAY_TEST_DEVICE").ok(), force_staging };
    match Context::new(&opts) {
        Ok(ctx) => Some(ctx),
        Err(e) if e.downcast_ref::<NoDevice>().is_some() && !in_ci() => {
            eprintln!("SKIPPED (no Vulkan device; CI=true would fail): {e}");
            None
        }
        Err(e) => panic!("GPU test needs a Vulkan device with validation layers: {e:#}"),
    }
}

pub fn project() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `../shared/cos426` (or VKRAY_COS426_DIR); None with a message when absent outside CI.
pub fn cos426_dir() -> Option<PathBuf> {
    let dir =
        std::env::var_os("VKRAY_COS426_DIR").map(PathBuf::from).unwrap_or_else(|| project().join("../shared/cos426"));
    if dir.is_dir() {
        return Some(dir);
    }
    assert!(!in_ci(), "COS 426 scenes not found at {} (set VKRAY_COS426_DIR)", dir.display());
    eprintln!("SKIPPED: COS 426 scenes not found at {} (set VKRAY_COS426_DIR)", dir.display());
    None
}

/// Every `*.json` under `dir`, recursively, sorted.
pub fn scenes_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = vec![];
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "json") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

pub fn out_dir(name: &str) -> PathBuf {
    let d = project().join("target/test-output").join(name);
    std::fs::create_dir_all(&d).unwrap();
    d
}
