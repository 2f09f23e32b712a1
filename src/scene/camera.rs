//! Camera bases: the assignment's fixed, rotated eye and the `vkray.camera` look-at camera, both
//! reduced to (eye, forward, right, up) with the field of view and aspect folded into right and up,
//! so a pixel's direction is normalize(forward + u·right + v·up) on every backend.

use glam::{DMat3, DVec3};
use std::f64::consts::PI;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraBasis {
    pub eye: DVec3,
    pub forward: DVec3,
    pub right: DVec3,
    pub up: DVec3,
}

/// Where the assignment's fixed camera stands before its rotation, and a look-at camera's default.
pub const DEFAULT_EYE: DVec3 = DVec3::new(0.0, 0.0, -25.0);

/// tan(fovY/2) of the assignment's fixed camera.
const FIXED_SCALE: f64 = 0.8;

/// The scene's camera: the assignment's fixed one, or vkray's look-at camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CameraSpec {
    /// The assignment's eye at (0, 0, -25), rotated by M = Rx(πx)·Ry(πy)·Rz(πz).
    Fixed {
        angle: DVec3,
    },
    LookAt {
        position: DVec3,
        look_at: DVec3,
        up: DVec3,
        fov_y_deg: f64,
    },
}

impl CameraSpec {
    pub fn basis(&self, width: u32, height: u32) -> CameraBasis {
        let aspect = width as f64 / height as f64;
        match *self {
            CameraSpec::Fixed { angle } => {
                let m = DMat3::from_rotation_x(PI * angle.x)
                    * DMat3::from_rotation_y(PI * angle.y)
                    * DMat3::from_rotation_z(PI * angle.z);
                CameraBasis {
                    eye: m * DEFAULT_EYE,
                    forward: m * DVec3::Z,
                    right: m * DVec3::new(FIXED_SCALE * aspect, 0.0, 0.0),
                    up: m * DVec3::new(0.0, FIXED_SCALE, 0.0),
                }
            }
            CameraSpec::LookAt { position, look_at, up, fov_y_deg } => {
                let s = (fov_y_deg.to_radians() / 2.0).tan();
                let f = (look_at - position).normalize();
                let right = up.cross(f).normalize();
                let true_up = f.cross(right);
                CameraBasis { eye: position, forward: f, right: right * (s * aspect), up: true_up * s }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_default_equals_fixed_camera() {
        let fixed = CameraSpec::Fixed { angle: DVec3::ZERO }.basis(800, 600);
        let look = CameraSpec::LookAt {
            position: DVec3::new(0.0, 0.0, -25.0),
            look_at: DVec3::ZERO,
            up: DVec3::Y,
            fov_y_deg: 77.3196,
        }
        .basis(800, 600);
        // fovY 77.3196° gives tan = 0.8 to about 5e-7 (the figure is rounded to 4 decimals).
        for (a, b) in
            [(fixed.eye, look.eye), (fixed.forward, look.forward), (fixed.right, look.right), (fixed.up, look.up)]
        {
            assert!((a - b).length() < 2e-6, "{a} vs {b}");
        }
    }

    #[test]
    fn rotation_moves_the_eye() {
        let b = CameraSpec::Fixed { angle: DVec3::new(0.0, 0.5, 0.0) }.basis(100, 100);
        // Ry(π/2) takes (0, 0, -25) to (-25, 0, 0) and +z to +x.
        assert!((b.eye - DVec3::new(-25.0, 0.0, 0.0)).length() < 1e-12);
        assert!((b.forward - DVec3::X).length() < 1e-12);
    }
}
