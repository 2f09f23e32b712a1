//! Flattening: a loaded scene becomes the `SceneData` both backends render (src/scene_data.rs),
//! in precision R, meshes expanded into triangles, and the BVH built over its bounded primitives.

use crate::real::{Real, Vector};
use crate::scene::{Accel, Bounce, PipelineChoice, Scene, ShadowPattern, Shape};
pub use crate::scene_data::*;
use rayon::prelude::*;

impl<R: Real> SceneData<R> {
    /// Flattens `scene` for a width x height image at animation frame 0 (the scene's own settings
    /// give the rest).
    pub fn new(scene: &Scene, width: u32, height: u32) -> Self {
        let v = |d: glam::DVec3| R::V::from_dvec3(d);
        let r = R::from_f64;
        let cam = scene.camera_at(0).basis(width, height);
        let s = &scene.settings;
        let mut data = SceneData {
            width,
            height,
            eye: v(cam.eye),
            forward: v(cam.forward),
            right: v(cam.right),
            up: v(cam.up),
            eps: r(s.eps),
            max_depth: s.max_depth,
            spp: s.spp.max(1),
            spp_columns: (1..).find(|c: &u32| c * c >= s.spp.max(1)).expect("a column count"),
            triangle: s.triangle,
            numerics: s.numerics,
            tir: s.tir,
            frame: 0,
            shadow_samples: s.soft_shadows.map_or(0, |k| k.samples),
            shadow_radius: r(s.soft_shadows.map_or(0.0, |k| k.radius)),
            shadow_pattern: s.soft_shadows.map_or(ShadowPattern::Grid, |k| k.pattern),
            materials: vec![],
            lights: scene
                .lights
                .iter()
                .map(|l| Light {
                    pos: v(l.pos),
                    color: v(l.color),
                    intensity: r(l.intensity),
                    attenuate: r(l.attenuate),
                })
                .collect(),
            planes: vec![],
            spheres: vec![],
            triangles: vec![],
            cuboids: vec![],
            cylinders: vec![],
            cones: vec![],
            bvh: Bvh::default(),
            use_bvh: false,
            accel: s.accel,
            specialise: s.pipeline == PipelineChoice::Specialised,
        };
        for (index, obj) in scene.objects.iter().enumerate() {
            let m = &obj.material;
            let material = data.materials.len() as u32;
            data.materials.push(Material {
                kind: m.kind,
                color: v(m.color),
                specular: v(m.specular),
                shininess: m.shininess as f32,
                reflect_type: m.reflect_type,
                reflectivity: r(m.reflectivity),
                refraction_ratio: r(m.refraction_ratio),
                special: m.special,
                checker_size: r(m.checker_size.unwrap_or(s.checker_size)),
                noise_frequency: r(m.noise_frequency),
                noise_octaves: m.noise_octaves,
            });
            let object = index as u32;
            let tri = |t: &[glam::DVec3; 3]| Prim {
                geom: Triangle { v0: v(t[0]), v1: v(t[1]), v2: v(t[2]) },
                object,
                material,
            };
            match &obj.shape {
                Shape::Plane { normal, dist } => {
                    data.planes.push(Prim { geom: Plane { normal: v(*normal), dist: r(*dist) }, object, material })
                }
                Shape::Sphere { center, radius } => {
                    let (k1, k2) = match (obj.bounce, s.animation) {
                        (Bounce::Custom { k1, k2 }, _) => (k1, k2),
                        (Bounce::Scene, Some(a)) => (a.k1, a.k2),
                        _ => (0.0, 1.0),
                    };
                    let geom = Sphere { center: v(*center), radius: r(*radius), bounce_k1: r(k1), bounce_k2: r(k2) };
                    data.spheres.push(Prim { geom, object, material })
                }
                Shape::Triangle(t) => data.triangles.push(tri(t)),
                // A mesh has millions: both cores, in the file's order.
                Shape::Mesh { mesh, .. } => {
                    let corners = |f: &[u32; 3]| tri(&f.map(|i| mesh.vertices[i as usize]));
                    data.triangles.par_extend(mesh.faces.par_iter().map(corners))
                }
                Shape::Cuboid { min, max } => {
                    data.cuboids.push(Prim { geom: Cuboid { min: v(*min), max: v(*max) }, object, material })
                }
                Shape::Cylinder { bottom, top, radius } => data.cylinders.push(Prim {
                    geom: Cylinder { bottom: v(*bottom), top: v(*top), radius: r(*radius) },
                    object,
                    material,
                }),
                Shape::Cone { base, apex, radius } => data.cones.push(Prim {
                    geom: Cone { bottom: v(*base), top: v(*apex), radius: r(*radius) },
                    object,
                    material,
                }),
            }
        }
        // The hardware modes keep the BVH too: the f64 kernel and the CPU twin trace it.
        if s.accel != Accel::None {
            data.bvh = crate::bvh::build(&data);
            data.use_bvh = !data.bvh.refs.is_empty() && data.bvh.fits_the_stack();
        }
        data
    }
}
