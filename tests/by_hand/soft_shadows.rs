//! Soft shadows (issue 38 item 2), from ../shared/scene-format.md §2 "Soft shadows" and
//! docs/scene-format.md: k×k shadow rays per light, the visibility the unblocked fraction, N·L
//! and the attenuation still from the light's centre; `grid`/`jittered` a square of side
//! 2·radius facing the shaded point (cell centres, or a uniform point per cell), `sphereAngles`
//! θ, φ stratified over k×k cells of [0, 2π)×[0, π), `sphereSolidAngle` u = cos φ and θ
//! stratified, p = (√(1−u²)cos θ, √(1−u²)sin θ, u), uniform on the sphere.
//!
//! The visibility fractions come from occluders that cover a known subset of the samples, so a
//! fraction off by one sample (7/9 for 6/9 or 8/9; 8/16 for 7/16 or 9/16) fails on every backend.
//! The placements are checked on `light_sample_point` itself, against the cells by hand.

use super::{every_backend, scene, OUTPUT_ROUNDING};
use glam::DVec3;
use std::f64::consts::PI;
use vkray::reference::random::RandomKey;
use vkray::reference::shadows::{light_sample_point, LightSampling};
use vkray::scene::ShadowPattern;

const PATTERNS: [(&str, ShadowPattern); 4] = [
    ("grid", ShadowPattern::Grid),
    ("jittered", ShadowPattern::Jittered),
    ("sphereAngles", ShadowPattern::SphereAngles),
    ("sphereSolidAngle", ShadowPattern::SphereSolidAngle),
];

/// The colour of a 1×1 frame (its one ray is the look-at camera's forward, exactly: u = v = 0)
/// on every backend, against `want` (a grey). Tolerances: f64 1e-12 (a dozen f64 roundings);
/// f32 1e-6 relative, about sixteen roundings of 2⁻²⁴ in N·L, the distance, the division by the
/// attenuation and the product with the visibility. One sample more or less moves the colour
/// by 1/16 of it or more.
fn assert_grey(text: &str, want: f64, what: &str) {
    for r in every_backend(&scene(text)) {
        let tol = if r.f32 { 1e-6 } else { OUTPUT_ROUNDING };
        let c = r.frame.color[0];
        for (ch, &got) in c[..3].iter().enumerate() {
            assert!(
                (got as f64 - want).abs() <= tol * want,
                "{what} on {}: channel {ch} is {got}, want {want} (the visibility {} of the unblocked value)",
                r.backend,
                got as f64 / want
            );
        }
    }
}

const FLOOR: &str = r#"{"type": "plane", "normal": [0, 1, 0], "dist": 0, "material": {"type": "LAMBERT_MATERIAL", "color": [0.5, 0.5, 0.5]}}"#;

