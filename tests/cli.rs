//! The `vkray` binary: renders, summary line, atomic output, clear errors, GPU fallback.

mod common;

use common::{text, vkray};
use std::path::Path;
use std::process::Command;

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect()
}

#[test]
fn cpu_render_writes_a_png_of_the_requested_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    let o = vkray(
        &[
            "render",
            "scenes/default.json",
            "-o",
            out.to_str().unwrap(),
            "--backend",
            "cpu",
            "--width",
            "40",
            "--height",
            "30",
            "--threads",
            "1",
            "--precision",
            "f64",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (40, 30));
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(line.contains("40x30 on cpu reference (f64, 1 threads)"), "{line}");
    assert!(leftovers(dir.path()).is_empty());
}

#[test]
fn gpu_render_names_the_device() {
    if common::gpu().is_none() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g.png");
    let o = vkray(
        &[
            "render",
            "scenes/primitives.json",
            "-o",
            out.to_str().unwrap(),
            "--backend",
            "gpu",
            "--width",
            "32",
            "--height",
            "24",
        ],
        &[("VKRAY_VALIDATION", "1")],
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("(gpu f32)"), "{}", text(&o));
    assert!(!text(&o).contains("validation error"), "{}", text(&o));
}

#[test]
fn errors_leave_an_existing_output_untouched() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("keep.png");
    std::fs::write(&out, b"old contents").unwrap();
    let bad = dir.path().join("bad.json");
    std::fs::write(&bad, r#"{"lights": [], "objects": [{"type": "sphere", "center": [0,0,0], "radius": -2}]}"#)
        .unwrap();
    let o = vkray(&["render", bad.to_str().unwrap(), "-o", out.to_str().unwrap(), "--backend", "cpu"], &[]);
    assert!(!o.status.success());
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("bad.json: objects[0].radius: must be > 0, got -2"), "{msg}");
    assert_eq!(std::fs::read(&out).unwrap(), b"old contents");
    assert!(leftovers(dir.path()).is_empty());
}

#[test]
fn unwritable_output_is_a_clear_error() {
    let o = vkray(
        &[
            "render",
            "scenes/default.json",
            "-o",
            "/nonexistent-dir/x.png",
            "--backend",
            "cpu",
            "--width",
            "8",
            "--height",
            "8",
        ],
        &[],
    );
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent-dir"), "{}", text(&o));
}

#[test]
fn missing_scene_file_is_named() {
    let o = vkray(&["render", "no/such/scene.json", "-o", "/tmp/x.png"], &[]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no/such/scene.json: cannot read scene"), "{}", text(&o));
}

/// `--backend auto` (the default) on a machine whose only Vulkan device is a CPU driver renders on
/// the CPU backend and says so on one stderr line, which --quiet hides; `--backend gpu` still
/// renders on that driver; on a machine with a GPU auto renders there. Asked through Vulkan
/// (`VKRAY_AUTO_PROBE_VULKAN`), and without it where the machine has no GPU device node, where
/// auto does not ask Vulkan at all.
#[test]
fn auto_prefers_the_cpu_backend_over_a_cpu_vulkan_driver() {
    let Some(ctx) = common::gpu() else { return };
    let cpu_driver = ctx.info.kind == ash::vk::PhysicalDeviceType::CPU;
    let name = ctx.info.name.clone();
    drop(ctx);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("auto.png");
    let args = ["render", "scenes/primitives.json", "-o", out.to_str().unwrap(), "--width", "24", "--height", "16"];
    let probe = [("VKRAY_AUTO_PROBE_VULKAN", "1")];
    let o = vkray(&args, &probe);
    assert!(o.status.success(), "{}", text(&o));
    let (stdout, stderr) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    if cpu_driver {
        assert!(stdout.contains("on cpu reference (f32"), "{}", text(&o));
        assert!(stderr.contains("auto: ") && stderr.contains(&name) && stderr.contains("CPU driver"), "{stderr}");
        assert_eq!(stderr.lines().count(), 1, "one line says what auto chose: {stderr}");
        let quiet = vkray(&[&args[..], &["--quiet"]].concat(), &probe);
        assert!(quiet.status.success() && quiet.stderr.is_empty(), "{}", text(&quiet));
        let gpu = vkray(&[&args[..], &["--backend", "gpu"]].concat(), &[]);
        assert!(String::from_utf8_lossy(&gpu.stdout).contains("(gpu f32)"), "{}", text(&gpu));
    } else {
        assert!(stdout.contains("(gpu f32)") && !stderr.contains("auto: "), "{}", text(&o));
    }
    // Without the probe: no GPU device node means the CPU backend, said on one line, the same image.
    let no_nodes = vkray::render::auto_backend::no_gpu_here(None, false, 2).is_some();
    let o = vkray(&args, &[]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{}", text(&o));
    if no_nodes {
        assert!(String::from_utf8_lossy(&o.stdout).contains("on cpu reference (f32"), "{}", text(&o));
        assert!(stderr.contains("auto: no GPU on this machine") && stderr.lines().count() == 1, "{stderr}");
    } else if cpu_driver {
        assert!(stderr.contains(&name) && stderr.contains("CPU driver"), "{stderr}");
    }
    let with_cpu = dir.path().join("cpu.png");
    let cpu_args =
        ["render", "scenes/primitives.json", "-o", with_cpu.to_str().unwrap(), "--width", "24", "--height", "16"];
    let cpu = vkray(&[&cpu_args[..], &["--backend", "cpu"]].concat(), &[]);
    assert!(cpu.status.success(), "{}", text(&cpu));
    if no_nodes || cpu_driver {
        assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&with_cpu).unwrap(), "auto rendered on the CPU backend");
    }
}

#[test]
fn no_vulkan_driver_falls_back_to_cpu_or_fails_when_gpu_is_demanded() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("f.png");
    // An ICD list naming no driver: the loader finds no device at all.
    // Auto asks Vulkan even on a machine without GPU device nodes (where it otherwise does not).
    let no_driver = [
        ("VK_DRIVER_FILES", "/nonexistent.json"),
        ("VK_ICD_FILENAMES", "/nonexistent.json"),
        ("VKRAY_AUTO_PROBE_VULKAN", "1"),
    ];
    let o = vkray(
        &["render", "scenes/default.json", "-o", out.to_str().unwrap(), "--width", "16", "--height", "12"],
        &no_driver,
    );
    assert!(o.status.success(), "{}", text(&o));
    let all = text(&o);
    assert!(all.contains("mesa-vulkan-drivers") && all.contains("falling back to the CPU backend"), "{all}");
    assert!(out.is_file());
    let o = vkray(
        &["render", "scenes/default.json", "-o", dir.path().join("g.png").to_str().unwrap(), "--backend", "gpu"],
        &no_driver,
    );
    assert!(!o.status.success());
    assert!(!dir.path().join("g.png").exists());
}

