//! Camera motion (`vkray.animation.camera`): an orbit about the camera's lookAt, or keyframes of
//! position, lookAt and field of view joined by cubic Hermite curves (Catmull-Rom tangents
//! inside, zero tangents at the first and last key, so the camera eases in and out). Each frame
//! resolves to an ordinary look-at camera, so `render --frame N` and `animate` agree.

use super::camera::CameraSpec;
use glam::{DQuat, DVec3};

#[derive(Debug, Clone, PartialEq)]
pub enum CameraMotion {
    /// The camera's position turns about `axis` (default: the camera's up) through its lookAt,
    /// `degrees_per_frame` a frame.
    Orbit { degrees_per_frame: f64, axis: Option<DVec3> },
    /// Keys sorted by frame; a key leaves out what the scene's camera gives.
    Keys(Vec<CameraKey>),
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraKey {
    pub frame: f64,
    pub position: Option<DVec3>,
    pub look_at: Option<DVec3>,
    pub fov_y_deg: Option<f64>,
}

/// The fixed camera of the assignment as the look-at camera it equals.
fn as_look_at(base: &CameraSpec) -> (DVec3, DVec3, DVec3, f64) {
    match *base {
        CameraSpec::LookAt { position, look_at, up, fov_y_deg } => (position, look_at, up, fov_y_deg),
        CameraSpec::Fixed { .. } => {
            let b = base.basis(1, 1);
            let fov = 2.0 * b.up.length().atan().to_degrees();
            (b.eye, b.eye + 25.0 * b.forward, b.up.normalize(), fov)
        }
    }
}

/// Hermite interpolation of samples (t_i, p_i) at t, clamped to the first and last.
fn hermite<T>(keys: &[(f64, T)], t: f64) -> T
where
    T: Copy + std::ops::Add<Output = T> + std::ops::Sub<Output = T> + std::ops::Mul<f64, Output = T>,
{
    let n = keys.len();
    if n == 1 || t <= keys[0].0 {
        return keys[0].1;
    }
    if t >= keys[n - 1].0 {
        return keys[n - 1].1;
    }
    let i = keys.windows(2).position(|w| t < w[1].0).expect("t inside the keys");
    let ((t0, p0), (t1, p1)) = (keys[i], keys[i + 1]);
    let tangent = |j: usize| {
        if j == 0 || j == n - 1 {
            p0 * 0.0
        } else {
            (keys[j + 1].1 - keys[j - 1].1) * (1.0 / (keys[j + 1].0 - keys[j - 1].0))
        }
    };
    let h = t1 - t0;
    let (m0, m1) = (tangent(i) * h, tangent(i + 1) * h);
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    // p0 + (p1 − p0)·h01: a track that does not change stays exactly constant.
    p0 + (p1 - p0) * (3.0 * s2 - 2.0 * s3) + m0 * (s3 - 2.0 * s2 + s) + m1 * (s3 - s2)
}

impl CameraMotion {
    /// The camera of frame `frame`, from the scene's camera `base`.
    pub fn at(&self, base: &CameraSpec, frame: u32) -> CameraSpec {
        let (position, look_at, up, fov_y_deg) = as_look_at(base);
        let f = frame as f64;
        match self {
            CameraMotion::Orbit { degrees_per_frame, axis } => {
                let turn = DQuat::from_axis_angle(axis.unwrap_or(up).normalize(), (degrees_per_frame * f).to_radians());
                CameraSpec::LookAt { position: look_at + turn * (position - look_at), look_at, up, fov_y_deg }
            }
            CameraMotion::Keys(keys) => {
                let track = |get: &dyn Fn(&CameraKey) -> Option<DVec3>, default: DVec3| -> Vec<(f64, DVec3)> {
                    keys.iter().map(|k| (k.frame, get(k).unwrap_or(default))).collect()
                };
                let fovs: Vec<(f64, f64)> = keys.iter().map(|k| (k.frame, k.fov_y_deg.unwrap_or(fov_y_deg))).collect();
                CameraSpec::LookAt {
                    position: hermite(&track(&|k| k.position, position), f),
                    look_at: hermite(&track(&|k| k.look_at, look_at), f),
                    up,
                    fov_y_deg: hermite(&fovs, f),
                }
            }
        }
    }
}

/// Why a camera cannot form an image, if it cannot (checked for every frame of an animation).
pub fn camera_problem(c: &CameraSpec) -> Option<&'static str> {
    let CameraSpec::LookAt { position, look_at, up, fov_y_deg } = *c else { return None };
    let forward = look_at - position;
    let length2 = forward.length_squared();
    if length2 == 0.0 || length2.is_nan() {
        Some("position and lookAt coincide")
    } else if up.cross(forward).length_squared() <= 1e-24 * up.length_squared() * forward.length_squared() {
        Some("up is parallel to the viewing direction")
    } else if !(fov_y_deg > 0.0 && fov_y_deg < 180.0) {
        Some("fovY leaves (0, 180) degrees")
    } else {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn base() -> CameraSpec {
        CameraSpec::LookAt { position: DVec3::new(0.0, 2.0, 10.0), look_at: DVec3::ZERO, up: DVec3::Y, fov_y_deg: 40.0 }
    }

    #[test]
    fn an_orbit_keeps_its_distance_and_comes_round() {
        let orbit = CameraMotion::Orbit { degrees_per_frame: 3.0, axis: None };
        let CameraSpec::LookAt { position: p0, .. } = orbit.at(&base(), 0) else { panic!() };
        let CameraSpec::LookAt { position: p30, .. } = orbit.at(&base(), 30) else { panic!() };
        let CameraSpec::LookAt { position: p120, .. } = orbit.at(&base(), 120) else { panic!() };
        assert!((p0 - DVec3::new(0.0, 2.0, 10.0)).length() < 1e-12);
        assert!((p30 - DVec3::new(10.0, 2.0, 0.0)).length() < 1e-9, "a quarter turn about +y: {p30}");
        assert!((p120 - p0).length() < 1e-9);
    }

    #[test]
    fn keys_are_hit_exactly_and_joined_smoothly() {
        let key = |frame: f64, x: f64| CameraKey {
            frame,
            position: Some(DVec3::new(x, 2.0, 10.0)),
            look_at: None,
            fov_y_deg: None,
        };
        let keys = CameraMotion::Keys(vec![key(0.0, 0.0), key(10.0, 5.0), key(30.0, 5.0)]);
        let x = |f: u32| match keys.at(&base(), f) {
            CameraSpec::LookAt { position, fov_y_deg, .. } => {
                assert_eq!(fov_y_deg, 40.0, "fovY from the scene's camera");
                position.x
            }
            _ => panic!(),
        };
        assert_eq!((x(0), x(10), x(30), x(50)), (0.0, 5.0, 5.0, 5.0));
        // Eases in: the first step is shorter than the next.
        assert!(x(1) > 0.0 && x(1) < x(2) - x(1));
        // No jump at a key: steps either side of frame 10 are close.
        let (before, after) = (x(10) - x(9), x(11) - x(10));
        assert!((before - after).abs() < 0.2, "{before} {after}");
    }

    #[test]
    fn the_fixed_camera_becomes_the_same_look_at_camera() {
        let fixed = CameraSpec::Fixed { angle: DVec3::new(0.1, 0.2, 0.0) };
        let still = CameraMotion::Orbit { degrees_per_frame: 0.0, axis: None }.at(&fixed, 5);
        let (a, b) = (fixed.basis(64, 48), still.basis(64, 48));
        for (u, v) in [(a.eye, b.eye), (a.forward, b.forward), (a.right, b.right), (a.up, b.up)] {
            assert!((u - v).length() < 1e-9, "{u} {v}");
        }
    }
}
