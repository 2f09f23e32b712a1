//! `vkray animate` (issue 9): videos, GIF, APNG and PNG sequences, shards, resume, interrupts.

mod common;

use common::text;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// vkray with the validation layer on (any validation error fails the run).
fn vkray(args: &[&str]) -> Output {
    vkray_env(args, &[])
}

fn vkray_env(args: &[&str], envs: &[(&str, &str)]) -> Output {
    let envs: Vec<(&str, &str)> = [("VKRAY_VALIDATION", "1")].into_iter().chain(envs.iter().copied()).collect();
    common::vkray(args, &envs)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// ffmpeg and ffprobe, which `.ci/run` installs; a skip (or under CI a failure) without them.
fn ffmpeg() -> bool {
    let ok = Command::new("ffprobe").arg("-version").stdout(Stdio::null()).status().is_ok_and(|s| s.success());
    assert!(ok || !common::in_ci(), "ffmpeg/ffprobe not installed (.ci/run installs them)");
    if !ok {
        eprintln!("SKIPPED: no ffprobe");
    }
    ok
}

/// (frames, width, height, duration in seconds) of a video's first stream.
fn probe(path: &Path) -> (u32, u32, u32, f64) {
    let o = Command::new("ffprobe")
        .args(["-v", "error", "-count_frames", "-select_streams", "v:0"])
        .args(["-show_entries", "stream=nb_read_frames,width,height:format=duration", "-of", "default=nw=1"])
        .arg(path)
        .output()
        .unwrap();
    assert!(o.status.success(), "ffprobe {}: {}", path.display(), text(&o));
    let out = String::from_utf8_lossy(&o.stdout).into_owned();
    let field = |k: &str| {
        out.lines().find_map(|l| l.strip_prefix(&format!("{k}="))).unwrap_or_else(|| panic!("{k} in {out}")).to_string()
    };
    (
        field("nb_read_frames").parse().unwrap(),
        field("width").parse().unwrap(),
        field("height").parse().unwrap(),
        field("duration").parse().unwrap(),
    )
}

fn bounce() -> String {
    common::project().join("scenes/bounce.json").to_string_lossy().into_owned()
}

fn files(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn videos_have_the_frames_size_and_duration_asked_for() {
    if !ffmpeg() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    // An odd size: yuv420p needs even sides, so the video is padded by one row and column.
    for (name, fps) in [("a.mp4", 30.0), ("a.webm", 24.0), ("a.mkv", 25.0)] {
        let out = dir.path().join(name);
        let fps_arg = fps.to_string();
        let o = vkray(&[
            "animate",
            &bounce(),
            "-o",
            s(&out),
            "--frames",
            "3..15",
            "--fps",
            &fps_arg,
            "--width",
            "33",
            "--height",
            "25",
            "--backend",
            "cpu",
        ]);
        assert!(o.status.success(), "{}", text(&o));
        let (frames, w, h, duration) = probe(&out);
        assert_eq!((frames, w, h), (12, 34, 26), "{name}");
        assert!((duration - 12.0 / fps).abs() < 0.05, "{name}: {duration} s");
    }
    assert_eq!(files(dir.path()), ["a.mkv", "a.mp4", "a.webm"], "no temporary files left");
}

#[test]
fn gif_and_apng_hold_every_frame_with_its_delay() {
    let dir = tempfile::tempdir().unwrap();
    let (gif_path, apng_path) = (dir.path().join("a.gif"), dir.path().join("a.apng"));
    for out in [&gif_path, &apng_path] {
        let o = vkray(&[
            "animate",
            &bounce(),
            "-o",
            s(out),
            "--frames",
            "0..9",
            "--fps",
            "30",
            "--width",
            "32",
            "--height",
            "24",
            "--backend",
            "cpu",
        ]);
        assert!(o.status.success(), "{}", text(&o));
    }
    let mut decoder = gif::DecodeOptions::new();
    decoder.set_color_output(gif::ColorOutput::RGBA);
    let mut gif = decoder.read_info(std::fs::File::open(&gif_path).unwrap()).unwrap();
    let mut delays = vec![];
    while let Some(f) = gif.read_next_frame().unwrap() {
        assert_eq!((f.width, f.height), (32, 24));
        delays.push(f.delay);
    }
    // Centiseconds, accumulated so that 9 frames at 30 fps last 0.30 s.
    assert_eq!(delays, [3, 4, 3, 3, 4, 3, 3, 4, 3]);
    let mut apng =
        png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&apng_path).unwrap())).read_info().unwrap();
    assert_eq!(apng.info().animation_control.map(|a| a.num_frames), Some(9));
    let mut buf = vec![0; apng.output_buffer_size().unwrap()];
    let mut frames = 0;
    while apng.next_frame(&mut buf).is_ok() {
        let fc = apng.info().frame_control.expect("every APNG frame has a frame control");
        assert_eq!((fc.width, fc.height, fc.delay_num, fc.delay_den), (32, 24, 1, 30));
        frames += 1;
    }
    assert_eq!(frames, 9);
    // Lossless: the APNG's last frame is the frame `render` gives.
    let single = dir.path().join("f8.png");
    let o = vkray(&[
        "render",
        &bounce(),
        "-o",
        s(&single),
        "--frame",
        "8",
        "--width",
        "32",
        "--height",
        "24",
        "--backend",
        "cpu",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(image::open(&single).unwrap().to_rgba8().into_raw(), buf);
}

/// Every PNG of a GPU sequence is the frame `vkray render --frame N` gives, pixel for pixel; the
/// shards together are the unsharded sequence, file for file.
#[test]
fn sequences_equal_single_renders_and_shards_add_up() {
    let Some(_ctx) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let all = dir.path().join("all");
    let size = ["--width", "40", "--height", "30", "--backend", "gpu"];
    let o = vkray(&[&["animate", &bounce(), "-o", &format!("{}/", s(&all)), "--frames", "5..12"][..], &size].concat());
    assert!(o.status.success(), "{}", text(&o));
    let names: Vec<String> = (5..12).map(|n| format!("frame_{n:04}.png")).collect();
    assert_eq!(files(&all), names);
    for n in [5, 8, 11] {
        let single = dir.path().join(format!("single{n}.png"));
        let o = vkray(&[&["render", &bounce(), "-o", s(&single), "--frame", &n.to_string()][..], &size].concat());
        assert!(o.status.success(), "{}", text(&o));
        let a = image::open(all.join(format!("frame_{n:04}.png"))).unwrap().to_rgba8();
        assert!(a == image::open(&single).unwrap().to_rgba8(), "frame {n} differs from render --frame {n}");
    }
    let sharded = dir.path().join("sharded");
    let pattern = format!("{}/f_%03d.png", s(&sharded));
    for i in 0..3 {
        let shard = format!("{i}/3");
        let o = vkray(
            &[&["animate", &bounce(), "-o", &pattern, "--frames", "5..12", "--shard", &shard][..], &size].concat(),
        );
        assert!(o.status.success(), "{}", text(&o));
    }
    for n in 5..12 {
        let a = std::fs::read(all.join(format!("frame_{n:04}.png"))).unwrap();
        assert_eq!(a, std::fs::read(sharded.join(format!("f_{n:03}.png"))).unwrap(), "frame {n}");
    }
    assert_eq!(files(&sharded).len(), 7);
}

#[test]
fn without_ffmpeg_a_video_is_refused_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.mp4");
    let empty = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_vkray"))
        .args(["animate", &bounce(), "-o", s(&out), "--backend", "cpu"])
        .env("PATH", empty.path())
        .output()
        .unwrap();
    let msg = text(&o);
    assert!(!o.status.success());
    assert!(
        msg.contains("needs the ffmpeg program") && msg.contains("apt-get install ffmpeg") && msg.contains(".gif"),
        "{msg}"
    );
    assert!(!msg.contains("frames ("), "nothing was rendered: {msg}");
    assert!(files(dir.path()).is_empty(), "no output, no temporary: {:?}", files(dir.path()));
}