#[test]
fn probe_prints_one_entry_per_ray() {
    let dir = tempfile::tempdir().unwrap();
    let rays = dir.path().join("rays.json");
    // Straight at the default scene's mirror sphere (object 5, centre (12, -12, 25), radius 8),
    // and up through the ceiling plane into nothing beyond it.
    let d = [12.0f64, -12.0, 50.0];
    let text_rays = format!(
        r#"[{{"origin": [0, 0, -25], "direction": [{}, {}, {}]}}, {{"origin": [0, 40, 0], "direction": [0, 1, 0]}}]"#,
        d[0], d[1], d[2]
    );
    std::fs::write(&rays, text_rays).unwrap();
    let mut backends = vec![vec!["--backend", "cpu"], vec!["--backend", "cpu", "--precision", "f32"]];
    if common::gpu().is_some() {
        backends.push(vec!["--backend", "gpu"]);
    }
    for extra in backends {
        let mut args = vec!["probe", "scenes/default.json", "--rays", rays.to_str().unwrap()];
        args.extend(extra.iter());
        let o = vkray(&args, &[]);
        assert!(o.status.success(), "{}", text(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        let hits = v.as_array().unwrap();
        assert_eq!(hits.len(), 2);
        assert_eq!(hits[0]["hit"], true);
        assert_eq!(hits[0]["object"], 5, "{extra:?}: {}", hits[0]);
        // |centre - origin| - r along the normalised direction.
        let want = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() - 8.0;
        let t = hits[0]["t"].as_f64().unwrap();
        assert!((t - want).abs() < 1e-4, "{extra:?}: t {t} want {want}");
        let n = hits[0]["normal"].as_array().unwrap();
        assert!(n[2].as_f64().unwrap() < 0.0, "outward normal faces the eye");
        assert_eq!(hits[1], serde_json::json!({"hit": false}));
    }
}

#[test]
fn probe_refuses_nonsense_rays() {
    let dir = tempfile::tempdir().unwrap();
    let rays = dir.path().join("bad.json");
    let bad = r#"[{"origin": [0, 0, 0], "direction": [0, 1, 0]}, {"origin": [0, 0, 0], "direction": [0, 0, 0]}]"#;
    std::fs::write(&rays, bad).unwrap();
    let o = vkray(&["probe", "scenes/default.json", "--rays", rays.to_str().unwrap()], &[]);
    assert!(!o.status.success());
    let msg = String::from_utf8_lossy(&o.stderr);
    assert!(msg.contains("bad.json: [1].direction: must be a non-zero finite vector"), "{msg}");
}

#[test]
fn compare_reports_statistics_and_writes_a_diff() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, d) = (dir.path().join("a.png"), dir.path().join("b.png"), dir.path().join("d.png"));
    let mut img = image::RgbaImage::from_pixel(10, 10, image::Rgba([100, 100, 100, 255]));
    img.save(&a).unwrap();
    img.put_pixel(3, 4, image::Rgba([110, 100, 100, 255]));
    img.save(&b).unwrap();
    let o = vkray(&["compare", a.to_str().unwrap(), b.to_str().unwrap(), "--diff", d.to_str().unwrap()], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    // One channel of one pixel off by 10: RMSE sqrt(100 / 300), 1 % of pixels off.
    assert!(
        out.contains("RMSE 0.5774/255") && out.contains("max abs 10/255") && out.contains(">2/255 1.0000%"),
        "{out}"
    );
    let diff = image::open(&d).unwrap().to_rgba8();
    assert_eq!(diff.get_pixel(3, 4).0[0], 160);
    assert_eq!(diff.get_pixel(0, 0).0[0], 0);
}

/// A scene over a truncating driver's loop limit (scenes/default.json with 24×24 soft-shadow
/// samples) renders on the GPU with the pixels the kernel's loop cap stopped finished on the CPU,
/// and says so. Run on the machine's driver if it truncates, else on Mesa 22.3 (`.ci/run` unpacks it).
#[test]
fn pixels_past_the_loop_limit_are_finished_on_the_cpu() {
    let Some(ctx) = common::gpu() else { return };
    let mut envs = vec![];
    if !vkray::gpu::loop_budget::truncates_loops(&ctx.info) {
        let Some(icd) = common::mesa_22_3() else { return };
        envs = common::mesa_22_3_env(&icd);
    }
    let envs: Vec<(&str, &str)> = envs.iter().map(|(k, v)| (*k, v.to_str().unwrap())).collect();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("soft.png");
    let o = vkray(
        &[
            "render",
            "scenes/default.json",
            "-o",
            out.to_str().unwrap(),
            "--width",
            "8",
            "--height",
            "6",
            "--soft-shadows",
            "24:grid",
            "--backend",
            "gpu",
        ],
        &envs,
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("were finished on the CPU") && text(&o).contains("llvmpipe"), "{}", text(&o));
    assert!(out.exists());
}

/// A mesh over the device's storage-buffer limit (issue 8, item 5): 1,401,138 triangles are
/// 134.5 MB in the f64 kernel's 96-byte layout, over lavapipe's 128 MiB. `--backend gpu` refuses
/// with the buffer, its size and the limit; `auto` renders on the CPU and says why.
#[test]
fn a_mesh_over_the_buffer_limit_is_refused_or_rendered_on_the_cpu() {
    let Some(ctx) = common::gpu() else { return };
    let limit = ctx.info.max_storage_buffer_range as u64;
    let side = 837usize; // cells per side: 2·837² triangles
    if 2 * (side * side) as u64 * 96 <= limit {
        common::skip(&format!("{} holds {} bytes per buffer: the mesh fits", ctx.info.name, limit));
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let mut obj = String::with_capacity(60 << 20);
    use std::fmt::Write as _;
    for j in 0..=side {
        for i in 0..=side {
            writeln!(obj, "v {} 0 {}", i as f64 / side as f64 - 0.5, j as f64 / side as f64 - 0.5).unwrap();
        }
    }
    let at = |i: usize, j: usize| j * (side + 1) + i + 1;
    for j in 0..side {
        for i in 0..side {
            writeln!(
                obj,
                "f {} {} {}\nf {} {} {}",
                at(i, j),
                at(i + 1, j),
                at(i + 1, j + 1),
                at(i, j),
                at(i + 1, j + 1),
                at(i, j + 1)
            )
            .unwrap();
        }
    }
    std::fs::write(dir.path().join("grid.obj"), obj).unwrap();
    let scene = dir.path().join("grid.json");
    std::fs::write(
        &scene,
        r#"{"lights": [{"pos": [0, 5, 0], "color": [1, 1, 1], "intensity": 10, "attenuate": 1}],
            "objects": [{"type": "mesh", "objFile": "grid.obj", "scale": 4}],
            "vkray": {"camera": {"position": [0, 3, 3], "lookAt": [0, 0, 0], "up": [0, 1, 0], "fovY": 45}}}"#,
    )
    .unwrap();
    let out = dir.path().join("grid.png");
    let (scene_arg, out_arg) = (scene.to_str().unwrap(), out.to_str().unwrap());
    let args = |backend: &'static str| {
        [
            "render",
            scene_arg,
            "-o",
            out_arg,
            "--precision",
            "f64",
            "--width",
            "8",
            "--height",
            "6",
            "--backend",
            backend,
        ]
    };
    let o = vkray(&args("gpu"), &[]);
    let msg = text(&o);
    assert!(!o.status.success(), "{msg}");
    let want = format!("the f64 kernel's TRIANGLES buffer needs {} bytes", 2 * side * side * 96);
    assert!(msg.contains(&want) && msg.contains(&format!("maxStorageBufferRange of {limit} bytes")), "{msg}");
    assert!(!out.exists(), "no output on an error");
    // Auto on a named device takes the GPU path even on a CPU driver (crate::render::auto_backend), so the
    // fallback is what is tested.
    let device = ctx.info.index.to_string();
    let o = vkray(&[&args("auto")[..], &["--device", &device]].concat(), &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("falling back to the CPU backend") && text(&o).contains("cpu reference (f64"),
        "{}",
        text(&o)
    );
    assert!(out.exists());
}

