//! The numerical hard cases of ../shared/numerics.md, each family with several instances (near
//! and far from the origin), on CPU f64, CPU f32 and GPU f32 through the probe path (the GPU
//! probe runs the renderer's own intersect_scene).
//!
//! Tolerances are ulp-scale of the coordinates involved: `ulp(R, s)` is one unit in the last
//! place at magnitude s (2^-23·s in f32, 2^-52·s in f64). The f32 backends also see their
//! inputs rounded to f32, so an f32 answer carries a few ulps of the largest coordinate of the
//! case however well it is computed; each bound below names its count and why.

mod common;

use glam::DVec3;
use std::path::Path;
use std::sync::Arc;
use vkray::gpu::Context;
use vkray::lab::hardcases::{
    capped, icosahedron, json_vec, measure_slender, scene_of, slender_capped, sphere, Backend, Lab, ProbeBackend, Rng,
};
use vkray::probe::{probe_cpu, probe_gpu, ProbeHit, ProbeRay};
use vkray::scene::{parse_scene, Scene};

/// The shared lab (hardcases::Lab), failing the test on any validation error when it ends.
struct Suite {
    lab: Lab,
    gpu: Option<Arc<Context>>,
}

impl Suite {
    fn new() -> Suite {
        let gpu = common::gpu();
        Suite { lab: Lab { gpu: gpu.clone() }, gpu }
    }

    fn backends(&self) -> Vec<Backend> {
        self.lab.backends()
    }

    fn probe(&self, b: Backend, scene: &Scene, rays: &[ProbeRay], t_min: Option<f64>) -> Vec<ProbeHit> {
        self.lab.probe(b, scene, rays, t_min)
    }
}

impl Drop for Suite {
    fn drop(&mut self) {
        if let Some(ctx) = &self.gpu {
            if !std::thread::panicking() {
                assert_eq!(ctx.validation_errors(), 0, "Vulkan validation errors");
            }
        }
    }
}

fn scene(objects: &str) -> Scene {
    scene_of(objects, "")
}

fn v(a: DVec3) -> String {
    json_vec(a)
}

fn ray(o: DVec3, d: DVec3) -> ProbeRay {
    ProbeRay { origin: o, direction: d }
}

/// Family 1: a small sphere 10^2 to 10^4 radii away; every aimed ray hits, t = D - r.
#[test]
fn small_sphere_far_away() {
    let s = Suite::new();
    let mut rng = Rng(1);
    for dist in [1e2, 1e3, 1e4] {
        for _ in 0..3 {
            let dir = rng.unit();
            let center = dir * dist;
            let sc = scene(&sphere(center, 1.0));
            // Straight at the centre, and at points up to 0.9 r off it.
            let mut rays = vec![ray(DVec3::ZERO, dir)];
            for _ in 0..8 {
                let off = rng.unit() * 0.9;
                rays.push(ray(DVec3::ZERO, center + (off - dir * off.dot(dir)) - DVec3::ZERO));
            }
            for b in s.backends() {
                let hits = s.probe(b, &sc, &rays, None);
                assert!(hits.iter().all(|h| h.hit), "{b:?} at {dist}: aimed rays must hit: {hits:?}");
                // The stable form loses nothing to cancellation: t is good to a few ulps of the
                // distance; 16 ulps covers f32 input rounding of the centre (1 ulp per coordinate)
                // and the dot products.
                let t = hits[0].t.unwrap();
                assert!((t - (dist - 1.0)).abs() <= 16.0 * b.ulp(dist), "{b:?} at {dist}: t = {t}");
            }
        }
    }
}

/// Family 2: a huge sphere as ground, rays starting just above it.
#[test]
fn huge_sphere_as_ground() {
    let s = Suite::new();
    for radius in [1e3, 1e4, 1e5] {
        let sc = scene(&sphere(DVec3::new(0.0, -radius, 0.0), radius));
        for h in [0.5, 2.0, 10.0] {
            let rays = [
                ray(DVec3::new(0.0, h, 0.0), DVec3::NEG_Y),
                ray(DVec3::new(3.0, h, -2.0), DVec3::new(0.0, -1.0, 0.01)),
            ];
            for b in s.backends() {
                let hits = s.probe(b, &sc, &rays, None);
                let t = hits[0].t.expect("straight down hits");
                // c0 = |f|² - r² cancels to about one ulp of r² / r: ~ulp(r) in t, times a few.
                assert!((t - h).abs() <= 8.0 * b.ulp(radius), "{b:?} r {radius} h {h}: t = {t}");
                assert!(hits[1].hit, "{b:?}");
                // No self-shadowing: from the hit point, spawned off the surface, towards a light above.
                let n = DVec3::from_array(hits[0].normal.unwrap());
                let h0 = &hits[0];
                let up =
                    [ray(spawn(b, h0, n), DVec3::new(0.3, 1.0, 0.2)), ray(spawn(b, h0, n), DVec3::new(1.0, 0.05, 0.0))];
                let again = s.probe(b, &sc, &up, Some(0.0));
                assert!(again.iter().all(|h| !h.hit), "{b:?} r {radius}: spawned ray re-hit the ground: {again:?}");
            }
        }
    }
}