#[test]
fn muxing_a_folder_names_missing_frames() {
    if !ffmpeg() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    let o = vkray(&[
        "animate",
        &bounce(),
        "-o",
        &format!("{}/", s(&frames)),
        "--frames",
        "0..6",
        "--width",
        "16",
        "--height",
        "12",
        "--backend",
        "cpu",
    ]);
    assert!(o.status.success(), "{}", text(&o));
    let out = dir.path().join("m.mp4");
    let o = vkray(&["animate", "--from-frames", s(&frames), "-o", s(&out), "--fps", "10"]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(probe(&out).0, 6);
    std::fs::remove_file(frames.join("frame_0002.png")).unwrap();
    std::fs::remove_file(frames.join("frame_0003.png")).unwrap();
    let out2 = dir.path().join("m2.mp4");
    let o = vkray(&["animate", "--from-frames", s(&frames), "-o", s(&out2)]);
    assert!(!o.status.success() && text(&o).contains("frames 2..=3 of 0..6 are missing"), "{}", text(&o));
    assert!(!out2.exists());
}

/// A `vkray animate` run held after some frames (VKRAY_TEST_HOLD_AFTER_FRAMES: the render loop
/// says so on stderr and waits for the signal there), its stderr read line by line, so a test
/// signals it on a line it waits for and no sleep races the renderer.
struct Held {
    child: std::process::Child,
    lines: std::sync::mpsc::Receiver<String>,
    reader: std::thread::JoinHandle<String>,
}

impl Held {
    fn start(args: &[&str], frames: u32, envs: &[(&str, &str)]) -> Held {
        use std::io::BufRead;
        let mut child = Command::new(env!("CARGO_BIN_EXE_vkray"))
            .args(args)
            .env("VKRAY_TEST_HOLD_AFTER_FRAMES", frames.to_string())
            .envs(envs.iter().copied())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let (tx, lines) = std::sync::mpsc::channel();
        let stderr = std::io::BufReader::new(child.stderr.take().unwrap());
        let reader = std::thread::spawn(move || {
            let mut all = String::new();
            for line in stderr.lines().map_while(Result::ok) {
                let _ = tx.send(line.clone());
                all += &line;
                all.push('\n');
            }
            all
        });
        Held { child, lines, reader }
    }

    /// Waits for a stderr line containing `what` (a generous deadline as the last guard only).
    fn wait_for(&mut self, what: &str) {
        loop {
            match self.lines.recv_timeout(std::time::Duration::from_secs(120)) {
                Ok(line) if line.contains(what) => return,
                Ok(_) => {}
                Err(_) => {
                    let _ = self.child.kill();
                    panic!("no stderr line with {what:?}");
                }
            }
        }
    }

    fn interrupt(&self) {
        let kill = Command::new("kill").args(["-INT", &self.child.id().to_string()]).status().unwrap();
        assert!(kill.success());
    }

    fn finish(self) -> Output {
        let mut out = self.child.wait_with_output().unwrap();
        out.stderr = self.reader.join().unwrap().into_bytes();
        out
    }
}

/// `vkray animate ARGS` held after `frames` frames, interrupted once it says so, and its output.
fn interrupted(args: &[&str], frames: u32) -> Output {
    let mut held = Held::start(args, frames, &[]);
    held.wait_for("holding after");
    held.interrupt();
    held.finish()
}

/// Ctrl-C (SIGINT) mid-sequence (after frame 3 of 200) leaves only complete frames and exits 130; `--resume` renders
/// the rest, and the folder then equals an uninterrupted run, file for file.
#[test]
fn an_interrupted_sequence_resumes_to_the_same_frames() {
    let dir = tempfile::tempdir().unwrap();
    let (cut, whole) = (dir.path().join("cut"), dir.path().join("whole"));
    let args = |out: &PathBuf, resume: bool| {
        let mut a: Vec<String> = ["animate", &bounce(), "-o", &format!("{}/", s(out)), "--frames", "0..200"]
            .into_iter()
            .map(String::from)
            .collect();
        a.extend(["--width", "96", "--height", "72", "--backend", "cpu", "--threads", "1"].map(String::from));
        if resume {
            a.push("--resume".into());
        }
        a
    };
    std::fs::create_dir_all(&cut).unwrap();
    let cut_args = args(&cut, false);
    let cut_args: Vec<&str> = cut_args.iter().map(String::as_str).collect();
    let o = interrupted(&cut_args, 3);
    assert_eq!(o.status.code(), Some(130), "{}", text(&o));
    assert!(text(&o).contains("interrupted: 3 frames done"), "{}", text(&o));
    // stderr is no terminal here, so no progress bar's line to end (issue 36 item 8).
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("vkray: stopping") && !err.contains("\n\nvkray: stopping") && !err.starts_with('\n'), "{err}");
    let done = files(&cut);
    assert!(done.len() == 3 && done.iter().all(|n| n.starts_with("frame_") && n.ends_with(".png")), "{done:?}");
    for n in &done {
        assert!(image::open(cut.join(n)).is_ok(), "{n} is complete");
    }
    let o = vkray(&args(&cut, true).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains(&format!("{} already complete", done.len())), "{}", text(&o));
    let o = vkray(&args(&whole, false).iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(files(&cut), files(&whole));
    for n in files(&whole) {
        assert_eq!(std::fs::read(cut.join(&n)).unwrap(), std::fs::read(whole.join(&n)).unwrap(), "{n}");
    }
}

/// An interrupted video is finished with the frames done: a file ffprobe reads in full, holding
/// exactly the 12 frames rendered before Ctrl-C.
#[test]
fn an_interrupted_video_is_finished_not_corrupt() {
    if !ffmpeg() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("v.mp4");
    let args = ["animate", &bounce(), "-o", s(&out), "--frames", "0..200", "--width", "96", "--height", "72"];
    let args = [&args[..], &["--backend", "cpu", "--threads", "1"]].concat();
    let o = interrupted(&args, 12);
    assert_eq!(o.status.code(), Some(130), "{}", text(&o));
    assert!(text(&o).contains("interrupted: 12 frames done"), "{}", text(&o));
    assert_eq!(probe(&out).0, 12, "the video holds exactly the frames done");
    assert_eq!(files(dir.path()), ["v.mp4"]);
}

/// Ctrl-C on a GIF finishes it with the frames done (a GIF needs no frame count up front); on an
/// APNG, whose header declares every frame, nothing is written and the message says why; neither
/// leaves a temporary.
#[test]
fn an_interrupted_gif_is_finished_and_an_interrupted_apng_not_written() {
    let dir = tempfile::tempdir().unwrap();
    for (name, frames) in [("a.gif", 5u32), ("a.apng", 4)] {
        let out = dir.path().join(name);
        let args = ["animate", &bounce(), "-o", s(&out), "--frames", "0..100", "--width", "32", "--height", "24"];
        let args = [&args[..], &["--backend", "cpu", "--threads", "1", "--quiet"]].concat();
        let o = interrupted(&args, frames);
        assert_eq!(o.status.code(), Some(130), "{name}: {}", text(&o));
        assert!(text(&o).contains(&format!("interrupted: {frames} frames done")), "{name}: {}", text(&o));
        // No summary on stdout: it named an output the APNG run does not write (issue 36 item 6).
        assert!(o.stdout.is_empty(), "{name}: {}", String::from_utf8_lossy(&o.stdout));
        if name.ends_with(".gif") {
            let file = std::fs::File::open(&out).unwrap();
            let mut decoder = gif::DecodeOptions::new().read_info(file).unwrap();
            let mut n = 0;
            while decoder.read_next_frame().unwrap().is_some() {
                n += 1;
            }
            assert_eq!(n, frames, "the GIF holds the frames done");
        } else {
            assert!(!out.exists(), "an interrupted APNG was written");
            assert!(text(&o).contains("was not written (an APNG declares its frame count first)"), "{}", text(&o));
        }
        assert!(!files(dir.path()).iter().any(|n| n.starts_with(".vkray-")), "a temporary was left");
        let _ = std::fs::remove_file(&out);
    }
}

/// Issue 38 item 4: each writer's commit made to fail at the rename itself (the test hook
/// VKRAY_TEST_FAIL_RENAME=NAME asks the kernel to rename onto `NAME/`, which it refuses): a PNG
/// of a sequence, a GIF, an APNG, a video and a muxed video. The run fails naming the file, the
/// file that was there keeps its bytes, and no temporary is left beside it.
#[test]
fn a_refused_rename_keeps_each_writers_old_file_and_leaves_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let frames = dir.path().join("frames");
    std::fs::create_dir(&frames).unwrap();
    let folder = format!("{}/", s(&frames));
    let video = ffmpeg();
    let mut runs = vec![(frames.join("frame_0001.png"), folder.clone()), (dir.path().join("a.gif"), String::new())];
    runs.push((dir.path().join("a.apng"), String::new()));
    if video {
        runs.push((dir.path().join("a.mp4"), String::new()));
    }
    let small = ["--frames", "0..3", "--width", "16", "--height", "12", "--backend", "cpu", "--quiet"];
    let check = |target: &Path, o: &Output| {
        let name = target.file_name().unwrap().to_str().unwrap();
        assert!(!o.status.success(), "{name}: {}", text(o));
        assert!(text(o).contains(&format!("cannot write {}", target.display())), "{name}: {}", text(o));
        assert!(std::fs::read(target).unwrap() == b"old", "{name} was changed by a run that failed");
        let left: Vec<String> =
            files(target.parent().unwrap()).into_iter().filter(|n| n.starts_with(".vkray-")).collect();
        assert!(left.is_empty(), "{name}: temporaries left: {left:?}");
    };
    for (target, arg) in &runs {
        std::fs::write(target, b"old").unwrap();
        let out = if arg.is_empty() { s(target) } else { arg.as_str() };
        let name = target.file_name().unwrap().to_str().unwrap();
        let o =
            vkray_env(&[&["animate", &bounce(), "-o", out][..], &small].concat(), &[("VKRAY_TEST_FAIL_RENAME", name)]);
        check(target, &o);
    }
    // The sequence stopped at its refused frame; run again without the hook it completes, and its
    // folder muxes (ffmpeg writing the temporary) into a video whose rename is refused.
    assert!(frames.join("frame_0000.png").is_file() && !frames.join("frame_0002.png").exists());
    let o = vkray(&[&["animate", &bounce(), "-o", &folder][..], &small].concat());
    assert!(o.status.success() && std::fs::read(frames.join("frame_0001.png")).unwrap() != b"old", "{}", text(&o));
    if video {
        let muxed = dir.path().join("m.mp4");
        std::fs::write(&muxed, b"old").unwrap();
        let o =
            vkray_env(&["animate", "--from-frames", &folder, "-o", s(&muxed)], &[("VKRAY_TEST_FAIL_RENAME", "m.mp4")]);
        check(&muxed, &o);
    }
}