/// `vkray bench` writes its three outputs: a table naming device, driver, threads, resolution and
/// commit with a row per backend and per setting, a CSV of the same rows, and a PNG plot.
#[test]
fn bench_writes_table_csv_and_plot() {
    let gpu = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let o = vkray(
        &[
            "bench",
            "scenes/primitives.json",
            "--quick",
            "--width",
            "24",
            "--height",
            "18",
            "--out",
            out.to_str().unwrap(),
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o));
    let md = std::fs::read_to_string(out.join("bench.md")).unwrap();
    assert!(md.contains("24×18") && md.contains("commit ") && md.contains("CPU backend threads"), "{md}");
    // GPU where there is one; CPU on one thread and on all, and on all with each other CPU path.
    let backends = if gpu.is_some() { 7 } else { 6 };
    for way in ["--cpu-path packet-sse", "--cpu-path simd", "--cpu-path plain", "--cpu-path binary"] {
        assert_eq!(md.lines().filter(|l| l.contains(way)).count(), 1, "a row for {way}: {md}");
    }
    let time_rows = md.lines().filter(|l| l.starts_with("| scenes/primitives.json | ")).count();
    let csv = std::fs::read_to_string(out.join("bench.csv")).unwrap();
    let (times, trades) = (csv.matches(",time,").count(), csv.matches(",trade,").count());
    assert_eq!(times, backends, "{csv}");
    // f32, f64, two triangle tests (primitives.json has triangles), no BVH, and on a GPU the
    // generic pipeline and, with ray queries, hw and hw-exact; spp 1 and 4; 2 patterns × 2 k.
    let ray_query = gpu.as_ref().is_some_and(|c| c.info.ray_query.supported());
    assert_eq!(trades, 11 + usize::from(gpu.is_some()) + 2 * usize::from(ray_query), "{csv}");
    if ray_query {
        let exact = md.lines().find(|l| l.contains("| exactness | ray queries, exact (hw-exact) |")).unwrap();
        assert!(exact.contains("| 0.000 % |"), "hw-exact agrees with f64 as the f32 kernel does: {exact}");
    }
    assert_eq!(time_rows, times + trades, "{md}");
    let f32_row = md.lines().find(|l| l.contains("| exactness | f32 kernel |")).unwrap();
    assert!(f32_row.contains("| 0.000 % |"), "the f32 kernel agrees with f64 on primitives.json: {f32_row}");
    // Every time comes with its range: min <= median <= max, in the CSV and in the table.
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no {name} column"));
    let (median, min, max) = (col("seconds"), col("seconds_min"), col("seconds_max"));
    for line in csv.lines().skip(1) {
        // Fields split at commas outside quotes ("CPU, 1 thread" is one field).
        let mut quoted = false;
        let f: Vec<&str> = line
            .split(|c| {
                quoted ^= c == '"';
                c == ',' && !quoted
            })
            .collect();
        let v = |i: usize| f[i].parse::<f64>().unwrap_or_else(|_| panic!("column {i} of {line}"));
        assert!(v(min) <= v(median) && v(median) <= v(max) && v(min) > 0.0, "{line}");
    }
    assert!(md.contains(" ms (") && md.contains(" s ("), "times with ranges: {md}");
    // One panel per group (exactness, antialiasing, soft shadows) side by side, one row per scene.
    let plot = image::open(out.join("bench.png")).unwrap();
    assert!(plot.height() > 100 && plot.width() > 2 * plot.height(), "{}x{}", plot.width(), plot.height());
}

/// `vkray bench --backends-only` times the backends and nothing else: no settings, no plot.
#[test]
fn bench_backends_only_writes_times_alone() {
    let gpu = common::gpu();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("b");
    let args = ["bench", "scenes/primitives.json", "--quick", "--backends-only", "--width", "24", "--height", "18"];
    // An earlier full run's plot is not left beside the new table (issue 36 item 2).
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("bench.png"), b"an old plot").unwrap();
    let o = vkray(&[&args[..], &["--out", out.to_str().unwrap()]].concat(), &[]);
    assert!(o.status.success(), "{}", text(&o));
    let csv = std::fs::read_to_string(out.join("bench.csv")).unwrap();
    // GPU where there is one; CPU on one thread and on all, and on all with each other CPU path.
    assert_eq!(csv.matches(",time,").count(), if gpu.is_some() { 7 } else { 6 }, "{csv}");
    assert_eq!(csv.matches(",trade,").count(), 0, "{csv}");
    let md = std::fs::read_to_string(out.join("bench.md")).unwrap();
    assert!(!md.contains("Speed against error") && !md.contains("bench.png"), "{md}");
    assert!(!out.join("bench.png").exists());
}

