//! Generators for the numerical hard cases (numerics.md), shared by the hard-case tests and the
//! accuracy report: a reproducible random sequence, scene builders, a closed mesh.

use crate::scene::{parse_scene, Scene};
use glam::DVec3;
use std::path::Path;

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
