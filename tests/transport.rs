//! Light-transport properties that hold whatever the implementation: animation periodicity,
//! an index-matched glass sphere is invisible, a glass slab shifts but does not bend rays, and
//! soft-shadow error falls as the sample count grows.

mod common;

use common::{render_cpu, render_with_context};
use std::path::Path;
use vkray::frame::Frame;
use vkray::output::compare::compare_frames;
use vkray::real::{Real, Vector};
use vkray::reference::scene_hit::intersect_scene;
use vkray::reference::shapes::Ray;
use vkray::reference::trace::{continue_ray, surface_facing};
use vkray::render::backend::{scene_data, Precision};
use vkray::scene::{parse_scene, Scene, ShadowPattern, Shape, SoftShadows};

fn scene(text: &str) -> Scene {
    parse_scene(text, Path::new("inline.json")).unwrap()
}

/// bounce.json with every sphere on the scene's animation (k1 = 10, k2 = 30).
fn bouncing() -> Scene {
    let mut s = vkray::scene::load_scene(&common::project().join("scenes/bounce.json")).unwrap();
    let a = s.settings.animation.expect("bounce.json is animated");
    for o in &mut s.objects {
        if let Shape::Sphere(g) = &mut o.shape {
            (g.bounce_k1, g.bounce_k2) = (a.k1, a.k2);
        }
    }
    s.settings.width = 64;
    s.settings.height = 48;
    s
}

fn assert_periodic(render: &dyn Fn(u32) -> Frame, what: &str) {
    let f0 = render(0);
    // f/K2 is an integer at 0, K2 and 2·K2, so the offset is exactly 0: bit-identical frames.
    assert_eq!(f0, render(30), "{what}: frame K2");
    assert_eq!(f0, render(60), "{what}: frame 2·K2");
    let half = render(15);
    let moved = compare_frames(&f0, &half);
    assert!(moved.over_2 > 50, "{what}: frame K2/2 must show the spheres raised by K1/2: {moved}");
}

#[test]
fn animation_repeats_every_k2_frames_on_cpu() {
    let s = bouncing();
    assert_periodic(&|f| render_cpu(&s, Precision::F64, None, f).unwrap(), "cpu");
}

#[test]
fn animation_repeats_every_k2_frames_on_gpu() {
    let Some(ctx) = common::gpu() else { return };
    let s = bouncing();
    assert_periodic(&|f| render_with_context(&ctx, &s, f).unwrap(), "gpu");
    assert_eq!(ctx.validation_errors(), 0);
}

#[test]
fn per_object_bounce_overrides_the_scene() {
    let s = vkray::scene::load_scene(&common::project().join("scenes/bounce.json")).unwrap();
    let d = scene_data::<f64>(&s, 10);
    let y = |i: usize| {
        let g = d.prims.spheres[i].geom;
        vkray::reference::animation::animated_center::<f64>(g.center, g.bounce_k1, g.bounce_k2, 10).y
    };
    // Scene animation k1 = 10, k2 = 30 at frame 10: 10·|0 − 1/3| = 10/3.
    assert!((y(0) - (-6.0 + 10.0 / 3.0)).abs() < 1e-12);
    // Own bounce k1 = 16, k2 = 20: 16·|round(0.5) − 0.5| = 8.
    assert!((y(1) - (-6.0 + 8.0)).abs() < 1e-12);
    // Opted out.
    assert_eq!(y(2), -6.0);
}

const MATCHED: &str = r#"{
  "lights": [{"pos": [200, 0, 0], "color": [1, 1, 1], "intensity": 400, "attenuate": 0.5}],
  "objects": [
    {"type": "plane", "normal": [0, 0, -1], "dist": -20, "material": {"color": [0.9, 0.6, 0.3], "special": "CHECKERBOARD", "checkerSize": 2}}
    SPHERE
  ],
  "vkray": {"width": 96, "height": 72, "maxDepth": 8}
}"#;

#[test]
fn index_matched_glass_sphere_is_invisible() {
    // Ratio 1 and no specular term: the sphere adds nothing and bends nothing. The light sits far
    // to the side so the sphere's shadow misses everything seen through it.
    let sphere = r#", {"type": "sphere", "center": [0, 0, 0], "radius": 8,
        "material": {"type": "LAMBERT_MATERIAL", "reflectType": "GLASS_REFLECT", "reflectivity": 1, "refractionRatio": 1}}"#;
    let without = scene(&MATCHED.replace("SPHERE", ""));
    let with = scene(&MATCHED.replace("SPHERE", sphere));
    let a = render_cpu(&without, Precision::F64, None, 0).unwrap();
    let b = render_cpu(&with, Precision::F64, None, 0).unwrap();
    let through: Vec<usize> = (0..b.object.len()).filter(|&i| b.object[i] == 1).collect();
    assert!(through.len() > 300, "the sphere must cover part of the image");
    for &i in &through {
        for c in 0..3 {
            // f64 paths through the sphere land on the wall within ~1e-14: equal colours up to
            // the last bits, far below one quantisation step.
            assert!((a.color[i][c] - b.color[i][c]).abs() < 1e-6, "pixel {i}: {:?} vs {:?}", a.color[i], b.color[i]);
        }
    }
    if let Some(ctx) = common::gpu() {
        let g = render_with_context(&ctx, &with, 0).unwrap();
        let stats = compare_frames(&g, &a);
        // The GPU in f32 against the f64 image without the sphere: the parity bound.
        assert!(stats.share_over_2() <= 0.005, "{stats}");
    }
}

