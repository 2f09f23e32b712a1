//! The GPU check's bundle (issue 37): scripts/gpu-bundle.sh makes it here, and its run.sh, copied
//! to a temporary folder with no repository above it and run with a PATH of bash and coreutils
//! alone (no cargo, git, grep or sed), checks lavapipe (`--allow-cpu`) and writes a complete
//! report; where a check cannot run it stops at once with one line that says why. The bundle is
//! made from this test build's own binary (`--binary`) at a small size (`--size`), two scenes,
//! so that the whole file stays within a minute or two on two cores; the release bundle differs
//! only in its binary and its size (docs/real-gpus.md).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The check's size here: 3072 pixels, so the 0.5 % bar allows 15 of them.
const SIZE: &str = "64x48";
/// One shipped scene with every primitive and one COS 426 scene with a mesh (the triangles the
/// ray-query modes trace through the hardware structure).
const SHIPPED: &str = "scenes/default.json";
const COS426: &str = "cos426/fall2023/scenes/mesh.json";
/// Every kernel lavapipe offers (shaderFloat64 and ray queries): run.sh's modes.
const MODES: [&str; 4] = ["f32 bvh", "f64 bvh", "f32 hw", "f32 hw-exact"];

/// coreutils' programs, all that run.sh may find on PATH beside bash.
const COREUTILS: &[&str] = &[
    "basename", "cat", "chmod", "cp", "cut", "date", "dirname", "du", "echo", "env", "head", "id", "ln", "ls", "mkdir",
    "mktemp", "mv", "nproc", "printf", "pwd", "readlink", "realpath", "rm", "rmdir", "sleep", "sort", "stat", "tail",
    "tee", "timeout", "touch", "tr", "true", "false", "uname", "wc",
];

/// `name` on this process's PATH.
fn on_path(name: &str) -> Option<PathBuf> {
    std::env::split_paths(&std::env::var_os("PATH")?).map(|d| d.join(name)).find(|p| p.is_file())
}

/// A folder of links to bash and coreutils: the PATH of a machine with nothing else.
fn bare_path(dir: &Path) -> PathBuf {
    let bin = dir.join("path");
    std::fs::create_dir_all(&bin).unwrap();
    for name in std::iter::once("bash").chain(COREUTILS.iter().copied()) {
        let link = bin.join(name);
        if let (Some(p), false) = (on_path(name), link.exists()) {
            std::os::unix::fs::symlink(p, link).unwrap();
        }
    }
    for absent in ["cargo", "rustc", "git", "grep", "sed", "awk", "dpkg"] {
        assert!(!bin.join(absent).exists(), "{absent} in the bare PATH");
    }
    bin
}

/// `scripts/gpu-bundle.sh` on this test's binary into `dir/made/gpu-check`, `extra` added; the
/// bundle's path after it was copied to `dir/elsewhere/gpu-check` and the original removed, so
/// that nothing can lean on where it was made.
fn make_bundle(dir: &Path, scenes: &[&str], extra: &[&str]) -> Option<PathBuf> {
    let cos426 = common::cos426_dir()?;
    let made = dir.join("made/gpu-check");
    let list = scenes.join(",");
    let out = Command::new("bash")
        .arg(common::project().join("scripts/gpu-bundle.sh"))
        .args(["--binary", env!("CARGO_BIN_EXE_vkray"), "--size", SIZE, "--scenes", &list, "--no-tarball"])
        .arg("--cos426")
        .arg(&cos426)
        .args(extra)
        .arg(&made)
        .output()
        .expect("run gpu-bundle.sh");
    assert!(out.status.success(), "gpu-bundle.sh failed:\n{}", common::text(&out));
    let copy = dir.join("elsewhere/gpu-check");
    std::fs::create_dir_all(copy.parent().unwrap()).unwrap();
    let status = Command::new("cp").arg("-a").arg(&made).arg(&copy).status().unwrap();
    assert!(status.success(), "copy the bundle");
    std::fs::remove_dir_all(dir.join("made")).unwrap();
    Some(copy)
}

/// The bundle's run.sh with `args`, from `dir` (no repository above it), with only bash and
/// coreutils on PATH and only the variables given: `envs` on top of PATH, HOME and a pipeline
/// cache of its own.
fn run_sh(dir: &Path, bundle: &Path, args: &[&str], envs: &[(&str, &Path)]) -> Output {
    let path = bare_path(dir);
    let mut cmd = Command::new(path.join("bash"));
    cmd.arg(bundle.join("run.sh"))
        .args(args)
        .current_dir(dir)
        .env_clear()
        .env("PATH", &path)
        .env("HOME", dir)
        .env("VKRAY_CACHE_DIR", dir.join("cache"));
    for (k, v) in envs {
        cmd.env(k, v);
    }
    cmd.output().expect("run run.sh")
}

