//! The render kernels as AMD GPUs' own compiler builds them (issue 33): Mesa 25's RADV, from the
//! mesa-vulkan-drivers .ci/run installs, makes a null device of an AMD family when
//! RADV_FORCE_FAMILY names one. It has no hardware: pipelines compile to that family's ISA and
//! report their statistics through VK_KHR_pipeline_executable_properties, which `vkray info
//! --kernels --json` prints; nothing may run on it. Each child process gets the variables for
//! itself, so no other test (and no `auto`) ever sees the null device. docs/real-gpus.md keeps
//! the figures per family.

mod common;

use serde_json::Value;
use std::path::Path;
use std::process::Command;

/// RADV's ICD as Debian's mesa-vulkan-drivers installs it.
const RADV_ICD: &str = "/usr/share/vulkan/icd.d/radeon_icd.json";

/// RDNA3, RDNA2 and GCN5: the generations the bars name.
const FAMILIES: [&str; 3] = ["navi31", "navi21", "vega10"];

/// The most VGPRs the f32 kernel may take: half of a wave's 256, 8 waves a SIMD on RDNA3.
const F32_VGPRS: f64 = 128.0;
/// The ray-query kernel's before issue 33, which it may not pass.
const RAY_QUERY_VGPRS: f64 = 144.0;

fn radv() -> Option<&'static Path> {
    let icd = Path::new(RADV_ICD);
    if icd.is_file() {
        Some(icd)
    } else {
        common::skip(&format!("no RADV ICD at {RADV_ICD} (mesa-vulkan-drivers from bookworm-backports)"));
        None
    }
}

/// `vkray ARGS` with only RADV, as a null device of `family` where one is given.
fn vkray_on_radv(icd: &Path, family: Option<&str>, args: &[&str]) -> std::process::Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_vkray"));
    cmd.current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .env("VK_DRIVER_FILES", icd)
        .env("VK_ICD_FILENAMES", icd)
        .env_remove("RADV_FORCE_FAMILY")
        .env_remove("VKRAY_TEST_DEVICE");
    if let Some(f) = family {
        cmd.env("RADV_FORCE_FAMILY", f);
    }
    cmd.output().expect("run vkray")
}

/// Each kernel `vkray info --kernels` compiled for `scene` on `family`, by "precision/accel".
fn kernels(icd: &Path, family: &str, scene: &str, extra: &[&str]) -> Vec<(String, Value)> {
    let mut args = vec!["info", "--kernels", scene, "--json"];
    args.extend(extra);
    let out = vkray_on_radv(icd, Some(family), &args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{family} {scene} {extra:?}: vkray info failed: {stderr}");
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("{family}: not JSON: {e}"));
    assert_eq!(doc["statistics"], true, "{family}: RADV offers no kernel statistics: {doc}");
    let name = doc["device"].as_str().unwrap_or_default().to_ascii_uppercase();
    assert!(name.contains(&family.to_ascii_uppercase()), "{family}: the device is {name}, not the null device");
    doc["kernels"]
        .as_array()
        .expect("a kernel list")
        .iter()
        .map(|k| {
            let tag = format!("{}/{}", k["precision"].as_str().unwrap(), k["accel"].as_str().unwrap());
            let exes = k["executables"].as_array().expect("executables");
            assert_eq!(exes.len(), 1, "{family} {tag}: a compute pipeline has one executable");
            (tag, exes[0]["statistics"].clone())
        })
        .collect()
}

/// Statistic `name` of a kernel (RADV's spelling); its absence fails: a renamed statistic must
/// not pass every bar by reading as nothing.
fn stat(stats: &Value, name: &str, what: &str) -> f64 {
    stats[name].as_f64().unwrap_or_else(|| panic!("{what}: no statistic {name:?} in {stats}"))
}

#[test]
fn render_kernels_fit_half_the_register_file_on_amd_families() {
    let Some(icd) = radv() else { return };
    let scenes: [(&str, &[&str]); 4] = [
        ("scenes/default.json", &[]),
        ("scenes/bunny.json", &[]),
        ("scenes/soft_jittered.json", &[]),
        ("scenes/default.json", &["--soft-shadows", "4"]),
    ];
    let mut table = vec![];
    for family in FAMILIES {
        for (scene, extra) in scenes {
            let compiled = kernels(icd, family, scene, extra);
            let tags: Vec<&str> = compiled.iter().map(|(t, _)| t.as_str()).collect();
            assert!(tags.contains(&"f32/bvh") && tags.contains(&"f64/bvh"), "{family} {scene}: {tags:?}");
            let rdna = family.starts_with("navi");
            assert_eq!(tags.contains(&"f32/hw"), rdna, "{family} {scene}: ray queries on RDNA2/3 only: {tags:?}");
            for (tag, stats) in &compiled {
                let what = format!("{family} {scene} {extra:?} {tag}");
                let vgprs = stat(stats, "VGPRs", &what);
                let (spilled, scratch) = (stat(stats, "Spilled VGPRs", &what), stat(stats, "Scratch size", &what));
                table.push(format!("{what}: {vgprs} VGPRs, {spilled} spilled, scratch {scratch}"));
                match tag.as_str() {
                    "f32/bvh" => {
                        assert!(vgprs <= F32_VGPRS, "{what}: {vgprs} VGPRs (bar {F32_VGPRS})");
                        assert_eq!((spilled, scratch), (0.0, 0.0), "{what}: spills or scratch");
                    }
                    "f64/bvh" if family == "navi31" => assert_eq!(scratch, 0.0, "{what}: scratch"),
                    "f32/hw" => assert!(vgprs <= RAY_QUERY_VGPRS, "{what}: {vgprs} VGPRs (bar {RAY_QUERY_VGPRS})"),
                    _ => {}
                }
            }
        }
    }
    println!("{}", table.join("\n"));
}

/// The null device compiles; it cannot run. RADV makes one only when RADV_FORCE_FAMILY is set,
/// and then a render must refuse it with an error saying why, not crash on it.
#[test]
fn a_null_device_is_never_rendered_on() {
    let Some(icd) = radv() else { return };
    // Without the variable RADV finds no AMD GPU here (Mesa 25 fails the enumeration outright).
    let listed = vkray_on_radv(icd, None, &["info"]);
    let text = String::from_utf8_lossy(&listed.stdout);
    assert!(!text.contains("RADV"), "RADV listed a device without RADV_FORCE_FAMILY: {text}");
    let dir = tempfile::tempdir().unwrap();
    let out_png = dir.path().join("out.png");
    let out_arg = out_png.to_str().unwrap();
    for backend in ["auto", "gpu"] {
        let args =
            ["render", "scenes/default.json", "--backend", backend, "--width", "16", "--height", "16", "-o", out_arg];
        let out = vkray_on_radv(icd, Some("navi31"), &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.code().is_some(), "--backend {backend} on a null device crashed: {stderr}");
        if backend == "gpu" {
            assert!(!out.status.success(), "--backend gpu rendered on a null device");
            assert!(stderr.contains("RADV_FORCE_FAMILY"), "--backend gpu: the error does not say why: {stderr}");
            assert!(!out_png.exists(), "a failed render left {out_arg}");
        } else {
            // auto renders on the CPU backend, saying why: the null device, or (on a machine with
            // no GPU node, as CI's) that no GPU is there at all.
            assert!(out.status.success() && out_png.exists(), "--backend auto: {stderr}");
            assert!(stderr.contains("CPU backend"), "--backend auto did not say it rendered on the CPU: {stderr}");
            std::fs::remove_file(&out_png).unwrap();
        }
    }
}