/// A device that does not finish a submission in time counts as lost (forced here with a
/// submission that never finishes and a 1 ms timeout): `--backend gpu` fails with a message
/// saying so and writes nothing; `auto` says so and renders on the CPU, the same image as
/// `--backend cpu`; `animate` falls back from the frame where it happened; through ray queries
/// (`--accel hw`) the build fails the same way. Each says once that the
/// device's objects are leaked: nothing waits for the submission still pending, which would hang
/// (issue 37: every drop waited for the device to go idle), nothing is destroyed under it, and
/// there is no validation error.
#[test]
fn a_hung_device_is_an_error_or_a_fallback() {
    let Some(ctx) = common::gpu() else { return };
    // Auto on a named device takes the GPU path even on a CPU driver (crate::render::auto_backend).
    let device = ctx.info.index.to_string();
    let ctx_has_ray_queries = ctx.info.ray_query.supported();
    drop(ctx);
    let dir = tempfile::tempdir().unwrap();
    let out = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    // Every submission waits on a semaphore nothing signals (a test hook: a device that never
    // finishes, as a hung GPU without a watchdog), so the fence wait times out for real and every
    // path after the timeout is the real one.
    let hung = [("VKRAY_GPU_TIMEOUT_MS", "1"), ("VKRAY_TEST_SIMULATE_HANG", "1"), ("VKRAY_VALIDATION", "1")];
    // Each run takes seconds (the CPU render, on a debug build); a wait for the device never ends.
    let limit = std::time::Duration::from_secs(120);
    let leaked = "its work may still be running, so its Vulkan objects are leaked, not destroyed";
    let args = |backend: &str, o: &str| {
        [
            "render",
            "scenes/soft_grid.json",
            "--soft-shadows",
            "8",
            "--width",
            "320",
            "--height",
            "240",
            "--backend",
            backend,
            "-o",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([o.to_string()])
        .collect::<Vec<_>>()
    };
    let within = |a: &[&str], env: &[(&str, &str)]| {
        common::vkray_within(a, env, limit)
            .unwrap_or_else(|| panic!("`vkray {}` hung: killed after {} s", a.join(" "), limit.as_secs()))
    };
    let run = |a: Vec<String>, env: &[(&str, &str)]| within(&a.iter().map(|s| s.as_str()).collect::<Vec<_>>(), env);
    let failed_once = |o: &std::process::Output| {
        assert!(!o.status.success(), "{}", text(o));
        assert!(text(o).contains("did not finish a submission within 0.001 s"), "{}", text(o));
        assert_eq!(text(o).matches(leaked).count(), 1, "{}", text(o));
        assert!(!text(o).contains("validation error"), "{}", text(o));
    };
    failed_once(&run(args("gpu", &out("gpu.png")), &hung));
    assert!(!dir.path().join("gpu.png").exists());
    // Through ray queries the hang comes in an acceleration-structure build, whose structures,
    // scratch and query pool are then abandoned too.
    if ctx_has_ray_queries {
        let bunny = ["render", "scenes/bunny.json", "--width", "64", "--height", "48", "--backend", "gpu"];
        failed_once(&within(&[&bunny[..], &["--accel", "hw", "-o", &out("hw.png")]].concat(), &hung));
        assert!(!dir.path().join("hw.png").exists());
    }
    let o = run([args("auto", &out("auto.png")), vec!["--device".into(), device.clone()]].concat(), &hung);
    assert!(o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("falling back to the CPU backend") && !text(&o).contains("validation error"),
        "{}",
        text(&o)
    );
    assert_eq!(text(&o).matches(leaked).count(), 1, "{}", text(&o));
    let o = run(args("cpu", &out("cpu.png")), &[]);
    assert!(o.status.success(), "{}", text(&o));
    let (a, b) = (std::fs::read(out("auto.png")).unwrap(), std::fs::read(out("cpu.png")).unwrap());
    assert!(a == b, "the fallback's image differs from the CPU backend's");
    let o = within(
        &[
            "animate",
            "scenes/soft_grid.json",
            "--soft-shadows",
            "8",
            "--width",
            "160",
            "--height",
            "120",
            "--frames",
            "0..3",
            "--device",
            &device,
            "-o",
            &out("frames"),
        ],
        &hung,
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("falling back to the CPU backend from frame 0"), "{}", text(&o));
    assert!(!text(&o).contains("validation error"), "{}", text(&o));
    assert_eq!(text(&o).matches(leaked).count(), 1, "{}", text(&o));
    assert_eq!(std::fs::read_dir(dir.path().join("frames")).unwrap().count(), 3);
}

/// A new output file gets 0666 less the umask, as any newly created file would (tempfile's own
/// files are 0600); a replaced file keeps its permissions.
#[test]
#[cfg(unix)]
fn new_files_follow_the_umask() {
    use std::os::unix::fs::PermissionsExt;
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_vkray");
    for (umask, want) in [("077", 0o600), ("002", 0o664), ("022", 0o644)] {
        let out = dir.path().join(format!("u{umask}.png"));
        let cmd = format!(
            "umask {umask} && exec {bin} render scenes/default.json --width 8 --height 6 --backend cpu -o {}",
            out.display()
        );
        let o = Command::new("sh").args(["-c", &cmd]).current_dir(common::project()).output().unwrap();
        assert!(o.status.success(), "{}", text(&o));
        let mode = std::fs::metadata(&out).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, want, "umask {umask}");
    }
    let kept = dir.path().join("u077.png");
    std::fs::set_permissions(&kept, std::fs::Permissions::from_mode(0o640)).unwrap();
    let o = vkray(
        &[
            "render",
            "scenes/default.json",
            "--width",
            "8",
            "--height",
            "6",
            "--backend",
            "cpu",
            "-o",
            kept.to_str().unwrap(),
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(std::fs::metadata(&kept).unwrap().permissions().mode() & 0o777, 0o640);
}

/// `vkray info` says whether each device can trace through ray queries: lavapipe from Mesa 25 on
/// can (acceleration structures and ray queries, issue 22), Mesa 22.3's cannot, and says what it
/// lacks. Both drivers are checked where both are here (`.ci/run` unpacks 22.3).
#[test]
fn info_says_which_devices_have_ray_queries() {
    let Some(ctx) = common::gpu() else { return };
    let o = vkray(&["info"], &[]);
    assert!(o.status.success(), "{}", text(&o));
    let lines = text(&o);
    assert!(lines.contains("ray queries "), "{lines}");
    let lavapipe = ctx.info.name.contains("llvmpipe");
    match vkray::gpu::loop_budget::mesa_version(&ctx.info.driver) {
        Some(v) if lavapipe && v >= (25, 0) => assert!(lines.contains("ray queries yes (scratch alignment"), "{lines}"),
        Some(_) if lavapipe => assert!(lines.contains("ray queries no (missing"), "{lines}"),
        _ => {}
    }
    let Some(icd) = common::mesa_22_3() else { return };
    let envs = common::mesa_22_3_env(&icd);
    let envs: Vec<(&str, &str)> = envs.iter().map(|(k, v)| (*k, v.to_str().unwrap())).collect();
    let o = vkray(&["info"], &envs);
    assert!(o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("Mesa 22.3"), "{}", text(&o));
    assert!(
        text(&o).contains("ray queries no (missing VK_KHR_acceleration_structure, VK_KHR_ray_query"),
        "{}",
        text(&o)
    );
}

/// `--accel hw` renders through ray queries where the device has them (the image the BVH gives
/// on a scene without triangles), is refused on the CPU backend, and on Mesa 22.3 (no ray
/// queries) fails naming what the device lacks, writing nothing.
#[test]
fn accel_hw_needs_ray_queries_and_says_what_is_missing() {
    let Some(ctx) = common::gpu() else { return };
    let dir = tempfile::tempdir().unwrap();
    let out = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let small = ["--width", "32", "--height", "24"];
    let render = |extra: &[&str], o: &str, envs: &[(&str, &str)]| {
        let mut args = vec!["render", "scenes/default.json", "-o", o];
        args.extend(small);
        args.extend(extra);
        vkray(&args, envs)
    };
    let o = render(&["--accel", "hw", "--backend", "cpu"], &out("cpu.png"), &[]);
    assert!(
        !o.status.success() && text(&o).contains("--accel hw traces through the GPU's ray queries"),
        "{}",
        text(&o)
    );
    assert!(!std::path::Path::new(&out("cpu.png")).exists());
    // The message names the mode asked for (issue 36 item 8: hw-exact was told "--accel hw").
    let o = render(&["--accel", "hw-exact", "--backend", "cpu"], &out("cpu.png"), &[]);
    assert!(!o.status.success() && text(&o).contains("--accel hw-exact traces"), "{}", text(&o));
    if ctx.info.ray_query.supported() {
        let o = render(&["--accel", "hw"], &out("hw.png"), &[]);
        assert!(o.status.success(), "{}", text(&o));
        let o = render(&["--accel", "bvh", "--backend", "gpu"], &out("bvh.png"), &[]);
        assert!(o.status.success(), "{}", text(&o));
        assert_eq!(std::fs::read(out("hw.png")).unwrap(), std::fs::read(out("bvh.png")).unwrap());
    }
    let Some(icd) = common::mesa_22_3() else { return };
    let envs = common::mesa_22_3_env(&icd);
    let envs: Vec<(&str, &str)> = envs.iter().map(|(k, v)| (*k, v.to_str().unwrap())).collect();
    let o = render(&["--accel", "hw"], &out("old.png"), &envs);
    assert!(!o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("cannot trace through ray queries: it lacks VK_KHR_acceleration_structure, VK_KHR_ray_query"),
        "{}",
        text(&o)
    );
    assert!(!std::path::Path::new(&out("old.png")).exists());
}

/// `render -o` writes what its name says (issue 24): each format decodes with a reader vkray does
/// not write with (the image crate's JPEG decoder, the exr crate's reader) to the right size;
/// the EXR's linear colour quantises (the kernel's `quantize`) to the PNG's bytes; `-o -` is the
/// PNG on standard output with the summary on stderr; the JPEG is the PNG within JPEG's loss.
#[test]
fn render_writes_the_format_its_name_says() {
    let dir = tempfile::tempdir().unwrap();
    let size = ["--width", "40", "--height", "30", "--backend", "cpu"];
    let render = |out: &str, extra: &[&str]| {
        let mut args = vec!["render", "scenes/primitives.json", "-o", out];
        args.extend_from_slice(&size);
        args.extend_from_slice(extra);
        let o = vkray(&args, &[]);
        assert!(o.status.success(), "{out}: {}", text(&o));
        o
    };
    let path = |n: &str| dir.path().join(n).to_string_lossy().into_owned();
    render(&path("a.png"), &[]);
    render(&path("a.jpg"), &["--quality", "95"]);
    render(&path("a.exr"), &[]);
    let piped = render("-", &["--quiet"]);
    let png = image::open(path("a.png")).unwrap().into_rgba8();
    assert_eq!(png.dimensions(), (40, 30));
    assert_eq!(&std::fs::read(path("a.png")).unwrap()[..8], b"\x89PNG\r\n\x1a\n");

    let jpg = std::fs::read(path("a.jpg")).unwrap();
    assert_eq!(&jpg[..2], b"\xff\xd8", "a JPEG's start-of-image marker");
    let jpg = image::load_from_memory_with_format(&jpg, image::ImageFormat::Jpeg).unwrap().into_rgb8();
    assert_eq!(jpg.dimensions(), (40, 30));
    // Lossy, so not byte for byte: a swapped channel or a shifted row would be tens of levels off.
    let diff: u64 =
        png.pixels().zip(jpg.pixels()).map(|(a, b)| (0..3).map(|k| a[k].abs_diff(b[k]) as u64).sum::<u64>()).sum();
    let mean = diff as f64 / (40.0 * 30.0 * 3.0);
    assert!(mean < 4.0, "the JPEG is {mean:.2} levels a channel from the PNG");

    let exr = exr::prelude::read_first_rgba_layer_from_file(
        path("a.exr"),
        |size, _| vec![[0f32; 3]; size.width() * size.height()],
        |px: &mut Vec<[f32; 3]>, p, (r, g, b, _a): (f32, f32, f32, f32)| px[p.y() * 40 + p.x()] = [r, g, b],
    )
    .unwrap();
    assert_eq!((exr.layer_data.size.width(), exr.layer_data.size.height()), (40, 30));
    let linear = &exr.layer_data.channel_data.pixels;
    for (i, (c, p)) in linear.iter().zip(png.pixels()).enumerate() {
        let q = c.map(vkray::reference::output::quantize);
        assert_eq!(q, [p[0], p[1], p[2]], "pixel {i}: the EXR's {c:?} does not quantise to the PNG's bytes");
    }
    assert!(
        linear.iter().any(|c| c.iter().any(|&v| v > 0.0 && v < 1.0 && v * 255.0 != (v * 255.0).round())),
        "linear values, not bytes"
    );

    let from_pipe = image::load_from_memory_with_format(&piped.stdout, image::ImageFormat::Png).unwrap().into_rgba8();
    assert!(from_pipe == png, "-o - gives another image");
    assert!(String::from_utf8_lossy(&piped.stderr).contains("-> standard output"), "{}", text(&piped));
}

/// An unknown extension is refused before anything renders (no summary line), with the list of
/// what `render` writes, and leaves no file; `--quality` off a JPEG and `-o -` with `--aov` are
/// refused too.
#[test]
fn render_refuses_an_unknown_image_kind_before_rendering() {
    let dir = tempfile::tempdir().unwrap();
    for (out, extra, want) in [
        ("a.jpg.txt", vec![], "unknown image kind .txt; expected .png, .jpg or .jpeg"),
        ("a", vec![], "no extension; expected .png"),
        ("a.png", vec!["--quality", "50"], "--quality applies to .jpg/.jpeg outputs only"),
        ("-", vec!["--aov", "depth"], "needs -o FILE, not -o -"),
    ] {
        let target = if out == "-" { out.to_string() } else { dir.path().join(out).to_string_lossy().into_owned() };
        let mut args = vec!["render", "scenes/primitives.json", "-o", &target, "--width", "8", "--height", "8"];
        args.extend(extra);
        let o = vkray(&args, &[]);
        assert!(!o.status.success(), "{out}: {}", text(&o));
        assert!(String::from_utf8_lossy(&o.stderr).contains(want), "{out}: {}", text(&o));
        assert!(o.stdout.is_empty(), "{out}: rendered before refusing: {}", text(&o));
    }
    assert_eq!(leftovers(dir.path()), Vec::<String>::new());
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "a refused output left a file");
}

/// One bad path on every subcommand that reads one (issue 24 item 3): a non-zero exit, the path
/// named first, the cause said once (not "(os error 2): … (os error 2)"), and for an output
/// folder that does not exist, said before anything renders.
#[test]
fn every_subcommand_names_a_bad_path_once() {
    let missing = "no/such/thing.json";
    let cases: Vec<(Vec<&str>, &str, &str)> = vec![
        (vec!["render", missing, "-o", "/tmp/vkray-x.png"], missing, "cannot read scene"),
        (vec!["animate", missing, "-o", "/tmp/vkray-x/"], missing, "cannot read scene"),
        (vec!["probe", missing, "--rays", "scenes/default.json"], missing, "cannot read scene"),
        (vec!["probe", "scenes/default.json", "--rays", missing], missing, "cannot read rays"),
        (vec!["compare", "no/such.png", "scenes/default.json"], "no/such.png", "cannot read image"),
        (vec!["bench", missing, "--quick", "--out", "/tmp/vkray-bench-x"], missing, "cannot read scene"),
        (vec!["view", missing], missing, "cannot read scene"),
        (
            vec!["animate", "--from-frames", "no/such/", "-o", "/tmp/vkray-x.mp4"],
            "no/such",
            "cannot read the frames folder",
        ),
        (
            vec!["render", "scenes/default.json", "-o", "no/such/dir/a.png"],
            "no/such/dir/a.png",
            "the folder no/such/dir does not exist",
        ),
        (
            vec!["animate", "scenes/bounce.json", "-o", "no/such/dir/m.gif"],
            "no/such/dir/m.gif",
            "the folder no/such/dir does not exist",
        ),
    ];
    for (args, path, what) in cases {
        // A display that is not there: `view` must name the scene before it asks for one.
        let o = vkray(&args, &[("DISPLAY", ":9999")]);
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(!o.status.success(), "{args:?}: {}", text(&o));
        assert!(err.contains(&format!("vkray: error: {path}: {what}")), "{args:?}: {err}");
        assert_eq!(err.matches("os error").count(), err.contains("os error") as usize, "{args:?}: said twice: {err}");
        assert!(o.stdout.is_empty(), "{args:?}: {}", text(&o));
    }
}

/// `--device` that matches nothing (README: "picks a device by its index or part of its name"):
/// an error naming the devices there are, with `--backend gpu` and with `auto` alike (a mistyped
/// name must not quietly render on the CPU); nothing is written.
#[test]
fn an_unmatched_device_is_an_error_naming_the_devices() {
    let Some(ctx) = common::gpu() else { return };
    let name = ctx.info.name.clone();
    drop(ctx);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    let args = |backend: &str| {
        vec!["render", "scenes/primitives.json", "-o", out.to_str().unwrap(), "--width", "16", "--height", "12"]
            .into_iter()
            .chain(["--device", "no-such-gpu", "--backend", backend])
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let run = |a: Vec<String>| vkray(&a.iter().map(String::as_str).collect::<Vec<_>>(), &[]);
    let o = run(args("gpu"));
    assert!(!o.status.success(), "{}", text(&o));
    assert!(
        text(&o).contains("no Vulkan device matches --device \"no-such-gpu\"") && text(&o).contains(&name),
        "{}",
        text(&o)
    );
    assert!(!out.exists());
    let o = run(args("auto"));
    assert!(!o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("no Vulkan device matches --device \"no-such-gpu\""), "{}", text(&o));
    assert!(!out.exists());
}

/// A device older than Vulkan 1.1 (the kernels are SPIR-V 1.3): described so through a test
/// hook, since no such device is at hand. `info` marks it, `--backend gpu` refuses it naming the
/// version, `auto` renders on the CPU.
#[test]
fn a_vulkan_1_0_device_is_refused_with_its_version() {
    if common::gpu().is_none() {
        return;
    }
    let old = [("VKRAY_TEST_DEVICE_API", "1.0"), ("VKRAY_AUTO_PROBE_VULKAN", "1")];
    let o = vkray(&["info"], &old);
    assert!(text(&o).contains("Vulkan 1.0.0"), "{}", text(&o));
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    let base = ["render", "scenes/primitives.json", "-o", out.to_str().unwrap(), "--width", "16", "--height", "12"];
    let o = vkray(&[&base[..], &["--backend", "gpu"]].concat(), &old);
    assert!(!o.status.success(), "{}", text(&o));
    assert!(text(&o).contains("supports Vulkan 1.0.0 only; vkray's kernels need Vulkan 1.1"), "{}", text(&o));
    // Named, the same refusal.
    let o = vkray(&[&base[..], &["--backend", "gpu", "--device", "0"]].concat(), &old);
    assert!(text(&o).contains("supports Vulkan 1.0.0 only"), "{}", text(&o));
    assert!(!out.exists());
    let o = vkray(&base, &old);
    assert!(o.status.success() && text(&o).contains("cpu reference"), "{}", text(&o));
}

/// An output path that is a folder, found once the image is encoded (README: "an error never
/// leaves a partial file or clobbers an existing one"): refused before any rename (commit_all
/// checks every target first); the error names the path, the folder and its contents are
/// untouched, and no temporary is left beside it.
#[test]
fn an_output_that_is_a_folder_is_refused_after_encoding_and_left_alone() {
    let dir = tempfile::tempdir().unwrap();
    let target = dir.path().join("a.png");
    std::fs::create_dir(&target).unwrap();
    std::fs::write(target.join("keep.txt"), "mine").unwrap();
    let o = vkray(
        &[
            "render",
            "scenes/primitives.json",
            "-o",
            target.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "12",
            "--backend",
            "cpu",
        ],
        &[],
    );
    assert!(!o.status.success(), "{}", text(&o));
    assert!(String::from_utf8_lossy(&o.stderr).contains(target.to_str().unwrap()), "{}", text(&o));
    assert!(target.is_dir() && std::fs::read_to_string(target.join("keep.txt")).unwrap() == "mine");
    assert_eq!(leftovers(dir.path()), Vec::<String>::new());
}

/// Issue 38 item 4: the rename itself refused (the test hook VKRAY_TEST_FAIL_RENAME=NAME asks
/// the kernel to rename onto `NAME/`, which it refuses: ENOTDIR), for each kind of output `render`
/// writes: the run fails naming the file, the file that was there keeps its bytes, and no
/// temporary is left beside it. With AOVs, the image's rename is the first: none of the AOVs is
/// written either; and an AOV's rename refused after the image's succeeded puts the old image
/// back (docs/usage.md: "a failure leaves none of them"), leaving no hidden copy behind.
#[test]
fn a_refused_rename_keeps_the_old_file_and_leaves_no_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n);
    let hidden = |dir: &Path| -> Vec<String> {
        let names = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned());
        names.filter(|n| n.starts_with('.')).collect()
    };
    for (name, aov) in [("a.png", None), ("a.jpg", None), ("a.exr", Some("depth"))] {
        std::fs::write(p(name), b"old").unwrap();
        let out = p(name);
        let mut args = vec!["render", "scenes/primitives.json", "-o", out.to_str().unwrap(), "--width", "16"];
        args.extend(["--height", "12", "--backend", "cpu"]);
        if let Some(aov) = aov {
            args.extend(["--aov", aov]);
        }
        let o = vkray(&args, &[("VKRAY_TEST_FAIL_RENAME", name)]);
        assert!(!o.status.success(), "{name}: {}", text(&o));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("cannot write {}", out.display())), "{name}: {err}");
        assert!(std::fs::read(p(name)).unwrap() == b"old", "{name} was changed by a render that failed");
        assert!(!p("a.depth.exr").exists(), "{name}: an AOV was written though the image was not");
        assert_eq!(leftovers(dir.path()), Vec::<String>::new(), "{name}");
        // Without the hook the same render replaces the file: the hook alone refused it.
        if aov.is_none() {
            let o = vkray(&args, &[]);
            assert!(o.status.success() && std::fs::read(p(name)).unwrap() != b"old", "{name}: {}", text(&o));
        }
    }
    // The last rename of three refused (the image's, then depth's, then normal's): the image is
    // put back, the depth AOV, new, removed again, the normal AOV never replaced.
    let out = p("a.exr");
    std::fs::write(p("a.normal.exr"), b"old normal").unwrap();
    let args = ["render", "scenes/primitives.json", "-o", out.to_str().unwrap(), "--width", "16", "--height", "12"];
    let args = [&args[..], &["--backend", "cpu", "--aov", "depth,normal"]].concat();
    let o = vkray(&args, &[("VKRAY_TEST_FAIL_RENAME", "a.normal.exr")]);
    assert!(!o.status.success() && text(&o).contains("a.normal.exr"), "{}", text(&o));
    assert!(std::fs::read(&out).unwrap() == b"old", "the image was replaced though an AOV failed");
    assert!(!p("a.depth.exr").exists(), "a new AOV was left though another failed");
    assert!(std::fs::read(p("a.normal.exr")).unwrap() == b"old normal", "the normal AOV was replaced");
    assert_eq!(hidden(dir.path()), Vec::<String>::new(), "temporaries or kept copies left");
}

