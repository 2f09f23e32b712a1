//! The accuracy report (docs/accuracy.md): per hard-case family the worst error of each backend
//! and method, the leak rate of the three triangle tests, self-hit counts with and without spawn
//! offsets, and the time each robust method costs.
//!
//!     cargo run --release --example accuracy_report

use glam::DVec3;
use std::fmt::Write as _;
use std::sync::Arc;
use std::time::Instant;
use vkray::gpu::probe::probe_refraction;
use vkray::gpu::{Context, ContextOptions};
use vkray::lab::hardcases::*;
use vkray::probe::spawn_from;
use vkray::probe::{probe_cpu, probe_gpu, ProbeHit, ProbeRay};
use vkray::reference::optics::refract_dir;
use vkray::render::backend::scene_data;
use vkray::scene::{load_scene, Scene, TriangleTest};

type B = Backend;
const BACKENDS: [B; 3] = [Backend::CpuF64, Backend::CpuF32, Backend::GpuF32];

/// The shared hard-case lab (hardcases::Lab) with its device, which the report needs.
struct Report {
    lab: Lab,
    ctx: Arc<Context>,
}

impl Report {
    fn probe(&self, b: B, s: &Scene, rays: &[ProbeRay], t_min: Option<f64>) -> Vec<ProbeHit> {
        self.lab.probe(b, s, rays, t_min)
    }
}

fn ray(o: DVec3, d: DVec3) -> ProbeRay {
    ProbeRay { origin: o, direction: d }
}

/// (misses, worst |t - want| in ulps of `scale`) over rays with known answers.
fn errors(hits: &[ProbeHit], want: &[f64], b: B, scale: f64) -> (usize, f64) {
    let mut misses = 0;
    let mut worst: f64 = 0.0;
    for (h, w) in hits.iter().zip(want) {
        match h.t {
            Some(t) => worst = worst.max((t - w).abs() / b.ulp(scale)),
            None => misses += 1,
        }
    }
    (misses, worst)
}

fn fmt_err((m, w): (usize, f64)) -> String {
    if m > 0 {
        format!("{w:.1} ({m} missed)")
    } else {
        format!("{w:.1}")
    }
}

