//! The kernel's texture functions, run on the GPU through the texture probe kernel (the very same
//! textures.glsl the renderer includes), against the f64 reference. (3.14 below is the Perlin
//! reference input, not π.)
#![allow(clippy::approx_constant)]

mod common;

use glam::DVec3;
use vkray::gpu::probe::probe_textures;
use vkray::reference::textures::{checker_factor, perlin_factor, perlin_noise};

#[test]
fn perlin_reference_value_on_the_gpu() {
    let Some(ctx) = common::gpu() else { return };
    let out = probe_textures(&ctx, &[[3.14, 42.0, 7.0, 1.0]]).unwrap();
    // f32 input rounding (3.14 is off by ~1e-7) times an O(1) slope: 1e-6 is a few ulps.
    assert!((out[0][0] as f64 - 0.13691995878400012).abs() < 1e-6, "{}", out[0][0]);
    assert_eq!(ctx.validation_errors(), 0);
}

#[test]
fn gpu_textures_match_the_f64_reference() {
    let Some(ctx) = common::gpu() else { return };
    let mut points = vec![];
    // Lattice points (noise exactly 0), negative coordinates, and far from the origin where
    // f32 still holds quarter units exactly (up to 2^21).
    for p in [[0.0, 0.0, 0.0], [3.0, -7.0, 12.0], [-200.0, 17.0, 255.0], [100000.0, -4096.0, 1.0]] {
        points.push([p[0], p[1], p[2], 0.25]);
    }
    for i in 0..400 {
        let t = i as f32;
        let scale = [1.0, 10.0, 1e3, 1e5][i % 4];
        // Coordinates on a 1/64 grid are exact in f32 up to 2^17, so both sides see the same point.
        let q = |a: f32| ((a * 0.37).sin() * scale * 64.0).round() / 64.0;
        points.push([q(t), q(t + 11.0), q(t + 23.0), 0.2]);
    }
    let out = probe_textures(&ctx, &points).unwrap();
    let mut worst = 0.0f64;
    for (p, o) in points.iter().zip(&out) {
        let x = DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
        let n = perlin_noise::<f64>(x);
        if x.fract() == DVec3::ZERO {
            assert_eq!(o[0], 0.0, "noise at lattice point {x}");
        }
        worst = worst.max((n - o[0] as f64).abs());
        // The fractal sum evaluates noise at p·f·2^i, and f32 rounds that product to ulp(|p·f·2^i|)
        // before the wrap can help: a position error of |p|·f·2^i·2^-24 per octave, weighted
        // 2^-i, summed over four octaves and carried with slope <= 2 through the noise and the
        // 0.5/1.875 normalisation. Bound: 1e-5 + 4·|p|·f·2^-24·2.
        let f = perlin_factor::<f64>(x, p[3] as f64, 4);
        let tol = 1e-5 + 8.0 * x.abs().max_element() * p[3] as f64 * 2f64.powi(-24);
        assert!((f - o[1] as f64).abs() < tol, "fractal at {x}: {f} vs {} (tol {tol})", o[1]);
        let c = checker_factor::<f64>(x, DVec3::Y, false, 1.0);
        assert_eq!(c as f32, o[2], "checker at {x}");
    }
    // The wrap keeps the lattice fraction exact, so even at 1e5 the f32 noise is good to f32
    // rounding of O(1) quantities: 1e-6.
    assert!(worst < 1e-6, "worst |gpu - f64| noise = {worst}");
    assert_eq!(ctx.validation_errors(), 0);
}
