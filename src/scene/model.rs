//! The loaded scene, in f64 and in the terms of scene-format.md. Everything downstream (the
//! reference's `SceneData`, the GPU upload) is derived from this one description.

use super::camera::CameraSpec;
use glam::DVec3;
use std::path::PathBuf;

#[derive(Debug, Clone)]
pub struct Scene {
    pub path: PathBuf,
    pub lights: Vec<Light>,
    pub objects: Vec<Object>,
    pub camera: CameraSpec,
    /// `vkray.animation.camera`: the camera moves from frame to frame.
    pub camera_motion: Option<super::CameraMotion>,
    pub settings: Settings,
    /// Unknown keys and other non-fatal findings, already phrased for the user.
    pub warnings: Vec<String>,
}

impl Scene {
    /// The camera of animation frame `frame` (the scene's camera unless it moves).
    pub fn camera_at(&self, frame: u32) -> CameraSpec {
        match &self.camera_motion {
            Some(m) => m.at(&self.camera, frame),
            None => self.camera,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    pub pos: DVec3,
    pub color: DVec3,
    pub intensity: f64,
    pub attenuate: f64,
}

#[derive(Debug, Clone)]
pub struct Object {
    pub shape: Shape,
    pub material: Material,
}

/// Each kind's shape as the file gave it, in f64 (its type and reader are in src/shapes/), and
/// the mesh, which flattens into triangles.
macro_rules! model_shape {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        #[derive(Debug, Clone, PartialEq)]
        pub enum Shape {
            $($kind(crate::shapes::$kind<f64>),)*
            /// Triangles already scaled and offset; `source` is the OBJ file that was read.
            Mesh {
                mesh: TriangleMesh,
                source: PathBuf,
            },
        }
    };
}

shape_kinds!(model_shape);

/// A mesh as the scene places it (v·scale + offset): its vertices once, and faces (polygons
/// already split into fans) that index them, as the OBJ file has them. Only the flattening
/// makes each face three corners, in the renderer's precision, so a 10⁶-triangle mesh is not
/// held twice in f64. Every index is below `vertices.len()` (the loader checks).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriangleMesh {
    pub vertices: Vec<DVec3>,
    pub faces: Vec<[u32; 3]>,
}

impl TriangleMesh {
    pub fn len(&self) -> usize {
        self.faces.len()
    }

    pub fn is_empty(&self) -> bool {
        self.faces.is_empty()
    }

    /// Face `i`'s three corners.
    pub fn triangle(&self, i: usize) -> [DVec3; 3] {
        self.faces[i].map(|v| self.vertices[v as usize])
    }
}

pub use super::material::{Material, MaterialKind, ReflectType, Special, DEFAULT_CHECKER_SIZE};

pub use crate::choices::{Accel, PipelineChoice, ShadowPattern, TriangleTest};

/// Each robust method beside the naive one it replaced (numerics.md), so both can be measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Numerics {
    /// Perpendicular-distance discriminant and q-form roots (else the textbook quadratic).
    pub sphere_stable: bool,
    /// Cylinders and cones solved from the ray point nearest their centre.
    pub quadric_shift: bool,
    /// Secondary rays from the recomputed hit point offset by ulps, t > 0 (else o + t·d, t > eps).
    pub spawn_offset: bool,
}

impl Default for Numerics {
    fn default() -> Self {
        Numerics { sphere_stable: true, quadric_shift: true, spawn_offset: true }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TirMode {
    Black,
    Reflect,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoftShadows {
    pub samples: u32,
    pub radius: f64,
    pub pattern: ShadowPattern,
}

impl SoftShadows {
    /// K's bound (K x K shadow rays per light and shaded point), in scenes and on the command line.
    pub const MAX_SAMPLES: u32 = 64;
    /// What `"softShadows": {}` means; a key or `--soft-shadows K[:PATTERN]` overrides its part.
    pub const DEFAULT: SoftShadows = SoftShadows { samples: 5, radius: 1.0, pattern: ShadowPattern::Jittered };
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Animation {
    pub k1: f64,
    pub k2: f64,
    pub frames: u32,
    pub fps: f64,
}

/// The `vkray` block, with the defaults of scene-format.md §3.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub width: u32,
    pub height: u32,
    pub max_depth: u32,
    pub eps: f64,
    pub triangle: TriangleTest,
    pub accel: Accel,
    pub numerics: Numerics,
    pub tir: TirMode,
    pub checker_size: f64,
    pub soft_shadows: Option<SoftShadows>,
    pub animation: Option<Animation>,
    /// Camera samples per pixel (stratified jitter; 1: the pixel centre, the assignment's rule).
    pub spp: u32,
    pub pipeline: PipelineChoice,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            width: 800,
            height: 600,
            max_depth: 8,
            eps: 1e-3,
            triangle: TriangleTest::Algebraic,
            accel: Accel::Bvh,
            pipeline: PipelineChoice::Specialised,
            numerics: Numerics::default(),
            tir: TirMode::Black,
            checker_size: DEFAULT_CHECKER_SIZE,
            soft_shadows: None,
            animation: None,
            spp: 1,
        }
    }
}
