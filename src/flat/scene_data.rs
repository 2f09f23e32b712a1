//! The scene flattened for rendering, in precision R (records; src/flat/mod.rs makes them from a
//! loaded scene): one list per primitive kind (meshes expanded into triangles that remember their
//! mesh's object index), materials, lights, camera, and the BVH over the bounded primitives.
//! Both backends read it: the reference renders it, the GPU upload (src/gpu/pack.rs) packs
//! `SceneData<f32>` (or `<f64>` for the double kernel), so both read the very same numbers.

use crate::layout::{GpuBvhNode, ShapeKind};
use crate::real::{Real, Vector};
use crate::scene::{MaterialKind, Numerics, ReflectType, ShadowPattern, Special, TirMode, TriangleTest};

/// A material parameter's type in precision R: `real` and `vec3r` follow R; `float` stays f32
/// in both (the kernel's pow); a `uint` keeps the model's type.
macro_rules! flat_type {
    ($r:ident, real) => {
        $r
    };
    ($r:ident, vec3r) => {
        $r::V
    };
    ($r:ident, float) => {
        f32
    };
    ($r:ident, uint $t:ident) => {
        $t
    };
}

/// A model parameter's value `$x` in precision R, rounded once.
macro_rules! flat_value {
    ($r:ident, real, $x:expr) => {
        $r::from_f64($x)
    };
    ($r:ident, vec3r, $x:expr) => {
        $r::V::from_dvec3($x)
    };
    ($r:ident, float, $x:expr) => {
        $x as f32
    };
    ($r:ident, uint, $x:expr) => {
        $x
    };
}

/// Whether a parameter's value is finite (a count or an enum always is).
macro_rules! flat_finite {
    (real, $x:expr) => {
        $x.to_f64().is_finite()
    };
    (vec3r, $x:expr) => {
        $x.to_dvec3().is_finite()
    };
    (float, $x:expr) => {
        $x.is_finite()
    };
    (uint, $x:expr) => {
        true
    };
}