/// tests/common's rule for "in CI" (issue 25): any value but "", "false" or "0".
#[test]
fn every_ci_spelling_counts_and_only_false_ones_do_not() {
    for yes in ["true", "1", "TRUE", "yes", "github"] {
        assert!(common::ci_value(Some(yes)), "{yes}");
    }
    for no in [None, Some(""), Some("false"), Some("0"), Some("False")] {
        assert!(!common::ci_value(no), "{no:?}");
    }
}

/// Issue 36 item 2: a `--device` that names no device is an error whatever the backend (the CPU
/// backend opens none), before any work and without touching the output.
#[test]
fn a_device_that_matches_nothing_is_refused_on_every_backend() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.png");
    let frames = dir.path().join("frames");
    let bench = dir.path().join("bench");
    let rays = dir.path().join("rays.json");
    std::fs::write(&rays, r#"[{"origin": [0, 1, 5], "direction": [0, 0, -1]}]"#).unwrap();
    let small = ["--width", "16", "--height", "12"];
    let want = "no-such-device-x9";
    let runs: Vec<Vec<&str>> = vec![
        ["render", "scenes/default.json", "-o", out.to_str().unwrap(), "--backend", "cpu", "--device", want].to_vec(),
        ["render", "scenes/default.json", "-o", out.to_str().unwrap(), "--backend", "auto", "--device", want].to_vec(),
        [
            "animate",
            "scenes/bounce.json",
            "-o",
            frames.to_str().unwrap(),
            "--frames",
            "0..1",
            "--backend",
            "cpu",
            "--device",
            want,
        ]
        .to_vec(),
        ["probe", "scenes/default.json", "--rays", rays.to_str().unwrap(), "--device", want].to_vec(),
        [
            "bench",
            "--backends-only",
            "--quick",
            "--quiet",
            "--out",
            bench.to_str().unwrap(),
            "--device",
            want,
            "scenes/default.json",
        ]
        .to_vec(),
    ];
    for mut args in runs {
        if args[0] != "probe" {
            args.extend(small);
        }
        let o = vkray(&args, &[]);
        assert!(!o.status.success(), "vkray {args:?} accepted a device that does not exist: {}", text(&o));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(&format!("--device {want:?}")), "vkray {args:?} should name the flag: {err}");
        assert!(!out.exists() && !frames.exists() && !bench.exists(), "vkray {args:?} wrote output");
    }
}