fn slab_exit<R: Real>(ratio: f64, dir: [f64; 3]) -> (R::V, R::V) {
    let text = format!(
        r#"{{"lights": [], "objects": [{{"type": "box", "minCorner": [-50, -50, 0], "maxCorner": [50, 50, 3],
           "material": {{"reflectType": "GLASS_REFLECT", "reflectivity": 1, "refractionRatio": {ratio}}}}}]}}"#
    );
    let s = scene(&text);
    let d = scene_data::<R>(&s, 0);
    let m = &d.materials[0];
    let d0 = R::V::from_dvec3(glam::DVec3::from_array(dir).normalize());
    let mut ray = Ray::<R> { origin: R::V::from_dvec3(glam::DVec3::new(0.3, -0.2, -5.0)), dir: d0 };
    let mut dirs = vec![];
    for _ in 0..2 {
        let t_min = if dirs.is_empty() { d.eps } else { R::ZERO };
        let hit = intersect_scene(&d, &ray, t_min, R::INF);
        assert_eq!(hit.object, 0, "the slab must be hit");
        ray = continue_ray(&d, &ray, &surface_facing(&d, &ray, &hit), m).expect("no TIR through a slab");
        dirs.push(ray.dir);
    }
    (dirs[0], dirs[1])
}

fn check_slab<R: Real>(tol: f64) {
    for ratio in [0.6, 0.8, 0.95, 1.3] {
        for dir in [[0.0, 0.0, 1.0], [0.3, 0.0, 1.0], [0.5, -0.4, 1.0], [-0.1, 0.2, 1.0]] {
            let d0 = glam::DVec3::from_array(dir).normalize();
            let (inside, out) = slab_exit::<R>(ratio, dir);
            let out = out.to_dvec3();
            assert!((out - d0).length() < tol, "{} ratio {ratio} dir {dir:?}: exit {out} vs {d0}", R::NAME);
            if dir[0] != 0.0 || dir[1] != 0.0 {
                assert!((inside.to_dvec3() - d0).length() > 1e-3, "the ray must bend inside the slab");
            }
        }
    }
}

#[test]
fn glass_slab_returns_a_parallel_ray() {
    // Entering with eta = r and leaving with 1/r through parallel faces restores the direction;
    // the only error is rounding in refract_dir: a few ulps of 1 (f64 1e-12, f32 1e-5).
    check_slab::<f64>(1e-12);
    check_slab::<f32>(1e-5);
}

fn soft_scene(k: u32, pattern: ShadowPattern) -> Scene {
    let mut s = vkray::scene::load_scene(&common::project().join("scenes/soft_jittered.json")).unwrap();
    s.settings.width = 48;
    s.settings.height = 36;
    s.settings.soft_shadows = Some(SoftShadows { samples: k, radius: 3.0, pattern });
    s
}

fn rmse(a: &Frame, b: &Frame) -> f64 {
    let sum: f64 =
        a.color.iter().zip(&b.color).map(|(x, y)| (0..3).map(|c| ((x[c] - y[c]) as f64).powi(2)).sum::<f64>()).sum();
    (sum / (3.0 * a.color.len() as f64)).sqrt()
}

#[test]
fn soft_shadow_error_falls_as_k_grows() {
    for pattern in
        [ShadowPattern::Grid, ShadowPattern::Jittered, ShadowPattern::SphereAngles, ShadowPattern::SphereSolidAngle]
    {
        // Each pattern converges to its own sample density, so each is measured against itself at k = 32.
        let reference = render_cpu(&soft_scene(32, pattern), Precision::F64, None, 0).unwrap();
        let errors: Vec<f64> = [2, 4, 8, 16]
            .iter()
            .map(|&k| rmse(&render_cpu(&soft_scene(k, pattern), Precision::F64, None, 0).unwrap(), &reference))
            .collect();
        println!("{pattern:?}: RMSE against k=32 for k = 2, 4, 8, 16: {errors:?}");
        assert!(errors.windows(2).all(|w| w[1] < w[0]), "{pattern:?}: error must fall with k: {errors:?}");
        assert!(errors[0] > 1e-3, "{pattern:?}: k = 2 must visibly differ (the test would be vacuous)");
    }
}