/// A check that cannot run: status 2, one line on stderr that says `why`, and no report folder
/// (but for the NVIDIA manifest the line names, where one was written).
fn assert_refused(out: &Output, report_dir: &Path, why: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{}", common::text(out));
    assert_eq!(stderr.lines().count(), 1, "one line on stderr:\n{stderr}");
    assert!(stderr.starts_with("run.sh: ") && stderr.contains(why), "expected \"{why}\":\n{stderr}");
    if let Ok(d) = std::fs::read_dir(report_dir) {
        let left: Vec<_> = d.map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
        assert_eq!(left, ["nvidia_icd.json"], "a check that did not run left {}", report_dir.display());
    }
}

#[test]
fn run_sh_checks_lavapipe_from_a_bare_folder_into_one_complete_report() {
    if common::lavapipe().is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let Some(bundle) = make_bundle(tmp.path(), &[SHIPPED, COS426], &[]) else { return };
    for part in ["bin/vkray", "lib/libvulkan.so.1", "layers/VkLayer_khronos_validation.json", "run.sh", "devices.sh"] {
        assert!(bundle.join(part).is_file(), "the bundle lacks {part}");
    }
    for scene in [SHIPPED, COS426] {
        let reference = bundle.join("references").join(scene.replace(".json", ".png"));
        let (w, h) = image::image_dimensions(&reference).unwrap_or_else(|e| panic!("{}: {e}", reference.display()));
        assert_eq!(format!("{w}x{h}"), SIZE, "{}", reference.display());
    }
    // As on a machine with neither a Vulkan loader (the hook hides the system's from the test
    // build, so only VKRAY_VULKAN_LIBRARY's loads) nor validation layers (VK_LAYER_PATH names an
    // empty folder, which replaces the loader's search): the bundle's own must serve.
    let no_layers = tmp.path().join("no-layers");
    std::fs::create_dir_all(&no_layers).unwrap();
    let report_dir = tmp.path().join("report");
    let args = ["--allow-cpu", "--out", "report", "--bench-size", "32x24", "--bench-backends-only", "llvmpipe"];
    let out = run_sh(
        tmp.path(),
        &bundle,
        &args,
        &[("VKRAY_TEST_NO_SYSTEM_LOADER", Path::new("1")), ("VK_LAYER_PATH", &no_layers)],
    );
    let report = std::fs::read_to_string(report_dir.join("report.md")).unwrap_or_default();
    println!("{}\n{report}", common::text(&out));
    assert!(out.status.success(), "run.sh failed:\n{}\n{report}", common::text(&out));

    let header = report.split("\n## ").next().unwrap();
    assert!(header.starts_with("# vkray GPU check\n"), "{header}");
    for line in [
        "- device: 0: llvmpipe",
        "- **a CPU driver, run with --allow-cpu: this is not a GPU check**",
        "- loader: none on this system: the bundled Khronos loader",
        "- validation: on (none on this system: the bundled VK_LAYER_KHRONOS_validation",
        &format!("scenes at {SIZE}"),
    ] {
        assert!(header.lines().any(|l| l.starts_with(line) || l.contains(line)), "no \"{line}\" in:\n{header}");
    }
    let section = |title: &str| -> &str {
        let start = report.find(&format!("\n## {title}\n")).unwrap_or_else(|| panic!("no section {title}:\n{report}"));
        let body = &report[start + 4 + title.len()..];
        &body[..body.find("\n## ").unwrap_or(body.len())]
    };
    let info = section("vkray info");
    assert!(info.contains("llvmpipe") && info.contains("ray queries yes"), "{info}");
    let kernels = section("vkray info --kernels (the device compiler's statistics, where the driver gives them)");
    assert!(kernels.contains("$ vkray info --kernels scenes/default.json\nllvmpipe"), "{kernels}");
    assert!(!kernels.contains("error"), "{kernels}");

    let table = section("Scenes on the device against the CPU f64 reference");
    assert!(!table.contains("- skipped:"), "lavapipe has every kernel:\n{table}");
    for scene in [SHIPPED, COS426] {
        for mode in MODES {
            let row = format!("| {scene} | {mode} | pass | ");
            let line = table.lines().find(|l| l.starts_with(&row)).unwrap_or_else(|| panic!("no \"{row}\":\n{table}"));
            if mode == "f32 hw-exact" {
                // The exact ray-query mode is the bvh image on lavapipe (docs/ray-queries.md).
                assert!(line.ends_with("| the bvh image |"), "{line}");
            }
        }
    }
    assert_eq!(table.matches("| pass |").count(), 2 * MODES.len(), "{table}");
    let bench = section("vkray bench --quick");
    assert!(!bench.contains("```"), "bench failed:\n{bench}");
    assert!(bench.contains("llvmpipe"), "bench names no device:\n{bench}");
    let summary = section("Summary");
    assert!(summary.contains("Summary: PASS on 0: llvmpipe"), "{summary}");
    assert!(
        summary.contains(&format!("{} of {} renders within the bar", 2 * MODES.len(), 2 * MODES.len())),
        "{summary}"
    );

    // Passing rows leave no image; the scratch and the partial report are gone.
    let mut left = vec![];
    let mut stack = vec![report_dir.join("images")];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p)
            } else {
                left.push(p)
            }
        }
    }
    assert!(left.is_empty(), "images of passing rows kept: {left:?}");
    assert!(!report_dir.join(".scratch").exists() && !report_dir.join(".report.md.partial").exists());
}