/// Issue 36 item 8: messages that say what holds. A side out of range is told the range vkray
/// takes (not u32's, not "use -- -5"); an unknown scene key far from every known one gets no
/// "did you mean". (That no help text names a Rust path is tests/docs_cli.rs's, over every
/// help text.)
#[test]
fn messages_say_what_holds() {
    for side in ["-5", "0", "99999"] {
        for flag in ["--width", "--height"] {
            let o = vkray(&["render", "scenes/default.json", "-o", "/nonexistent/x.png", flag, side], &[]);
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(!o.status.success() && err.contains("is not in 1..=16384"), "{flag} {side}: {err}");
            assert!(!err.contains("-- -5") && !err.contains("4294967295"), "{flag} {side}: {err}");
        }
    }
    let o = vkray(&["bench", "--width", "-5"], &[]);
    assert!(String::from_utf8_lossy(&o.stderr).contains("is not in 1..=16384"), "{}", text(&o));

    let dir = tempfile::tempdir().unwrap();
    for (key, hint) in [("foo", None), ("sp", Some("did you mean `spp`?"))] {
        let scene = dir.path().join("s.json");
        let text_of = std::fs::read_to_string(common::project().join("scenes/default.json")).unwrap();
        let mut json: serde_json::Value = serde_json::from_str(&text_of).unwrap();
        json["vkray"][key] = serde_json::json!(1);
        std::fs::write(&scene, json.to_string()).unwrap();
        let out = dir.path().join("a.png");
        let o = vkray(
            &["render", scene.to_str().unwrap(), "-o", out.to_str().unwrap(), "--width", "8", "--height", "6"],
            &[],
        );
        let err = String::from_utf8_lossy(&o.stderr);
        // An unknown key is a warning that names it (the render goes on).
        assert!(err.contains(&format!("unknown key `{key}`")), "{key}: {err}");
        match hint {
            Some(h) => assert!(err.contains(h), "{key} is a slip for spp: {err}"),
            None => assert!(!err.contains("did you mean"), "{key} is no slip for any key: {err}"),
        }
    }

    let afile = dir.path().join("afile");
    std::fs::write(&afile, "").unwrap();
    let o = vkray(&["bench", "--quick", "--backends-only", "--out", afile.to_str().unwrap()], &[]);
    assert!(!o.status.success() && text(&o).contains("exists and is not a folder"), "{}", text(&o));
}

