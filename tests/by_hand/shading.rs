//! The light model against values worked out by hand (issue 25 item 1), not against the kernel's
//! twin: a mistake both twins shared would pass every parity test, and fails here. Each test's
//! comment derives its expected colour from ../shared/scene-format.md §2 ("Light model",
//! "Bounces", "Refraction"); the scenes are small enough that the geometry is exact (hits at the
//! origin, light directions at 45°). These run on the f64 reference's own functions (a colour
//! along one ray, one refraction); the kernel is held to them through the twins' parity.
//!
//! Tolerances, each at what its arithmetic needs: EXACT where the derivation is exact and the
//! reference computes it in f64 (a dozen roundings of 2⁻⁵³ through square roots and divisions
//! are 1.3e-15; 1e-14 leaves room); PHONG for the highlight, which both twins raise to the
//! shininess in f32 (GLSL has no double pow); DECIMALS for directions given to seven decimals.

use glam::DVec3;
use std::path::Path;
use vkray::flat::SceneData;
use vkray::reference::trace::{continue_ray, surface_facing, trace_ray};
use vkray::reference::types::Ray;
use vkray::render::backend::scene_data;

fn scene(lights: &str, objects: &str, vkray: &str) -> SceneData<f64> {
    let text = format!(r#"{{"lights": [{lights}], "objects": [{objects}], "vkray": {{{vkray}}}}}"#);
    let s = vkray::scene::parse_scene(&text, Path::new("by-hand.json")).unwrap();
    scene_data::<f64>(&s, 0)
}

/// The colour a camera ray from `from` towards `to` gathers.
fn color(data: &SceneData<f64>, from: DVec3, to: DVec3) -> DVec3 {
    trace_ray(data, Ray { origin: from, dir: (to - from).normalize() }, 0).0
}

/// `got` within `rel` of `want`'s largest component, componentwise.
fn close(got: DVec3, want: DVec3, rel: f64, what: &str) {
    within(got, want, rel * want.abs().max_element(), what);
}

/// `got` within `abs` of `want`, componentwise.
fn within(got: DVec3, want: DVec3, abs: f64, what: &str) {
    let err = (got - want).abs().max_element();
    assert!(err <= abs, "{what}: got {got}, want {want} (off by {err:e}, more than {abs:e})");
}

/// f64 arithmetic on an exact derivation.
const EXACT: f64 = 1e-14;

/// The Phong highlight: R·V rounded to f32 (2⁻²⁴ relative), squared by pow (twice that) and pow's
/// own error (at most 1 ulp, 2⁻²³ relative): 2.4e-7 of the highlight, which is under half of the
/// colour (0.042 of 0.092 off the peak; at the peak R·V rounds to 1 and pow is exact).
const PHONG: f64 = 2.4e-7;

/// A unit direction whose hand values are rounded to seven decimals: each component within half a
/// unit of the seventh, 5e-8 absolute (an ulp's worth of f64 arithmetic on top is 1e-16).
const DECIMALS: f64 = 5e-8;

const FLOOR_LAMBERT: &str = r#"{"type": "plane", "normal": [0, 1, 0], "dist": 0, "material": {"type": "LAMBERT_MATERIAL", "color": [0.5, 0.5, 0.5]}}"#;

/// Lambert: the floor y = 0 seen straight down at the origin, one light at (10, 10, 0).
/// L = (1, 1, 0)/√2, N = (0, 1, 0), so N·L = 1/√2; d = 10√2; attenuation = attenuate·d = 2·10√2.
/// diffuse = color · N·L · intensity · lightColor / attenuation
///         = 0.5 · (1/√2) · 4 · (1, 0.5, 0.25) / (20√2) = 0.05 · (1, 0.5, 0.25).
#[test]
fn lambert_is_n_dot_l_times_intensity_over_attenuate_times_distance() {
    let data =
        scene(r#"{"pos": [10, 10, 0], "color": [1, 0.5, 0.25], "intensity": 4, "attenuate": 2}"#, FLOOR_LAMBERT, "");
    let c = color(&data, DVec3::new(0.0, 5.0, 0.0), DVec3::ZERO);
    close(c, DVec3::new(0.05, 0.025, 0.0125), EXACT, "Lambert at 45°");
    // The light below the floor faces its back: max(0, N·L) = 0 (the normal is turned to the eye).
    let below =
        scene(r#"{"pos": [10, -10, 0], "color": [1, 1, 1], "intensity": 4, "attenuate": 2}"#, FLOOR_LAMBERT, "");
    assert_eq!(color(&below, DVec3::new(0.0, 5.0, 0.0), DVec3::ZERO), DVec3::ZERO);
}

/// Phong: the same floor and light, specular (0.2, 0.4, 0.6), shininess 2. R = reflect(−L, N) =
/// (−1, 1, 0)/√2. Seen from (−5, 5, 0), V = (−1, 1, 0)/√2 = R, so R·V = 1 and the highlight is
/// specular · 1 · 4/(20√2) · lightColor on top of the diffuse 0.05·lightColor (white light):
/// 0.05 + spec · 0.1414213562 (4/(20√2) = 1/(5√2)). Seen from straight above, V = (0, 1, 0),
/// R·V = 1/√2, (1/√2)² = 1/2: the highlight halves.
#[test]
fn phong_adds_specular_times_r_dot_v_to_the_shininess() {
    let floor = r#"{"type": "plane", "normal": [0, 1, 0], "dist": 0, "material": {"type": "PHONG_MATERIAL",
        "color": [0.5, 0.5, 0.5], "specular": [0.2, 0.4, 0.6], "shininess": 2}}"#;
    let data = scene(r#"{"pos": [10, 10, 0], "color": [1, 1, 1], "intensity": 4, "attenuate": 2}"#, floor, "");
    let spec = DVec3::new(0.2, 0.4, 0.6);
    let k = 1.0 / (5.0 * 2f64.sqrt());
    let at_peak = color(&data, DVec3::new(-5.0, 5.0, 0.0), DVec3::ZERO);
    close(at_peak, DVec3::splat(0.05) + spec * k, PHONG, "Phong at the highlight's peak");
    let above = color(&data, DVec3::new(0.0, 5.0, 0.0), DVec3::ZERO);
    close(above, DVec3::splat(0.05) + spec * k * 0.5, PHONG, "Phong with R·V = 1/√2, shininess 2");
}

/// BASIC is unlit: its colour once per light, times that light's visibility. Two lights, one of
/// them hidden from the origin by a sphere: (0.2, 0.3, 0.1) once, not twice; with neither
/// hidden, twice.
#[test]
fn basic_is_its_colour_once_per_visible_light() {
    let floor = r#"{"type": "plane", "normal": [0, 1, 0], "dist": 0, "material": {"type": "BASIC_MATERIAL", "color": [0.2, 0.3, 0.1]}}"#;
    let lights = r#"{"pos": [10, 10, 0], "color": [1, 1, 1], "intensity": 1, "attenuate": 1},
                    {"pos": [-10, 10, 0], "color": [1, 1, 1], "intensity": 1, "attenuate": 1}"#;
    let base = DVec3::new(0.2, 0.3, 0.1);
    let eye = DVec3::new(0.0, 5.0, 0.0);
    close(color(&scene(lights, floor, ""), eye, DVec3::ZERO), base * 2.0, EXACT, "BASIC, two lights");
    // A sphere on the segment from the origin to (−10, 10, 0), off the camera ray.
    let blocker = r#"{"type": "sphere", "center": [-5, 5, 0], "radius": 1,
        "material": {"type": "BASIC_MATERIAL", "color": [1, 1, 1]}}"#;
    let hidden = scene(lights, &format!("{floor}, {blocker}"), "");
    close(color(&hidden, eye, DVec3::ZERO), base, EXACT, "BASIC, one light hidden");
}

/// A hard shadow removes exactly that light's term: Lambert with the (10, 10, 0) light of the
/// first test plus a second one at (−10, 10, 0) (the same derivation, mirrored: 0.05 each for a
/// white light), the second hidden by a sphere on its segment: 0.05, not 0.1.
#[test]
fn a_blocked_light_adds_nothing_and_an_unblocked_one_all_of_its_term() {
    let lights = r#"{"pos": [10, 10, 0], "color": [1, 1, 1], "intensity": 4, "attenuate": 2},
                    {"pos": [-10, 10, 0], "color": [1, 1, 1], "intensity": 4, "attenuate": 2}"#;
    let eye = DVec3::new(0.0, 5.0, 0.0);
    close(color(&scene(lights, FLOOR_LAMBERT, ""), eye, DVec3::ZERO), DVec3::splat(0.1), EXACT, "two lights");
    let blocker = r#"{"type": "sphere", "center": [-5, 5, 0], "radius": 1,
        "material": {"type": "LAMBERT_MATERIAL", "color": [1, 1, 1]}}"#;
    let shadowed = scene(lights, &format!("{FLOOR_LAMBERT}, {blocker}"), "");
    close(color(&shadowed, eye, DVec3::ZERO), DVec3::splat(0.05), EXACT, "one light blocked");
}

