//! Generators for the numerical hard cases (numerics.md), shared by the hard-case tests and the
//! accuracy report: a reproducible random sequence, scene builders, a closed mesh.
//! Over the 400 lines the project keeps to: lab code, one generator after another.

use crate::gpu::Context;
use crate::probe::{probe_cpu, probe_gpu, spawn_from, ProbeHit, ProbeRay};
use crate::scene::{parse_scene, Scene};
use glam::DVec3;
use std::path::Path;
use std::sync::Arc;

/// A backend the hard cases run on: the CPU reference in f64 or f32, or the GPU's f32 kernel.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Backend {
    CpuF64,
    CpuF32,
    GpuF32,
}

impl Backend {
    /// One unit in the last place at magnitude `scale` in this backend's precision.
    pub fn ulp(self, scale: f64) -> f64 {
        match self {
            Backend::CpuF64 => scale * 2f64.powi(-52),
            _ => scale * 2f64.powi(-23),
        }
    }

    pub fn unit_roundoff(self) -> f64 {
        self.ulp(1.0) / 2.0
    }

    /// The origin of a ray this backend's renderer spawns from hit h on the side of n.
    pub fn spawn(self, h: &ProbeHit, n: DVec3) -> DVec3 {
        match self {
            Backend::CpuF64 => spawn_from::<f64>(h, n).expect("a hit"),
            _ => spawn_from::<f32>(h, n).expect("a hit"),
        }
    }
}

/// What the hard-case test and the accuracy report share: the backends there are (the GPU one
/// where a device is) and their probes, every hit checked finite.
pub struct Lab {
    pub gpu: Option<Arc<Context>>,
}

impl Lab {
    pub fn backends(&self) -> Vec<Backend> {
        let mut b = vec![Backend::CpuF64, Backend::CpuF32];
        if self.gpu.is_some() {
            b.push(Backend::GpuF32);
        }
        b
    }

    /// Closest hits of `rays` (t_min: the scene's eps when None) at animation frame `frame`.
    pub fn probe_frame(
        &self,
        b: Backend,
        scene: &Scene,
        rays: &[ProbeRay],
        t_min: Option<f64>,
        frame: u32,
    ) -> Vec<ProbeHit> {
        let hits = match b {
            Backend::CpuF64 => probe_cpu::<f64>(scene, rays, t_min, frame),
            Backend::CpuF32 => probe_cpu::<f32>(scene, rays, t_min, frame),
            Backend::GpuF32 => {
                probe_gpu(self.gpu.as_ref().expect("a GPU backend"), scene, rays, t_min, frame).expect("GPU probe")
            }
        };
        for (r, h) in rays.iter().zip(&hits) {
            if h.hit {
                let finite = h.t.unwrap().is_finite()
                    && h.point.unwrap().iter().all(|x| x.is_finite())
                    && h.normal.unwrap().iter().all(|x| x.is_finite());
                assert!(finite, "{b:?}: non-finite hit {h:?} for {r:?}");
            }
        }
        hits
    }

    pub fn probe(&self, b: Backend, scene: &Scene, rays: &[ProbeRay], t_min: Option<f64>) -> Vec<ProbeHit> {
        self.probe_frame(b, scene, rays, t_min, 0)
    }
}

/// A reproducible pseudo-random sequence (SplitMix64).
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [-1, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E3779B97F4A7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58476D1CE4E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D049BB133111EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    pub fn vec(&mut self) -> DVec3 {
        DVec3::new(self.uniform(), self.uniform(), self.uniform())
    }

    /// A uniformly distributed unit vector.
    pub fn unit(&mut self) -> DVec3 {
        loop {
            let p = self.vec();
            if p.length_squared() > 1e-4 && p.length_squared() <= 1.0 {
                return p.normalize();
            }
        }
    }
}

