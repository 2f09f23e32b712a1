//! The OBJ loader on any bytes, through a scene that uses the file as a mesh.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    vkray::lab::fuzzing::obj_mesh(data);
});
