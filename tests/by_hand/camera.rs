//! The camera (issue 38 item 1), from ../shared/scene-format.md §1: the eye at (0, 0, −25)
//! looking along +z, M = Rx(π·x)·Ry(π·y)·Rz(π·z) (column vectors: Rz applies first) applied to
//! the eye and to every direction, the pixel (i, j) of a W×H image sampled at its centre, u =
//! (i + 0.5)/W·2 − 1, v = 1 − (j + 0.5)/H·2, and its direction M·(u·0.8·W/H, v·0.8, 1),
//! normalised; and §3's look-at camera, normalize(f + u·s·(W/H)·right + v·s·trueUp).
//!
//! The camera basis is computed once on the host and shared by both twins (src/scene/camera.rs),
//! so only a frame shows what it does: each scene is a sphere of radius 1000 centred on the eye,
//! which every camera ray meets at t = 1000 from inside, where the outward normal is the ray's
//! own direction and the normal output (turned towards the ray) its negation. So the normal
//! output of pixel (i, j) is −(its camera ray's direction), and the depth output 1000, when the
//! eye is where the hand derivation puts it; a rotation order swapped, a pixel centre moved by
//! half a pixel or the 0.8 changed moves every ray by far more than the tolerances.
//!
//! Images are 4×2 (W/H = 2), so u ∈ {−0.75, −0.25, 0.25, 0.75}, v ∈ {0.5, −0.5}, and before M
//! pixel (0, 0) looks along (−0.75·1.6, 0.5·0.8, 1) = (−1.2, 0.4, 1) and pixel (2, 1) along
//! (0.25·1.6, −0.5·0.8, 1) = (0.4, −0.4, 1).
//!
//! Rotations by a quarter turn, written as maps of (x, y, z):
//! Rx(π/2): (x, −z, y); Ry(π/2): (z, y, −x); Rz(π/2): (−y, x, z).

use super::{every_backend, scene, OUTPUT_ROUNDING};
use glam::DVec3;
use std::f64::consts::FRAC_1_SQRT_2 as H;

const W: u32 = 4;
const HEIGHT: u32 = 2;
const RADIUS: f64 = 1000.0;

struct Case {
    what: &'static str,
    /// The scene's camera: a top-level `cameraAngle` entry, or a `vkray.camera` object.
    camera_angle: Option<[f64; 3]>,
    look_at: Option<&'static str>,
    /// Where the eye is, by hand.
    eye: DVec3,
    /// The (unnormalised) direction of the ray at (u, v), by hand.
    dir: fn(f64, f64) -> DVec3,
    /// Two pixels' directions worked out by hand from the rotation maps above, to hold `dir` to.
    pixels: [((u32, u32), DVec3); 2],
}

