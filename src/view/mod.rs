//! `vkray view SCENE`: a window that shows the scene through the render kernel, with an orbiting
//! camera, animation playback, live reload and saving of the exact frame `vkray render` gives.
//!
//! - `app`: the window, its events and what each request does;
//! - `presenter`: the swapchain the frames are copied into (same device, same queue);
//! - `kernel`: the full-size and preview renderers;
//! - `orbit`: the camera's orbit, zoom and pan, and its `vkray.camera` block;
//! - `input`: the requests, and the keys that make them;
//! - `script`: `--script` files of requests (tests, demos);
//! - `reload`: watching the scene and its OBJ files.

mod app;
pub mod input;
mod kernel;
mod options;
pub mod orbit;
mod reload;
pub mod script;

use anyhow::{anyhow, Context as _, Result};
pub use options::{ApplyFlags, ViewOptions};

/// The message without a display; the test suite checks it.
pub const NO_DISPLAY: &str = "vkray view needs a display, and DISPLAY and WAYLAND_DISPLAY are unset; use 'vkray render SCENE -o OUT.png' to write an image";

fn has_display() -> bool {
    ["DISPLAY", "WAYLAND_DISPLAY", "WAYLAND_SOCKET"].iter().any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()))
}

pub fn run(opts: ViewOptions) -> Result<()> {
    // Bad input fails before a window opens, and before the display is asked for, so a bad path
    // is named the same way on every subcommand.
    let steps = opts.script.as_deref().map(script::read).transpose()?;
    let loaded = crate::scene::load_scene_warning(&opts.scene)?;
    let mut scene = loaded.clone();
    (opts.apply)(&mut scene, None)?;
    if !has_display() {
        anyhow::bail!(NO_DISPLAY);
    }
    let event_loop = winit::event_loop::EventLoop::new().map_err(|e| {
        // winit's text starts with the source location of its error; the reason follows it.
        let text = e.to_string();
        let reason = match text.split_once(": ") {
            Some((at, reason)) if at.starts_with("os error at ") => reason.to_string(),
            _ => text,
        };
        let display = std::env::var("WAYLAND_DISPLAY").or_else(|_| std::env::var("DISPLAY")).unwrap_or_default();
        anyhow!("cannot open the display {display}: {reason}; use 'vkray render SCENE -o OUT.png' to write an image")
    })?;
    let mut viewer = app::Viewer::new(opts, loaded, scene, steps);
    event_loop.run_app(&mut viewer).context("the window's event loop")?;
    viewer.finish()
}
