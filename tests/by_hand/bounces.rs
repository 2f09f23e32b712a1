//! Paths of more than one bounce (issue 38 item 3), from ../shared/scene-format.md §2
//! "Bounces": up to maxDepth (default 8) segments; at each hit add weight · localColor, and on a
//! MIRROR or GLASS with reflectivity ≥ EPS continue, the weight multiplied by the reflectivity;
//! otherwise stop.
//!
//! The scenes are a corridor between two mirror planes, y = 0 (the floor) and y = 10 (the
//! ceiling), each PHONG with specular 0 (a mirror gets only the specular term: nothing of its
//! own). The camera ray starts at (0, 5, 0) along (1, −1, 0)/√2 (a 1×1 look-at frame towards
//! (5, 0, 0), whose one ray is the forward direction) and zigzags at 45°: its k-th mirror hit is at
//! x = 5 + 10(k − 1), on the floor for odd k, on the ceiling for even k. A BASIC wall x = X ends
//! it: BASIC adds its colour once per light that sees the point (one light, beside the wall), so
//! the pixel is (product of the reflectivities met) · colour.

use super::{every_backend, scene, OUTPUT_ROUNDING};

const WALL_COLOUR: [f64; 3] = [0.8, 0.4, 0.2];

/// The corridor with floor and ceiling reflectivities, the wall at x = `wall`, and `extra` in
/// the vkray block.
fn corridor(floor: f64, ceiling: f64, wall: f64, extra: &str) -> String {
    let mirror = |normal: i32, dist: f64, r: f64| {
        format!(
            r#"{{"type": "plane", "normal": [0, {normal}, 0], "dist": {dist}, "material": {{"type": "PHONG_MATERIAL",
            "color": [0.9, 0.9, 0.9], "specular": [0, 0, 0], "shininess": 10, "reflectType": "MIRROR_REFLECT", "reflectivity": {r}}}}}"#
        )
    };
    let [a, b, c] = WALL_COLOUR;
    format!(
        r#"{{"lights": [{{"pos": [{light}, 5, 0], "color": [1, 1, 1], "intensity": 1, "attenuate": 1}}],
        "objects": [{floor}, {ceiling},
          {{"type": "plane", "normal": [1, 0, 0], "dist": {wall}, "material": {{"type": "BASIC_MATERIAL", "color": [{a}, {b}, {c}]}}}}],
        "vkray": {{"width": 1, "height": 1, "camera": {{"position": [0, 5, 0], "lookAt": [5, 0, 0], "up": [0, 1, 0], "fovY": 40}}{extra}}}}}"#,
        light = wall - 2.0,
        floor = mirror(1, 0.0, floor),
        ceiling = mirror(1, 10.0, ceiling),
    )
}

/// The pixel on every backend against weight · WALL_COLOUR. Tolerances: f64, the output's
/// rounding to f32 (the weights are products of powers of two, exact, or of 0.001 and 1; the
/// colour is BASIC's own). f32: the colour and a reflectivity rounded to f32 (2⁻²⁴ relative
/// each) and one product per bounce, exact for powers of two: at most three roundings here
/// (0.001's, its product and the colour's), 1.8e-7; 2e-7. A bounce's reflectivity applied twice
/// or not at all changes the weight by a factor 2 or more.
fn assert_weight(text: &str, weight: f64, what: &str) {
    for r in every_backend(&scene(text)) {
        let tol = if r.f32 { 2e-7 } else { OUTPUT_ROUNDING };
        let c = r.frame.color[0];
        for ch in 0..3 {
            let want = weight * WALL_COLOUR[ch];
            let got = c[ch] as f64;
            assert!(
                (got - want).abs() <= tol * want.max(f64::MIN_POSITIVE) || (want == 0.0 && got == 0.0),
                "{what} on {}: channel {ch} is {got}, want {want} (weight {weight}; got {} of the wall's colour)",
                r.backend,
                got / WALL_COLOUR[ch]
            );
        }
    }
}

/// Two mirrors, 0.5 then 0.25: the wall at x = 20 is met after the floor (x = 5) and the ceiling
/// (x = 15), the ray coming down from (15, 10) reaching x = 20 at y = 5. Weight 0.5 · 0.25 =
/// 0.125: the pixel is (0.1, 0.05, 0.025). Swapped (0.25 first) the same: a product.
#[test]
fn reflectivity_multiplies_along_the_path() {
    assert_weight(&corridor(0.5, 0.25, 20.0, ""), 0.125, "floor 0.5, ceiling 0.25");
    assert_weight(&corridor(0.25, 0.5, 20.0, ""), 0.125, "floor 0.25, ceiling 0.5");
    // Three mirrors (floor, ceiling, floor at x = 25): the wall at 30 is met with 0.5·0.25·0.5.
    assert_weight(&corridor(0.5, 0.25, 30.0, ""), 0.0625, "three bounces");
}

/// The default maxDepth is 8 segments: 7 mirror hits and the wall (the eighth segment), not 8
/// and the wall. Mirrors of 0.5: the wall at x = 70 comes after the hits at 5, 15, ..., 65
/// (seven), weight 0.5⁷ = 1/128; at x = 80 after eight (the ninth segment): black. With
/// maxDepth 9 that ninth segment is traced: 0.5⁸.
#[test]
fn the_default_max_depth_is_eight_segments() {
    assert_weight(&corridor(0.5, 0.5, 70.0, ""), 1.0 / 128.0, "seven bounces, default maxDepth");
    assert_weight(&corridor(0.5, 0.5, 80.0, ""), 0.0, "eight bounces, default maxDepth");
    assert_weight(&corridor(0.5, 0.5, 80.0, r#", "maxDepth": 9"#), 1.0 / 256.0, "eight bounces, maxDepth 9");
}

/// A reflectivity below EPS (1e-3 by default) ends the path; at EPS it goes on. The wall at 20
/// behind two mirrors: with the floor at 0.0009 the path ends there (the floor adds nothing of
/// its own), black; at 0.001 (= EPS, the same number in both precisions) the weight is 0.001 ·
/// 1 (a ceiling of reflectivity 1).
#[test]
fn a_reflectivity_below_eps_ends_the_path() {
    assert_weight(&corridor(0.0009, 1.0, 20.0, ""), 0.0, "reflectivity 0.0009 < EPS");
    assert_weight(&corridor(0.001, 1.0, 20.0, ""), 0.001, "reflectivity 0.001 = EPS");
    // With eps raised to 0.01 the same 0.001 ends the path: it is EPS that decides.
    assert_weight(&corridor(0.001, 1.0, 20.0, r#", "eps": 0.01"#), 0.0, "reflectivity 0.001 < eps 0.01");
}
