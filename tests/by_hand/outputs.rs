//! The per-pixel outputs (issue 38 item 5), from docs/usage.md `--aov`: the object, the depth
//! ("distance from the eye along the pixel's unit camera ray") and the normal ("turned towards
//! the camera") of what the primary ray met, whatever the path does after it.
//!
//! The scenes are the corridor of bounces.rs cut short: a mirror floor y = 0 (object 0) under a
//! BASIC ceiling y = 10 (object 1) whose given normal (0, 1, 0) points away from the camera
//! below it. A 1×1 look-at frame from (0, 5, 0), whose one ray is the forward direction:
//! - towards (5, 0, 0): the ray meets the floor at (5, 0, 0), t = |(5, −5, 0)| = 5√2, where the
//!   normal (0, 1, 0) already faces the ray; the reflected ray (1, 1, 0)/√2 goes on to the
//!   ceiling at (15, 10, 0), another 10√2, whose turned normal is (0, −1, 0). So the outputs are
//!   object 0, depth 5√2, normal (0, 1, 0); a depth that leaked from the reflection would be
//!   15√2 (the path's length) or 10√2 (its last segment), and the normal or object the ceiling's;
//! - towards (5, 10, 0): the ray meets the ceiling from below at t = 5√2, and its normal,
//!   turned towards the ray, is (0, −1, 0), not the (0, 1, 0) the scene gives.

use super::{every_backend, scene, OUTPUT_ROUNDING};

fn corridor(look_at: [f64; 3]) -> String {
    let [x, y, z] = look_at;
    format!(
        r#"{{"lights": [{{"pos": [0, 5, 0], "color": [1, 1, 1], "intensity": 1, "attenuate": 1}}],
        "objects": [
          {{"type": "plane", "normal": [0, 1, 0], "dist": 0, "material": {{"type": "PHONG_MATERIAL",
            "color": [0.9, 0.9, 0.9], "specular": [0, 0, 0], "shininess": 10, "reflectType": "MIRROR_REFLECT", "reflectivity": 0.5}}}},
          {{"type": "plane", "normal": [0, 1, 0], "dist": 10, "material": {{"type": "BASIC_MATERIAL", "color": [1, 1, 1]}}}}],
        "vkray": {{"width": 1, "height": 1, "camera": {{"position": [0, 5, 0], "lookAt": [{x}, {y}, {z}], "up": [0, 0, 1], "fovY": 40}}}}}}"#
    )
}

/// Pixel 0's object, depth and normal on every backend. Tolerances: the normal is a plane's
/// given one, (0, ±1, 0), exact in both precisions, and turning it is a negation: held exactly.
/// The depth: f64, the output's rounding to f32; f32, 3e-7 relative: the forward direction's
/// normalisation (a square root and a division, 2⁻²⁴ each) and the plane's division, about five
/// roundings of 6e-8. A leaked depth is twice or three times this one.
fn assert_outputs(text: &str, object: u32, normal: [f32; 3], what: &str) {
    let depth = 5.0 * 2f64.sqrt();
    for r in every_backend(&scene(text)) {
        let f = &r.frame;
        assert_eq!(f.object[0], object, "{what} on {}: the primary ray's object", r.backend);
        assert_eq!(f.normal[0], normal, "{what} on {}: the primary hit's normal, turned towards the ray", r.backend);
        let tol = if r.f32 { 3e-7 } else { OUTPUT_ROUNDING };
        let got = f.depth[0] as f64;
        assert!(
            (got - depth).abs() <= tol * depth,
            "{what} on {}: depth {got}, want 5√2 = {depth} (a leak from the reflection: 15√2 = {}, 10√2 = {})",
            r.backend,
            3.0 * depth,
            2.0 * depth
        );
    }
}

#[test]
fn depth_normal_and_object_are_the_primary_hits_through_a_reflection() {
    assert_outputs(&corridor([5.0, 0.0, 0.0]), 0, [0.0, 1.0, 0.0], "the mirror floor");
}

#[test]
fn the_normal_is_turned_to_face_the_camera_ray() {
    assert_outputs(&corridor([5.0, 10.0, 0.0]), 1, [0.0, -1.0, 0.0], "the ceiling from below");
}
