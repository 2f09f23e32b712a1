//! The test hooks: `VKRAY_TEST_*` variables that let a test put the program in a state it cannot
//! reach on this machine or in time (a hung device, a pre-1.1 device, a render held at a known
//! frame). Read only in a build with the `test-hooks` feature, which `cargo test` turns on
//! through the crate's dev-dependency on itself; a user's `cargo build` or `cargo install` has
//! none, and every hook reads as unset there. tests/test_hooks.rs checks that no other file reads
//! one.

/// The hook `name`'s value (a `VKRAY_TEST_*` variable), or None where it is unset or the build
/// has no hooks.
pub fn var(name: &str) -> Option<String> {
    debug_assert!(name.starts_with("VKRAY_TEST_"), "{name} is not a test hook");
    if cfg!(feature = "test-hooks") {
        std::env::var(name).ok()
    } else {
        None
    }
}

/// Whether the hook `name` is set to 1.
pub fn flag(name: &str) -> bool {
    var(name).is_some_and(|v| v == "1")
}