/// The origin of a ray spawned from hit h on the side of n, as the backend's renderer does it.
fn spawn(b: Backend, h: &ProbeHit, n: DVec3) -> DVec3 {
    b.spawn(h, n)
}

/// Family 3: rays tangent to a sphere, a cylinder side and a cone side: finite, and the GPU
/// decides hit or miss exactly as the CPU does in the same precision.
#[test]
fn tangent_rays() {
    let s = Suite::new();
    for offset in [DVec3::ZERO, DVec3::new(1e3, -2e3, 5e2), DVec3::new(-1e4, 3e4, 1e4)] {
        let objects = [
            (sphere(offset, 2.0), ray(offset + DVec3::new(2.0, 0.0, -10.0), DVec3::Z)),
            (
                capped("cylinder", offset, offset + DVec3::Y * 4.0, 1.5),
                ray(offset + DVec3::new(1.5, 2.0, -10.0), DVec3::Z),
            ),
            // Cone: base radius 2 at y = 0, apex at 4; at y = 2 the radius is 1.
            (capped("cone", offset, offset + DVec3::Y * 4.0, 2.0), ray(offset + DVec3::new(1.0, 2.0, -10.0), DVec3::Z)),
        ];
        for (obj, r) in objects {
            let sc = scene(&obj);
            // The exact tangent and rays nudged inside and outside by a few ulps.
            let nudge = offset.abs().max_element().max(10.0) * 2f64.powi(-20);
            let rays =
                [r, ray(r.origin - DVec3::X * nudge, r.direction), ray(r.origin + DVec3::X * nudge, r.direction)];
            let cpu32 = s.probe(Backend::CpuF32, &sc, &rays, None);
            s.probe(Backend::CpuF64, &sc, &rays, None);
            if s.gpu.is_some() {
                let gpu = s.probe(Backend::GpuF32, &sc, &rays, None);
                let decide = |h: &Vec<ProbeHit>| h.iter().map(|x| x.hit).collect::<Vec<_>>();
                assert_eq!(decide(&gpu), decide(&cpu32), "{obj}: GPU and CPU f32 disagree on tangent rays");
            }
        }
    }
}

/// Family 4: rays from inside each closed shape find the far surface, with an outward normal.
#[test]
fn rays_from_inside_find_the_far_surface() {
    let s = Suite::new();
    for offset in [DVec3::ZERO, DVec3::new(1e3, 1e3, -1e3), DVec3::new(5e4, 0.0, 5e4)] {
        let o = offset + DVec3::new(0.0, 1.0, 0.0);
        let cases = [
            (sphere(offset + DVec3::Y, 3.0), DVec3::X, 3.0),
            (
                format!(
                    r#"{{"type": "box", "minCorner": {}, "maxCorner": {}}}"#,
                    v(offset - DVec3::splat(2.0)),
                    v(offset + DVec3::splat(2.0))
                ),
                DVec3::Z,
                2.0,
            ),
            (capped("cylinder", offset, offset + DVec3::Y * 4.0, 2.5), DVec3::X, 2.5),
            // Cone, base radius 2 at y = 0, apex at y = 4: radius 1.5 at y = 1.
            (capped("cone", offset, offset + DVec3::Y * 4.0, 2.0), DVec3::NEG_X, 1.5),
            // Up the axis from inside a cylinder: the top cap.
            (capped("cylinder", offset, offset + DVec3::Y * 4.0, 2.5), DVec3::Y, 3.0),
        ];
        for (obj, dir, want) in cases {
            let sc = scene(&obj);
            for b in s.backends() {
                let h = s.probe(b, &sc, &[ray(o, dir)], None)[0];
                let t = h.t.unwrap_or_else(|| panic!("{b:?}: {obj} from inside must hit"));
                // Coordinates up to |offset|: 16 ulps of it (input rounding plus the shift).
                assert!(
                    (t - want).abs() <= 16.0 * b.ulp(offset.length().max(4.0)),
                    "{b:?} {obj}: t = {t}, want {want}"
                );
                assert!(DVec3::from_array(h.normal.unwrap()).dot(dir) > 0.0, "{b:?} {obj}: normal must point out");
            }
        }
    }
}