/// Issue 36 item 5: values that cannot do what they say are refused (`probe --t-min nan`, with
/// which every ray misses) or said (`--threads` above the cores: the cores are used).
#[test]
fn values_out_of_reach_are_refused_or_said() {
    let dir = tempfile::tempdir().unwrap();
    let rays = dir.path().join("rays.json");
    std::fs::write(&rays, r#"[{"origin": [0, 1, 5], "direction": [0, 0, -1]}]"#).unwrap();
    for t in ["nan", "-1", "inf"] {
        let o =
            vkray(&["probe", "scenes/default.json", "--rays", rays.to_str().unwrap(), &format!("--t-min={t}")], &[]);
        assert!(!o.status.success() && text(&o).contains("--t-min"), "--t-min {t}: {}", text(&o));
    }
    let o = vkray(&["probe", "scenes/default.json", "--rays", rays.to_str().unwrap(), "--t-min", "0"], &[]);
    assert!(o.status.success(), "{}", text(&o));

    let cores = std::thread::available_parallelism().unwrap().get();
    let many = (cores * 8).to_string();
    let out = dir.path().join("a.png");
    let o = vkray(
        &[
            "render",
            "scenes/default.json",
            "-o",
            out.to_str().unwrap(),
            "--width",
            "16",
            "--height",
            "12",
            "--backend",
            "cpu",
            "--threads",
            &many,
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o));
    let all = text(&o);
    assert!(all.contains(&format!("--threads {many}")) && all.contains(&format!("using {cores}")), "{all}");
    assert!(all.contains(&format!("{cores} threads")), "the summary names the threads used: {all}");

    // A frame past the animation renders and is said; --from-frames refuses render flags.
    let o = vkray(
        &[
            "render",
            "scenes/bounce.json",
            "-o",
            out.to_str().unwrap(),
            "--width",
            "8",
            "--height",
            "6",
            "--backend",
            "cpu",
            "--frame",
            "99999",
        ],
        &[],
    );
    assert!(o.status.success() && text(&o).contains("--frame 99999 is past the scene's"), "{}", text(&o));
    let frames = dir.path().join("frames");
    let o = vkray(
        &[
            "animate",
            "scenes/bounce.json",
            "-o",
            frames.to_str().unwrap(),
            "--frames",
            "0..2",
            "--width",
            "8",
            "--height",
            "6",
            "--backend",
            "cpu",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o));
    let gif = dir.path().join("a.gif");
    for flag in [["--width", "5"], ["--spp", "4"], ["--backend", "cpu"]] {
        let o = vkray(
            &["animate", "--from-frames", frames.to_str().unwrap(), "-o", gif.to_str().unwrap(), flag[0], flag[1]],
            &[],
        );
        assert!(!o.status.success() && text(&o).contains(&format!("{} would change nothing", flag[0])), "{}", text(&o));
        assert!(!gif.exists());
    }
}

/// Issue 36 item 4: a folder vkray may not write in is refused before the render (the message
/// names the folder; it was "cannot create a temporary file", after rendering); a symbolic link is
/// written through (the link stays a link, its target takes the image and keeps its mode).
#[cfg(unix)]
#[test]
fn outputs_are_checked_before_rendering_and_written_through_links() {
    use std::os::unix::fs::PermissionsExt;
    use std::os::unix::process::CommandExt;
    let dir = tempfile::tempdir().unwrap();
    std::fs::set_permissions(dir.path(), std::fs::Permissions::from_mode(0o755)).unwrap();
    let ro = dir.path().join("ro");
    std::fs::create_dir(&ro).unwrap();
    std::fs::set_permissions(&ro, std::fs::Permissions::from_mode(0o555)).unwrap();
    // Root writes in a mode-555 folder; CI runs as root, so the render runs as nobody there.
    let privileged = std::fs::write(ro.join("probe"), b"").is_ok();
    let _ = std::fs::remove_file(ro.join("probe"));
    let out = ro.join("x.png");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_vkray"));
    cmd.args(["render", "scenes/default.json", "-o", out.to_str().unwrap(), "--spp", "16"])
        .args(["--width", "64", "--height", "48", "--backend", "cpu"])
        .current_dir(common::project());
    if privileged {
        cmd.uid(65534).gid(65534);
    }
    let o = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    assert!(err.contains(&format!("cannot write in the folder {}", ro.display())), "{err}");
    assert!(o.stdout.is_empty() && std::fs::read_dir(&ro).unwrap().next().is_none(), "{err}");

    let target = dir.path().join("real.png");
    std::fs::write(&target, b"old").unwrap();
    std::fs::set_permissions(&target, std::fs::Permissions::from_mode(0o640)).unwrap();
    let link = dir.path().join("link.png");
    std::os::unix::fs::symlink("real.png", &link).unwrap();
    let o = vkray(
        &[
            "render",
            "scenes/default.json",
            "-o",
            link.to_str().unwrap(),
            "--width",
            "20",
            "--height",
            "10",
            "--backend",
            "cpu",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o));
    assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink(), "the link was replaced by a file");
    assert_eq!(image::open(&target).unwrap().width(), 20, "the link's target holds the new image");
    assert_eq!(std::fs::metadata(&target).unwrap().permissions().mode() & 0o777, 0o640);
    assert!(leftovers(dir.path()).is_empty());
    // Root may keep a replaced file's owner, and does.
    if privileged {
        use std::os::unix::fs::MetadataExt;
        std::os::unix::fs::chown(&target, Some(65534), Some(65534)).unwrap();
        let o = vkray(
            &[
                "render",
                "scenes/default.json",
                "-o",
                link.to_str().unwrap(),
                "--width",
                "21",
                "--height",
                "10",
                "--backend",
                "cpu",
            ],
            &[],
        );
        assert!(o.status.success(), "{}", text(&o));
        let m = std::fs::metadata(&target).unwrap();
        assert_eq!((m.uid(), m.gid(), image::open(&target).unwrap().width()), (65534, 65534, 21));
    }
}