/// A mirror adds reflectivity × what its reflected ray sees, and its own light only through the
/// specular term (none here: specular 0), never diffuse. The eye at (−5, 5, 0) looks at the
/// origin of a mirror floor (colour 0.9, reflectivity 0.5); the reflected ray (1, 1, 0)/√2 meets
/// a BASIC sphere at (5, 5, 0), colour (0.4, 0.2, 0.6), lit by one light it can see: 0.5 · that.
#[test]
fn a_mirror_adds_reflectivity_times_what_it_reflects_and_no_diffuse() {
    let mirror = r#"{"type": "plane", "normal": [0, 1, 0], "dist": 0, "material": {"type": "PHONG_MATERIAL",
        "color": [0.9, 0.9, 0.9], "specular": [0, 0, 0], "shininess": 10,
        "reflectType": "MIRROR_REFLECT", "reflectivity": 0.5}}"#;
    let ball = r#"{"type": "sphere", "center": [5, 5, 0], "radius": 1,
        "material": {"type": "BASIC_MATERIAL", "color": [0.4, 0.2, 0.6]}}"#;
    let light = r#"{"pos": [-5, 6, 0], "color": [1, 1, 1], "intensity": 3, "attenuate": 1}"#;
    let data = scene(light, &format!("{mirror}, {ball}"), "");
    let c = color(&data, DVec3::new(-5.0, 5.0, 0.0), DVec3::ZERO);
    close(c, DVec3::new(0.2, 0.1, 0.3), EXACT, "mirror");
    // maxDepth 1: the path ends at the mirror, which has nothing of its own to add.
    let shallow = scene(light, &format!("{mirror}, {ball}"), r#""maxDepth": 1"#);
    assert_eq!(color(&shallow, DVec3::new(-5.0, 5.0, 0.0), DVec3::ZERO), DVec3::ZERO);
}