/// A moving camera (an orbit, and keys with a changing field of view) renders each frame as
/// `render --frame N` does, on the GPU (its camera comes in a rewritten GLOBALS buffer) and on
/// the CPU; and the GPU frame is not the previous one (the camera did move).
#[test]
fn a_moving_camera_renders_what_render_frame_gives() {
    let gpu = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let keys = dir.path().join("keys.json");
    std::fs::write(
        &keys,
        r#"{"lights": [{"pos": [5, 10, -10], "color": [1, 1, 1], "intensity": 50, "attenuate": 1}],
            "objects": [{"type": "plane", "normal": [0, 1, 0], "dist": -1, "material": {"special": "CHECKERBOARD"}},
                        {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": {"color": [0.9, 0.3, 0.2]}}],
            "vkray": {"camera": {"position": [0, 2, -8], "lookAt": [0, 0, 0], "fovY": 50},
                      "animation": {"frames": 12, "camera": {"keys": [{"frame": 0}, {"frame": 6, "position": [6, 3, -4]},
                                                                      {"frame": 11, "position": [0, 5, 6], "fovY": 30}]}}}}"#,
    )
    .unwrap();
    let turntable = common::project().join("scenes/turntable.json");
    let backends: Vec<&str> = if gpu.is_some() { vec!["cpu", "gpu"] } else { vec!["cpu"] };
    for scene in [keys.as_path(), turntable.as_path()] {
        for backend in &backends {
            let out = dir.path().join(format!("{backend}-{}", scene.file_stem().unwrap().to_string_lossy()));
            let size = ["--width", "40", "--height", "30", "--backend", backend];
            let o = vkray(
                &[&["animate", s(scene), "-o", &format!("{}/", s(&out)), "--frames", "3..9"][..], &size].concat(),
            );
            assert!(o.status.success(), "{}", text(&o));
            let frame = |n: u32| image::open(out.join(format!("frame_{n:04}.png"))).unwrap().to_rgba8();
            for n in [4, 8] {
                let single = dir.path().join("single.png");
                let o =
                    vkray(&[&["render", s(scene), "-o", s(&single), "--frame", &n.to_string()][..], &size].concat());
                assert!(o.status.success(), "{}", text(&o));
                assert!(
                    frame(n) == image::open(&single).unwrap().to_rgba8(),
                    "{}: frame {n} on {backend}",
                    scene.display()
                );
                assert!(frame(n) != frame(n - 1), "{}: the camera moved between {} and {n}", scene.display(), n - 1);
            }
        }
    }
}

/// A second Ctrl-C quits at once (README: "the first stops after the frame being rendered; a
/// second one quits at once"): the loop is held busy past the first signal, the second ends the
/// process with 130 before any clean finish (no "interrupted: … frames done" summary).
/// `animate` of bounce.json into `out`, held busy past a first Ctrl-C and given a second.
fn interrupted_twice(out: &str) -> Output {
    let args = ["animate", &bounce(), "-o", out, "--frames", "0..50", "--width", "16"];
    let args = [&args[..], &["--height", "12", "--backend", "cpu", "--threads", "1"]].concat();
    let mut held = Held::start(&args, 2, &[("VKRAY_TEST_HOLD_PAST_STOP", "1")]);
    held.wait_for("holding after");
    held.interrupt();
    held.wait_for("Ctrl-C again to quit at once");
    held.interrupt();
    held.finish()
}

#[test]
fn a_second_ctrl_c_quits_at_once() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("frames");
    let o = interrupted_twice(&format!("{}/", s(&out)));
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(!stderr.contains("frames done"), "the second Ctrl-C let the run finish cleanly: {stderr}");

    // A GIF holds its temporary for the whole run: quitting at once removes it (issue 36 item 6)
    // and leaves no file under the output's name.
    let gif = dir.path().join("a.gif");
    let o = interrupted_twice(s(&gif));
    assert_eq!(o.status.code(), Some(130), "{}", text(&o));
    let left: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    assert!(!left.iter().any(|n| n.contains(".tmp") || n.starts_with(".vkray-")), "temporaries left: {left:?}");
    assert!(!gif.exists(), "{left:?}");
}

