//! The viewer's camera: a look-at camera that drags orbit about its lookAt, the wheel moves
//! towards or away from it and right-drags pan, and that prints as the `vkray.camera` block giving
//! exactly this camera.

use crate::scene::CameraSpec;
use glam::{DMat3, DVec3};
use std::f64::consts::PI;

/// Radians of orbit per pixel of drag: half a turn across about 300 pixels.
const RADIANS_PER_PIXEL: f64 = 0.01;
/// Each wheel step multiplies the distance from the eye to lookAt by this.
const ZOOM_PER_STEP: f64 = 0.9;
/// The eye never gets closer to lookAt than this (it would pass through it).
const MIN_DISTANCE: f64 = 1e-3;
/// How close (radians) the view direction may come to the up vector, which would leave the
/// camera without a right vector (the scene loader refuses such a camera too).
const POLE_MARGIN: f64 = 1e-3;

/// A look-at camera, the fields of `vkray.camera`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LookAt {
    pub position: DVec3,
    pub look_at: DVec3,
    pub up: DVec3,
    pub fov_y_deg: f64,
}

impl LookAt {
    /// The look-at form of a scene's camera. The assignment's fixed camera is read off its own
    /// basis (camera.rs): its eye, looking at the origin, its up, and the fovY whose tan(fovY/2)
    /// is the length of its up vector; the same rays to within rounding.
    pub fn from_spec(spec: &CameraSpec) -> LookAt {
        match *spec {
            CameraSpec::LookAt { position, look_at, up, fov_y_deg } => LookAt { position, look_at, up, fov_y_deg },
            CameraSpec::Fixed { .. } => {
                // The up vector does not depend on the aspect; any size will do.
                let b = spec.basis(1, 1);
                LookAt {
                    position: b.eye,
                    look_at: DVec3::ZERO,
                    up: b.up.normalize(),
                    fov_y_deg: 2.0 * b.up.length().atan().to_degrees(),
                }
            }
        }
    }

    /// Whether it still forms an image: finite, the eye off lookAt, up off the view direction
    /// (what the scene loader checks of a pasted camera). A move that would break it is dropped.
    pub fn is_usable(&self) -> bool {
        let forward = self.look_at - self.position;
        let finite = self.position.is_finite() && self.look_at.is_finite() && forward.is_finite();
        finite && forward.length_squared() > 0.0 && self.up.cross(forward.normalize()).length() > 1e-9
    }

    pub fn spec(&self) -> CameraSpec {
        CameraSpec::LookAt { position: self.position, look_at: self.look_at, up: self.up, fov_y_deg: self.fov_y_deg }
    }

    /// Turns the eye about lookAt: `dx` pixels about the up vector, `dy` about the camera's
    /// right vector, stopping short of looking along up. The scene turns the way the cursor
    /// moves (a drag to the right takes the eye to the left), as the pan moves it with the cursor.
    pub fn orbit(&mut self, dx: f64, dy: f64) {
        let up = self.up.normalize();
        let offset = self.position - self.look_at;
        let yawed = DMat3::from_axis_angle(up, dx * RADIANS_PER_PIXEL) * offset;
        let right = up.cross(-yawed).normalize();
        let pitched = DMat3::from_axis_angle(right, dy * RADIANS_PER_PIXEL) * yawed;
        let from_up = pitched.angle_between(up);
        let offset =
            if right.is_finite() && from_up > POLE_MARGIN && from_up < PI - POLE_MARGIN { pitched } else { yawed };
        self.position = self.look_at + offset;
    }

    /// Moves the eye towards lookAt by `steps` wheel steps (negative: away).
    pub fn zoom(&mut self, steps: f64) {
        let offset = self.position - self.look_at;
        let distance = (offset.length() * ZOOM_PER_STEP.powf(steps)).max(MIN_DISTANCE);
        self.position = self.look_at + offset.normalize() * distance;
    }

    /// Moves eye and lookAt together so the point under the cursor follows a drag of (dx, dy)
    /// pixels in a view `height` pixels tall.
    pub fn pan(&mut self, dx: f64, dy: f64, height: u32) {
        let forward = self.look_at - self.position;
        let distance = forward.length();
        let right = self.up.cross(forward).normalize();
        let true_up = forward.normalize().cross(right);
        let per_pixel = 2.0 * distance * (self.fov_y_deg.to_radians() / 2.0).tan() / height.max(1) as f64;
        let shift = (-dx * right + dy * true_up) * per_pixel;
        self.position += shift;
        self.look_at += shift;
    }