/// Glass refracts with eta = refractionRatio entering and 1/refractionRatio leaving (eta =
/// n_i/n_t), by Snell's law: sin θt = eta · sin θi. With refractionRatio 0.5:
/// - entering at θi = 20°: sin θt = 0.5 · 0.3420201 = 0.1710101, direction (0.1710101, −0.9852693, 0);
/// - leaving at 20°: eta = 2, sin θt = 0.6840403, direction (0.6840403, −0.7294442, 0) — a
///   test that swapped eta and 1/eta gives the other one;
/// - leaving at 45°: 2 · 0.7071068 > 1, total internal reflection: with `black` the path ends,
///   with `reflect` it reflects back down, to (0.7071068, −0.7071068, 0).
#[test]
fn glass_refracts_by_eta_entering_and_its_inverse_leaving_and_tir_both_ways() {
    let glass = |tir: &str| {
        let obj = r#"{"type": "plane", "normal": [0, 1, 0], "dist": 0, "material": {"type": "PHONG_MATERIAL",
            "color": [1, 1, 1], "specular": [0, 0, 0], "shininess": 10,
            "reflectType": "GLASS_REFLECT", "reflectivity": 1, "refractionRatio": 0.5}}"#;
        scene("", obj, &format!(r#""totalInternalReflection": "{tir}""#))
    };
    let ray_at = |deg: f64, from_above: bool| {
        let (s, c) = deg.to_radians().sin_cos();
        let dir = if from_above { DVec3::new(s, -c, 0.0) } else { DVec3::new(s, c, 0.0) };
        Ray { origin: -dir * 3.0, dir }
    };
    let through = |data: &SceneData<f64>, ray: Ray<f64>| {
        let hit = vkray::reference::scene_hit::find_hit(data, &ray, data.eps, f64::INFINITY, false);
        assert_ne!(hit.object, vkray::layout::NO_OBJECT, "the ray meets the plane");
        let s = surface_facing(data, &ray, &hit);
        (s.inside, continue_ray(data, &ray, &s, &data.materials[hit.material as usize]))
    };
    let black = glass("black");
    // From above the plane the normal (0, 1, 0) needs no turning: entering.
    let (inside, r) = through(&black, ray_at(20.0, true));
    assert!(!inside);
    within(r.unwrap().dir, DVec3::new(0.1710101, -0.9852693, 0.0), DECIMALS, "entering at 20°");
    // From below, the normal is turned: leaving. Mirror the expected direction for a ray going up.
    let (inside, r) = through(&black, ray_at(20.0, false));
    assert!(inside);
    within(r.unwrap().dir, DVec3::new(0.6840403, 0.7294442, 0.0), DECIMALS, "leaving at 20°");
    let (_, r) = through(&black, ray_at(45.0, false));
    assert!(r.is_none(), "past the critical angle, `black` ends the path");
    let (_, r) = through(&glass("reflect"), ray_at(45.0, false));
    let r = r.expect("past the critical angle, `reflect` reflects");
    let h = std::f64::consts::FRAC_1_SQRT_2;
    close(r.dir, DVec3::new(h, -h, 0.0), EXACT, "internal reflection");
}