/// Families 5 and 6: rays parallel and nearly parallel (1e-4 rad) to the axis through a cap;
/// through the cap's rim; down the cone's axis onto its apex; along a cone generator.
#[test]
fn axis_parallel_rim_apex_and_generator_rays() {
    let s = Suite::new();
    for offset in [DVec3::ZERO, DVec3::new(2e3, -1e3, 4e3), DVec3::new(0.0, 3e4, 0.0)] {
        let cyl = scene(&capped("cylinder", offset, offset + DVec3::Y * 4.0, 1.0));
        let cone = scene(&capped("cone", offset, offset + DVec3::Y * 4.0, 2.0));
        let tilt = DVec3::new(1e-4, -1.0, 0.0);
        let cyl_rays = [
            ray(offset + DVec3::new(0.3, 10.0, 0.2), DVec3::NEG_Y),
            ray(offset + DVec3::new(-0.5, 10.0, 0.0), tilt),
            ray(offset + DVec3::new(0.3, -6.0, 0.0), DVec3::Y),
            // Exactly through the rim of the top cap, straight down (rim counts as inside).
            ray(offset + DVec3::new(1.0, 10.0, 0.0), DVec3::NEG_Y),
        ];
        let cone_rays = [
            ray(offset + DVec3::new(0.0, 9.0, 0.0), DVec3::NEG_Y),
            ray(offset + DVec3::new(0.5, -6.0, 0.0), DVec3::Y),
            // Along a generator: from above the apex, parallel to apex -> rim (2, 0, 0).
            ray(offset + DVec3::new(-1.0, 6.0, 0.0), DVec3::new(2.0, -4.0, 0.0)),
        ];
        let scale = offset.length().max(10.0);
        for b in s.backends() {
            let h = s.probe(b, &cyl, &cyl_rays, None);
            assert!(h.iter().all(|x| x.hit), "{b:?} cylinder at {offset}: {h:?}");
            // Caps are planes: t is good to a few ulps of the coordinates.
            for (i, want) in [(0, 6.0), (2, 6.0), (3, 6.0)] {
                assert!((h[i].t.unwrap() - want).abs() <= 16.0 * b.ulp(scale), "{b:?} cylinder ray {i}: {:?}", h[i]);
            }
            assert!((h[1].t.unwrap() - 6.0).abs() < 1e-3 + 16.0 * b.ulp(scale), "{b:?} tilted: {:?}", h[1]);
            let h = s.probe(b, &cone, &cone_rays, None);
            assert!(h[0].hit && h[1].hit, "{b:?} cone at {offset}: {h:?}");
            // The apex is a double root: good to ~sqrt(ulp) of the scale (see shapes_tests.rs).
            let sqrt_ulp = b.ulp(1.0).sqrt() * scale;
            assert!((h[0].t.unwrap() - 5.0).abs() <= 4.0 * sqrt_ulp.max(b.ulp(scale) * 16.0), "{b:?} apex: {:?}", h[0]);
            assert!((h[1].t.unwrap() - 6.0).abs() <= 16.0 * b.ulp(scale), "{b:?} base cap: {:?}", h[1]);
            // The generator ray touches the side along a whole segment or just misses it: finite either way.
        }
    }
}