/// Issue 36 items 3 and 5: what an output cannot honour is refused before any frame, naming the
/// flag: `-o -` (no folder named `-`), `--crf`/`--codec` on a GIF or frames, a GIF above 50 fps.
#[test]
fn options_an_output_cannot_honour_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let gif = dir.path().join("a.gif");
    let frames = dir.path().join("frames");
    let base = ["animate", &bounce(), "--frames", "0..2", "--width", "8", "--height", "6", "--backend", "cpu"]
        .map(String::from);
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["-o", "-"], "-o -"),
        (vec!["-o", s(&gif), "--crf", "20"], "--crf"),
        (vec!["-o", s(&gif), "--codec", "libx264"], "--codec"),
        (vec!["-o", s(&frames), "--crf", "20"], "--crf"),
        (vec!["-o", s(&gif), "--fps", "60"], "--fps 60"),
    ];
    for (extra, flag) in cases {
        let mut args: Vec<&str> = base.iter().map(String::as_str).collect();
        args.extend(extra);
        let o = common::vkray(&args, &[]);
        assert!(!o.status.success() && text(&o).contains(flag), "{args:?}: {}", text(&o));
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert!(left.is_empty() && !common::project().join("-").exists(), "{args:?} wrote {left:?}");
    }
    let mut args: Vec<&str> = base.iter().map(String::as_str).collect();
    args.extend(["-o", s(&gif), "--fps", "50"]);
    let o = common::vkray(&args, &[]);
    assert!(o.status.success(), "50 fps is a GIF's fastest: {}", text(&o));
}
