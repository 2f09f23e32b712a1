//! Texture tests. The Perlin reference value is Ken Perlin's published one for his Java
//! reference implementation (quoted in ../shared/numerics.md); 3.14 is that input, not π.
#![allow(clippy::approx_constant)]

use super::*;
use glam::{DVec3, Vec3A as Vec3};

#[test]
fn perlin_reference_value_f64() {
    let n = perlin_noise::<f64>(DVec3::new(3.14, 42.0, 7.0));
    // The same operations as the reference implementation in f64: equal to a few ulps.
    assert!((n - 0.13691995878400012).abs() < 1e-15, "{n}");
}

#[test]
fn perlin_reference_value_f32() {
    let n = perlin_noise::<f32>(Vec3::new(3.14, 42.0, 7.0));
    // f32 inputs carry 2^-24 relative rounding (3.14 is off by 1e-7); the noise's slope is O(1),
    // so 1e-6 is a few of those ulps.
    assert!((n as f64 - 0.13691995878400012).abs() < 1e-6, "{n}");
}

#[test]
fn perlin_is_zero_at_lattice_points_and_periodic() {
    for p in [[0.0, 0.0, 0.0], [1.0, 2.0, 3.0], [-5.0, 17.0, -200.0], [255.0, -1.0, 12345.0]] {
        assert_eq!(perlin_noise::<f64>(DVec3::from_array(p)), 0.0, "{p:?}");
        assert_eq!(perlin_noise::<f32>(Vec3::from_array(p.map(|x| x as f32))), 0.0, "{p:?}");
    }
    // Negative coordinates: period 256 holds exactly, and the value is not trivially 0.
    let a = perlin_noise::<f64>(DVec3::new(-3.3, -0.7, -12.25));
    let b = perlin_noise::<f64>(DVec3::new(-3.3 + 256.0, -0.7 + 512.0, -12.25 + 256.0));
    assert!(a != 0.0 && (a - b).abs() < 1e-12, "{a} {b}");
}

#[test]
fn perlin_f32_keeps_its_fraction_far_from_the_origin() {
    // At 1e5 + 0.25 the f32 input itself is exact (0.25 is a multiple of ulp(1e5) = 2^-7), and
    // the wrap makes the lattice fraction exact too: f32 must agree with f64 to f32 rounding.
    let p = DVec3::new(100000.25, -70000.5, 0.375);
    let n64 = perlin_noise::<f64>(p);
    let n32 = perlin_noise::<f32>(p.as_vec3a());
    assert!((n64 - n32 as f64).abs() < 1e-6, "{n64} vs {n32}");
}

#[test]
fn checker_tiles_and_boundaries() {
    let size = 8.0;
    // 3-D parity: neighbouring tiles alternate.
    let f = |x: f64, y: f64, z: f64| checker_factor::<f64>(DVec3::new(x, y, z), DVec3::Y, false, size);
    assert_eq!(f(1.0, 1.0, 1.0), 1.0);
    assert_eq!(f(9.0, 1.0, 1.0), CHECKER_DARK);
    assert_eq!(f(-1.0, 1.0, 1.0), CHECKER_DARK, "negative coordinates");
    assert_eq!(f(-9.0, -1.0, 9.0), 1.0, "floors -2 - 1 + 1: even");
    // A face exactly on a tile boundary (x = 8) is one tile, whatever rounding does to x.
    let on = f(8.0, 3.0, 3.0);
    assert_eq!(f(8.0 - 1e-9, 3.0, 3.0), on);
    assert_eq!(f(8.0 + 1e-9, 3.0, 3.0), on);
    // Planes use their own 2-D frame: moving along the normal changes nothing.
    let n = DVec3::new(0.0, 1.0, 0.0);
    let g = |p: DVec3| checker_factor::<f64>(p, n, true, size);
    assert_eq!(g(DVec3::new(3.0, -30.0, 5.0)), g(DVec3::new(3.0, 70.0, 5.0)));
    assert_ne!(g(DVec3::new(3.0, -30.0, 5.0)), g(DVec3::new(11.0, -30.0, 5.0)));
}

#[test]
fn plane_axis_is_orthonormal() {
    for n in [DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(0.6, 0.0, 0.8), DVec3::new(-0.95, 0.3, 0.0).normalize()] {
        let ax = plane_axis::<f64>(n);
        assert!((ax.length() - 1.0).abs() < 1e-12 && ax.dot(n).abs() < 1e-12, "{n}");
    }
}