    /// `"camera": {...}`, the key to paste into the scene's `vkray` block. serde_json writes each
    /// number as the shortest text that parses back to the same f64 (and the loader parses with
    /// float_roundtrip), so the pasted camera is this one to the bit.
    pub fn json_block(&self) -> String {
        let n = |x: f64| serde_json::to_string(&x).expect("a finite number");
        let v = |d: DVec3| format!("[{}, {}, {}]", n(d.x), n(d.y), n(d.z));
        format!(
            "\"camera\": {{\"position\": {}, \"lookAt\": {}, \"up\": {}, \"fovY\": {}}}",
            v(self.position),
            v(self.look_at),
            v(self.up),
            n(self.fov_y_deg)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> LookAt {
        LookAt {
            position: DVec3::new(0.0, 2.0, -20.0),
            look_at: DVec3::new(1.0, 0.0, 0.0),
            up: DVec3::Y,
            fov_y_deg: 50.0,
        }
    }

    #[test]
    fn orbit_keeps_the_distance_to_look_at() {
        let mut c = camera();
        let d = (c.position - c.look_at).length();
        c.orbit(120.0, -40.0);
        assert!(((c.position - c.look_at).length() - d).abs() < 1e-9);
        assert_eq!(c.look_at, camera().look_at);
        assert_ne!(c.position, camera().position);
    }

    #[test]
    fn the_scene_follows_the_cursor() {
        let mut c =
            LookAt { position: DVec3::new(0.0, 0.0, -25.0), look_at: DVec3::ZERO, up: DVec3::Y, fov_y_deg: 60.0 };
        // The screen's right is +x here (camera.rs: right = up × forward).
        c.orbit(10.0, 0.0);
        assert!(c.position.x < 0.0, "a drag to the right takes the eye left: {}", c.position);
        c.orbit(-10.0, 10.0);
        assert!(c.position.y > 0.0, "a drag down takes the eye up: {}", c.position);
        let mut p = camera();
        let before = p.position;
        p.pan(10.0, 10.0, 100);
        let right = p.up.cross(p.look_at - p.position).normalize();
        assert!((p.position - before).dot(right) < 0.0 && (p.position - before).y > 0.0);
    }

    #[test]
    fn orbit_stops_short_of_the_pole() {
        let mut c = camera();
        c.orbit(0.0, 10_000.0);
        let angle = (c.position - c.look_at).angle_between(c.up);
        assert!(angle > POLE_MARGIN && angle < PI - POLE_MARGIN, "{angle}");
    }

    #[test]
    fn zoom_scales_the_distance_and_pan_moves_both() {
        let mut c = camera();
        let d = (c.position - c.look_at).length();
        c.zoom(2.0);
        assert!(((c.position - c.look_at).length() - d * 0.81).abs() < 1e-9);
        let before = c;
        c.pan(10.0, 5.0, 120);
        assert!(((c.position - before.position) - (c.look_at - before.look_at)).length() < 1e-12);
        assert!((c.position - before.position).length() > 0.0);
    }

    #[test]
    fn a_move_too_far_leaves_an_unusable_camera() {
        let mut c = camera();
        assert!(c.is_usable());
        c.zoom(-1e6);
        assert!(!c.is_usable(), "{c:?}");
        let mut c = camera();
        c.pan(1e308, 0.0, 1);
        assert!(!c.is_usable(), "{c:?}");
    }

    #[test]
    fn the_fixed_camera_becomes_the_same_rays() {
        let fixed = CameraSpec::Fixed { angle: DVec3::new(0.08, 0.3, 0.0) };
        let a = fixed.basis(160, 120);
        let b = LookAt::from_spec(&fixed).spec().basis(160, 120);
        for (x, y) in [(a.eye, b.eye), (a.forward, b.forward), (a.right, b.right), (a.up, b.up)] {
            assert!((x - y).length() < 1e-9, "{x} vs {y}");
        }
    }

    #[test]
    fn the_printed_block_parses_back_to_the_same_camera() {
        let mut c = camera();
        c.orbit(33.0, 17.0);
        c.zoom(1.5);
        let text = format!("{{\"vkray\": {{{}}}, \"lights\": [], \"objects\": []}}", c.json_block());
        let scene = crate::scene::parse_scene(&text, std::path::Path::new("pasted.json")).unwrap();
        assert_eq!(scene.camera, c.spec());
    }
}
