//! The viewer: a winit window, its mouse and keyboard (and `--script`) requests, and when to
//! render at which quality. Everything runs on the event-loop thread: a preview frame (a quarter
//! of the pixels or fewer, kernel.rs) is rendered per batch of input events while the camera
//! moves, and the full-quality frame once input has stopped for REFINE_AFTER, a band of rows per
//! turn of the loop (kernel.rs REFINE_STEP), so neither a drag nor a key waits on a full frame:
//! input cancels the refine after at most one band. (A worker thread would not help: the device's
//! one queue runs a submission at a time, and one thread keeps the window and swapchain simple.)
//!
//! Over the 400 lines the project keeps to: the event loop and its state machine (input,
//! preview, refine, save, reload) read as one.

use super::input::{Action, ShadowSetting};
use super::kernel::{Kernels, Quality};
use super::options::ViewOptions;
use super::orbit::LookAt;
use super::reload::Watcher;
use super::script::Step;
use crate::frame::Frame;
use crate::gpu::context::PresentTarget;
use crate::gpu::presenter::Presenter;
use crate::gpu::{Context, ContextOptions};
use crate::render::backend::Precision;
use crate::scene::{CameraSpec, Scene};
use anyhow::{anyhow, Context as _, Result};
use raw_window_handle::{HasDisplayHandle, HasWindowHandle};
use std::collections::VecDeque;
use std::sync::Arc;
use std::time::{Duration, Instant};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, ControlFlow};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

/// How long input must stop before the full-quality frame replaces the preview.
const REFINE_AFTER: Duration = Duration::from_millis(150);
/// Pixels of wheel motion (touchpads) per wheel step.
const PIXELS_PER_STEP: f64 = 40.0;

/// The device, the window and what draws into it. Fields drop in order: the presenter and the
/// renderers before the context (which holds the surface), the window last.
struct Gfx {
    presenter: Presenter,
    kernels: Kernels,
    ctx: Arc<Context>,
    window: Window,
}

/// The image in the window.
struct Shown {
    frame: Frame,
    quality: Quality,
    took: Duration,
}

struct Script {
    steps: VecDeque<Step>,
    sleep_until: Option<Instant>,
    /// Reloads a `wait-reload` has already waited for.
    reloads_waited: u64,
}

#[derive(Default)]
struct Mouse {
    left: bool,
    right: bool,
    at: Option<(f64, f64)>,
}

pub struct Viewer {
    opts: ViewOptions,
    /// The last scene that loaded, as in its file, and with the flags and shadow setting applied.
    loaded: Scene,
    scene: Scene,
    shadows: ShadowSetting,
    precision: Precision,
    /// The camera the user moved to; None: the scene's own (moving, if it is animated).
    camera: Option<LookAt>,
    frame: u32,
    playing: bool,
    next_tick: Instant,
    gfx: Option<Gfx>,
    shown: Option<Shown>,
    /// A preview is due (the camera or the frame changed).
    preview_due: bool,
    /// A full frame is due now (a reload, a new setting), no preview first.
    full_due: bool,
    last_change: Instant,
    mouse: Mouse,
    /// The last reload's error, shown in the title until a reload succeeds.
    reload_error: Option<String>,
    watcher: Watcher,
    reloads: u64,
    script: Option<Script>,
    failure: Option<anyhow::Error>,
}

impl Viewer {
    pub fn new(opts: ViewOptions, loaded: Scene, scene: Scene, steps: Option<Vec<Step>>) -> Viewer {
        let watcher = Watcher::new(&opts.scene, Some(&loaded));
        let now = Instant::now();
        Viewer {
            precision: opts.precision,
            frame: opts.frame,
            opts,
            loaded,
            scene,
            shadows: ShadowSetting::Scene,
            camera: None,
            playing: false,
            next_tick: now,
            gfx: None,
            shown: None,
            preview_due: true,
            full_due: false,
            last_change: now,
            mouse: Mouse::default(),
            reload_error: None,
            watcher,
            reloads: 0,
            script: steps.map(|s| Script { steps: s.into(), sleep_until: None, reloads_waited: 0 }),
            failure: None,
        }
    }

