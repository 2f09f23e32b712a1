//! Flattening: a loaded scene becomes the `SceneData` both backends render (src/flat/scene_data.rs),
//! in precision R, meshes expanded into triangles, and the BVH built over its bounded primitives.

pub mod bvh;
pub mod invariants;
pub mod leaf_block;
pub mod packet_reach;
pub mod scene_data;
pub mod wide_bvh;
pub mod wide_packet;

pub use crate::flat::scene_data::*;
use crate::real::{Real, Vector};
use crate::scene::{Accel, PipelineChoice, Scene, ShadowPattern, Shape};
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
            prims: Prims::default(),
            bvh: Bvh::default(),
            use_bvh: false,
            wide: None,
            accel: s.accel,
            specialise: s.pipeline == PipelineChoice::Specialised,
        };
        for (index, obj) in scene.objects.iter().enumerate() {
            let m = &obj.material;
            let material = data.materials.len() as u32;
            data.materials.push(Material::new(m));
            let object = index as u32;
            match &obj.shape {
                // A mesh has millions: both cores, in the file's order.
                Shape::Mesh { mesh, .. } => {
                    let v = R::V::from_dvec3;
                    let corners = |f: &[u32; 3]| {
                        let [v0, v1, v2] = f.map(|i| v(mesh.vertices[i as usize]));
                        Prim { geom: Triangle { v0, v1, v2 }, object, material }
                    };
                    data.prims.triangles.par_extend(mesh.faces.par_iter().map(corners))
                }
                shape => data.prims.push(shape, object, material),
            }
        }
        // The hardware modes keep the BVH too: the f64 kernel and the CPU twin trace it.
        if s.accel != Accel::None {
            data.bvh = crate::flat::bvh::build(&data);
            data.use_bvh = !data.bvh.refs.is_empty() && data.bvh.fits_the_stack();
        }
        data
    }
}

/// Flattening each kind's shape, generated from the kind table (each kind's `from_model` is in
/// its file in src/shapes/).
macro_rules! prims_push {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        impl<R: Real> Prims<R> {
            /// Appends `shape` (not a mesh: its triangles come in parallel) in precision R.
            fn push(&mut self, shape: &Shape, object: u32, material: u32) {
                match shape {
                    $(Shape::$kind(g) => self.$list.push(Prim { geom: $kind::from_model(g), object, material }),)*
                    Shape::Mesh { .. } => unreachable!("a mesh is flattened by the caller"),
                }
            }
        }
    };
}

shape_kinds!(prims_push);
