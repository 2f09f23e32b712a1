//! The whole load path: a scene (before the first NUL byte) and the OBJ file it may name as
//! `mesh.obj` (after it), loaded, flattened and checked.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    vkray::lab::fuzzing::load_path(data);
});
