//! `vkray probe`: closest hits of given rays on any backend, as JSON. The GPU path runs the ray
//! probe kernel, which calls the renderer's own intersect_scene; the CPU path the reference's.

use crate::gpu::probe::probe_rays;
use crate::gpu::Context;
use crate::layout::GpuProbeRay;
use crate::real::{Real, Vector};
use crate::reference::scene_hit::{intersect_scene, NO_OBJECT};
use crate::reference::shapes::Ray;
use crate::render::backend::{scene_data, Precision};
use crate::scene::Scene;
use anyhow::{bail, Context as _, Result};
use glam::DVec3;
use serde::Serialize;
use std::path::Path;
use std::sync::Arc;

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeRay {
    pub origin: DVec3,
    /// Any non-zero finite vector; probes normalise it.
    pub direction: DVec3,
}

/// One probe answer; `t` is the distance along the normalised direction, `normal` the outward
/// geometric normal (not turned towards the ray), `object` the index in the scene's `objects`,
/// `error_bound` how far off the surface the renderer starts rays spawned from this hit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ProbeHit {
    pub hit: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub t: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub object: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub point: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub normal: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_bound: Option<f64>,
}

impl ProbeHit {
    const MISS: ProbeHit = ProbeHit { hit: false, t: None, object: None, point: None, normal: None, error_bound: None };

    fn new(t: f64, object: u32, point: DVec3, normal: DVec3, err: f64) -> ProbeHit {
        ProbeHit {
            hit: true,
            t: Some(t),
            object: Some(object),
            point: Some(point.to_array()),
            normal: Some(normal.to_array()),
            error_bound: Some(err),
        }
    }
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RayJson {
    origin: [f64; 3],
    direction: [f64; 3],
}

/// The origin of a ray that the renderer, in precision R, spawns from hit `h` on the side that n
/// points to (None for a miss): so tests and reports spawn exactly as the kernel does.
pub fn spawn_from<R: Real>(h: &ProbeHit, n: DVec3) -> Option<DVec3> {
    let p = R::V::from_dvec3(DVec3::from_array(h.point?));
    let err = R::from_f64(h.error_bound?);
    Some(crate::reference::spawn::spawn_origin::<R>(p, R::V::from_dvec3(n), err, true).to_dvec3())
}

/// Reads RAYS.json: an array of {"origin": [x,y,z], "direction": [x,y,z]}.
pub fn read_rays(path: &Path) -> Result<Vec<ProbeRay>> {
    let text = std::fs::read_to_string(path).with_context(|| format!("{}: cannot read rays", path.display()))?;
    let rays: Vec<RayJson> = serde_json::from_str(&text)
        .map_err(|e| anyhow::anyhow!("{}:{}:{}: {}", path.display(), e.line(), e.column(), e))?;
    rays.iter()
        .enumerate()
        .map(|(i, r)| {
            let (o, d) = (DVec3::from_array(r.origin), DVec3::from_array(r.direction));
            if !o.is_finite() {
                bail!("{}: [{i}].origin: must be finite, got {o}", path.display());
            }
            if !d.is_finite() || d.length_squared() == 0.0 || !d.length().is_finite() {
                bail!("{}: [{i}].direction: must be a non-zero finite vector, got {d}", path.display());
            }
            Ok(ProbeRay { origin: o, direction: d })
        })
        .collect()
}

/// Probes on the CPU reference in precision R, with t_min = `t_min` (the scene's eps if None).
pub fn probe_cpu<R: Real>(scene: &Scene, rays: &[ProbeRay], t_min: Option<f64>, frame: u32) -> Vec<ProbeHit> {
    let data = scene_data::<R>(scene, frame);
    let t_min = t_min.map_or(data.eps, R::from_f64);
    rays.iter()
        .map(|r| {
            let ray = Ray { origin: R::V::from_dvec3(r.origin), dir: R::V::from_dvec3(r.direction).unit() };
            let h = intersect_scene(&data, &ray, t_min, R::INF);
            if h.object == NO_OBJECT {
                ProbeHit::MISS
            } else {
                ProbeHit::new(h.t.to_f64(), h.object, h.point.to_dvec3(), h.normal.to_dvec3(), h.err.to_f64())
            }
        })
        .collect()
}

/// Probes on the GPU (f32 kernel).
pub fn probe_gpu(
    ctx: &Arc<Context>,
    scene: &Scene,
    rays: &[ProbeRay],
    t_min: Option<f64>,
    frame: u32,
) -> Result<Vec<ProbeHit>> {
    let mut data = scene_data::<f32>(scene, frame);
    if let Some(t) = t_min {
        data.eps = t as f32;
    }
    let input: Vec<GpuProbeRay> = rays
        .iter()
        .map(|r| GpuProbeRay {
            origin: r.origin.as_vec3().to_array(),
            dir: r.direction.as_vec3().to_array(),
            ..Default::default()
        })
        .collect();
    let hits = probe_rays(ctx, &data, &input)?;
    let v = |a: [f32; 3]| DVec3::new(a[0] as f64, a[1] as f64, a[2] as f64);
    let mut out: Vec<ProbeHit> = hits
        .iter()
        .map(|h| match h.object {
            NO_OBJECT | crate::layout::code::LOOP_CUT => ProbeHit::MISS,
            _ => ProbeHit::new(h.t as f64, h.object, v(h.point), v(h.normal), h.err as f64),
        })
        .collect();
    // Rays the kernel's loop cap stopped (a truncating lavapipe): the f32 twin answers them, in
    // one call (one flattening of the scene).
    let cut: Vec<usize> = (0..hits.len()).filter(|&i| hits[i].object == crate::layout::code::LOOP_CUT).collect();
    if !cut.is_empty() {
        let again: Vec<ProbeRay> = cut.iter().map(|&i| rays[i]).collect();
        for (&i, h) in cut.iter().zip(probe_cpu::<f32>(scene, &again, t_min, frame)) {
            out[i] = h;
        }
    }
    Ok(out)
}

/// Dispatches on backend and precision (the GPU probe is f32).
pub fn probe(
    scene: &Scene,
    rays: &[ProbeRay],
    gpu: Option<&Arc<Context>>,
    precision: Precision,
    t_min: Option<f64>,
    frame: u32,
) -> Result<Vec<ProbeHit>> {
    match (gpu, precision) {
        (Some(_), Precision::F64) => bail!("the GPU probe runs the f32 kernel; use --precision f32 or --backend cpu"),
        (Some(ctx), Precision::F32) => probe_gpu(ctx, scene, rays, t_min, frame),
        (None, Precision::F32) => Ok(probe_cpu::<f32>(scene, rays, t_min, frame)),
        (None, Precision::F64) => Ok(probe_cpu::<f64>(scene, rays, t_min, frame)),
    }
}