/// A 3×3 grid of radius 3 on a light at (0, 10, 0), seen from the origin of a Lambert floor
/// (colour 0.5; the camera looks there from (0, 5, −5)). The square faces the point: its axis is
/// (0, 1, 0), its frame plane_axis's (the checker's: x̂ × ŷ = ẑ, then ŷ × ẑ = x̂), its cell
/// centres at offsets ((i + 0.5)/3·2 − 1)·3 ∈ {−2, 0, 2} along both: the nine points (x, 10, z),
/// x, z ∈ {−2, 0, 2} (any axis-aligned frame gives the same nine).
/// A box x ∈ [0.5, 1.5], y ∈ [4, 6], z ∈ [−5, 0.5]: the shadow ray to (x, 10, z) from the origin
/// is at (x, z)·y/10, so between y = 4 and 6 at (0.4…0.6)·(x, z). x = 2 gives 0.8…1.2, inside
/// [0.5, 1.5]; x = 0 or −2 outside. z = 2 gives 0.8…1.2 > 0.5, outside; z = 0 or −2 inside. So
/// exactly (2, 10, 0) and (2, 10, −2) are blocked: visibility 7/9.
/// Unblocked, N·L = 1 (the light straight above), d = 10, attenuation 1·10:
/// 0.5 · 1 · intensity 2 / 10 = 0.1; with the shadow, 0.1 · 7/9.
#[test]
fn an_occluder_over_two_of_nine_grid_samples_leaves_seven_ninths() {
    let occluder = r#"{"type": "box", "minCorner": [0.5, 4, -5], "maxCorner": [1.5, 6, 0.5], "material": {}}"#;
    let text = |soft: &str| {
        format!(
            r#"{{"lights": [{{"pos": [0, 10, 0], "color": [1, 1, 1], "intensity": 2, "attenuate": 1}}],
            "objects": [{FLOOR}, {occluder}],
            "vkray": {{"width": 1, "height": 1, "camera": {{"position": [0, 5, -5], "lookAt": [0, 0, 0], "up": [0, 1, 0], "fovY": 40}}{soft}}}}}"#
        )
    };
    let soft = text(r#", "softShadows": {"samples": 3, "radius": 3, "pattern": "grid"}"#);
    assert_grey(&soft, 0.1 * 7.0 / 9.0, "3×3 grid");
    // The hard shadow's one ray, to the centre (0, 10, 0), passes x = 0: unblocked.
    assert_grey(&text(""), 0.1, "hard shadow");
    // `--soft-shadows 0` forces hard shadows on the scene that asks for soft ones (docs/usage.md),
    // through the command line: its EXR holds the linear colour (f32; the same 1e-6 as above).
    // And `--soft-shadows 2:grid` replaces its k: offsets ((i + 0.5)/2·2 − 1)·3 = ±1.5, the
    // samples (x, 10, z) for x, z ∈ {−1.5, 1.5}, of which only (1.5, 10, −1.5) is behind the box
    // (at y = 4…6 the ray is at (0.6…0.9, −0.9…−0.6)): visibility 3/4.
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("soft.json");
    std::fs::write(&path, &soft).unwrap();
    for (flag, want) in [(None, 0.1 * 7.0 / 9.0), (Some("0"), 0.1), (Some("2:grid"), 0.1 * 3.0 / 4.0)] {
        let out = dir.path().join("a.exr");
        let mut args = vec!["render", path.to_str().unwrap(), "-o", out.to_str().unwrap(), "--backend", "cpu"];
        args.extend(flag.iter().flat_map(|k| ["--soft-shadows", k]));
        let o = super::common::vkray(&args, &[]);
        assert!(o.status.success(), "{}", super::common::text(&o));
        let got = red(&out);
        assert!((got - want).abs() <= 1e-6 * want, "--soft-shadows {flag:?}: {got}, want {want}");
    }
}

/// Pixel 0's red channel of an EXR vkray wrote.
fn red(path: &std::path::Path) -> f64 {
    use exr::prelude::*;
    let image = read_first_rgba_layer_from_file(
        path,
        |_, _: &RgbaChannels| Vec::new(),
        |px: &mut Vec<f32>, _, (r, _g, _b, _a): (f32, f32, f32, f32)| px.push(r),
    )
    .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    image.layer_data.channel_data.pixels[0] as f64
}

/// Every pattern with k = 4 (16 samples) on a light of radius 1 at (0, 20, 0), seen from the
/// origin of the floor (the camera straight above, at (0, 5, 0)). A box over the half-space
/// z < 0 (x ∈ [−50, 50], y ∈ [10, 12], z ∈ [−50, 0]), whose face z = 0 holds the shaded point
/// and the light's centre: a shadow ray from the origin (z = 0) to a sample of height z stays
/// on z's side all the way, so exactly the samples with z < 0 are blocked. Which they are:
/// - grid, jittered: the axis is (0, 1, 0), so one frame axis is ẑ (or x̂, the other being ẑ)
///   and the offsets along it ((i + a)/4·2 − 1) with a ∈ [0, 1) are negative for i = 0, 1 and
///   not for i = 2, 3: 8 of 16;
/// - sphereAngles: z = cos φ, φ = π(j + r)/4 with r ∈ [0, 1): above π/2 (z < 0) for j = 2, 3,
///   below for j = 0, 1: 8 of 16;
/// - sphereSolidAngle: z = u = (j + r)/4·2 − 1: negative for j = 0, 1: 8 of 16.
///
/// Unblocked: N·L = 1, d = 20, 0.5 · 4/(1·20) = 0.1; with half the samples, 0.05.
#[test]
fn a_half_space_occluder_hides_half_of_every_pattern() {
    for (name, _) in PATTERNS {
        let text = format!(
            r#"{{"lights": [{{"pos": [0, 20, 0], "color": [1, 1, 1], "intensity": 4, "attenuate": 1}}],
            "objects": [{FLOOR},
              {{"type": "box", "minCorner": [-50, 10, -50], "maxCorner": [50, 12, 0], "material": {{}}}}],
            "vkray": {{"width": 1, "height": 1, "camera": {{"position": [0, 5, 0], "lookAt": [0, 0, 0], "up": [0, 0, 1], "fovY": 40}},
              "softShadows": {{"samples": 4, "radius": 1, "pattern": "{name}"}}}}}}"#
        );
        assert_grey(&text, 0.05, name);
    }
}