macro_rules! flat_material {
    ($($(#[$meta:meta])* $field:ident : $ft:ident $($model:ident)? = $key:literal $read:ident $(($($arg:expr),*))? or $default:expr;)*) => {
        /// A material in precision R, its parameters as src/material_params.rs declares them.
        pub struct Material<R: Real> {
            $($(#[$meta])* pub $field: flat_type!(R, $ft $($model)?),)*
        }

        // By hand: a derive cannot see through the field types' macro.
        impl<R: Real> Clone for Material<R> {
            fn clone(&self) -> Self {
                *self
            }
        }
        impl<R: Real> Copy for Material<R> {}
        impl<R: Real> std::fmt::Debug for Material<R> {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.debug_struct("Material")$(.field(stringify!($field), &self.$field))*.finish()
            }
        }

        impl<R: Real> Material<R> {
            pub fn new(m: &crate::scene::Material) -> Self {
                Material { $($field: flat_value!(R, $ft, m.$field)),* }
            }

            /// Whether every number in it is finite.
            pub fn is_finite(&self) -> bool {
                true $(&& flat_finite!($ft, self.$field))*
            }
        }
    };
}

material_params!(flat_material);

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

pub use crate::shapes::kinds::*;
pub use crate::shapes::FlatShape;

/// The primitives of one kind, whatever their shape's type.
pub trait ShapeList: Sync {
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    fn shape(&self, i: usize) -> &dyn FlatShape;
    /// Primitive i's object index (its place in the file) and material index.
    fn object_material(&self, i: usize) -> (u32, u32);
}

impl<G: FlatShape> ShapeList for Vec<Prim<G>> {
    fn len(&self) -> usize {
        self.as_slice().len()
    }
    fn shape(&self, i: usize) -> &dyn FlatShape {
        &self[i].geom
    }
    fn object_material(&self, i: usize) -> (u32, u32) {
        (self[i].object, self[i].material)
    }
}

/// Each kind's primitives, one list a kind (the kind table's lists), a mesh's triangles in
/// `triangles`.
macro_rules! prim_lists {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        #[derive(Debug, Clone)]
        pub struct Prims<R: Real> {
            $(pub $list: Vec<Prim<$kind<R>>>,)*
        }

        impl<R: Real> Default for Prims<R> {
            fn default() -> Self {
                Prims { $($list: vec![],)* }
            }
        }

        impl<R: Real> Prims<R> {
            /// The primitives of `kind`.
            pub fn of(&self, kind: ShapeKind) -> &dyn ShapeList {
                match kind {
                    $(ShapeKind::$kind => &self.$list,)*
                }
            }
        }
    };
}

shape_kinds!(prim_lists);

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
    pub prims: Prims<R>,
    /// The BVH over the bounded primitives, and whether rays use it (`vkray.accel`; off when
    /// there is nothing to bound or the tree is deeper than the kernel's stack).
    pub bvh: Bvh,
    pub use_bvh: bool,
    /// The CPU backend's four-wide copy of `bvh` (src/flat/wide_bvh.rs), traversed instead of
    /// it where present; the kernel and the reference render keep the binary tree.
    pub wide: Option<crate::flat::wide_bvh::WideBvh<R>>,
    /// What the scene asked for (`vkray.accel`, `--accel`): the GPU f32 kernel traces through ray
    /// queries for the hardware modes.
    pub accel: crate::scene::Accel,
    /// Whether the GPU pipeline leaves out what the scene does not use (`vkray.pipeline`).
    pub specialise: bool,
}

impl<R: Real> SceneData<R> {
    /// The primitives of `kind` (a mesh's triangles included).
    pub fn shapes(&self, kind: ShapeKind) -> &dyn ShapeList {
        self.prims.of(kind)
    }

    /// How many primitives of `kind` the scene has.
    pub fn count(&self, kind: ShapeKind) -> usize {
        self.shapes(kind).len()
    }

    /// With a wide tree, where the binary tree is in use.
    pub fn with_wide_tree(mut self) -> Self {
        if self.use_bvh {
            let triangles = &self.prims.triangles;
            let corners = |i: usize| {
                let t = &triangles[i];
                ([t.geom.v0, t.geom.v1, t.geom.v2], t.object, t.material)
            };
            self.wide = Some(crate::flat::wide_bvh::WideBvh::collapse(&self.bvh.nodes, &self.bvh.refs, corners));
        }
        self
    }

    /// The CPU backend's tree for `path`: the wide one where the binary root has children (a
    /// binary tree that is one leaf, a few primitives, is traversed faster as it is:
    /// docs/cpu-speed.md), its tests four lanes at once or one at a time; the binary one for
    /// `CpuPath::Binary`.
    pub fn with_cpu_tree(self, path: crate::choices::CpuPath) -> Self {
        match self.bvh.nodes.first() {
            Some(root) if root.count == 0 && path != crate::choices::CpuPath::Binary => {
                let mut data = self.with_wide_tree();
                if let Some(wide) = &mut data.wide {
                    use crate::choices::CpuPath;
                    wide.simd = matches!(path, CpuPath::Simd | CpuPath::Packet | CpuPath::PacketSse);
                    wide.packets = matches!(path, CpuPath::Packet | CpuPath::PacketSse);
                    wide.lanes8 = path == CpuPath::Packet && crate::flat::packet_reach::available();
                }
                data
            }
            _ => self,
        }
    }

    /// Points the camera at `b` (an animated camera's frame).
    pub fn set_camera(&mut self, b: &crate::scene::CameraBasis) {
        let v = |d: glam::DVec3| R::V::from_dvec3(d);
        (self.eye, self.forward, self.right, self.up) = (v(b.eye), v(b.forward), v(b.right), v(b.up));
    }
}
