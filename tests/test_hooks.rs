//! The test hooks (src/test_hooks.rs) are read in one place, which a build without the
//! `test-hooks` feature compiles to "unset": no other file of src/ names a `VKRAY_TEST_*`
//! variable outside a comment, and this test build has the hooks (the dev-dependency).

mod common;

use std::path::Path;

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn only_test_hooks_rs_reads_a_test_hook() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = vec![];
    rust_files(&src, &mut files);
    let mut readers = vec![];
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            // A hook's name in code must go through test_hooks::var or ::flag.
            if code.contains("\"VKRAY_TEST_") && !code.contains("test_hooks::") && !f.ends_with("test_hooks.rs") {
                readers.push(format!("{}:{}: {}", f.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(readers.is_empty(), "test hooks read outside src/test_hooks.rs:\n{}", readers.join("\n"));
}

/// `cargo test` builds the binary the tests spawn with its hooks (the dev-dependency on itself),
/// and `vkray info` marks a device below Vulkan 1.1 unsupported (docs/usage.md; issue 38 item 5):
/// every device line when each is described as 1.0 (VKRAY_TEST_DEVICE_API), the version the
/// line shows; none described as 1.1, the least vkray takes.
#[test]
fn the_binary_the_tests_spawn_has_its_hooks_and_info_marks_a_pre_1_1_device() {
    let info = |api: &str| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_vkray"))
            .arg("info")
            .env("VKRAY_TEST_DEVICE_API", api)
            .output()
            .expect("run vkray info");
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    let old = info("1.0");
    if old.contains("no Vulkan devices") {
        return common::skip(&format!("no Vulkan device to describe:\n{old}"));
    }
    // A device's first line: "0: NAME (KIND), Vulkan 1.0.0, driver ...".
    let devices = |text: &str| -> Vec<String> {
        text.lines()
            .filter(|l| l.split(':').next().is_some_and(|i| i.parse::<u32>().is_ok()))
            .map(String::from)
            .collect()
    };
    let marked = " - unsupported: vkray needs Vulkan 1.1";
    let lines = devices(&old);
    assert!(!lines.is_empty(), "no device lines:\n{old}");
    for l in &lines {
        assert!(l.contains(", Vulkan 1.0.0,") && l.ends_with(marked), "the hook was not read, or 1.0 not marked:\n{l}");
    }
    let least = info("1.1");
    for l in devices(&least) {
        assert!(l.contains(", Vulkan 1.1.0,") && !l.contains("unsupported"), "Vulkan 1.1 is enough:\n{l}");
    }
}