fn sampling(pattern: ShadowPattern, k: u32, radius: f64) -> LightSampling<f64> {
    LightSampling { radius, pattern, k }
}

fn key(pixel: u32) -> RandomKey {
    RandomKey { pixel, frame: 0, stream: 0 }
}

/// Grid samples are the cell centres, sample s in cell (s mod k, s div k). k = 2, radius 1,
/// centre c = (1, 2, 3): offsets ((i + 0.5)/2·2 − 1)·1 = ∓0.5 along the frame axes.
/// - axis (0, 1, 0): frame x̂ × ŷ = ẑ, then ŷ × ẑ = x̂: s = 0..3 at c + (−0.5, 0, −0.5),
///   c + (−0.5, 0, 0.5), c + (0.5, 0, −0.5), c + (0.5, 0, 0.5);
/// - axis (1, 0, 0) (|x| ≥ 0.9: the helper is ŷ): ŷ × x̂ = −ẑ, then x̂ × (−ẑ) = ŷ: s = 0 at
///   c + 0.5·ẑ − 0.5·ŷ = (1, 1.5, 3.5), s = 3 at c − 0.5·ẑ + 0.5·ŷ = (1, 2.5, 2.5).
#[test]
fn grid_samples_are_the_cell_centres_of_a_square_facing_the_point() {
    let c = DVec3::new(1.0, 2.0, 3.0);
    let grid = sampling(ShadowPattern::Grid, 2, 1.0);
    let at = |axis: DVec3, s: u32| light_sample_point::<f64>(c, axis, &grid, s, key(7));
    let up = [(0.5, 2.0, 2.5), (0.5, 2.0, 3.5), (1.5, 2.0, 2.5), (1.5, 2.0, 3.5)];
    for (s, want) in up.into_iter().enumerate() {
        let got = at(DVec3::Y, s as u32);
        assert!((got - DVec3::from(want)).length() < 1e-15, "sample {s} along ŷ: {got}, want {want:?}");
    }
    for (s, want) in [(0, (1.0, 1.5, 3.5)), (3, (1.0, 2.5, 2.5))] {
        let got = at(DVec3::X, s);
        assert!((got - DVec3::from(want)).length() < 1e-15, "sample {s} along x̂: {got}, want {want:?}");
    }
}

/// Jittered: each sample in its own cell of the square, on the plane through the light's centre
/// facing the point. Axis n = (1, 2, 2)/3: the frame is ax = normalize(x̂ × n) = (0, −1, 1)/√2,
/// ay = n × ax = (4, −1, −1)/(3√2); sample s's offsets along them in
/// [(i/k·2 − 1)·r, ((i + 1)/k·2 − 1)·r] × the same for j, for 64 keys.
#[test]
fn jittered_samples_each_fill_their_own_cell() {
    let (k, r) = (4, 2.0);
    let c = DVec3::new(-1.0, 0.5, 4.0);
    let n = DVec3::new(1.0, 2.0, 2.0) / 3.0;
    let ax = DVec3::new(0.0, -1.0, 1.0) / 2f64.sqrt();
    let ay = DVec3::new(4.0, -1.0, -1.0) / (3.0 * 2f64.sqrt());
    let soft = sampling(ShadowPattern::Jittered, k, r);
    let cell = |i: u32| ((i as f64 / k as f64 * 2.0 - 1.0) * r, ((i + 1) as f64 / k as f64 * 2.0 - 1.0) * r);
    // f64 arithmetic on values of about 5: 1e-12 absolute is thousands of ulps, and a sample one
    // cell over is 1 away.
    let tol = 1e-12;
    for pixel in 0..64 {
        for s in 0..k * k {
            let d = light_sample_point::<f64>(c, n, &soft, s, key(pixel)) - c;
            assert!(d.dot(n).abs() < tol, "sample {s} is off the plane facing the point: {d}");
            for (along, axis, (lo, hi)) in [("i", ax, cell(s % k)), ("j", ay, cell(s / k))] {
                let x = d.dot(axis);
                assert!(
                    x >= lo - tol && x <= hi + tol,
                    "key {pixel} sample {s}: {x} along {along} is outside [{lo}, {hi}]"
                );
            }
        }
    }
}

