//! `vkray view` under Xvfb: the window opens on lavapipe with validation on, a `--script` drives the
//! real input handlers, and what it saves is what `vkray render` writes for the same camera.
//! Each test starts its own Xvfb; without Xvfb they skip (outside CI) or fail (CI=true).

mod common;

use common::{in_ci, project, text, vkray};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::atomic::{AtomicU32, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The test window: small, so lavapipe renders it in milliseconds.
const SIZE: [&str; 4] = ["--width", "160", "--height", "120"];
const WIDTH: usize = 160;
const HEIGHT: usize = 120;
const TIMEOUT: Duration = Duration::from_secs(60);

/// An Xvfb server, killed when dropped (a failing test included).
struct Xvfb {
    child: Child,
    display: String,
}

impl Drop for Xvfb {
    fn drop(&mut self) {
        // SIGTERM, so that it removes its lock file and socket; SIGKILL if it lingers.
        let _ = Command::new("kill").args(["-TERM", &self.child.id().to_string()]).status();
        let start = Instant::now();
        while self.child.try_wait().ok().flatten().is_none() {
            if start.elapsed() > Duration::from_secs(5) {
                let _ = self.child.kill();
                let _ = self.child.wait();
                break;
            }
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

static NEXT_DISPLAY: AtomicU32 = AtomicU32::new(0);

/// A fresh Xvfb; None (a skip) without Xvfb outside CI. Each server gets a display number never
/// used before in this process (from the process id, then counting), since a number handed
/// back by a server just stopped can race with its cleanup; one another process holds makes Xvfb
/// exit, and the next number is tried. `-displayfd 1` has it write its number to stdout once it
/// accepts connections.
fn xvfb() -> Option<Xvfb> {
    let base = 100 + (std::process::id() % 1000) * 32;
    for _ in 0..64 {
        let n = base + NEXT_DISPLAY.fetch_add(1, Ordering::SeqCst);
        let spawned = Command::new("Xvfb")
            .args([&format!(":{n}"), "-displayfd", "1", "-screen", "0", "1024x768x24", "-nolisten", "tcp"])
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn();
        let mut child = match spawned {
            Ok(c) => c,
            Err(e) => {
                assert!(!in_ci(), "Xvfb not found (apt-get install xvfb; .ci/run installs it): {e}");
                eprintln!("SKIPPED: Xvfb not found (apt-get install xvfb); CI=true would fail");
                return None;
            }
        };
        let mut out = child.stdout.take().unwrap();
        let server = Xvfb { child, display: format!(":{n}") };
        let mut ready = String::new();
        let mut byte = [0u8; 1];
        while out.read(&mut byte).unwrap_or(0) == 1 && byte[0] != b'\n' {
            ready.push(byte[0] as char);
        }
        // Ready by -displayfd, and then by a client's own connection: once (1 run in about 40 of
        // the suite) a viewer started right after the number arrived could not open the display.
        if ready.trim() == n.to_string() && accepts_clients(&server.display) {
            return Some(server);
        }
    }
    panic!("no Xvfb display could be started from :{base}");
}

/// Whether an X client (xwininfo) can connect to `display` within 10 s.
fn accepts_clients(display: &str) -> bool {
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(10) {
        let probe = Command::new("xwininfo").args(["-root", "-display", display]).output();
        match probe {
            Ok(o) if o.status.success() => return true,
            Ok(_) => std::thread::sleep(Duration::from_millis(50)),
            Err(e) => panic!("xwininfo (apt-get install x11-utils; .ci/run installs it): {e}"),
        }
    }
    false
}

/// A running viewer: its stderr collected on a thread, so the test can read it while it runs.
struct Viewer {
    child: Child,
    stdout: std::thread::JoinHandle<String>,
    stderr: Arc<Mutex<String>>,
    stderr_reader: std::thread::JoinHandle<()>,
}

impl Viewer {
    fn start(x: &Xvfb, scene: &Path, script: &str, dir: &Path) -> Viewer {
        let script_path = dir.join("script.txt");
        std::fs::write(&script_path, script).unwrap();
        let mut args: Vec<String> = vec!["view".into(), scene.display().to_string()];
        args.extend(SIZE.iter().map(|s| s.to_string()));
        args.extend(["--backend".into(), "gpu".into()]);
        args.extend(["--script".into(), script_path.display().to_string()]);
        args.extend(["--save-dir".into(), dir.display().to_string()]);
        let mut child = Command::new(env!("CARGO_BIN_EXE_vkray"))
            .args(&args)
            .current_dir(project())
            .env("DISPLAY", &x.display)
            .env_remove("WAYLAND_DISPLAY")
            .env("VKRAY_VALIDATION", "1")
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("run vkray view");
        let mut out = child.stdout.take().unwrap();
        let stdout = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = out.read_to_string(&mut s);
            s
        });
        let stderr = Arc::new(Mutex::new(String::new()));
        let mut err = child.stderr.take().unwrap();
        let collected = stderr.clone();
        let stderr_reader = std::thread::spawn(move || {
            let mut buf = [0u8; 4096];
            while let Ok(n) = err.read(&mut buf) {
                if n == 0 {
                    break;
                }
                collected.lock().unwrap().push_str(&String::from_utf8_lossy(&buf[..n]));
            }
        });
        Viewer { child, stdout, stderr, stderr_reader }
    }

    fn stderr(&self) -> String {
        self.stderr.lock().unwrap().clone()
    }

    fn running(&mut self) -> bool {
        self.child.try_wait().unwrap().is_none()
    }

    /// Waits until `ready` holds, failing with the viewer's stderr after TIMEOUT or if it exits.
    fn wait_for(&mut self, what: &str, ready: impl Fn(&Viewer) -> bool) {
        let start = Instant::now();
        while !ready(self) {
            assert!(self.running(), "vkray view exited while waiting for {what}:\n{}", self.stderr());
            assert!(start.elapsed() < TIMEOUT, "timed out waiting for {what}:\n{}", self.stderr());
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Waits for it to exit; asserts success with no validation error (the layer is on, close
    /// included); returns its stdout and stderr.
    fn finish(mut self) -> (String, String) {
        let start = Instant::now();
        while self.running() {
            if start.elapsed() > TIMEOUT {
                let _ = self.child.kill();
                panic!("vkray view did not quit:\n{}", self.stderr());
            }
            std::thread::sleep(Duration::from_millis(20));
        }
        let status = self.child.wait().unwrap();
        let stdout = self.stdout.join().unwrap();
        self.stderr_reader.join().unwrap();
        let stderr = self.stderr.lock().unwrap().clone();
        assert!(status.success(), "vkray view failed ({status}):\n{stdout}{stderr}");
        assert!(!stderr.contains("validation error"), "validation errors:\n{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        (stdout, stderr)
    }
}

/// The titles of the display's windows (xwininfo, from x11-utils).
fn titles(x: &Xvfb) -> String {
    let o = Command::new("xwininfo").args(["-root", "-tree", "-display", &x.display]).output();
    match o {
        Ok(o) => String::from_utf8_lossy(&o.stdout).into_owned(),
        Err(e) => panic!("xwininfo (x11-utils) is needed: {e}"),
    }
}

fn pixels(path: &Path) -> image::RgbaImage {
    vkray::output::image_out::read_rgba8(path).unwrap_or_else(|e| panic!("{}: {e:#}", path.display()))
}

/// `vkray render SCENE` at the test size on the GPU: its pixels.
fn render(scene: &Path, out: &Path) -> image::RgbaImage {
    let mut args = vec!["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--backend", "gpu"];
    args.extend(SIZE);
    let o = vkray(&args, &[]);
    assert!(o.status.success(), "{}", text(&o));
    pixels(out)
}

/// A fresh folder for one test, holding a copy of scenes/default.json.
fn workspace(name: &str) -> (PathBuf, PathBuf) {
    let dir = common::out_dir(&format!("view/{name}"));
    for e in std::fs::read_dir(&dir).unwrap() {
        let _ = std::fs::remove_file(e.unwrap().path());
    }
    let scene = dir.join("scene.json");
    std::fs::copy(project().join("scenes/default.json"), &scene).unwrap();
    (dir, scene)
}

/// Replaces the file in one step (a rename), as the viewer should see one edit, not a half-written
/// file; the new modification time is what the viewer polls for.
fn write_atomically(path: &Path, text: &str) {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

/// The scene text with its first coloured object's colour changed.
fn recoloured(scene: &str) -> String {
    let mut v: serde_json::Value = serde_json::from_str(scene).unwrap();
    let objects = v["objects"].as_array_mut().unwrap();
    let material = objects
        .iter_mut()
        .map(|o| &mut o["material"])
        .find(|m| m.get("color").is_some())
        .expect("an object with a colour");
    material["color"] = serde_json::json!([0.1, 0.9, 0.2]);
    serde_json::to_string_pretty(&v).unwrap()
}

fn saved(dir: &Path, i: u32) -> PathBuf {
    dir.join(format!("view-{i:04}.png"))
}

#[test]
fn the_saved_frame_is_what_render_gives_for_the_printed_camera() {
    let Some(x) = xvfb() else { return };
    let (dir, scene) = workspace("camera");
    let script = "orbit 40 -15\nzoom 2\npan 12 -7\norbit -5 25\nkey c\nkey s\nkey r\nkey s\n";
    let (stdout, _) = Viewer::start(&x, &scene, script, &dir).finish();
    let block = stdout.lines().find(|l| l.starts_with("\"camera\":")).unwrap_or_else(|| panic!("no camera:\n{stdout}"));
    // Pasted into the scene's vkray block.
    let camera: serde_json::Value = serde_json::from_str(&format!("{{{block}}}")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    let vkray_block = v.as_object_mut().unwrap().entry("vkray").or_insert(serde_json::json!({}));
    vkray_block["camera"] = camera["camera"].clone();
    let pasted = dir.join("pasted.json");
    std::fs::write(&pasted, serde_json::to_string_pretty(&v).unwrap()).unwrap();

    let viewed = pixels(&saved(&dir, 0));
    let rendered = render(&pasted, &dir.join("render.png"));
    assert_eq!(viewed.dimensions(), (WIDTH as u32, HEIGHT as u32));
    assert!(viewed.as_raw() == rendered.as_raw(), "the saved frame differs from vkray render of the printed camera");
    let unmoved = render(&scene, &dir.join("unmoved.png"));
    assert!(viewed.as_raw() != unmoved.as_raw(), "the script's moves did not move the camera");
    assert!(pixels(&saved(&dir, 1)).as_raw() == unmoved.as_raw(), "r did not restore the scene's camera");
}

/// `--accel hw` in the viewer traces through ray queries as `vkray render --accel hw` does (it
/// once failed: its context was made without them). Mesa 25's lavapipe has ray queries; a device
/// without them is a skip, which CI (Mesa 25) never takes.
#[test]
fn the_viewer_traces_through_ray_queries_with_accel_hw() {
    let Some(x) = xvfb() else { return };
    let (dir, scene) = workspace("accel-hw");
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    v.as_object_mut().unwrap().insert("vkray".into(), serde_json::json!({"accel": "hw"}));
    std::fs::write(&scene, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let has_rq = vkray::gpu::list_devices().unwrap_or_default().iter().any(|d| d.ray_query.supported());
    if !has_rq {
        common::skip("no Vulkan device with ray queries (lavapipe from Mesa 25 has them)");
        return;
    }
    let (_, stderr) = Viewer::start(&x, &scene, "key s\n", &dir).finish();
    let viewed = pixels(&saved(&dir, 0));
    let rendered = render(&scene, &dir.join("render.png"));
    assert!(
        viewed.as_raw() == rendered.as_raw(),
        "the viewer's --accel hw frame differs from vkray render's:\n{stderr}"
    );
}

/// An X window dump (xwd's format: a big-endian header, a colour map, then rows of pixels) as
/// RGB rows of `width` x `height` from the top-left corner.
fn xwd_corner(dump: &[u8], width: usize, height: usize) -> Vec<[u8; 3]> {
    let field = |i: usize| u32::from_be_bytes(dump[4 * i..4 * i + 4].try_into().unwrap()) as usize;
    let (header, bits_per_pixel, bytes_per_line, ncolors) = (field(0), field(11), field(12), field(19));
    let (byte_order, masks) = (field(7), [field(14), field(15), field(16)]);
    assert_eq!(bits_per_pixel, 32, "a 24-bit screen stores 32 bits a pixel");
    let data = &dump[header + 12 * ncolors..];
    let mut out = vec![];
    for y in 0..height {
        for x in 0..width {
            let b: [u8; 4] = data[y * bytes_per_line + 4 * x..][..4].try_into().unwrap();
            let p = if byte_order == 0 { u32::from_le_bytes(b) } else { u32::from_be_bytes(b) } as usize;
            out.push(masks.map(|m| ((p & m) >> m.trailing_zeros()) as u8));
        }
    }
    out
}

/// The display's top-left `size` pixels (xwd -root), taken again for up to 10 s until `ready`
/// holds; the last one either way. None (a skip) without xwd outside CI.
fn screenshot_until(x: &Xvfb, size: (usize, usize), ready: impl Fn(&[[u8; 3]]) -> bool) -> Option<Vec<[u8; 3]>> {
    let start = Instant::now();
    loop {
        let dump = match Command::new("xwd").args(["-root", "-silent", "-display", &x.display]).output() {
            Ok(d) => d,
            Err(e) => {
                assert!(!in_ci(), "xwd (x11-apps) is needed: {e}");
                eprintln!("SKIPPED: xwd not found (apt-get install x11-apps); CI=true would fail");
                return None;
            }
        };
        assert!(dump.status.success(), "xwd: {}", String::from_utf8_lossy(&dump.stderr));
        let shot = xwd_corner(&dump.stdout, size.0, size.1);
        if ready(&shot) || start.elapsed() > Duration::from_secs(10) {
            return Some(shot);
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

#[test]
fn a_screenshot_of_the_window_shows_the_scene() {
    let Some(x) = xvfb() else { return };
    let (dir, scene) = workspace("screenshot");
    // The script holds the window open until the test has its screenshot and touches the scene.
    let mut viewer = Viewer::start(&x, &scene, "key s\nwait-reload\n", &dir);
    viewer.wait_for("the first saved frame", |_| saved(&dir, 0).exists());
    let frame = pixels(&saved(&dir, 0));
    let off = |shot: &[[u8; 3]]| {
        shot.iter().zip(frame.pixels()).filter(|(s, f)| (0..3).any(|c| s[c].abs_diff(f.0[c]) > 2)).count()
    };
    // The present may reach the X server a moment after the file is written.
    let Some(shot) = screenshot_until(&x, (WIDTH, HEIGHT), |shot| off(shot) * 100 < shot.len()) else {
        let _ = viewer.child.kill();
        return;
    };
    let title = titles(&x);
    assert!(title.contains("vkray — scene.json — ") && title.contains(" ms — 160×120 (full) — f32 — "), "{title}");
    write_atomically(&scene, &std::fs::read_to_string(&scene).unwrap());
    viewer.finish();

    let flat: Vec<u8> = shot.iter().flat_map(|p| [p[0], p[1], p[2], 255]).collect();
    let crop = image::RgbaImage::from_raw(WIDTH as u32, HEIGHT as u32, flat).unwrap();
    vkray::output::image_out::write_png_atomic(&crop, &dir.join("screenshot.png")).unwrap();
    let off = off(&shot);
    let distinct: std::collections::HashSet<[u8; 3]> = shot.iter().copied().collect();
    assert!(distinct.len() > 50, "the window looks blank: {} colours", distinct.len());
    assert!(off * 100 < shot.len(), "{off} of {} window pixels differ from the saved frame", shot.len());
}

#[test]
fn an_edit_to_the_scene_is_rendered() {
    let Some(x) = xvfb() else { return };
    let (dir, scene) = workspace("reload");
    let mut viewer = Viewer::start(&x, &scene, "key s\nwait-reload\nkey s\n", &dir);
    viewer.wait_for("the first saved frame", |_| saved(&dir, 0).exists());
    let edited = recoloured(&std::fs::read_to_string(&scene).unwrap());
    write_atomically(&scene, &edited);
    let (_, stderr) = viewer.finish();
    assert!(stderr.contains("reloaded"), "{stderr}");

    let (before, after) = (pixels(&saved(&dir, 0)), pixels(&saved(&dir, 1)));
    assert!(before.as_raw() != after.as_raw(), "the edit did not change the frame");
    let expected = dir.join("edited.json");
    std::fs::write(&expected, &edited).unwrap();
    assert!(after.as_raw() == render(&expected, &dir.join("render.png")).as_raw(), "differs from vkray render");
}

#[test]
fn a_broken_edit_keeps_the_window_open_and_names_the_error() {
    let Some(x) = xvfb() else { return };
    let (dir, scene) = workspace("broken");
    let mut viewer = Viewer::start(&x, &scene, "key s\nwait-reload\nwait-reload\nkey s\n", &dir);
    viewer.wait_for("the first saved frame", |_| saved(&dir, 0).exists());
    let broken = "{\n  \"lights\": [\n    {\"pos\": [0, 1, 2],, }\n  ],\n  \"objects\": []\n}\n";
    let e = serde_json::from_str::<serde_json::Value>(broken).unwrap_err();
    write_atomically(&scene, broken);
    viewer.wait_for("the error", |v| v.stderr().contains("showing last good image"));
    std::thread::sleep(Duration::from_millis(300));
    assert!(viewer.running(), "the viewer closed on a broken edit:\n{}", viewer.stderr());
    let at = format!("{}:{}:{}", scene.display(), e.line(), e.column());
    assert!(viewer.stderr().contains(&at), "expected {at} in:\n{}", viewer.stderr());
    let title = titles(&x);
    assert!(title.contains(&at) && title.contains("showing last good image"), "{title}");

    // Fixed (and recoloured, so that the recovery shows): the viewer renders the new scene.
    let fixed = recoloured(&std::fs::read_to_string(project().join("scenes/default.json")).unwrap());
    write_atomically(&scene, &fixed);
    let (_, stderr) = viewer.finish();
    assert_eq!(stderr.matches("showing last good image").count(), 1, "the error is printed once:\n{stderr}");
    let expected = dir.join("fixed.json");
    std::fs::write(&expected, &fixed).unwrap();
    let after = pixels(&saved(&dir, 1));
    assert!(after.as_raw() != pixels(&saved(&dir, 0)).as_raw(), "the fix did not re-render");
    assert!(after.as_raw() == render(&expected, &dir.join("render.png")).as_raw(), "differs from vkray render");
}

#[test]
fn without_a_display_view_says_so_and_suggests_render() {
    let o = Command::new(env!("CARGO_BIN_EXE_vkray"))
        .args(["view", "scenes/default.json"])
        .current_dir(project())
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .env_remove("WAYLAND_SOCKET")
        .output()
        .unwrap();
    let t = text(&o);
    assert!(!o.status.success(), "{t}");
    assert!(t.contains("needs a display") && t.contains("vkray render SCENE -o OUT.png"), "{t}");
    assert!(!t.contains("panicked"), "{t}");
    assert_eq!(t.lines().count(), 1, "one line: {t}");
}

#[test]
fn frame_precision_and_shadow_keys_give_what_render_gives_for_those_flags() {
    let Some(x) = xvfb() else { return };
    let dir = common::out_dir("view/keys");
    for e in std::fs::read_dir(&dir).unwrap() {
        let _ = std::fs::remove_file(e.unwrap().path());
    }
    let scene = project().join("scenes/bounce.json");
    // → steps past frame 59 back to 0 in a 60-frame animation: frame 7, then 8.
    let script = "frame 7\nkey right\nkey f\nkey 3\nkey s\nkey 1\nkey f\nkey left\nkey s\n";
    Viewer::start(&x, &scene, script, &dir).finish();
    let mut args = vec!["render", scene.to_str().unwrap(), "-o", "", "--backend", "gpu"];
    args.extend(SIZE);
    let out = dir.join("render.png");
    let flags = |extra: &[&'static str]| {
        let mut a = args.clone();
        a[3] = out.to_str().unwrap();
        a.extend(extra);
        let o = vkray(&a, &[]);
        assert!(o.status.success(), "{}", text(&o));
        pixels(&out)
    };
    let f64_soft = flags(&["--frame", "8", "--precision", "f64", "--soft-shadows", "3"]);
    assert!(pixels(&saved(&dir, 0)).as_raw() == f64_soft.as_raw(), "frame 8, f64, 3x3 shadows differs");
    let plain = flags(&["--frame", "7"]);
    assert!(pixels(&saved(&dir, 1)).as_raw() == plain.as_raw(), "frame 7 (f32, the scene's shadows) differs");
    assert!(f64_soft.as_raw() != plain.as_raw());
}

/// xdotool with `args` on the test display; None (a skip) without it outside CI.
fn xdotool(x: &Xvfb, args: &[&str]) -> Option<String> {
    match Command::new("xdotool").args(args).env("DISPLAY", &x.display).output() {
        Ok(o) => {
            assert!(o.status.success(), "xdotool {args:?}: {}", String::from_utf8_lossy(&o.stderr));
            Some(String::from_utf8_lossy(&o.stdout).into_owned())
        }
        Err(e) => {
            assert!(!in_ci(), "xdotool is needed (apt-get install xdotool; .ci/run installs it): {e}");
            eprintln!("SKIPPED: xdotool not found (apt-get install xdotool); CI=true would fail");
            None
        }
    }
}

#[test]
fn real_mouse_and_key_events_move_the_camera_and_save_it() {
    let Some(x) = xvfb() else { return };
    let (dir, scene) = workspace("events");
    // No script steps but a wait: the X events (XTEST, as a user's) drive it, `q` ends it.
    let mut viewer = Viewer::start(&x, &scene, "wait-reload\n", &dir);
    viewer.wait_for("the full frame in the window", |_| titles(&x).contains("(full)"));
    let Some(found) = xdotool(&x, &["search", "--name", "^vkray"]) else {
        let _ = viewer.child.kill();
        return;
    };
    let window = found.lines().next().expect("the viewer's window").to_string();
    // Without a window manager nothing gives the window the keyboard focus.
    xdotool(&x, &["windowfocus", "--sync", &window]);
    xdotool(&x, &["mousemove", "--window", &window, "80", "60", "mousedown", "1"]);
    for _ in 0..5 {
        xdotool(&x, &["mousemove_relative", "--", "8", "-3"]);
    }
    xdotool(&x, &["mouseup", "1", "click", "4", "mousedown", "3", "mousemove_relative", "6", "4", "mouseup", "3"]);
    xdotool(&x, &["key", "c", "key", "s"]);
    viewer.wait_for("the saved frame", |_| saved(&dir, 0).exists());
    // A wider window: the swapchain is made again, the frame scaled to its height, centred.
    xdotool(&x, &["windowsize", "--sync", &window, "400", "200"]);
    let grey = |shot: &[[u8; 3]]| shot[100 * 400 + 10] == [31, 31, 31];
    let shot = screenshot_until(&x, (400, 200), grey).expect("xwd");
    let at = |x: usize, y: usize| shot[y * 400 + x];
    assert_eq!(at(10, 100), [31, 31, 31], "the margin is the clear colour (0.12 grey)");
    assert_eq!(at(390, 100), [31, 31, 31], "the margin is the clear colour (0.12 grey)");
    let middle: std::collections::HashSet<[u8; 3]> = (67..333).map(|x| at(x, 100)).collect();
    assert!(middle.len() > 20, "the scaled frame is not in the middle: {} colours", middle.len());
    xdotool(&x, &["key", "q"]);
    let (stdout, _) = viewer.finish();

    let block = stdout.lines().find(|l| l.starts_with("\"camera\":")).unwrap_or_else(|| panic!("no camera:\n{stdout}"));
    let camera: serde_json::Value = serde_json::from_str(&format!("{{{block}}}")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&scene).unwrap()).unwrap();
    v.as_object_mut().unwrap().entry("vkray").or_insert(serde_json::json!({}))["camera"] = camera["camera"].clone();
    let pasted = dir.join("pasted.json");
    std::fs::write(&pasted, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    let viewed = pixels(&saved(&dir, 0));
    assert!(viewed.as_raw() == render(&pasted, &dir.join("render.png")).as_raw(), "differs from render");
    assert!(viewed.as_raw() != render(&scene, &dir.join("unmoved.png")).as_raw(), "the events did not move the camera");
}

#[test]
fn playing_advances_frames_and_an_obj_edit_reloads() {
    let Some(x) = xvfb() else { return };
    let dir = common::out_dir("view/play");
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_file() {
            let _ = std::fs::remove_file(p);
        }
    }
    // bounce.json's spheres move; its plane becomes meshes.json's prism, read from an OBJ file.
    std::fs::create_dir_all(dir.join("objects")).unwrap();
    let obj = dir.join("objects/prism.obj");
    std::fs::copy(project().join("scenes/objects/prism.obj"), &obj).unwrap();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(project().join("scenes/bounce.json")).unwrap()).unwrap();
    v["objects"].as_array_mut().unwrap().push(serde_json::json!(
        {"type": "mesh", "objFile": "objects/prism.obj", "scale": 4, "offset": [0, 4, 20], "material": {"color": [0.9, 0.9, 0.2]}}
    ));
    let scene = dir.join("scene.json");
    std::fs::write(&scene, serde_json::to_string_pretty(&v).unwrap()).unwrap();
    // Play until frame 3 is reached (an event the viewer waits for, not a time), then pause.
    let script = "key space\nwait-frame 3\nkey space\nkey s\nwait-reload\nkey s\n";
    let mut viewer = Viewer::start(&x, &scene, script, &dir);
    // The file can exist before the line that names its frame is written out whole: wait for both.
    let saved_line = |v: &Viewer| v.stderr().lines().any(|l| l.contains("saved ") && l.trim_end().ends_with(')'));
    viewer.wait_for("the first saved frame", |v| saved(&dir, 0).exists() && saved_line(v));
    let frame: u32 = viewer
        .stderr()
        .lines()
        .find_map(|l| l.split("frame ").nth(1))
        .and_then(|f| f.trim_end_matches(')').parse().ok())
        .unwrap_or_else(|| panic!("no saved frame number in:\n{}", viewer.stderr()));
    assert!(frame >= 3, "playing to frame 3 paused at frame {frame}");
    let at = |f: u32, out: &str| {
        let f = f.to_string();
        let out = dir.join(out);
        let mut args = vec!["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--backend", "gpu"];
        args.extend(["--frame", &f]);
        args.extend(SIZE);
        let o = vkray(&args, &[]);
        assert!(o.status.success(), "{}", text(&o));
        pixels(&out)
    };
    assert!(pixels(&saved(&dir, 0)).as_raw() == at(frame, "played.png").as_raw(), "frame {frame} differs");
    let text = std::fs::read_to_string(&obj).unwrap();
    // The OBJ's first vertex moved: the prism changes shape.
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let first = lines.iter().position(|l| l.starts_with("v ")).expect("a vertex");
    let mut xyz: Vec<f64> = lines[first][2..].split_whitespace().map(|w| w.parse().unwrap()).collect();
    xyz[1] += 0.5;
    lines[first] = format!("v {} {} {}", xyz[0], xyz[1], xyz[2]);
    write_atomically(&obj, &(lines.join("\n") + "\n"));
    let (_, stderr) = viewer.finish();
    assert!(stderr.contains("reloaded"), "{stderr}");
    let after = pixels(&saved(&dir, 1));
    assert!(after.as_raw() == at(frame, "edited.png").as_raw(), "the OBJ edit: differs from render");
    assert!(after.as_raw() != pixels(&saved(&dir, 0)).as_raw(), "the OBJ edit did not re-render");
}