#[test]
fn run_sh_refuses_a_cpu_driver_no_loader_and_no_driver_in_one_line() {
    if common::lavapipe().is_none() {
        return;
    }
    let tmp = tempfile::tempdir().unwrap();
    let Some(bundle) = make_bundle(tmp.path(), &[SHIPPED], &["--no-validation-layer"]) else { return };
    let out_dir = |name: &str| tmp.path().join(name);

    // Lavapipe is the only device here: not a GPU check without --allow-cpu, named or not.
    let out = run_sh(tmp.path(), &bundle, &["--out", "cpu"], &[]);
    assert_refused(&out, &out_dir("cpu"), "(CPU)): this is not a GPU check");
    let out = run_sh(tmp.path(), &bundle, &["--out", "cpu-named", "llvmpipe"], &[]);
    assert_refused(&out, &out_dir("cpu-named"), "a CPU driver: this is not a GPU check (pass --allow-cpu");

    // No driver: the loader's driver list names a file that is not there.
    let missing = tmp.path().join("no-such-icd.json");
    let out = run_sh(
        tmp.path(),
        &bundle,
        &["--allow-cpu", "--out", "no-icd"],
        &[("VK_DRIVER_FILES", &missing), ("VK_ICD_FILENAMES", &missing)],
    );
    assert_refused(&out, &out_dir("no-icd"), "no Vulkan driver (ICD): the loader lists no device");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains(&format!("name files that do not exist: {}", missing.display()))
    );

    // The NVIDIA driver's library without its manifest: run.sh writes one that points at it and
    // says what came of it (here an empty file, which no loader loads).
    let nvidia = tmp.path().join("nvidia-driver");
    std::fs::create_dir_all(&nvidia).unwrap();
    std::fs::write(nvidia.join("libGLX_nvidia.so.0"), b"").unwrap();
    let out = run_sh(tmp.path(), &bundle, &["--out", "nvidia"], &[("LD_LIBRARY_PATH", &nvidia)]);
    let manifest = out_dir("nvidia").join("nvidia_icd.json");
    assert_refused(&out, &out_dir("nvidia"), "this is not a GPU check (the NVIDIA driver ");
    assert!(
        String::from_utf8_lossy(&out.stderr).contains(&format!(
            "{}/libGLX_nvidia.so.0 has no ICD manifest; the one written for it ({}) gave the loader no device",
            nvidia.display(),
            manifest.display()
        )),
        "{}",
        common::text(&out)
    );
    let written = std::fs::read_to_string(&manifest).unwrap();
    assert!(written.contains(&format!("\"library_path\": \"{}/libGLX_nvidia.so.0\"", nvidia.display())), "{written}");

    // No loader: the system's hidden (the hook) and the bundle's removed.
    std::fs::remove_file(bundle.join("lib/libvulkan.so.1")).unwrap();
    let out = run_sh(
        tmp.path(),
        &bundle,
        &["--allow-cpu", "--out", "no-loader"],
        &[("VKRAY_TEST_NO_SYSTEM_LOADER", Path::new("1"))],
    );
    assert_refused(
        &out,
        &out_dir("no-loader"),
        "no Vulkan loader: the system has no libvulkan.so.1 (install libvulkan1)",
    );
}