/// A scene of the given JSON objects, no lights, with extra `vkray` settings (JSON, may be "").
pub fn scene_of(objects: &str, vkray: &str) -> Scene {
    let text = format!(r#"{{"lights": [], "objects": [{objects}], "vkray": {{{vkray}}}}}"#);
    parse_scene(&text, Path::new("hardcase.json")).expect("generated scene is valid")
}

pub fn json_vec(a: DVec3) -> String {
    format!("[{:?}, {:?}, {:?}]", a.x, a.y, a.z)
}

pub fn sphere(c: DVec3, r: f64) -> String {
    format!(r#"{{"type": "sphere", "center": {}, "radius": {r:?}}}"#, json_vec(c))
}

pub fn capped(kind: &str, bottom: DVec3, top: DVec3, r: f64) -> String {
    format!(
        r#"{{"type": "{kind}", "bottomCenter": {}, "topCenter": {}, "radius": {r:?}}}"#,
        json_vec(bottom),
        json_vec(top)
    )
}

pub fn aabb(lo: DVec3, hi: DVec3) -> String {
    format!(r#"{{"type": "box", "minCorner": {}, "maxCorner": {}}}"#, json_vec(lo), json_vec(hi))
}

pub fn triangle(t: [DVec3; 3]) -> String {
    format!(r#"{{"type": "triangle", "t1": {}, "t2": {}, "t3": {}}}"#, json_vec(t[0]), json_vec(t[1]), json_vec(t[2]))
}

/// A closed icosahedron of circumradius ~1.9·scale around `offset`: its triangles and JSON.
pub fn icosahedron(scale: f64, offset: DVec3) -> (Vec<[DVec3; 3]>, String) {
    let g = (1.0 + 5f64.sqrt()) / 2.0;
    let vs = [
        [-1.0, g, 0.0],
        [1.0, g, 0.0],
        [-1.0, -g, 0.0],
        [1.0, -g, 0.0],
        [0.0, -1.0, g],
        [0.0, 1.0, g],
        [0.0, -1.0, -g],
        [0.0, 1.0, -g],
        [g, 0.0, -1.0],
        [g, 0.0, 1.0],
        [-g, 0.0, -1.0],
        [-g, 0.0, 1.0],
    ]
    .map(|p| DVec3::from_array(p) * scale + offset);
    let faces = [
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    let tris: Vec<[DVec3; 3]> = faces.iter().map(|f| [vs[f[0]], vs[f[1]], vs[f[2]]]).collect();
    let json = tris.iter().map(|t| triangle(*t)).collect::<Vec<_>>().join(",");
    (tris, json)
}

/// One cylinder or cone of the slender-shape family (issue 7): sides from h/r = 1/200 to 200,
/// sizes 10⁻⁴ to 10⁴, on a coordinate axis through the origin (its walls cross coordinate planes,
/// where offsets built per coordinate are smallest) or tilted and moved off the origin.
#[derive(Debug, Clone)]
pub struct CappedCase {
    pub kind: &'static str,
    /// Cylinder: bottom centre. Cone: base centre.
    pub bottom: DVec3,
    /// Cylinder: top centre. Cone: apex.
    pub top: DVec3,
    pub radius: f64,
    pub label: String,
}

impl CappedCase {
    pub fn json(&self) -> String {
        capped(self.kind, self.bottom, self.top, self.radius)
    }

    pub fn height(&self) -> f64 {
        (self.top - self.bottom).length()
    }

    /// The smaller of height and radius: the scale of the shape's thin direction.
    pub fn thin(&self) -> f64 {
        self.height().min(self.radius)
    }

    /// A point on the surface and its outward normal, for u, v in [0, 1) and a part: 0 the side
    /// (u the height from `bottom`, v the angle), 1 the bottom cap (u the radius), 2 the top cap
    /// (cylinders only; a cone's top is its apex).
    pub fn surface_point(&self, part: u32, u: f64, v: f64) -> (DVec3, DVec3) {
        let axis = (self.top - self.bottom).normalize();
        let (e1, e2) = axis.any_orthonormal_pair();
        let theta = v * std::f64::consts::TAU;
        let radial = e1 * theta.cos() + e2 * theta.sin();
        let h = self.height();
        match (part, self.kind) {
            (0, "cylinder") => (self.bottom + axis * (u * h) + radial * self.radius, radial),
            (0, _) => {
                // u = 0 at the base, 1 at the apex; radius shrinks linearly to the apex.
                let slope = self.radius / h;
                let normal = (radial + axis * slope).normalize();
                (self.bottom + axis * (u * h) + radial * (self.radius * (1.0 - u)), normal)
            }
            (1, _) => (self.bottom + radial * (self.radius * u.sqrt()), -axis),
            _ => (self.top + radial * (self.radius * u.sqrt()), axis),
        }
    }

    /// A point inside the solid (on the axis, a quarter of the way from `bottom`).
    pub fn interior(&self) -> DVec3 {
        self.bottom + (self.top - self.bottom) * 0.25
    }

    /// Rays that must hit near chosen surface spots: from outside along the outward normal
    /// (jittered), aimed just inside the surface (1 % of the way to an interior point, so inside
    /// the solid however thin it is there), with u drawn near the ends (rims, the apex, near the
    /// axis) two thirds of the time. Returns (origin, direction) pairs.
    pub fn aimed_rays(&self, rng: &mut Rng, count: usize) -> Vec<(DVec3, DVec3)> {
        let parts = if self.kind == "cylinder" { 3 } else { 2 };
        let extent = self.height().max(self.radius);
        (0..count)
            .map(|i| {
                let part = (i % parts) as u32;
                let r = rng.uniform() * 0.5 + 0.5;
                // Within 1 % of the ends: closer, f32 cannot place a point inside a 200:1 cone's
                // tip (its radius there is a few ulps of the coordinates); the on-axis rays
                // probe the tip.
                let u = match i / parts % 3 {
                    0 => r,
                    1 => r * 1e-2,
                    _ => 1.0 - r * 1e-2,
                };
                let (p, n) = self.surface_point(part, u.clamp(1e-6, 1.0 - 1e-6), rng.uniform() * 0.5 + 0.5);
                // Aim a little inside, so the ray crosses the surface rather than grazing it.
                let target = p + (self.interior() - p) * 1e-2;
                let origin = p + (n + rng.unit() * 0.5).normalize_or(n) * (3.0 * extent);
                (origin, target - origin)
            })
            .collect()
    }

    /// Rays from a point on the axis beyond the top (or apex) looking back along the axis, aimed
    /// inside the solid close to the axis: the view in which f32 used to lose the pixels next
    /// to a cone's axis.
    pub fn on_axis_rays(&self, rng: &mut Rng, count: usize) -> Vec<(DVec3, DVec3)> {
        let axis = (self.top - self.bottom).normalize();
        let (e1, e2) = axis.any_orthonormal_pair();
        let h = self.height();
        let origin = self.top + axis * (3.0 * h.max(self.radius));
        (0..count)
            .map(|i| {
                let theta = rng.uniform() * std::f64::consts::PI;
                let radial = e1 * theta.cos() + e2 * theta.sin();
                // Depth below the top from 10⁻³ to 1 of the height, log-uniform.
                let f = 10f64.powf(-3.0 * (i as f64 + 0.5) / count as f64);
                let local_radius = if self.kind == "cone" { self.radius * f } else { self.radius };
                let target = self.top - axis * (f * h) + radial * (0.5 * local_radius * (rng.uniform() * 0.5 + 0.5));
                (origin, target - origin)
            })
            .collect()
    }
}

/// The slender-shape family: both kinds × h/r ∈ {1/200, 1, 17, 200} × sizes 10⁻⁴, 1, 10⁴ ×
/// {on the y axis through the origin, tilted and off the origin by three sizes}.
pub fn slender_capped() -> Vec<CappedCase> {
    let mut cases = vec![];
    let tilt = DVec3::new(0.3, 1.0, -0.45).normalize();
    for kind in ["cylinder", "cone"] {
        for aspect in [1.0 / 200.0, 1.0, 17.0, 200.0] {
            for size in [1e-4, 1.0, 1e4] {
                // The larger of height and diameter is `size`.
                let (h, r) = if aspect >= 2.0 { (size, size / aspect) } else { (size * aspect, size / 2.0) };
                for placed in ["on the y axis", "tilted, off the origin"] {
                    let (bottom, axis) = if placed == "on the y axis" {
                        (DVec3::new(0.0, -h / 2.0, 0.0), DVec3::Y)
                    } else {
                        (DVec3::new(2.0, -1.5, 1.0) * size, tilt)
                    };
                    cases.push(CappedCase {
                        kind,
                        bottom,
                        top: bottom + axis * h,
                        radius: r,
                        label: format!("{kind} h/r {aspect} size {size:e} {placed}"),
                    });
                }
            }
        }
    }
    cases
}

/// One backend as the slender-shape harness sees it: closest hits with t_min = 0, the origin of a
/// ray spawned from a hit on the side of n (as the renderer spawns it), and its unit roundoff.
pub struct ProbeBackend<'a> {
    pub probe: &'a dyn Fn(&Scene, &[ProbeRay]) -> Vec<ProbeHit>,
    pub spawn: &'a dyn Fn(&ProbeHit, DVec3) -> DVec3,
    pub unit_roundoff: f64,
}

/// What the slender-shape harness counted for one shape on one backend.
#[derive(Debug, Default, Clone, Copy)]
pub struct SlenderCounts {
    pub aimed: usize,
    /// Aimed rays that must hit but did not.
    pub missed: usize,
    pub outward: usize,
    /// Outward spawned rays that hit the shape again.
    pub rehits: usize,
    pub inward: usize,
    /// Inward spawned rays that escaped or hit their own start.
    pub lost: usize,
    /// Rays not asked of this precision: [aimed rays whose f64 chord is under the resolution,
    /// aimed rays entering a cone where its radius is under it, inward rays with no far side
    /// beyond 4 spawn offsets or an adjacent face within 16].
    pub exempt: [usize; 3],
}

impl SlenderCounts {
    pub fn failures(&self) -> usize {
        self.missed + self.rehits + self.lost
    }
}

/// Family 10 on one slender or flat cylinder or cone: `aimed` rays at the sides near both ends,
/// the rims, the caps and the apex, and `on_axis` rays looking down the axis, must hit; from each
/// hit 8 rays into the outward hemisphere (towards lights at all angles, grazing ones included)
/// must hit nothing, and one into the solid must find the far side, not its start (a hit within
/// 10⁻³ of the thin dimension with the starting face's outward normal; a nearby rim's other face is
/// a true exit). `reference` is the CPU f64 backend, which decides what is resolvable: an aimed ray
/// whose chord through the solid is under 64 units of roundoff of the shape's magnitude (through
/// the last ulps of a 200:1 cone's tip), or which enters a cone where its radius is under that (the
/// tip is a needle a few ulps wide there), need not hit; an inward ray need not find a far side
/// closer than 4 spawn offsets, or an adjacent face (across an edge) closer than 16 (it may start
/// past it). Those are counted in `exempt`.
pub fn measure_slender(
    case: &CappedCase,
    b: &ProbeBackend,
    reference: &ProbeBackend,
    rng: &mut Rng,
    aimed_count: usize,
    on_axis: usize,
) -> SlenderCounts {
    const OUTWARD_PER_HIT: usize = 8;
    let sc = scene_of(&case.json(), "");
    let mut rays = case.aimed_rays(rng, aimed_count);
    rays.extend(case.on_axis_rays(rng, on_axis));
    let aimed: Vec<ProbeRay> = rays.into_iter().map(|(origin, direction)| ProbeRay { origin, direction }).collect();
    let magnitude = case.bottom.abs().max_element() + case.top.abs().max_element() + case.radius + case.height();
    let resolution = 64.0 * b.unit_roundoff * magnitude;
    // The f64 chord of each aimed ray through the solid, and how far its entry is from a cone's axis.
    let entry = (reference.probe)(&sc, &aimed);
    let beyond: Vec<ProbeRay> = aimed
        .iter()
        .zip(&entry)
        .map(|(r, h)| ProbeRay {
            origin: r.origin + r.direction.normalize() * (h.t.unwrap_or(0.0) * (1.0 + 1e-12)),
            direction: r.direction,
        })
        .collect();
    let exit = (reference.probe)(&sc, &beyond);
    let axis = (case.top - case.bottom).normalize();
    let mut counts = SlenderCounts { aimed: aimed.len(), ..Default::default() };
    let first = (b.probe)(&sc, &aimed);
    let (mut spawned, mut inward, mut starts) = (vec![], vec![], vec![]);
    for (i, (r, h)) in aimed.iter().zip(&first).enumerate() {
        let chord = if entry[i].hit { exit[i].t.unwrap_or(0.0) } else { 0.0 };
        let tip_radius = match (case.kind, entry[i].point) {
            ("cone", Some(p)) => {
                let e = DVec3::from_array(p) - case.top;
                (e - axis * e.dot(axis)).length()
            }
            _ => f64::INFINITY,
        };
        if chord < resolution || tip_radius < resolution {
            counts.exempt[usize::from(chord >= resolution)] += 1;
            continue;
        }
        let (Some(normal), Some(err), Some(point)) = (h.normal, h.error_bound, h.point) else {
            counts.missed += 1;
            continue;
        };
        let n = DVec3::from_array(normal);
        let n = if n.dot(r.direction) > 0.0 { -n } else { n };
        for _ in 0..OUTWARD_PER_HIT {
            let mut d = rng.unit();
            if d.dot(n) < 0.0 {
                d = -d;
            }
            spawned.push(ProbeRay { origin: (b.spawn)(h, n), direction: d + n * 1e-3 });
        }
        inward.push(ProbeRay { origin: (b.spawn)(h, -n), direction: -n + rng.unit() * 0.3 });
        starts.push((n, err, DVec3::from_array(point)));
    }
    counts.outward = spawned.len();
    counts.inward = inward.len();
    counts.rehits = (b.probe)(&sc, &spawned).iter().filter(|h| h.hit).count();
    let inside = (b.probe)(&sc, &inward);
    // The far side in f64, from 4 offsets along the ray (the spawned origin is about 1 off).
    let far: Vec<ProbeRay> = inward
        .iter()
        .zip(&starts)
        .map(|(r, (_, err, p))| ProbeRay { origin: *p + r.direction.normalize() * (4.0 * err), direction: r.direction })
        .collect();
    let far = (reference.probe)(&sc, &far);
    for ((h, (n, err, _)), f) in inside.iter().zip(&starts).zip(&far) {
        // No far side beyond 4 offsets; or one within 16 on an adjacent face (not the opposite
        // wall): the hit point is uncertain by about its offset along the surface too, so a start
        // that close to an edge may lie past the adjacent face (a flat cylinder's side within a
        // few ulps of its cap).
        let adjacent_edge = match (f.t, f.normal) {
            (Some(t), Some(fnormal)) => t < 12.0 * err && DVec3::from_array(fnormal).dot(*n).abs() < 0.9,
            _ => true,
        };
        if adjacent_edge {
            counts.exempt[2] += 1;
            continue;
        }
        let own_start = match (h.t, h.normal) {
            (Some(t), Some(hn)) => t <= 1e-3 * case.thin() && DVec3::from_array(hn).dot(*n) > 0.999,
            _ => true,
        };
        counts.lost += usize::from(own_start);
    }
    counts
}
