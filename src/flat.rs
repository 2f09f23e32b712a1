//! The scene flattened for rendering, in precision R: one list per primitive kind (meshes
//! expanded into triangles that remember their mesh's object index), materials, lights, camera.
//! Both backends import it: the reference renders it, the GPU upload (src/gpu/upload.rs) packs
//! `SceneData<f32>` (or `<f64>` for the double kernel), so both read the very same numbers.

use crate::bvh::Bvh;
use crate::real::{Real, Vector};
use crate::scene::{
    Accel, Bounce, MaterialKind, Numerics, PipelineChoice, ReflectType, Scene, ShadowPattern, Shape, Special, TirMode,
    TriangleTest,
};
use crate::shape_kind::ShapeKind;
use rayon::prelude::*;

#[derive(Debug, Clone, Copy)]
pub struct Material<R: Real> {
    pub kind: MaterialKind,
    pub color: R::V,
    pub specular: R::V,
    pub shininess: f32,
    pub reflect_type: ReflectType,
    pub reflectivity: R,
    pub refraction_ratio: R,
    pub special: Special,
    pub checker_size: R,
    pub noise_frequency: R,
    pub noise_octaves: u32,
}

#[derive(Debug, Clone, Copy)]
pub struct Light<R: Real> {
    pub pos: R::V,
    pub color: R::V,
    pub intensity: R,
    pub attenuate: R,
}

/// A primitive with the object it belongs to (its index in the file's `objects`) and its material.
#[derive(Debug, Clone, Copy)]
pub struct Prim<G> {
    pub geom: G,
    pub object: u32,
    pub material: u32,
}

#[derive(Debug, Clone, Copy)]
pub struct Plane<R: Real> {
    pub normal: R::V,
    pub dist: R,
}
#[derive(Debug, Clone, Copy)]
pub struct Sphere<R: Real> {
    pub center: R::V,
    pub radius: R,
    /// The bounce animation's k1, k2 (k1 = 0: static).
    pub bounce_k1: R,
    pub bounce_k2: R,
}
#[derive(Debug, Clone, Copy)]
pub struct Triangle<R: Real> {
    pub v0: R::V,
    pub v1: R::V,
    pub v2: R::V,
}
#[derive(Debug, Clone, Copy)]
pub struct Cuboid<R: Real> {
    pub min: R::V,
    pub max: R::V,
}
/// A cylinder (bottom, top) or a cone (base as `bottom`, apex as `top`).
#[derive(Debug, Clone, Copy)]
pub struct Capped<R: Real> {
    pub bottom: R::V,
    pub top: R::V,
    pub radius: R,
}

#[derive(Debug, Clone)]
pub struct SceneData<R: Real> {
    pub width: u32,
    pub height: u32,
    pub eye: R::V,
    pub forward: R::V,
    pub right: R::V,
    pub up: R::V,
    pub eps: R,
    pub max_depth: u32,
    /// Camera samples per pixel, in a grid `spp_columns` wide (the smallest with columns² ≥ spp).
    pub spp: u32,
    pub spp_columns: u32,
    pub triangle: TriangleTest,
    pub numerics: Numerics,
    pub tir: TirMode,
    /// Animation frame (the kernel's push constant).
    pub frame: u32,
    /// Soft shadows: k (0 = hard), sample radius, pattern.
    pub shadow_samples: u32,
    pub shadow_radius: R,
    pub shadow_pattern: ShadowPattern,
    pub materials: Vec<Material<R>>,
    pub lights: Vec<Light<R>>,
    pub planes: Vec<Prim<Plane<R>>>,
    pub spheres: Vec<Prim<Sphere<R>>>,
    pub triangles: Vec<Prim<Triangle<R>>>,
    pub cuboids: Vec<Prim<Cuboid<R>>>,
    pub cylinders: Vec<Prim<Capped<R>>>,
    pub cones: Vec<Prim<Capped<R>>>,
    /// The BVH over the bounded primitives, and whether rays use it (`vkray.accel`; off when
    /// there is nothing to bound or the tree is deeper than the kernel's stack).
    pub bvh: Bvh,
    pub use_bvh: bool,
    /// Whether the GPU pipeline leaves out what the scene does not use (`vkray.pipeline`).
    pub specialise: bool,
}

impl<R: Real> SceneData<R> {
    /// How many primitives of `kind` the scene has (a mesh's triangles included).
    pub fn count(&self, kind: ShapeKind) -> usize {
        match kind {
            ShapeKind::Plane => self.planes.len(),
            ShapeKind::Sphere => self.spheres.len(),
            ShapeKind::Triangle => self.triangles.len(),
            ShapeKind::Cuboid => self.cuboids.len(),
            ShapeKind::Cylinder => self.cylinders.len(),
            ShapeKind::Cone => self.cones.len(),
        }
    }

    /// Flattens `scene` for a width x height image at animation frame 0 (the scene's own settings
    /// give the rest).
    /// Points the camera at `b` (an animated camera's frame).
    pub fn set_camera(&mut self, b: &crate::scene::CameraBasis) {
        let v = |d: glam::DVec3| R::V::from_dvec3(d);
        (self.eye, self.forward, self.right, self.up) = (v(b.eye), v(b.forward), v(b.right), v(b.up));
    }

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
                    geom: Capped { bottom: v(*bottom), top: v(*top), radius: r(*radius) },
                    object,
                    material,
                }),
                Shape::Cone { base, apex, radius } => data.cones.push(Prim {
                    geom: Capped { bottom: v(*base), top: v(*apex), radius: r(*radius) },
                    object,
                    material,
                }),
            }
        }
        if s.accel == Accel::Bvh {
            data.bvh = crate::bvh::build(&data);
            data.use_bvh = !data.bvh.refs.is_empty() && data.bvh.fits_the_stack();
        }
        data
    }
}