fn cases() -> Vec<Case> {
    vec![
        // M = I: the model itself.
        Case {
            what: "no cameraAngle",
            camera_angle: None,
            look_at: None,
            eye: DVec3::new(0.0, 0.0, -25.0),
            dir: |u, v| DVec3::new(u * 0.8 * 2.0, v * 0.8, 1.0),
            pixels: [((0, 0), DVec3::new(-1.2, 0.4, 1.0)), ((2, 1), DVec3::new(0.4, -0.4, 1.0))],
        },
        // M = Rx(π/2)·Ry(π/2): (x, y, z) ↦ Rx(z, y, −x) = (z, x, y). Eye (0, 0, −25) ↦ (−25, 0, 0).
        // The other order, Ry·Rx: (x, y, z) ↦ Ry(x, −z, y) = (y, −z, −x), eye (0, 25, 0).
        Case {
            what: "cameraAngle [0.5, 0.5, 0]",
            camera_angle: Some([0.5, 0.5, 0.0]),
            look_at: None,
            eye: DVec3::new(-25.0, 0.0, 0.0),
            dir: |u, v| DVec3::new(1.0, u * 1.6, v * 0.8),
            pixels: [((0, 0), DVec3::new(1.0, -1.2, 0.4)), ((2, 1), DVec3::new(1.0, 0.4, -0.4))],
        },
        // M = Rx·Ry·Rz, all quarter turns: (x, y, z) ↦ (Rx·Ry)(−y, x, z) = (z, −y, x). Eye
        // (0, 0, −25) ↦ (−25, 0, 0), the same as above: only the directions tell Rz apart.
        // Rz·Ry·Rx instead: (x, y, z) ↦ Rz(y, −z, −x) = (z, y, −x).
        Case {
            what: "cameraAngle [0.5, 0.5, 0.5]",
            camera_angle: Some([0.5, 0.5, 0.5]),
            look_at: None,
            eye: DVec3::new(-25.0, 0.0, 0.0),
            dir: |u, v| DVec3::new(1.0, -v * 0.8, u * 1.6),
            pixels: [((0, 0), DVec3::new(1.0, -0.4, -1.2)), ((2, 1), DVec3::new(1.0, 0.4, 0.4))],
        },
        // An eighth of a turn (the π in π·y): Ry(π/4): (x, y, z) ↦ ((x + z)/√2, y, (z − x)/√2).
        // Eye (0, 0, −25) ↦ (−25/√2, 0, −25/√2); (−1.2, 0.4, 1) ↦ (−0.2/√2, 0.4, 2.2/√2).
        Case {
            what: "cameraAngle [0, 0.25, 0]",
            camera_angle: Some([0.0, 0.25, 0.0]),
            look_at: None,
            eye: DVec3::new(-25.0 * H, 0.0, -25.0 * H),
            dir: |u, v| DVec3::new((u * 1.6 + 1.0) * H, v * 0.8, (1.0 - u * 1.6) * H),
            pixels: [((0, 0), DVec3::new(-0.2 * H, 0.4, 2.2 * H)), ((2, 1), DVec3::new(1.4 * H, -0.4, 0.6 * H))],
        },
        // Look-at from (1, 2, 3) to (1, 2, 13), up (1, 1, 0), fovY 90° (s = tan 45° = 1):
        // f = (0, 0, 1); right = normalize(up × f) = normalize(1·1 − 0·0, 0·0 − 1·1, 0) = (1, −1, 0)/√2;
        // trueUp = f × right = (0·0 − 1·(−1), 1·1 − 0·0, 0)/√2 = (1, 1, 0)/√2. So the ray at
        // (u, v) is f + 2u·right + v·trueUp = ((2u + v)/√2, (v − 2u)/√2, 1): pixel (0, 0)
        // (−1/√2, 2/√2, 1), pixel (2, 1) (0, −1/√2, 1).
        Case {
            what: "look-at, up tilted",
            camera_angle: None,
            look_at: Some(r#""position": [1, 2, 3], "lookAt": [1, 2, 13], "up": [1, 1, 0], "fovY": 90"#),
            eye: DVec3::new(1.0, 2.0, 3.0),
            dir: |u, v| DVec3::new((2.0 * u + v) * H, (v - 2.0 * u) * H, 1.0),
            pixels: [((0, 0), DVec3::new(-H, 2.0 * H, 1.0)), ((2, 1), DVec3::new(0.0, -H, 1.0))],
        },
    ]
}

fn scene_of(c: &Case) -> vkray::scene::Scene {
    let e = c.eye;
    let angle =
        c.camera_angle.map(|a| format!(r#""cameraAngle": [{}, {}, {}], "#, a[0], a[1], a[2])).unwrap_or_default();
    let camera = c.look_at.map(|l| format!(r#", "camera": {{{l}}}"#)).unwrap_or_default();
    scene(&format!(
        r#"{{{angle}"lights": [], "objects": [{{"type": "sphere", "center": [{}, {}, {}], "radius": {RADIUS},
            "material": {{"type": "BASIC_MATERIAL"}}}}], "vkray": {{"width": {W}, "height": {HEIGHT}{camera}}}}}"#,
        e.x, e.y, e.z
    ))
}

/// Pixel (i, j)'s centre as (u, v).
fn centre(i: u32, j: u32) -> (f64, f64) {
    ((i as f64 + 0.5) / W as f64 * 2.0 - 1.0, 1.0 - (j as f64 + 0.5) / HEIGHT as f64 * 2.0)
}

/// Tolerances. CPU f64: the direction normalised, the sphere solved and the normal (p − c)/r
/// formed in f64 (a few ulps of 1026/1000, about 1e-15), then rounded to the f32 output:
/// OUTPUT_ROUNDING. f32 (the reference's f32 twin and the kernel): the same steps in f32, each
/// rounding by 2⁻²⁴ ≈ 6e-8 of its magnitude (1026/1000 for p − c), a square root and a division
/// up to 3 ulps on a Vulkan device: 4e-7 is about seven roundings, for the normal and for the
/// depth (the quadratic's root). A half-pixel shift moves a direction by more than 0.1 here, a
/// 0.8 made 0.81 by more than 0.005, a swapped rotation order moves the eye by 25√2 or turns
/// every direction.
fn tolerances(f32: bool) -> (f64, f64) {
    if f32 {
        (4e-7, 4e-7)
    } else {
        (OUTPUT_ROUNDING, OUTPUT_ROUNDING)
    }
}

#[test]
fn every_camera_ray_is_m_times_the_pixel_centres_direction() {
    for c in cases() {
        for ((i, j), want) in c.pixels {
            let (u, v) = centre(i, j);
            assert!(((c.dir)(u, v) - want).length() < 1e-15, "{}: the hand derivation's own pixel ({i}, {j})", c.what);
        }
        let s = scene_of(&c);
        for r in every_backend(&s) {
            let (normal_tol, depth_tol) = tolerances(r.f32);
            for j in 0..HEIGHT {
                for i in 0..W {
                    let (u, v) = centre(i, j);
                    let want = -(c.dir)(u, v).normalize();
                    let k = (j * W + i) as usize;
                    let got = DVec3::from(r.frame.normal[k].map(f64::from));
                    let err = (got - want).abs().max_element();
                    assert!(
                        err <= normal_tol,
                        "{} on {}: pixel ({i}, {j}) looks along {}, not {} (off by {err:e})",
                        c.what,
                        r.backend,
                        -got,
                        -want
                    );
                    let depth = r.frame.depth[k] as f64;
                    assert!(
                        (depth - RADIUS).abs() <= depth_tol * RADIUS,
                        "{} on {}: pixel ({i}, {j}) met the sphere around the eye {} at t = {depth}, not {RADIUS}: the eye is not there",
                        c.what,
                        r.backend,
                        c.eye
                    );
                }
            }
        }
    }
}
