//! The scene parser on any bytes: every input either loads or returns an error, and a scene that
//! loads flattens (f32 and f64, BVH built) into data that satisfies the kernel's invariants.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    vkray::lab::fuzzing::scene_json(data);
});