/// Every backend: CPU f32, CPU f64 and (when present) the GPU f32 kernel.
fn all_backends(s: &Scene) -> Vec<(&'static str, Frame)> {
    let mut out = vec![
        ("cpu f32", render_cpu(s, Precision::F32, None, 0).unwrap()),
        ("cpu f64", render_cpu(s, Precision::F64, None, 0).unwrap()),
    ];
    if let Some(ctx) = common::gpu() {
        out.push(("gpu f32", render_with_context(&ctx, s, 0).unwrap()));
        assert_eq!(ctx.validation_errors(), 0);
    }
    out
}

/// A light lying exactly on a wall lights the floor in front of it: its shadow rays end at
/// (1 − SHADOW_EPSILON) of the distance, so the wall it sits on (met at t ≈ distance, either side
/// of it by rounding) never shadows it. With rays ending at the full distance, floor pixels were
/// shadowed at random.
#[test]
fn a_light_on_a_wall_is_not_shadowed_by_it() {
    let s = scene(
        r#"{"lights": [{"pos": [0.3, 4, 10], "color": [1, 1, 1], "intensity": 10, "attenuate": 1}],
            "objects": [{"type": "plane", "normal": [0, 1, 0], "dist": 0},
                        {"type": "plane", "normal": [0, 0, -1], "dist": -10}],
            "vkray": {"width": 48, "height": 36,
                      "camera": {"position": [0, 3, -10], "lookAt": [0, 0, 5], "up": [0, 1, 0], "fovY": 50}}}"#,
    );
    for (name, f) in all_backends(&s) {
        let floor: Vec<usize> = (0..f.object.len()).filter(|&i| f.object[i] == 0).collect();
        assert!(floor.len() > 500, "{name}: the floor must fill the lower frame");
        let dark = floor.iter().filter(|&&i| f.color[i][..3].iter().all(|&c| c == 0.0)).count();
        assert_eq!(dark, 0, "{name}: {dark} of {} floor pixels shadowed by the wall the light is on", floor.len());
    }
}

/// A light exactly at a shaded point (the centre pixel's hit) has no direction: it adds nothing
/// there, on every backend, and no colour is NaN (0/0 made it NaN before, and GLSL's max is
/// undefined for NaN).
#[test]
fn a_light_at_the_shaded_point_adds_nothing() {
    let s = scene(
        r#"{"lights": [{"pos": [0, 0, 0], "color": [1, 1, 1], "intensity": 10, "attenuate": 1},
                       {"pos": [2, 3, 1], "color": [1, 1, 1], "intensity": 10, "attenuate": 1}],
            "objects": [{"type": "plane", "normal": [0, 1, 0], "dist": 0}],
            "vkray": {"width": 33, "height": 33,
                      "camera": {"position": [0, 5, 0], "lookAt": [0, 0, 0], "up": [0, 0, 1], "fovY": 40}}}"#,
    );
    for (name, f) in all_backends(&s) {
        assert!(f.color.iter().all(|c| c.iter().all(|x| x.is_finite())), "{name}: a colour is not finite");
        // The centre pixel looks straight down onto the first light; the second still lights it.
        let centre = f.color[16 * 33 + 16];
        assert!(centre[0] > 0.0, "{name}: centre pixel {centre:?}");
    }
}

/// Camera samples per pixel (`--spp`, stratified jitter) converge: against a 64-sample f64
/// render, 16 samples are closer than 4, and 4 closer than the pixel centre alone. The GPU
/// agrees with the CPU at 4 samples.
#[test]
fn samples_per_pixel_converge_on_both_backends() {
    let mut s = scene(
        r#"{"lights": [{"pos": [0, 10, -5], "color": [1, 1, 1], "intensity": 40, "attenuate": 1}],
            "objects": [{"type": "plane", "normal": [0, 1, 0], "dist": -1, "material": {"special": "CHECKERBOARD"}},
                        {"type": "sphere", "center": [0, 0, 3], "radius": 1}],
            "vkray": {"width": 48, "height": 36, "checkerSize": 0.5,
                      "camera": {"position": [0, 1, -6], "lookAt": [0, 0, 3], "fovY": 40}}}"#,
    );
    let at = |s: &mut Scene, spp: u32, p: Precision| {
        s.settings.spp = spp;
        render_cpu(s, p, None, 0).unwrap()
    };
    let reference = at(&mut s, 64, Precision::F64);
    let rmse: Vec<f64> =
        [1, 4, 16].iter().map(|&n| compare_frames(&at(&mut s, n, Precision::F32), &reference).rmse).collect();
    println!("RMSE against 64 samples: 1 {:.3}, 4 {:.3}, 16 {:.3}", rmse[0], rmse[1], rmse[2]);
    assert!(rmse[2] < rmse[1] && rmse[1] < rmse[0], "{rmse:?}");
    let Some(ctx) = common::gpu() else { return };
    s.settings.spp = 4;
    let gpu = render_with_context(&ctx, &s, 0).unwrap();
    let stats = compare_frames(&gpu, &at(&mut s, 4, Precision::F32));
    assert!(stats.over_1 == 0 && stats.object_mismatch == 0, "GPU and CPU at 4 samples: {stats}");
    assert_eq!(ctx.validation_errors(), 0);
}