fn family_table(lab: &Report, out: &mut String) {
    let mut rng = Rng(42);
    writeln!(out, "## Worst error per family\n\nWorst |t − exact| in ulps of the case's scale (largest coordinate), over all instances; misses of rays that must hit in brackets.\n").unwrap();
    writeln!(out, "| family | method | scale | CPU f64 | CPU f32 | GPU f32 |\n| --- | --- | --- | --- | --- | --- |")
        .unwrap();
    // 1. Small sphere far away.
    for dist in [1e2, 1e3, 1e4, 1e5] {
        for stable in [false, true] {
            let mut row = vec![];
            for b in BACKENDS {
                let mut all = (0, 0.0f64);
                let mut r2 = Rng(7);
                for _ in 0..8 {
                    let dir = r2.unit();
                    let mut s = scene_of(&sphere(dir * dist, 1.0), "");
                    s.settings.numerics.sphere_stable = stable;
                    let rays = [ray(DVec3::ZERO, dir)];
                    let e = errors(&lab.probe(b, &s, &rays, None), &[dist - 1.0], b, dist);
                    all = (all.0 + e.0, all.1.max(e.1));
                }
                row.push(fmt_err(all));
            }
            let m = if stable { "stable" } else { "naive" };
            writeln!(out, "| 1 small sphere at {dist:e} radii | {m} | {dist:e} | {} |", row.join(" | ")).unwrap();
        }
    }
    // 2. Huge sphere as ground, ray from 1 above.
    for radius in [1e4, 1e5] {
        for stable in [false, true] {
            let mut row = vec![];
            for b in BACKENDS {
                let mut s = scene_of(&sphere(DVec3::new(0.0, -radius, 0.0), radius), "");
                s.settings.numerics.sphere_stable = stable;
                let rays = [ray(DVec3::new(0.0, 1.0, 0.0), DVec3::NEG_Y), ray(DVec3::new(2.0, 1.0, 1.0), DVec3::NEG_Y)];
                // The second ray meets the sphere at x² + z² = 5: t = 1 + R − sqrt(R² − 5), written
                // without cancellation.
                let want = [1.0, 1.0 + 5.0 / (radius + (radius * radius - 5.0).sqrt())];
                row.push(fmt_err(errors(&lab.probe(b, &s, &rays, None), &want, b, radius)));
            }
            let m = if stable { "stable" } else { "naive" };
            writeln!(out, "| 2 ground sphere r = {radius:e} | {m} | {radius:e} | {} |", row.join(" | ")).unwrap();
        }
    }
    // 4/5. Cylinder and cone seen from far away (the case the origin shift is for): side rays and
    // near-axis rays through a cap, from a distance D; and from inside.
    for dist in [1e2, 1e4, 1e5] {
        for shift in [false, true] {
            let mut row = vec![];
            for b in BACKENDS {
                let o = DVec3::new(10.0, -20.0, 5.0);
                let mut cyl = scene_of(&capped("cylinder", o, o + DVec3::Y * 4.0, 2.0), "");
                let mut cone = scene_of(&capped("cone", o, o + DVec3::Y * 4.0, 2.0), "");
                cyl.settings.numerics.quadric_shift = shift;
                cone.settings.numerics.quadric_shift = shift;
                let tilt = DVec3::new(1e-4, -1.0, 0.0);
                let c_rays = [
                    ray(o + DVec3::new(-dist, 2.0, 0.3), DVec3::X),
                    ray(o + DVec3::new(0.5 - 1e-4 * dist, 4.0 + dist, 0.0), tilt),
                    ray(o + DVec3::Y, DVec3::X),
                ];
                // Side: x² = r² − 0.09; cap: dist / cos(1e-4 rad); inside: r.
                let c_want = [dist - (4.0f64 - 0.09).sqrt(), dist * (1.0f64 + 1e-8).sqrt(), 2.0];
                let k_rays = [ray(o + DVec3::new(-dist, 2.0, 0.0), DVec3::X), ray(o + DVec3::Y, DVec3::X)];
                let k_want = [dist - 1.0, 1.5];
                let a = errors(&lab.probe(b, &cyl, &c_rays, None), &c_want, b, dist);
                let k = errors(&lab.probe(b, &cone, &k_rays, None), &k_want, b, dist);
                row.push(fmt_err((a.0 + k.0, a.1.max(k.1))));
            }
            let m = if shift { "shifted" } else { "naive" };
            writeln!(
                out,
                "| 3-5 cylinder and cone seen from {dist:e} (side, near-axis cap, inside) | {m} | {dist:e} | {} |",
                row.join(" | ")
            )
            .unwrap();
        }
    }
    // 9. Grazing rays on far planes.
    for dist in [1.0, 1e3, 1e5] {
        let mut row = vec![];
        for b in BACKENDS {
            let s = scene_of(&format!(r#"{{"type": "plane", "normal": [0, 1, 0], "dist": {dist:?}}}"#), "");
            let rays: Vec<ProbeRay> = [1e-1, 1e-2, 1e-3]
                .iter()
                .map(|&k| ray(DVec3::new(0.0, dist + 1.0, 0.0), DVec3::new(1.0, -k, 0.0)))
                .collect();
            let want: Vec<f64> = [1e-1f64, 1e-2, 1e-3].iter().map(|k| (1.0 + k * k).sqrt() / k).collect();
            row.push(fmt_err(errors(&lab.probe(b, &s, &rays, None), &want, b, dist.max(1.0) * 1e3)));
        }
        writeln!(
            out,
            "| 9 grazing ray (slope 1e-3) on a plane at {dist:e} | — | {:e} | {} |",
            dist.max(1.0) * 1e3,
            row.join(" | ")
        )
        .unwrap();
    }
    // 8. Degenerate triangles: any hit is wrong.
    for mode in [TriangleTest::Algebraic, TriangleTest::Geometric, TriangleTest::Watertight] {
        let mut row = vec![];
        for b in BACKENDS {
            let mut wrong = 0;
            for offset in [DVec3::ZERO, DVec3::new(1e4, 0.0, 0.0)] {
                for t in [
                    [DVec3::new(-1.0, 0.0, 5.0), DVec3::new(0.0, 0.0, 5.0), DVec3::new(1.0, 0.0, 5.0)],
                    [DVec3::new(0.0, 0.0, 5.0); 3],
                    [DVec3::new(-1.0, 0.0, 5.0), DVec3::new(1.0, 0.0, 5.0), DVec3::new(1.0, 0.0, 5.0)],
                ] {
                    let mut sc = scene_of(&triangle(t.map(|p| p + offset)), "");
                    sc.settings.triangle = mode;
                    let rays: Vec<ProbeRay> =
                        (0..32).map(|_| ray(offset + rng.vec() * 0.01, DVec3::Z + rng.vec() * 0.01)).collect();
                    wrong += lab.probe(b, &sc, &rays, None).iter().filter(|h| h.hit).count();
                }
            }
            row.push(format!("{wrong} hits"));
        }
        writeln!(out, "| 8 degenerate triangles (192 rays) | {mode:?} | 1e4 | {} |", row.join(" | ")).unwrap();
    }
    // 11. Critical angle: TIR decisions against CPU f64 outside a 1e-6 band in sin(θ).
    {
        let eta = 1.5f64;
        let crit = 1.0 / eta;
        let sins: Vec<f64> = (-3000..=3000).map(|i| crit + i as f64 * 1e-7).collect();
        let dirs: Vec<DVec3> = sins.iter().map(|&s| DVec3::new(s, 0.0, -(1.0 - s * s).sqrt())).collect();
        let truth: Vec<bool> = dirs.iter().map(|&d| refract_dir::<f64>(d, DVec3::Z, eta).is_none()).collect();
        let cpu32: Vec<bool> =
            dirs.iter().map(|d| refract_dir::<f32>(d.as_vec3a(), glam::Vec3A::Z, eta as f32).is_none()).collect();
        let inputs: Vec<[f32; 4]> = dirs.iter().map(|d| [d.x as f32, d.y as f32, d.z as f32, eta as f32]).collect();
        let gpu: Vec<bool> = probe_refraction(&lab.ctx, &inputs).unwrap().iter().map(|o| o[3] == 1.0).collect();
        let outside =
            |v: &Vec<bool>| (0..sins.len()).filter(|&i| v[i] != truth[i] && (sins[i] - crit).abs() > 1e-6).count();
        let inside = |v: &Vec<bool>| (0..sins.len()).filter(|&i| v[i] != truth[i]).count();
        writeln!(
            out,
            "| 11 TIR decision, 6001 angles within 3e-4 of critical (disagreements: outside band / all) | — | 1 | 0 / 0 | {} / {} | {} / {} |",
            outside(&cpu32),
            inside(&cpu32),
            outside(&gpu),
            inside(&gpu)
        )
        .unwrap();
    }
    // 12. A slab 1e-4 thick: is the exit face found from inside?
    for spawn_offset in [false, true] {
        let mut row = vec![];
        for b in BACKENDS {
            let mut found = 0;
            let mut total = 0;
            for offset in [DVec3::ZERO, DVec3::new(1e3, 0.0, 1e3)] {
                let mut sc =
                    scene_of(&aabb(offset + DVec3::new(-5.0, 0.0, -5.0), offset + DVec3::new(5.0, 1e-4, 5.0)), "");
                sc.settings.numerics.spawn_offset = spawn_offset;
                for _ in 0..16 {
                    let o = offset + DVec3::new(rng.uniform() * 3.0, 3.0, rng.uniform() * 3.0);
                    let first = lab.probe(b, &sc, &[ray(o, DVec3::NEG_Y)], None)[0];
                    let (Some(_), Some(t)) = (first.point, first.t) else { continue };
                    let start = if spawn_offset {
                        match b {
                            Backend::CpuF64 => spawn_from::<f64>(&first, DVec3::NEG_Y).unwrap(),
                            _ => spawn_from::<f32>(&first, DVec3::NEG_Y).unwrap(),
                        }
                    } else {
                        o + DVec3::NEG_Y * t
                    };
                    let t_min = if spawn_offset { 0.0 } else { 1e-3 };
                    total += 1;
                    found += usize::from(lab.probe(b, &sc, &[ray(start, DVec3::NEG_Y)], Some(t_min))[0].hit);
                }
            }
            row.push(format!("{found}/{total} found"));
        }
        let m = if spawn_offset { "offset" } else { "eps" };
        writeln!(out, "| 12 exit face of a 1e-4 slab | {m} | 1e3 | {} |", row.join(" | ")).unwrap();
    }
    // 15. An animated sphere far from the origin, frame by frame.
    {
        let base = DVec3::new(3e4, 0.0, 2e4);
        let sc = vkray::scene::parse_scene(
            &format!(
                r#"{{"lights": [], "objects": [{}], "vkray": {{"animation": {{"k1": 40, "k2": 30}}}}}}"#,
                sphere(base, 2.0)
            ),
            std::path::Path::new("anim.json"),
        )
        .unwrap();
        let mut row = vec![];
        for b in BACKENDS {
            let mut worst: f64 = 0.0;
            for frame in 0..30 {
                let phase = frame as f64 / 30.0;
                let c = base + DVec3::Y * 40.0 * (phase.round() - phase).abs();
                let rays = [ray(c - DVec3::Z * 50.0, DVec3::Z)];
                let h = match b {
                    Backend::CpuF64 => probe_cpu::<f64>(&sc, &rays, None, frame)[0],
                    Backend::CpuF32 => probe_cpu::<f32>(&sc, &rays, None, frame)[0],
                    Backend::GpuF32 => probe_gpu(&lab.ctx, &sc, &rays, None, frame).unwrap()[0],
                };
                worst = worst.max((h.t.unwrap_or(f64::INFINITY) - 48.0).abs() / b.ulp(4e4));
            }
            row.push(format!("{worst:.1}"));
        }
        writeln!(out, "| 15 animated sphere at 4e4, 30 frames | stable | 4e4 | {} |", row.join(" | ")).unwrap();
    }
    writeln!(out).unwrap();
}

fn leak_table(lab: &Report, out: &mut String) {
    writeln!(out, "## Leak rate of the triangle tests\n\nRays from random points inside a closed icosahedron (circumradius 5.7) towards its vertices, edge midpoints and random directions; a ray that hits nothing escaped.\n").unwrap();
    writeln!(
        out,
        "| distance from origin | test | rays | CPU f64 | CPU f32 | GPU f32 |\n| --- | --- | --- | --- | --- | --- |"
    )
    .unwrap();
    for dist in [1.0, 1e3, 1e5] {
        let offset = DVec3::new(dist, -dist, dist) / 3f64.sqrt();
        let (tris, json) = icosahedron(3.0, offset);
        let mut rng = Rng(99);
        let mut rays = vec![];
        for _ in 0..40 {
            let o = offset + rng.vec();
            for t in &tris {
                for target in [t[0], t[1], t[2], (t[0] + t[1]) * 0.5, (t[1] + t[2]) * 0.5, (t[2] + t[0]) * 0.5] {
                    rays.push(ray(o, target - o));
                }
            }
            for _ in 0..120 {
                rays.push(ray(o, rng.unit()));
            }
        }
        for mode in [TriangleTest::Algebraic, TriangleTest::Geometric, TriangleTest::Watertight] {
            let mut s = scene_of(&json, "");
            s.settings.triangle = mode;
            let mut row = vec![];
            for b in BACKENDS {
                let escaped = lab.probe(b, &s, &rays, Some(0.0)).iter().filter(|h| !h.hit).count();
                row.push(format!("{:.2e}", escaped as f64 / rays.len() as f64));
            }
            writeln!(out, "| {dist:e} | {mode:?} | {} | {} |", rays.len(), row.join(" | ")).unwrap();
        }
    }
    writeln!(out).unwrap();
}

fn self_hit_table(lab: &Report, out: &mut String) {
    writeln!(out, "## Self-hits of spawned rays\n\nRays hit a primitive (random scale 10^±4, offsets up to 1e4 but no object below 1e-3 of its distance), then leave the hit point outwards in random directions; any hit of a convex primitive or a plane/triangle is a self-hit. *offset*: recomputed point moved along the normal by the hit's error bound (glsl/spawn.glsl), t > 0 (the default). *eps*: o + t·d, t > 1e-3 (the assignment). *none*: o + t·d, t > 0.\n").unwrap();
    writeln!(out, "| spawn | rays | CPU f64 | CPU f32 | GPU f32 |\n| --- | --- | --- | --- | --- |").unwrap();
    for mode in ["offset", "eps", "none"] {
        let mut row = vec![];
        let mut total = 0;
        for b in BACKENDS {
            let mut rng = Rng(10);
            let (mut rehits, mut count) = (0, 0);
            for _ in 0..8 {
                let scale = 10f64.powf(rng.uniform() * 4.0);
                let offset = rng.vec() * (scale * 1e3).min(1e4);
                let n0 = DVec3::new(0.3, 1.0, -0.2).normalize();
                let shapes = [
                    sphere(offset, scale),
                    aabb(offset - DVec3::splat(scale), offset + DVec3::splat(scale)),
                    capped("cylinder", offset - DVec3::Y * scale, offset + DVec3::Y * scale, scale * 0.7),
                    capped("cone", offset - DVec3::Y * scale, offset + DVec3::Y * scale, scale),
                    format!(r#"{{"type": "plane", "normal": {}, "dist": {:?}}}"#, json_vec(n0), n0.dot(offset)),
                    triangle([
                        offset + DVec3::new(-2.0, -1.0, 0.3) * scale,
                        offset + DVec3::new(2.0, -1.0, -0.2) * scale,
                        offset + DVec3::new(0.0, 2.0, 0.1) * scale,
                    ]),
                ];
                for obj in shapes {
                    let s = scene_of(&obj, "");
                    let rays: Vec<ProbeRay> = (0..16)
                        .map(|_| {
                            let o = offset + rng.unit() * 6.0 * scale;
                            ray(o, offset + rng.vec() * 0.5 * scale - o)
                        })
                        .collect();
                    let first = lab.probe(b, &s, &rays, Some(0.0));
                    let mut spawned = vec![];
                    for (r, h) in rays.iter().zip(&first) {
                        let (Some(_), Some(t)) = (h.point, h.t) else { continue };
                        let n = DVec3::from_array(h.normal.unwrap());
                        let n = if n.dot(r.direction) > 0.0 { -n } else { n };
                        let naive_p = r.origin + r.direction.normalize() * t;
                        for _ in 0..8 {
                            let mut d = rng.unit();
                            if d.dot(n) < 0.0 {
                                d = -d;
                            }
                            let o = match (mode, b) {
                                ("offset", Backend::CpuF64) => spawn_from::<f64>(h, n).unwrap(),
                                ("offset", _) => spawn_from::<f32>(h, n).unwrap(),
                                _ => naive_p,
                            };
                            spawned.push(ray(o, d + n * 1e-3));
                        }
                    }
                    let t_min = if mode == "eps" { Some(1e-3) } else { Some(0.0) };
                    rehits += lab.probe(b, &s, &spawned, t_min).iter().filter(|h| h.hit).count();
                    count += spawned.len();
                }
            }
            total = count;
            row.push(format!("{rehits}"));
        }
        writeln!(out, "| {mode} | {total} | {} |", row.join(" | ")).unwrap();
    }
    writeln!(out, "\n(*eps* also loses real hits closer than 1e-3: a 1e-4 slab's far face, objects smaller than eps; the hard-case tests show both.)\n").unwrap();
}

fn median_ms(f: &mut dyn FnMut()) -> f64 {
    f();
    let mut t: Vec<f64> = (0..5)
        .map(|_| {
            let s = Instant::now();
            f();
            s.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[2]
}

fn cost_table(lab: &Report, out: &mut String) {
    writeln!(out, "## Cost of the robust methods\n\nTime per frame at 640×480 (median of 5 after a warm-up; GPU includes upload and pipeline creation), CPU reference f32 on all threads. Ratios are robust / naive in the same run.\n").unwrap();
    writeln!(
        out,
        "| scene | method | GPU ms | GPU ratio | CPU ms | CPU ratio |\n| --- | --- | --- | --- | --- | --- |"
    )
    .unwrap();
    let load = |p: &str| {
        let mut s = load_scene(std::path::Path::new(p)).unwrap();
        s.settings.width = 640;
        s.settings.height = 480;
        s
    };
    type Setter = fn(&mut Scene, u8);
    let cases: [(&str, &str, &[&str], Setter); 4] = [
        ("../shared/cos426/fall2023/scenes/default.json", "sphere", &["naive", "stable"], |s, i| {
            s.settings.numerics.sphere_stable = i == 1
        }),
        ("scenes/primitives.json", "cylinder/cone", &["naive", "shifted"], |s, i| {
            s.settings.numerics.quadric_shift = i == 1
        }),
        ("scenes/mirrors.json", "spawn", &["eps", "offset"], |s, i| s.settings.numerics.spawn_offset = i == 1),
        ("scenes/meshes.json", "triangle", &["algebraic", "geometric", "watertight"], |s, i| {
            s.settings.triangle =
                [TriangleTest::Algebraic, TriangleTest::Geometric, TriangleTest::Watertight][i as usize]
        }),
    ];
    for (path, what, variants, set) in cases {
        if !std::path::Path::new(path).exists() {
            continue;
        }
        let mut base: Option<(f64, f64)> = None;
        for (i, name) in variants.iter().enumerate() {
            let mut s = load(path);
            set(&mut s, i as u8);
            let g = median_ms(&mut || {
                vkray::gpu::render_gpu(&lab.ctx, &scene_data::<f32>(&s, 0)).unwrap();
            });
            let c = median_ms(&mut || {
                vkray::reference::render(&scene_data::<f32>(&s, 0));
            });
            let (g0, c0) = *base.get_or_insert((g, c));
            writeln!(out, "| `{path}` | {what}: {name} | {g:.1} | {:.2} | {c:.1} | {:.2} |", g / g0, c / c0).unwrap();
        }
    }
    writeln!(out).unwrap();
}

/// Family 10 on slender and flat cylinders and cones (hardcases::measure_slender, the harness
/// tests/hard_cases.rs asserts with), rates per kind and aspect over sizes and placements.
fn slender_table(lab: &Report, out: &mut String) {
    writeln!(
        out,
        "## Slender and flat cylinders and cones\n\n`hardcases::measure_slender` on 48 shapes (h/r 1/200, 1, 17, 200; sizes 10⁻⁴, 1, 10⁴; on the y axis through the origin, or tilted and off it): per shape 12,500 rays aimed at sides, rims, caps and tips and looking down the axis (*missed*: must hit, did not), 8 outward spawned rays per hit (*re-hit*), one inward (*lost*: escaped or hit its start). Rates over the 6 shapes of each row, per backend. Rays a precision cannot resolve (chord or cone radius under 64 units of roundoff of the shape's magnitude; a far side within 4 offsets, or an adjacent face within 16) are exempt and counted. The closing note of issue 7 gives the same figures for the code before it.\n"
    )
    .unwrap();
    writeln!(
        out,
        "| shape | h/r | backend | missed | re-hit | lost | exempt |\n| --- | --- | --- | --- | --- | --- | --- |"
    )
    .unwrap();
    let mut rng = Rng(70);
    let cases = slender_capped();
    let probes: Vec<_> = BACKENDS
        .iter()
        .map(|&b| {
            (
                move |sc: &Scene, rays: &[ProbeRay]| lab.probe(b, sc, rays, Some(0.0)),
                move |h: &ProbeHit, n: DVec3| match b {
                    Backend::CpuF64 => spawn_from::<f64>(h, n).unwrap(),
                    _ => spawn_from::<f32>(h, n).unwrap(),
                },
                b.unit_roundoff(),
            )
        })
        .collect();
    let reference = ProbeBackend { probe: &probes[0].0, spawn: &probes[0].1, unit_roundoff: probes[0].2 };
    for kind in ["cylinder", "cone"] {
        for aspect in ["0.005", "1", "17", "200"] {
            for (bi, name) in ["CPU f64", "CPU f32", "GPU f32"].iter().enumerate() {
                let (p, sp, u) = &probes[bi];
                let backend = ProbeBackend { probe: p, spawn: sp, unit_roundoff: *u };
                let mut total = SlenderCounts::default();
                for case in cases.iter().filter(|c| c.kind == kind && c.label.contains(&format!("h/r {aspect} "))) {
                    let c = measure_slender(case, &backend, &reference, &mut rng, 11_500, 1_000);
                    total.aimed += c.aimed;
                    total.missed += c.missed;
                    total.outward += c.outward;
                    total.rehits += c.rehits;
                    total.inward += c.inward;
                    total.lost += c.lost;
                    (0..3).for_each(|k| total.exempt[k] += c.exempt[k]);
                }
                let pct = |a: usize, n: usize| format!("{:.3} % ({a})", 100.0 * a as f64 / n.max(1) as f64);
                writeln!(
                    out,
                    "| {kind} | {aspect} | {name} | {} | {} | {} | {} |",
                    pct(total.missed, total.aimed),
                    pct(total.rehits, total.outward),
                    pct(total.lost, total.inward),
                    total.exempt.iter().sum::<usize>()
                )
                .unwrap();
            }
        }
    }
    writeln!(out).unwrap();
}

fn main() -> anyhow::Result<()> {
    let ctx = Context::new(&ContextOptions::default())?;
    let lab = Report { lab: Lab { gpu: Some(ctx.clone()) }, ctx: ctx.clone() };
    let mut out = format!(
        "# Accuracy report\n\nGenerated by `cargo run --release --example accuracy_report` on {} (driver {}), {} CPU threads. \
         The families are those of `../shared/numerics.md`; `tests/hard_cases.rs` asserts them, this report measures them, naive methods included.\n\n",
        ctx.info.name,
        ctx.info.driver,
        rayon::current_num_threads()
    );
    family_table(&lab, &mut out);
    leak_table(&lab, &mut out);
    self_hit_table(&lab, &mut out);
    slender_table(&lab, &mut out);
    cost_table(&lab, &mut out);
    std::fs::create_dir_all("docs")?;
    std::fs::write("docs/accuracy.md", &out)?;
    println!("{out}");
    Ok(())
}
