//! The scene flattened for rendering, in precision R (records; src/flat.rs makes them from a
//! loaded scene): one list per primitive kind (meshes expanded into triangles that remember their
//! mesh's object index), materials, lights, camera, and the BVH over the bounded primitives.
//! Both backends read it: the reference renders it, the GPU upload (src/gpu/pack.rs) packs
//! `SceneData<f32>` (or `<f64>` for the double kernel), so both read the very same numbers.

use crate::layout::GpuBvhNode;
use crate::real::{Real, Vector};
use crate::scene::{MaterialKind, Numerics, ReflectType, ShadowPattern, Special, TirMode, TriangleTest};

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
/// A capped cylinder between the centres of its end discs.
#[derive(Debug, Clone, Copy)]
pub struct Cylinder<R: Real> {
    pub bottom: R::V,
    pub top: R::V,
    pub radius: R,
}
/// A capped cone: its base disc's centre as `bottom`, its apex as `top` (the kernel's `Capped`).
#[derive(Debug, Clone, Copy)]
pub struct Cone<R: Real> {
    pub bottom: R::V,
    pub top: R::V,
    pub radius: R,
}

/// A flattened BVH: nodes (root first), leaf references (kind << BVH_KIND_SHIFT | index) and
/// its depth (the root alone is 1).
#[derive(Debug, Clone, Default)]
pub struct Bvh {
    pub nodes: Vec<GpuBvhNode>,
    pub refs: Vec<u32>,
    pub depth: u32,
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
    pub cylinders: Vec<Prim<Cylinder<R>>>,
    pub cones: Vec<Prim<Cone<R>>>,
    /// The BVH over the bounded primitives, and whether rays use it (`vkray.accel`; off when
    /// there is nothing to bound or the tree is deeper than the kernel's stack).
    pub bvh: Bvh,
    pub use_bvh: bool,
    /// What the scene asked for (`vkray.accel`, `--accel`): the GPU f32 kernel traces through ray
    /// queries for the hardware modes.
    pub accel: crate::scene::Accel,
    /// Whether the GPU pipeline leaves out what the scene does not use (`vkray.pipeline`).
    pub specialise: bool,
}

impl<R: Real> SceneData<R> {
    /// Points the camera at `b` (an animated camera's frame).
    pub fn set_camera(&mut self, b: &crate::scene::CameraBasis) {
        let v = |d: glam::DVec3| R::V::from_dvec3(d);
        (self.eye, self.forward, self.right, self.up) = (v(b.eye), v(b.forward), v(b.right), v(b.up));
    }
}
