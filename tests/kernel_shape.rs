//! The render kernel's shape that its speed rests on (issue 19): every ray a path traces (camera,
//! bounce and shadow rays) goes through one call of `find_hit`, so lavapipe and any driver that
//! inlines the whole kernel hold one copy of the traversal. Read off the SPIR-V the build made
//! (glslang keeps functions as functions and leaves out those main never reaches), for both
//! precisions.

use vkray::gpu::pack::KernelReal;

/// SPIR-V words of a module (little-endian, as glslang writes them).
fn words(bytes: &[u8]) -> Vec<u32> {
    assert_eq!(bytes.len() % 4, 0, "SPIR-V is a sequence of 32-bit words");
    let w: Vec<u32> = bytes.chunks_exact(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect();
    assert_eq!(w[0], 0x0723_0203, "the SPIR-V magic number");
    w
}

/// The literal string of an instruction's operands (nul-terminated, packed four bytes a word).
fn literal(operands: &[u32]) -> String {
    let bytes: Vec<u8> = operands.iter().flat_map(|w| w.to_le_bytes()).take_while(|&b| b != 0).collect();
    String::from_utf8(bytes).expect("a UTF-8 name")
}

/// For each function of the module named `name(...)` by OpName: how many OpFunctionCall
/// instructions call it.
fn call_sites(spv: &[u8], name: &str) -> Vec<usize> {
    const OP_NAME: u32 = 5;
    const OP_FUNCTION_CALL: u32 = 57;
    let w = words(spv);
    let mut at = 5;
    let mut named = vec![];
    let mut calls = vec![];
    while at < w.len() {
        let (count, opcode) = ((w[at] >> 16) as usize, w[at] & 0xffff);
        assert!(count > 0 && at + count <= w.len(), "a well-formed instruction at word {at}");
        let operands = &w[at + 1..at + count];
        if opcode == OP_NAME && literal(&operands[1..]).starts_with(&format!("{name}(")) {
            named.push(operands[0]);
        }
        if opcode == OP_FUNCTION_CALL {
            calls.push(operands[2]);
        }
        at += count;
    }
    named.iter().map(|id| calls.iter().filter(|c| *c == id).count()).collect()
}

#[test]
fn every_ray_goes_through_one_find_hit() {
    for (kernel, spv) in [(f32::RENDER_KERNEL, f32::RENDER_SPV), (f64::RENDER_KERNEL, f64::RENDER_SPV)] {
        assert_eq!(call_sites(spv, "find_hit"), vec![1], "{kernel}: find_hit, one function called at one place");
        // The traversal itself is find_hit's, and path_step, called once from the lane loop, is
        // the one caller of find_hit.
        assert_eq!(call_sites(spv, "traverse_bvh"), vec![1], "{kernel}: traverse_bvh");
        assert_eq!(call_sites(spv, "path_step"), vec![1], "{kernel}: path_step");
        // What would add a second traversal: the closest-hit wrapper the probe kernel uses.
        assert_eq!(call_sites(spv, "intersect_scene"), Vec::<usize>::new(), "{kernel}: intersect_scene is the probe's");
    }
}

/// The parser above finds calls where there are some (so the test above cannot pass on a module
/// it failed to read): the intersectors are called from their hit_ functions.
#[test]
fn the_call_counter_sees_calls() {
    let spheres = call_sites(f32::RENDER_SPV, "hit_sphere");
    assert_eq!(spheres.len(), 1, "hit_sphere is one function");
    assert!(spheres[0] >= 2, "hit_sphere is called by the linear loop and hit_kind: {spheres:?}");
}
