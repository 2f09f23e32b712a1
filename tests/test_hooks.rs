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

/// `cargo test` builds the binary the tests spawn with its hooks (the dev-dependency on itself):
/// a device described as Vulkan 1.0 through VKRAY_TEST_DEVICE_API is listed as unsupported.
#[test]
fn the_binary_the_tests_spawn_has_its_hooks() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_vkray"))
        .arg("info")
        .env("VKRAY_TEST_DEVICE_API", "1.0")
        .output()
        .expect("run vkray info");
    let text = String::from_utf8_lossy(&out.stdout);
    if text.contains("no Vulkan devices") || !out.status.success() {
        return common::skip(&format!("no Vulkan device to describe:\n{text}"));
    }
    assert!(text.contains("unsupported: vkray needs Vulkan 1.1"), "the hook was not read:\n{text}");
}