/// Family 7: no ray from inside a closed mesh escapes in watertight mode, including rays aimed
/// exactly at vertices and edge midpoints, near and far from the origin.
#[test]
fn watertight_meshes_do_not_leak() {
    let s = Suite::new();
    let mut rng = Rng(7);
    for offset in [DVec3::ZERO, DVec3::new(1e3, -1e3, 1e3), DVec3::new(1e5, 1e5, -1e5)] {
        let (tris, json) = icosahedron(3.0, offset);
        let mut sc = parse_scene(
            &format!(r#"{{"lights": [], "objects": [{json}], "vkray": {{"triangle": "watertight"}}}}"#),
            Path::new("ico.json"),
        )
        .unwrap();
        sc.settings.triangle = vkray::scene::TriangleTest::Watertight;
        let mut rays = vec![];
        for _ in 0..4 {
            let o = offset + rng.vec() * 0.5;
            for t in &tris {
                for target in [t[0], t[1], t[2], (t[0] + t[1]) * 0.5, (t[1] + t[2]) * 0.5, (t[0] + t[1] + t[2]) / 3.0] {
                    rays.push(ray(o, target - o));
                }
            }
        }
        for b in s.backends() {
            let hits = s.probe(b, &sc, &rays, Some(0.0));
            let escaped = hits.iter().filter(|h| !h.hit).count();
            assert_eq!(escaped, 0, "{b:?} at {offset}: {escaped} of {} rays escaped the closed mesh", rays.len());
        }
    }
}

/// Family 8: degenerate triangles and rays in a triangle's plane: no hit, no NaN.
#[test]
fn degenerate_triangles_are_never_hit() {
    let s = Suite::new();
    for offset in [DVec3::ZERO, DVec3::new(1e4, 0.0, 0.0)] {
        let tri = |a: DVec3, b: DVec3, c: DVec3| {
            format!(
                r#"{{"type": "triangle", "t1": {}, "t2": {}, "t3": {}}}"#,
                v(a + offset),
                v(b + offset),
                v(c + offset)
            )
        };
        let cases = [
            tri(DVec3::new(-1.0, 0.0, 5.0), DVec3::new(0.0, 0.0, 5.0), DVec3::new(1.0, 0.0, 5.0)),
            tri(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, 5.0)),
            tri(DVec3::new(-1.0, 0.0, 5.0), DVec3::new(1.0, 0.0, 5.0), DVec3::new(1.0, 0.0, 5.0)),
        ];
        for mode in ["algebraic", "geometric", "watertight"] {
            for obj in &cases {
                let text = format!(r#"{{"lights": [], "objects": [{obj}], "vkray": {{"triangle": "{mode}"}}}}"#);
                let sc = parse_scene(&text, Path::new("deg.json")).unwrap();
                let rays = [
                    ray(offset, DVec3::Z),
                    ray(offset + DVec3::new(0.5, 0.0, 0.0), DVec3::Z),
                    // In the (degenerate) triangle's line / plane.
                    ray(offset + DVec3::new(-5.0, 0.0, 5.0), DVec3::X),
                ];
                for b in s.backends() {
                    let hits = s.probe(b, &sc, &rays, None);
                    assert!(hits.iter().all(|h| !h.hit), "{b:?} {mode} {obj}: {hits:?}");
                }
            }
        }
        // A proper triangle seen edge-on, from within its plane.
        let sc = scene(&tri(DVec3::new(-1.0, 0.0, 5.0), DVec3::new(1.0, 0.0, 5.0), DVec3::new(0.0, 2.0, 5.0)));
        for b in s.backends() {
            assert!(!s.probe(b, &sc, &[ray(offset + DVec3::new(-5.0, 0.5, 5.0), DVec3::X)], None)[0].hit, "{b:?}");
        }
    }
}

/// Family 9: grazing rays on planes, and planes far from the origin.
#[test]
fn grazing_rays_and_far_planes() {
    let s = Suite::new();
    for dist in [0.0, 1e3, 1e5] {
        let sc = scene(&format!(r#"{{"type": "plane", "normal": [0, 1, 0], "dist": {dist:?}}}"#));
        for slope in [1e-1, 1e-2, 1e-3] {
            let o = DVec3::new(0.0, dist + 1.0, 0.0);
            let d = DVec3::new(1.0, -slope, 0.0);
            let want = d.length() / slope;
            for b in s.backends() {
                let h = s.probe(b, &sc, &[ray(o, d)], None)[0];
                let t = h.t.unwrap_or_else(|| panic!("{b:?}: grazing ray must hit"));
                // t = (dist - n·o)/(n·d): 1 - y cancels to ~ulp(dist), then divided by the slope.
                let tol = 8.0 * b.ulp(dist.max(1.0)) / slope + 8.0 * b.ulp(want);
                assert!((t - want).abs() <= tol, "{b:?} dist {dist} slope {slope}: t {t} want {want}");
                let y = h.point.unwrap()[1];
                // The recomputed point lies on the plane to an ulp of dist.
                assert!((y - dist).abs() <= 2.0 * b.ulp(dist.max(1.0)), "{b:?}: point off the plane: {y}");
            }
        }
    }
}

/// Family 10: rays spawned from every primitive's surface never re-hit it: outwards (reflection,
/// shadow rays) nothing is hit; inwards (refraction) only the far side, well away from the start.
#[test]
fn spawned_rays_do_not_rehit_their_surface() {
    let s = Suite::new();
    let mut rng = Rng(10);
    let mut checked = 0;
    for _ in 0..6 {
        // Scales 10^±4 and offsets up to 1e4, but no object smaller than 1e-3 of its distance
        // from the origin: below that f32 cannot represent its shape (ulp(1e4) is 1e-3).
        let scale = 10f64.powf(rng.uniform() * 4.0);
        let offset = rng.vec() * (scale * 1e3).min(1e4);
        let shapes = [
            (sphere(offset, scale), true),
            (
                format!(
                    r#"{{"type": "box", "minCorner": {}, "maxCorner": {}}}"#,
                    v(offset - DVec3::splat(scale)),
                    v(offset + DVec3::splat(scale))
                ),
                true,
            ),
            (capped("cylinder", offset - DVec3::Y * scale, offset + DVec3::Y * scale, scale * 0.7), true),
            (capped("cone", offset - DVec3::Y * scale, offset + DVec3::Y * scale, scale), true),
            (
                format!(
                    r#"{{"type": "plane", "normal": {}, "dist": {:?}}}"#,
                    v(DVec3::new(0.3, 1.0, -0.2).normalize()),
                    DVec3::new(0.3, 1.0, -0.2).normalize().dot(offset)
                ),
                false,
            ),
            (
                format!(
                    r#"{{"type": "triangle", "t1": {}, "t2": {}, "t3": {}}}"#,
                    v(offset + DVec3::new(-2.0, -1.0, 0.3) * scale),
                    v(offset + DVec3::new(2.0, -1.0, -0.2) * scale),
                    v(offset + DVec3::new(0.0, 2.0, 0.1) * scale)
                ),
                false,
            ),
        ];
        for (obj, solid) in shapes {
            let sc = scene(&obj);
            // Rays from a camera at 6 scales away towards points near the object's centre.
            let rays: Vec<ProbeRay> = (0..16)
                .map(|_| {
                    let o = offset + rng.unit() * 6.0 * scale;
                    ray(o, offset + rng.vec() * 0.5 * scale - o)
                })
                .collect();
            for b in s.backends() {
                // t_min 0: at scales below the scene eps the eps rule would skip the near side.
                let first = s.probe(b, &sc, &rays, Some(0.0));
                let mut spawned = vec![];
                let mut inward = vec![];
                for (r, h) in rays.iter().zip(&first) {
                    let Some(normal) = h.normal else { continue };
                    let n = DVec3::from_array(normal);
                    let n = if n.dot(r.direction) > 0.0 { -n } else { n };
                    // Outwards: random directions in the hemisphere of n (reflection, shadow).
                    for _ in 0..4 {
                        let mut d = rng.unit();
                        if d.dot(n) < 0.0 {
                            d = -d;
                        }
                        spawned.push(ray(spawn(b, h, n), d + n * 1e-3));
                    }
                    // Inwards (refraction) from the same point.
                    inward.push(ray(spawn(b, h, -n), -n + rng.unit() * 0.3));
                }
                let out = s.probe(b, &sc, &spawned, Some(0.0));
                let rehits = out.iter().filter(|h| h.hit).count();
                assert_eq!(rehits, 0, "{b:?} {obj}: {rehits} of {} outward spawned rays re-hit", spawned.len());
                let inside = s.probe(b, &sc, &inward, Some(0.0));
                for h in &inside {
                    if solid {
                        let t = h.t.unwrap_or_else(|| panic!("{b:?} {obj}: an inward ray must find the far side"));
                        assert!(t > 1e-3 * scale, "{b:?} {obj}: inward ray re-hit its start at t = {t}");
                    } else {
                        assert!(!h.hit, "{b:?} {obj}: a ray through a surface re-hit it: {h:?}");
                    }
                }
                checked += spawned.len() + inward.len();
            }
        }
    }
    assert!(checked > 1000, "too few spawned rays checked: {checked}");
}

/// Family 12: coincident and nearly coincident surfaces: a sphere resting on a plane, and a slab
/// 1e-4 thick, whose exit face the spawned inner ray must find although 1e-4 < eps.
#[test]
fn coincident_surfaces_and_thin_slabs() {
    let s = Suite::new();
    for offset in [DVec3::ZERO, DVec3::new(1e3, 0.0, 1e3)] {
        let slab = scene(&format!(
            r#"{{"type": "box", "minCorner": {}, "maxCorner": {}}}"#,
            v(offset + DVec3::new(-5.0, 0.0, -5.0)),
            v(offset + DVec3::new(5.0, 1e-4, 5.0))
        ));
        let resting = scene(&format!(
            r#"{},{{"type": "plane", "normal": [0, 1, 0], "dist": {:?}}}"#,
            sphere(offset + DVec3::new(0.0, 1.0, 0.0), 1.0),
            offset.y
        ));
        for b in s.backends() {
            let down = ray(offset + DVec3::new(0.5, 3.0, 0.2), DVec3::NEG_Y);
            let h = s.probe(b, &slab, &[down], None)[0];
            let inner = s.probe(b, &slab, &[ray(spawn(b, &h, DVec3::NEG_Y), DVec3::NEG_Y)], Some(0.0))[0];
            let t = inner.t.unwrap_or_else(|| panic!("{b:?}: the slab's bottom face must be found"));
            // 1e-4 minus the spawn offset (the hit's error bound), within f32's rounding of the
            // slab's coordinates (a few ulps of |offset|).
            let err = h.error_bound.unwrap();
            assert!(t > 0.0 && (t - (1e-4 - err)).abs() < 1e-6 + 8.0 * b.ulp(offset.length()), "{b:?}: t = {t}");
            // The sphere touches the plane at one point; rays beside it see the sphere, not the plane.
            let hits = s.probe(
                b,
                &resting,
                &[
                    ray(offset + DVec3::new(0.0, 1.0, -10.0), DVec3::Z),
                    ray(offset + DVec3::new(0.0, 5.0, 0.0), DVec3::NEG_Y),
                ],
                None,
            );
            assert_eq!(hits[0].object, Some(0), "{b:?}");
            assert_eq!(hits[1].object, Some(0), "{b:?}: from above the sphere is first");
        }
    }
}

/// Family 15: an animated sphere travelling far from the origin keeps ulp-scale accuracy per frame.
#[test]
fn animated_sphere_far_from_the_origin() {
    let s = Suite::new();
    let base = DVec3::new(3e4, 0.0, 2e4);
    let text = format!(
        r#"{{"lights": [], "objects": [{}], "vkray": {{"animation": {{"k1": 40, "k2": 30}}}}}}"#,
        sphere(base, 2.0)
    );
    let sc = parse_scene(&text, Path::new("anim.json")).unwrap();
    for frame in [0, 7, 15, 22, 29] {
        let phase = frame as f64 / 30.0;
        let y = 40.0 * (phase.round() - phase).abs();
        let c = base + DVec3::Y * y;
        let o = c - DVec3::Z * 50.0;
        for b in s.backends() {
            let rays = [ray(o, DVec3::Z)];
            let h = match b {
                Backend::CpuF64 => probe_cpu::<f64>(&sc, &rays, None, frame)[0],
                Backend::CpuF32 => probe_cpu::<f32>(&sc, &rays, None, frame)[0],
                Backend::GpuF32 => probe_gpu(s.gpu.as_ref().unwrap(), &sc, &rays, None, frame).unwrap()[0],
            };
            let t = h.t.unwrap_or_else(|| panic!("{b:?} frame {frame}: must hit"));
            // Centre, offset and origin are ~4e4 in size: 16 ulps of that.
            assert!((t - 48.0).abs() <= 16.0 * b.ulp(4e4), "{b:?} frame {frame}: t = {t}");
        }
    }
}

/// Family 14: NaN and infinite rays are refused with a clear error (scenes: tests/scene_errors.rs).
#[test]
fn nonsense_rays_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("zero.json", r#"[{"origin": [0, 0, 0], "direction": [0, 0, 0]}]"#),
        ("huge.json", r#"[{"origin": [0, 0, 0], "direction": [1e308, 1e308, 0]}]"#),
        ("string.json", r#"[{"origin": [0, 0, 0], "direction": "up"}]"#),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let e = vkray::probe::read_rays(&p).expect_err("must be refused").to_string();
        assert!(e.contains(name), "{e}");
    }
}

/// Families 3-5 from afar: cylinder and cone sides seen from 10^2 to 10^5 away (the origin
/// shift keeps the quadratic's constant term from cancelling).
#[test]
fn quadrics_seen_from_far() {
    let s = Suite::new();
    let o = DVec3::new(10.0, -20.0, 5.0);
    let cyl = scene(&capped("cylinder", o, o + DVec3::Y * 4.0, 2.0));
    let cone = scene(&capped("cone", o, o + DVec3::Y * 4.0, 2.0));
    for dist in [1e2, 1e3, 1e4, 1e5] {
        for b in s.backends() {
            let h = s.probe(b, &cyl, &[ray(o + DVec3::new(-dist, 2.0, 0.3), DVec3::X)], None)[0];
            let want = dist - (4.0f64 - 0.09).sqrt();
            // The distance dominates: 8 ulps of it (the report shows the naive solve at ~1e3).
            assert!((h.t.expect("side hit") - want).abs() <= 8.0 * b.ulp(dist), "{b:?} cylinder from {dist}: {h:?}");
            let h = s.probe(b, &cone, &[ray(o + DVec3::new(-dist, 2.0, 0.0), DVec3::X)], None)[0];
            assert!(
                (h.t.expect("side hit") - (dist - 1.0)).abs() <= 8.0 * b.ulp(dist),
                "{b:?} cone from {dist}: {h:?}"
            );
        }
    }
}

/// Family 11: refraction at and near the critical angle on the GPU (the renderer's refract_dir,
/// through the optics probe): never NaN, unit refracted rays, and the TIR decision of GPU f32
/// agrees with CPU f64 except within 1e-6 of the critical sin(θ) (f32's rounding of the
/// direction's components is ~6e-8; the band is 16 times that).
#[test]
fn critical_angle_on_the_gpu() {
    let s = Suite::new();
    let Some(ctx) = s.gpu.clone() else { return };
    for eta in [1.5f64, 1.0 / 0.8, 2.4] {
        let critical = 1.0 / eta;
        let sins: Vec<f64> = (-3000..=3000).map(|i| critical + i as f64 * 1e-7).collect();
        let inputs: Vec<[f32; 4]> =
            sins.iter().map(|&s| [s as f32, 0.0, -(1.0 - s * s).sqrt() as f32, eta as f32]).collect();
        let out = vkray::gpu::probe::probe_refraction(&ctx, &inputs).unwrap();
        let mut disagree_outside = 0;
        for (&sin, o) in sins.iter().zip(&out) {
            assert!(o.iter().all(|x| x.is_finite()), "NaN at sin {sin}");
            let tir_gpu = o[3] == 1.0;
            if !tir_gpu {
                let len = (o[0] * o[0] + o[1] * o[1] + o[2] * o[2]).sqrt();
                assert!((len - 1.0).abs() < 1e-5, "refracted length {len} at sin {sin}");
            }
            let d = DVec3::new(sin, 0.0, -(1.0 - sin * sin).sqrt());
            let tir_cpu = vkray::reference::optics::refract_dir::<f64>(d, DVec3::Z, eta).is_none();
            if tir_gpu != tir_cpu && (sin - critical).abs() > 1e-6 {
                disagree_outside += 1;
            }
        }
        assert_eq!(disagree_outside, 0, "eta {eta}: TIR decisions differ outside the band");
    }
}

/// Family 10 on slender and flat cylinders and cones (h/r from 1/200 to 200, sizes 10⁻⁴ to 10⁴,
/// walls crossing coordinate planes, tilted and off the origin), as `hardcases::measure_slender`
/// defines it: aimed and on-axis rays all hit, outward spawned rays never re-hit, inward ones find
/// the far side. 10⁵ outward rays per shape and backend; the budget for failures is zero. What a
/// precision cannot represent (a chord or a cone tip under 64 units of its roundoff of the shape's
/// magnitude) is exempt, counted, and must stay under 2 % of the rays, so the test cannot pass by
/// exempting.
#[test]
fn slender_quadrics_spawned_rays_never_rehit() {
    let suite = Suite::new();
    let s = &suite;
    let mut rng = Rng(70);
    let backend = |b: Backend| {
        (
            move |sc: &Scene, rays: &[ProbeRay]| s.probe(b, sc, rays, Some(0.0)),
            move |h: &ProbeHit, n: DVec3| spawn(b, h, n),
            b.unit_roundoff(),
        )
    };
    let (p64, s64, u64) = backend(Backend::CpuF64);
    let reference = ProbeBackend { probe: &p64, spawn: &s64, unit_roundoff: u64 };
    let (mut failures, mut outward, mut exempt, mut considered) = (vec![], 0, [0usize; 3], 0);
    for case in slender_capped() {
        for b in s.backends() {
            let (p, sp, u) = backend(b);
            let c = measure_slender(
                &case,
                &ProbeBackend { probe: &p, spawn: &sp, unit_roundoff: u },
                &reference,
                &mut rng,
                11_500,
                1_000,
            );
            outward += c.outward;
            considered += c.aimed + c.inward;
            (0..3).for_each(|k| exempt[k] += c.exempt[k]);
            if c.failures() > 0 {
                failures.push(format!("{b:?} {}: {c:?}", case.label));
            }
        }
    }
    println!("slender quadrics: {outward} outward rays; exempt: {exempt:?} of {considered}");
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    assert!(outward >= 48 * 3 * 95_000, "too few spawned rays checked: {outward}");
    let exempted: usize = exempt.iter().sum();
    assert!((exempted as f64) < 0.02 * considered as f64, "{exempted} of {considered} rays exempted as unresolvable");
}

/// Family 12, coplanar faces of different primitives (issue 7, ties): a plane, a box face and a
/// triangle lying in the same axis-aligned plane compute t with the same formula (plane_t) and
/// so tie exactly; the tie goes to the object earlier in the file, whichever kind it is, for
/// every ray and on every backend (with the box's t as (lo − o)·(1/d) and the triangle's by
/// Möller–Trumbore, the winner changed from ray to ray with the rounding).
#[test]
fn coplanar_faces_tie_to_the_earlier_object() {
    let s = Suite::new();
    let mut rng = Rng(12);
    for (axis, level) in [(1usize, 1.0f64), (0, -2.5), (2, 0.375)] {
        let unit = |i: usize| DVec3::from_array(std::array::from_fn(|k| f64::from(u8::from(k == i))));
        let n = unit(axis);
        let (u, w) = (unit((axis + 1) % 3), unit((axis + 2) % 3));
        let plane = format!(r#"{{"type": "plane", "normal": {}, "dist": {level:?}}}"#, v(n));
        let cuboid = vkray::lab::hardcases::aabb(n * (level - 2.0) - (u + w) * 3.0, n * level + (u + w) * 3.0);
        let tri = vkray::lab::hardcases::triangle([
            n * level - (u + w) * 3.0,
            n * level + u * 6.0 - w * 3.0,
            n * level + w * 6.0 - u * 3.0,
        ]);
        let objects = [plane, cuboid, tri];
        for order in [[0, 1, 2], [1, 0, 2], [2, 1, 0], [1, 2, 0]] {
            let sc = scene(&order.iter().map(|&i| objects[i].clone()).collect::<Vec<_>>().join(","));
            // From above the shared plane, down onto it inside all three primitives.
            let rays: Vec<ProbeRay> = (0..400)
                .map(|_| {
                    let target = n * level + u * (rng.uniform() * 1.5) + w * (rng.uniform() * 1.5);
                    let o =
                        target + (n * 2.0 + u * rng.uniform() + w * rng.uniform()) * (1.0 + rng.uniform().abs() * 50.0);
                    ray(o, target - o)
                })
                .collect();
            for b in s.backends() {
                let hits = s.probe(b, &sc, &rays, Some(0.0));
                let wrong = hits.iter().filter(|h| h.object != Some(0)).count();
                assert_eq!(
                    wrong,
                    0,
                    "{b:?} axis {axis} order {order:?}: {wrong} of {} rays chose a later coplanar object",
                    rays.len()
                );
            }
        }
    }
}

/// The BVH finds what the linear loop finds, for every ray (issue 8): 250 primitives of every
/// bounded kind (animated spheres among them) scattered at three scales, 4,000 rays from inside
/// and outside the cloud, spawned-style (t_min 0) and primary-style (t_min eps); every probe
/// answer (hit, t, object, point, normal, error bound) is identical with `accel: bvh` and
/// `accel: none` on every backend.
#[test]
fn the_bvh_finds_what_the_linear_loop_finds() {
    let s = Suite::new();
    for (seed, scale) in [(81u64, 1e-3), (82, 1.0), (83, 1e3)] {
        let mut rng = Rng(seed);
        let mut objects = vec![];
        let p = |rng: &mut Rng| rng.vec() * (10.0 * scale);
        for i in 0..50 {
            let c = p(&mut rng);
            objects.push(if i % 5 == 0 {
                format!(
                    r#"{{"type": "sphere", "center": {}, "radius": {:?}, "bounce": {{"k1": {:?}, "k2": 7}}}}"#,
                    v(c),
                    scale * 0.4,
                    scale
                )
            } else {
                sphere(c, scale * (0.2 + 0.5 * rng.uniform().abs()))
            });
            let (a, b, c2) = (p(&mut rng), rng.vec() * scale, rng.vec() * scale);
            objects.push(vkray::lab::hardcases::triangle([a, a + b, a + c2]));
            let lo = p(&mut rng);
            objects.push(vkray::lab::hardcases::aabb(lo, lo + (rng.vec().abs() + DVec3::splat(0.1)) * scale));
            let b0 = p(&mut rng);
            objects.push(capped("cylinder", b0, b0 + rng.unit() * scale * 2.0, scale * 0.3));
            objects.push(capped(
                "cone",
                b0 + DVec3::X * scale,
                b0 + DVec3::X * scale + rng.unit() * scale * 2.0,
                scale * 0.5,
            ));
        }
        objects.push(r#"{"type": "plane", "normal": [0, 1, 0], "dist": -1e9}"#.into());
        let rays: Vec<ProbeRay> = (0..4000)
            .map(|i| {
                let o = if i % 2 == 0 { p(&mut rng) } else { rng.unit() * (30.0 * scale) };
                ray(o, rng.unit())
            })
            .collect();
        let with = scene_of(&objects.join(","), r#""accel": "bvh""#);
        let without = scene_of(&objects.join(","), r#""accel": "none""#);
        for frame in [0, 3] {
            for b in s.backends() {
                for t_min in [Some(0.0), None] {
                    let probe = |sc: &Scene| match b {
                        Backend::CpuF64 => probe_cpu::<f64>(sc, &rays, t_min, frame),
                        Backend::CpuF32 => probe_cpu::<f32>(sc, &rays, t_min, frame),
                        Backend::GpuF32 => probe_gpu(s.gpu.as_ref().unwrap(), sc, &rays, t_min, frame).unwrap(),
                    };
                    let (a, c) = (probe(&with), probe(&without));
                    let hits = c.iter().filter(|h| h.hit).count();
                    assert!(hits > 400, "{b:?}: too few hits to compare ({hits})");
                    let differ = a.iter().zip(&c).filter(|(x, y)| x != y).count();
                    assert_eq!(
                        differ, 0,
                        "{b:?} scale {scale} frame {frame} t_min {t_min:?}: {differ} of 4000 rays differ"
                    );
                }
            }
        }
    }
}