    /// After the event loop: the first error, or a validation error seen.
    pub fn finish(mut self) -> Result<()> {
        self.close();
        match self.failure.take() {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }

    /// Destroys every Vulkan object (the device waits idle first) and then the window.
    fn close(&mut self) {
        if let Some(Gfx { presenter, kernels, ctx, window }) = self.gfx.take() {
            drop(presenter);
            drop(kernels);
            let errors = ctx.validation_errors();
            drop(ctx);
            drop(window);
            if errors > 0 && self.failure.is_none() {
                self.failure = Some(anyhow!("{errors} Vulkan validation error(s), printed above"));
            }
        }
    }

    fn fail(&mut self, event_loop: &ActiveEventLoop, e: anyhow::Error) {
        if self.failure.is_none() {
            self.failure = Some(e);
        }
        event_loop.exit();
    }

    fn open(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let (w, h) = (self.scene.settings.width, self.scene.settings.height);
        let attributes =
            Window::default_attributes().with_title("vkray").with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = event_loop.create_window(attributes).context("cannot open a window")?;
        let target = PresentTarget {
            display: window.display_handle().context("the window's display")?.as_raw(),
            window: window.window_handle().context("the window's handle")?.as_raw(),
        };
        let ctx = Context::new(&ContextOptions {
            device: self.opts.device.clone(),
            present: Some(target),
            // `--accel hw` (flag or scene block) traces through ray queries, as `vkray render` does.
            ray_query: self.scene.settings.accel.is_hardware(),
            env: self.opts.env.clone(),
            ..Default::default()
        })?;
        let presenter = Presenter::new(&ctx)?;
        let kernels = Kernels::new(&ctx, &self.scene, self.precision)?;
        self.gfx = Some(Gfx { presenter, kernels, ctx, window });
        Ok(())
    }

    /// The camera of the frame shown: the user's, or the scene's.
    fn camera_spec(&self) -> CameraSpec {
        match &self.camera {
            Some(c) => c.spec(),
            None => self.scene.camera_at(self.frame),
        }
    }

    fn look_at(&self) -> LookAt {
        self.camera.unwrap_or_else(|| LookAt::from_spec(&self.scene.camera_at(self.frame)))
    }

    /// Takes the moved camera, unless the move broke it (zoomed or panned to infinity).
    fn move_to(&mut self, camera: LookAt) {
        if camera.is_usable() {
            self.camera = Some(camera);
        }
    }

    fn changed(&mut self) {
        self.preview_due = true;
        self.last_change = Instant::now();
        // A refine under way is of the old camera or frame.
        if let Some(gfx) = &mut self.gfx {
            gfx.kernels.cancel_refine();
        }
    }

    /// One step of the full frame; shown once complete.
    fn refine(&mut self) -> Result<()> {
        let camera = self.camera_spec();
        let frame = self.frame;
        let Some(gfx) = &mut self.gfx else { return Ok(()) };
        if let Some((image, took)) = gfx.kernels.refine(&camera, frame)? {
            let size = gfx.window.inner_size();
            gfx.presenter.present(&image, (size.width, size.height))?;
            self.shown = Some(Shown { frame: image, quality: Quality::Full, took });
            self.update_title();
        }
        Ok(())
    }

    fn refining(&self) -> bool {
        self.gfx.as_ref().is_some_and(|g| g.kernels.refining())
    }

    /// Renders at `quality` and shows it.
    fn draw(&mut self, quality: Quality) -> Result<()> {
        let camera = self.camera_spec();
        let frame = self.frame;
        let Some(gfx) = &mut self.gfx else { return Ok(()) };
        let start = Instant::now();
        let image = gfx.kernels.render(quality, &camera, frame)?;
        let took = start.elapsed();
        let size = gfx.window.inner_size();
        gfx.presenter.present(&image, (size.width, size.height))?;
        self.shown = Some(Shown { frame: image, quality, took });
        self.update_title();
        Ok(())
    }

    /// Shows the last image again (an expose or a resize).
    fn redraw(&mut self) -> Result<()> {
        let (Some(gfx), Some(shown)) = (&mut self.gfx, &self.shown) else { return Ok(()) };
        let size = gfx.window.inner_size();
        gfx.presenter.present(&shown.frame, (size.width, size.height))
    }

    fn update_title(&self) {
        let Some(gfx) = &self.gfx else { return };
        let name = self
            .opts
            .scene
            .file_name()
            .map_or_else(|| self.opts.scene.display().to_string(), |n| n.to_string_lossy().into_owned());
        let title = match (&self.reload_error, &self.shown) {
            (Some(e), _) => format!("vkray — {e} — showing last good image"),
            (None, None) => format!("vkray — {name}"),
            (None, Some(s)) => {
                let quality = if s.quality == Quality::Full { "full" } else { "preview" };
                let precision = if self.precision == Precision::F64 { "f64" } else { "f32" };
                let mut t = format!(
                    "vkray — {name} — {:.1} ms — {}×{} ({quality}) — {precision} — {}",
                    s.took.as_secs_f64() * 1e3,
                    s.frame.width,
                    s.frame.height,
                    gfx.ctx.info.name
                );
                if self.scene.settings.animation.is_some() || self.frame != 0 {
                    t += &format!(" — frame {}{}", self.frame, if self.playing { " ▶" } else { "" });
                }
                match self.shadows.samples() {
                    None => {}
                    Some(0) => t += " — hard shadows",
                    Some(k) => t += &format!(" — shadows {k}×{k}"),
                }
                t
            }
        };
        gfx.window.set_title(&title);
    }

    /// Renderers for `scene` in `precision`; on success they, the scene and the precision are the
    /// viewer's, on failure nothing changes.
    fn rebuild(&mut self, scene: Scene, precision: Precision) -> Result<()> {
        if let Some(gfx) = &mut self.gfx {
            gfx.kernels = Kernels::new(&gfx.ctx, &scene, precision)?;
        }
        (self.scene, self.precision) = (scene, precision);
        self.full_due = true;
        Ok(())
    }

    /// `loaded` with the flags and the shadow setting applied.
    fn applied(&self, loaded: &Scene) -> Result<Scene> {
        let mut s = loaded.clone();
        (self.opts.apply)(&mut s, self.shadows.samples())?;
        Ok(s)
    }

    /// A watched file changed: load it again; a broken edit keeps the last good image.
    fn reload(&mut self) {
        self.reloads += 1;
        let attempt = (|| -> Result<(Scene, Scene)> {
            let loaded = crate::scene::load_scene_warning(&self.opts.scene)?;
            let scene = self.applied(&loaded)?;
            Ok((loaded, scene))
        })();
        let result = attempt.and_then(|(loaded, scene)| self.rebuild(scene, self.precision).map(|()| loaded));
        match result {
            Ok(loaded) => {
                self.watcher.follow(&self.opts.scene, &loaded);
                self.loaded = loaded;
                self.reload_error = None;
                eprintln!("vkray view: reloaded {}", self.opts.scene.display());
            }
            Err(e) => {
                let message = format!("{e:#}");
                if self.reload_error.as_ref() != Some(&message) {
                    eprintln!("vkray view: {message} — showing last good image");
                }
                self.reload_error = Some(message);
                self.update_title();
            }
        }
    }

    /// The full-quality frame, rendered first where the window shows a preview.
    fn full_frame(&mut self) -> Result<&Frame> {
        let stale = self.preview_due || self.full_due || self.refining();
        if self.shown.as_ref().is_none_or(|s| s.quality != Quality::Full) || stale {
            self.draw(Quality::Full)?;
            self.preview_due = false;
            self.full_due = false;
        }
        self.shown.as_ref().map(|s| &s.frame).context("no frame to save yet: the window is not open")
    }

    fn save(&mut self) -> Result<()> {
        let dir = self.opts.save_dir.clone();
        let frame_number = self.frame;
        let frame = self.full_frame()?;
        let path = (0..).map(|i| dir.join(format!("view-{i:04}.png"))).find(|p| !p.exists()).expect("an unused name");
        // The encoder and atomic write `vkray render` uses: the same file for the same frame.
        crate::output::image_out::encode_png(&frame.rgba8, frame.width, frame.height, &path)?.commit()?;
        eprintln!("vkray view: saved {} ({}x{}, frame {frame_number})", path.display(), frame.width, frame.height);
        Ok(())
    }

    fn act(&mut self, event_loop: &ActiveEventLoop, action: Action) {
        let height = self.gfx.as_ref().map_or(self.scene.settings.height, |g| g.window.inner_size().height);
        let result = match action {
            Action::Orbit { dx, dy } => {
                let mut c = self.look_at();
                c.orbit(dx, dy);
                self.move_to(c);
                Ok(())
            }
            Action::Pan { dx, dy } => {
                let mut c = self.look_at();
                c.pan(dx, dy, height);
                self.move_to(c);
                Ok(())
            }
            Action::Zoom(steps) => {
                let mut c = self.look_at();
                c.zoom(steps);
                self.move_to(c);
                Ok(())
            }
            Action::Frame(n) => {
                self.frame = n;
                Ok(())
            }
            Action::Step(by) => {
                self.frame = self.stepped(by);
                Ok(())
            }
            Action::TogglePlay => {
                self.playing = !self.playing;
                self.next_tick = Instant::now();
                Ok(())
            }
            Action::ResetCamera => {
                self.camera = None;
                Ok(())
            }
            Action::Save => self.save(),
            Action::PrintCamera => {
                use std::io::Write;
                let block = self.look_at().json_block();
                let mut out = std::io::stdout().lock();
                writeln!(out, "{block}").and_then(|_| out.flush()).context("writing the camera to stdout")
            }
            Action::TogglePrecision => {
                let other = if self.precision == Precision::F32 { Precision::F64 } else { Precision::F32 };
                self.rebuild(self.scene.clone(), other)
            }
            Action::Shadows(k) => match ShadowSetting::from_key(k) {
                Some(setting) => {
                    let before = std::mem::replace(&mut self.shadows, setting);
                    let r = self.applied(&self.loaded).and_then(|s| self.rebuild(s, self.precision));
                    if r.is_err() {
                        self.shadows = before;
                    }
                    r
                }
                None => Ok(()),
            },
            Action::Quit => {
                event_loop.exit();
                Ok(())
            }
        };
        match action {
            Action::Orbit { .. }
            | Action::Pan { .. }
            | Action::Zoom(_)
            | Action::Frame(_)
            | Action::Step(_)
            | Action::ResetCamera => self.changed(),
            Action::TogglePlay => self.update_title(),
            _ => {}
        }
        if let Err(e) = result {
            match action {
                // A setting the device cannot take (f64 without shaderFloat64) or a file that
                // cannot be written is reported; the viewer goes on.
                Action::TogglePrecision | Action::Shadows(_) | Action::Save | Action::PrintCamera => {
                    eprintln!("vkray view: {e:#}")
                }
                _ => self.fail(event_loop, e),
            }
        }
    }

    /// The frame `by` frames on, within the animation's frames when it has them.
    fn stepped(&self, by: i32) -> u32 {
        match self.scene.settings.animation {
            Some(a) => (self.frame as i64 + by as i64).rem_euclid(a.frames as i64) as u32,
            None => self.frame.saturating_add_signed(by),
        }
    }

    /// The next script step, if one is due; None while it sleeps or waits for a reload, or when
    /// there is no script.
    fn next_step(&mut self, now: Instant) -> Option<Option<Action>> {
        let reloads = self.reloads;
        let frame = self.frame;
        let script = self.script.as_mut()?;
        loop {
            if let Some(t) = script.sleep_until {
                if now < t {
                    return None;
                }
                script.sleep_until = None;
            }
            match script.steps.front() {
                // The script is over: quit.
                None => return Some(Some(Action::Quit)),
                Some(Step::WaitReload) => {
                    if reloads <= script.reloads_waited {
                        return None;
                    }
                    script.reloads_waited += 1;
                    script.steps.pop_front();
                }
                Some(Step::WaitFrame(n)) => {
                    if frame < *n {
                        return None;
                    }
                    script.steps.pop_front();
                }
                Some(Step::Sleep(d)) => {
                    script.sleep_until = Some(now + *d);
                    script.steps.pop_front();
                }
                Some(Step::Do(a)) => {
                    let a = *a;
                    script.steps.pop_front();
                    return Some(Some(a));
                }
            }
        }
    }

    /// One turn of the loop after its events: reload, script, playback, then render.
    fn tick(&mut self, event_loop: &ActiveEventLoop) -> Result<()> {
        let now = Instant::now();
        if self.watcher.changed(now) {
            self.reload();
        }
        if let Some(Some(action)) = self.next_step(now) {
            self.act(event_loop, action);
        }
        if self.playing && now >= self.next_tick {
            let fps = self.scene.settings.animation.map_or(30.0, |a| a.fps);
            self.next_tick = now + Duration::from_secs_f64(1.0 / fps);
            self.frame = self.stepped(1);
            self.changed();
        }
        // The full frame comes a band of rows per turn (kernel.rs REFINE_STEP), so input that
        // arrives meanwhile is handled after one band, not a whole frame.
        if self.full_due {
            // A rebuild made new renderers: no refine is under way.
            self.full_due = false;
            self.preview_due = false;
            self.refine()?;
        } else if self.preview_due {
            self.preview_due = false;
            self.draw(Quality::Preview)?;
        } else if self.refining()
            || (self.shown.as_ref().is_some_and(|s| s.quality == Quality::Preview)
                && now.duration_since(self.last_change) >= REFINE_AFTER)
        {
            self.refine()?;
        }
        Ok(())
    }

    /// When the loop must wake next, with nothing happening.
    fn wake_at(&self) -> Option<Instant> {
        if self.preview_due || self.full_due || self.refining() {
            return None;
        }
        let mut at = self.watcher.deadline();
        if self.shown.as_ref().is_some_and(|s| s.quality == Quality::Preview) {
            at = at.min(self.last_change + REFINE_AFTER);
        }
        if self.playing {
            at = at.min(self.next_tick);
        }
        if let Some(s) = &self.script {
            match (s.sleep_until, s.steps.front()) {
                (Some(t), _) => at = at.min(t),
                (None, Some(Step::WaitReload | Step::WaitFrame(_))) => {}
                (None, _) => return None,
            }
        }
        Some(at)
    }

    fn key(&mut self, event_loop: &ActiveEventLoop, key: &Key) {
        let name = match key {
            Key::Named(NamedKey::Space) => "space".to_string(),
            Key::Named(NamedKey::ArrowLeft) => "left".to_string(),
            Key::Named(NamedKey::ArrowRight) => "right".to_string(),
            Key::Named(NamedKey::Escape) => "escape".to_string(),
            Key::Character(c) => c.to_lowercase(),
            _ => return,
        };
        if let Some(a) = Action::for_key(&name) {
            self.act(event_loop, a);
        }
    }
}

impl ApplicationHandler for Viewer {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_none() && self.failure.is_none() {
            if let Err(e) = self.open(event_loop) {
                self.fail(event_loop, e);
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(_) => {
                if let Some(g) = &mut self.gfx {
                    g.presenter.resized();
                    g.window.request_redraw();
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.redraw() {
                    self.fail(event_loop, e);
                }
            }
            WindowEvent::KeyboardInput { event, .. } if event.state == ElementState::Pressed => {
                // Held arrows step on; other keys act once per press.
                let steps = matches!(event.logical_key, Key::Named(NamedKey::ArrowLeft | NamedKey::ArrowRight));
                if !event.repeat || steps {
                    self.key(event_loop, &event.logical_key);
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                let down = state == ElementState::Pressed;
                match button {
                    MouseButton::Left => self.mouse.left = down,
                    MouseButton::Right => self.mouse.right = down,
                    _ => {}
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let at = (position.x, position.y);
                if let Some(was) = self.mouse.at {
                    let (dx, dy) = (at.0 - was.0, at.1 - was.1);
                    if self.mouse.left {
                        self.act(event_loop, Action::Orbit { dx, dy });
                    } else if self.mouse.right {
                        self.act(event_loop, Action::Pan { dx, dy });
                    }
                }
                self.mouse.at = Some(at);
            }
            WindowEvent::CursorLeft { .. } => self.mouse.at = None,
            WindowEvent::MouseWheel { delta, .. } => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y as f64,
                    MouseScrollDelta::PixelDelta(p) => p.y / PIXELS_PER_STEP,
                };
                self.act(event_loop, Action::Zoom(steps));
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, event_loop: &ActiveEventLoop) {
        if self.gfx.is_none() || event_loop.exiting() {
            return;
        }
        if let Err(e) = self.tick(event_loop) {
            self.fail(event_loop, e);
            return;
        }
        event_loop.set_control_flow(match self.wake_at() {
            Some(t) => ControlFlow::WaitUntil(t),
            None => ControlFlow::Poll,
        });
    }

    fn exiting(&mut self, _event_loop: &ActiveEventLoop) {
        self.close();
    }
}