/// The two sphere patterns: every sample on the sphere of the light's radius, in its own cell.
/// sphereAngles: θ = atan2(y, x) in [2πi/k, 2π(i + 1)/k), φ (from +z) in [πj/k, π(j + 1)/k);
/// sphereSolidAngle: θ the same, z/r = u in [j/k·2 − 1, (j + 1)/k·2 − 1). Tolerances: both
/// twins take sin and cos in f32 (GLSL has no double trigonometry), 2⁻²⁴ relative, so positions
/// are held to 1e-6 of the radius and angles to 1e-6 rad; a sample in the wrong cell is a
/// quarter of a turn or more away.
#[test]
fn sphere_samples_lie_on_the_sphere_in_their_own_cells() {
    let (k, r) = (4u32, 2.0);
    let c = DVec3::new(3.0, -2.0, 1.0);
    let tol = 1e-6;
    for (name, pattern) in
        [("sphereAngles", ShadowPattern::SphereAngles), ("sphereSolidAngle", ShadowPattern::SphereSolidAngle)]
    {
        let soft = sampling(pattern, k, r);
        for pixel in 0..64 {
            for s in 0..k * k {
                // The axis does not matter to the sphere patterns: any.
                let d = light_sample_point::<f64>(c, DVec3::Y, &soft, s, key(pixel)) - c;
                let (i, j) = ((s % k) as f64, (s / k) as f64);
                assert!(
                    (d.length() - r).abs() < tol * r,
                    "{name}: sample {s} is {} from the centre, not {r}",
                    d.length()
                );
                let theta = d.y.atan2(d.x).rem_euclid(2.0 * PI);
                // A θ just under 2π may read as just over 0 after rounding: compare on the circle.
                let lo = 2.0 * PI * i / k as f64;
                let past = (theta - lo).rem_euclid(2.0 * PI);
                assert!(
                    past <= 2.0 * PI / k as f64 + tol || past >= 2.0 * PI - tol,
                    "{name}: key {pixel} sample {s}: θ = {theta} is outside cell {i}"
                );
                if pattern == ShadowPattern::SphereAngles {
                    let phi = d.truncate().length().atan2(d.z);
                    let (lo, hi) = (PI * j / k as f64, PI * (j + 1.0) / k as f64);
                    assert!(
                        phi >= lo - tol && phi <= hi + tol,
                        "{name}: key {pixel} sample {s}: φ = {phi} outside [{lo}, {hi}]"
                    );
                } else {
                    let u = d.z / r;
                    let (lo, hi) = (j / k as f64 * 2.0 - 1.0, (j + 1.0) / k as f64 * 2.0 - 1.0);
                    assert!(
                        u >= lo - tol && u <= hi + tol,
                        "{name}: key {pixel} sample {s}: u = {u} outside [{lo}, {hi}]"
                    );
                }
            }
        }
    }
}

/// sphereSolidAngle is uniform on the sphere: by Archimedes' hat-box theorem a cap of half-angle
/// α holds (1 − cos α)/2 of the sphere's area, so of uniform samples the share within cos α of
/// any direction is (1 − cos α)/2: 0.1 for cos α = 0.8, whichever direction (the six axis
/// directions and an oblique one, which no stratum lines up with). sphereAngles is not (denser
/// at the poles, on purpose): φ uniform puts acos(0.8)/π = 0.2048 of its samples in the +z
/// cap, twice the uniform share. 4,096 keys of 16 samples: a share's standard error for
/// independent samples is √(0.1·0.9/65536) = 0.0012 (stratification only lowers it); 0.007 is
/// six of them.
#[test]
fn sphere_solid_angle_samples_are_uniform_and_sphere_angles_denser_at_the_poles() {
    let k = 4u32;
    let keys = 4096;
    let share = |pattern: ShadowPattern, towards: DVec3| {
        let soft = sampling(pattern, k, 1.0);
        let mut inside = 0;
        for pixel in 0..keys {
            for s in 0..k * k {
                if light_sample_point::<f64>(DVec3::ZERO, DVec3::Y, &soft, s, key(pixel)).dot(towards) > 0.8 {
                    inside += 1;
                }
            }
        }
        inside as f64 / (keys * k * k) as f64
    };
    let oblique = DVec3::new(1.0, 2.0, -2.0) / 3.0;
    for towards in [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y, DVec3::Z, -DVec3::Z, oblique] {
        let got = share(ShadowPattern::SphereSolidAngle, towards);
        assert!(
            (got - 0.1).abs() < 0.007,
            "sphereSolidAngle: {got} of the samples within cos 0.8 of {towards}, not 0.1"
        );
    }
    let polar = share(ShadowPattern::SphereAngles, DVec3::Z);
    let want = 0.8f64.acos() / PI;
    assert!((polar - want).abs() < 0.007, "sphereAngles: {polar} of its samples in the +z cap, not {want}");
}
