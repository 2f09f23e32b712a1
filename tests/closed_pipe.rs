//! Issue 36 item 1: every subcommand whose standard output's reader has gone away stops as Unix
//! tools do on SIGPIPE: exit 141, nothing on stderr, no panic, whatever RUST_BACKTRACE says.
//!
//! The reader is a real process (`true`) that has exited before vkray starts, so every write
//! vkray makes to standard output meets a closed pipe, however short its output.

mod common;

use std::process::{Command, Stdio};

/// `args` run with standard output into a pipe whose reader has exited; (exit code, stderr).
fn with_closed_stdout(args: &[&str]) -> (Option<i32>, String) {
    let (reader, writer) = std::io::pipe().expect("a pipe");
    let mut gone = Command::new("true").stdin(reader).spawn().expect("run true");
    assert!(gone.wait().expect("true exits").success());
    let o = Command::new(env!("CARGO_BIN_EXE_vkray"))
        .args(args)
        .current_dir(common::project())
        .env("RUST_BACKTRACE", "1")
        .stdout(writer)
        .stderr(Stdio::piped())
        .output()
        .expect("run vkray");
    (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned())
}

fn assert_quiet_141(args: &[&str]) {
    let (code, stderr) = with_closed_stdout(args);
    assert!(!stderr.contains("panicked"), "vkray {args:?} panicked: {stderr}");
    assert_eq!(code, Some(141), "vkray {args:?}: exit {code:?}, stderr: {stderr}");
    assert!(stderr.trim().is_empty(), "vkray {args:?} should stop quietly: {stderr}");
}

#[test]
fn every_subcommand_stops_quietly_on_a_closed_pipe() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("a.png");
    let png = png.to_str().unwrap();
    let small = ["--width", "16", "--height", "12", "--backend", "cpu"];
    let render: Vec<&str> = ["render", "scenes/default.json", "-o", png].iter().chain(&small).copied().collect();
    assert_quiet_141(&render);
    // The image written, the summary line lost: the output stands.
    assert!(std::path::Path::new(png).exists());
    let to_stdout: Vec<&str> = ["render", "scenes/default.json", "-o", "-"].iter().chain(&small).copied().collect();
    assert_quiet_141(&to_stdout);
    assert_quiet_141(&["compare", png, png]);

    let frames = dir.path().join("frames");
    let frames = frames.to_str().unwrap();
    let animate: Vec<&str> =
        ["animate", "scenes/bounce.json", "-o", frames, "--frames", "0..2"].iter().chain(&small).copied().collect();
    assert_quiet_141(&animate);
    let gif = dir.path().join("a.gif");
    assert_quiet_141(&["animate", "--from-frames", frames, "-o", gif.to_str().unwrap()]);

    // Enough rays that the JSON is larger than a pipe's buffer.
    let rays: Vec<String> =
        (0..2000).map(|i| format!(r#"{{"origin": [0, 1, 5], "direction": [{}, 0, -1]}}"#, i as f64 * 1e-4)).collect();
    let rays_file = dir.path().join("rays.json");
    std::fs::write(&rays_file, format!("[{}]", rays.join(","))).unwrap();
    assert_quiet_141(&["probe", "scenes/default.json", "--rays", rays_file.to_str().unwrap()]);

    assert_quiet_141(&["completions", "fish"]);
    assert_quiet_141(&["man"]);
    assert_quiet_141(&["info"]);
    let bench = dir.path().join("bench");
    assert_quiet_141(&[
        "bench",
        "--backends-only",
        "--quick",
        "--quiet",
        "--width",
        "16",
        "--height",
        "12",
        "--out",
        bench.to_str().unwrap(),
        "scenes/default.json",
    ]);
}