/// Issue 36 item 6: the render summary's time is wall time to the image in place, writing
/// included: at least the sum of the phases `--timings` prints (each rounded to 1 ms, hence the
/// 3 ms slack for three terms).
#[test]
fn the_summary_time_includes_writing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    let o = vkray(
        &[
            "render",
            "scenes/default.json",
            "-o",
            out.to_str().unwrap(),
            "--width",
            "1024",
            "--height",
            "768",
            "--backend",
            "cpu",
            "--timings",
        ],
        &[],
    );
    assert!(o.status.success(), "{}", text(&o));
    let (stdout, stderr) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
    let seconds = |s: &str| -> Vec<f64> {
        // Each number just before " s" (the text after the last " s" is no time).
        let parts: Vec<&str> = s.split(" s").collect();
        parts[..parts.len() - 1]
            .iter()
            .filter_map(|p| p.rsplit(' ').next().and_then(|n| n.parse::<f64>().ok()))
            .collect()
    };
    let summary = seconds(stdout.split(" in ").nth(1).expect("a summary with its time"))[0];
    let timings = stderr.lines().find(|l| l.contains("timings:")).expect("a timings line");
    let phases: f64 = seconds(timings).iter().sum();
    let write = seconds(timings.split("write ").nth(1).unwrap())[0];
    assert!(write > 0.003, "the write must be long enough to tell: {timings}");
    assert!(summary + 0.003 >= phases, "summary {summary} s is less than the phases' {phases} s: {stdout}{timings}");
}

/// Issue 38 item 5: `--timings` prints, on one stderr line, each phase docs/usage.md names in the
/// order they run (load, device, flatten and BVH build, upload and pipeline, render, write; the
/// CPU backend opens no device and uploads nothing), each a time in seconds, and the BVH's nodes,
/// size and depth: those of the scene's BVH as the library builds it, its nodes counted and its
/// depth walked here, 32 bytes a node and 4 a reference. `--accel none` says there is none.
#[test]
fn timings_name_every_phase_and_the_bvh() {
    let path = common::project().join("scenes/bunny.json");
    let bvh = vkray::render::backend::scene_data::<f32>(&common::scene_at(&path, 16, 12), 0).bvh;
    fn depth(nodes: &[vkray::layout::GpuBvhNode], i: usize) -> u32 {
        let n = &nodes[i];
        if n.count > 0 {
            1
        } else {
            1 + depth(nodes, n.first as usize).max(depth(nodes, n.first as usize + 1))
        }
    }
    let mib = (bvh.nodes.len() * 32 + bvh.refs.len() * 4) as f64 / (1 << 20) as f64;
    let want_bvh = format!("BVH {} nodes, {mib:.1} MiB, depth {}", bvh.nodes.len(), depth(&bvh.nodes, 0));
    assert!(mib >= 0.1, "a BVH large enough that its size shows: {want_bvh}");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    let run = |backend: &str, more: &[&str]| {
        let args = ["render", "scenes/bunny.json", "-o", out.to_str().unwrap(), "--width", "16", "--height", "12"];
        vkray(&[&args[..], &["--backend", backend, "--timings"], more].concat(), &[])
    };
    let cpu = ["load", "flatten+bvh", "render", "write"];
    let gpu = ["load", "device", "flatten+bvh", "upload+pipeline", "render", "write"];
    for (backend, phases, more, bvh) in [
        ("cpu", &cpu[..], &[][..], want_bvh.as_str()),
        ("cpu", &cpu, &["--accel", "none"], "no BVH"),
        ("gpu", &gpu, &[], &want_bvh),
    ] {
        let o = run(backend, more);
        if backend == "gpu" && !o.status.success() && text(&o).contains("no Vulkan") && !common::in_ci() {
            common::skip("no Vulkan device for the GPU's phases");
            continue;
        }
        assert!(o.status.success(), "{}", text(&o));
        let err = String::from_utf8_lossy(&o.stderr);
        let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("vkray: timings: ")).collect();
        let [line] = lines[..] else { panic!("{backend}: one timings line, not {}: {err}", lines.len()) };
        let (times, size) = line["vkray: timings: ".len()..].split_once("; ").expect("phases; BVH");
        let named: Vec<&str> = times
            .split(", ")
            .map(|t| {
                let (name, secs) =
                    t.split_once(' ').unwrap_or_else(|| panic!("{backend}: a phase is NAME SECONDS s: {t}"));
                let secs = secs.strip_suffix(" s").and_then(|x| x.parse::<f64>().ok());
                assert!(secs.is_some_and(|x| x >= 0.0), "{backend}: phase {name}'s time: {t}");
                name
            })
            .collect();
        assert_eq!(named, phases, "{backend} {more:?}: {line}");
        assert_eq!(size, bvh, "{backend} {more:?}: {line}");
    }
}

/// Issue 36 item 3: one output rule. `compare --diff` follows its name as `render -o` does (PNG,
/// JPEG, `-` for standard output with the statistics on stderr; anything else refused before
/// reading), `compare` reads the EXR vkray writes (equal to the PNG of the same render), and
/// `-o -` on a terminal (a pseudo-terminal from `script`) is refused.
#[test]
fn outputs_follow_one_rule_and_compare_reads_what_vkray_writes() {
    let dir = tempfile::tempdir().unwrap();
    let p = |n: &str| dir.path().join(n).to_str().unwrap().to_string();
    for name in ["a.png", "a.exr"] {
        let o = vkray(
            &["render", "scenes/default.json", "-o", &p(name), "--width", "40", "--height", "30", "--backend", "cpu"],
            &[],
        );
        assert!(o.status.success(), "{}", text(&o));
    }
    let o = vkray(&["compare", &p("a.png"), &p("a.exr")], &[]);
    assert!(o.status.success() && String::from_utf8_lossy(&o.stdout).contains("max abs 0/255"), "{}", text(&o));

    let o = vkray(&["compare", &p("a.png"), &p("a.png"), "--diff", &p("d.jpg")], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert_eq!(&std::fs::read(p("d.jpg")).unwrap()[..2], &[0xFF, 0xD8], "a .jpg diff is a JPEG");
    for bad in ["d.txt", "d.exr", "d"] {
        let o = vkray(&["compare", &p("a.png"), &p("a.png"), "--diff", &p(bad)], &[]);
        assert!(!o.status.success() && text(&o).contains("--diff"), "{bad}: {}", text(&o));
        assert!(!Path::new(&p(bad)).exists(), "{bad} was written");
        assert!(o.stdout.is_empty(), "{bad}: the statistics were printed before the refusal");
    }
    let o = vkray(&["compare", &p("a.png"), &p("a.png"), "--diff", "-"], &[]);
    assert!(o.status.success(), "{}", text(&o));
    assert!(o.stdout.starts_with(b"\x89PNG"), "the diff's PNG on stdout");
    assert!(String::from_utf8_lossy(&o.stderr).contains("RMSE"), "the statistics on stderr");
    assert!(!common::project().join("-").exists());

    // `script` (util-linux, in every Debian) gives the command a pseudo-terminal for stdout.
    let bin = env!("CARGO_BIN_EXE_vkray");
    for args in [
        format!("{bin} render scenes/default.json -o - --width 8 --height 6 --backend cpu"),
        format!("{bin} compare {} {} --diff -", p("a.png"), p("a.png")),
    ] {
        let o =
            Command::new("script").args(["-qec", &args, "/dev/null"]).current_dir(common::project()).output().unwrap();
        let all = text(&o);
        assert!(!o.status.success() && all.contains("standard output is a terminal"), "{args}: {all}");
        assert!(!all.contains("PNG\r\n") && !all.contains("IHDR"), "{args}: PNG bytes went to the terminal");
    }
}
