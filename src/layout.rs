// The byte layout of everything the host uploads to the kernel (std430 storage buffers and the
// push-constant block). This file is also `include!`d by `build.rs`, which compares every struct
// here against what naga reflects from the compiled SPIR-V: sizes, member names, member offsets,
// array strides, binding numbers and specialisation-constant ids. A std430 mismatch is therefore a
// build error, never a wrong image. Keep it free of crate-internal paths so both sides compile it.
//
// Rules: field names equal the GLSL member names; padding fields start with `_pad` and exist only
// on the Rust side; `vec3` members are followed by a 4-byte scalar so no hidden padding appears.

/// One reflected-layout record per uploaded struct.
#[derive(Debug)]
pub struct StructLayout {
    pub rust: &'static str,
    pub glsl: &'static str,
    pub size: usize,
    pub members: &'static [(&'static str, usize)],
}

macro_rules! gpu_structs {
    ($( $(#[$meta:meta])* struct $name:ident as $glsl:literal { $($field:ident : $ty:ty),* $(,)? } )*) => {
        $(
            $(#[$meta])*
            #[repr(C)]
            #[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
            pub struct $name { $(pub $field: $ty),* }
        )*
        pub const STRUCT_LAYOUTS: &[StructLayout] = &[$(
            StructLayout {
                rust: stringify!($name),
                glsl: $glsl,
                size: std::mem::size_of::<$name>(),
                members: &[$((stringify!($field), std::mem::offset_of!($name, $field))),*],
            }
        ),*];
    };
}

/// `pub const NAME: u32 = value;` for each entry, and `ALL`, the table of (name, value) that
/// `build.rs` emits into `codes.glsl`, so the GLSL and the host name one number.
macro_rules! named_u32s {
    ($($(#[$meta:meta])* $name:ident = $value:expr),* $(,)?) => {
        $($(#[$meta])* pub const $name: u32 = $value;)*
        pub const ALL: &[(&str, u32)] = &[$((stringify!($name), $name)),*];
    };
}

gpu_structs! {
    /// Per-scene constants: camera basis, counts (`counts[SHAPE_*]`: primitives of each kind),
    /// tolerances.
    struct GpuGlobals as "Globals" {
        eye: [f32; 3], eps: f32,
        forward: [f32; 3], max_depth: u32,
        right: [f32; 3], num_lights: u32,
        up: [f32; 3], tir_reflect: u32,
        counts: [u32; code::SHAPE_KINDS as usize], shadow_samples: u32, shadow_pattern: u32,
        shadow_radius: f32, spp: u32, spp_columns: u32, _pad2: u32,
    }
    struct GpuMaterial as "Material" {
        color: [f32; 3], kind: u32,
        specular: [f32; 3], shininess: f32,
        reflect_type: u32, reflectivity: f32, refraction_ratio: f32, special: u32,
        checker_size: f32, noise_frequency: f32, noise_octaves: u32, _pad0: u32,
    }
    struct GpuLight as "Light" {
        pos: [f32; 3], intensity: f32,
        color: [f32; 3], attenuate: f32,
    }
    struct GpuPlane as "Plane" {
        normal: [f32; 3], dist: f32,
        material: u32, object: u32, _pad0: u32, _pad1: u32,
    }
    /// `bounce_k1`, `bounce_k2`: the animation's triangle wave (k1 = 0: the sphere stays put).
    struct GpuSphere as "Sphere" {
        center: [f32; 3], radius: f32,
        material: u32, object: u32, bounce_k1: f32, bounce_k2: f32,
    }
    struct GpuTriangle as "Triangle" {
        v0: [f32; 3], material: u32,
        v1: [f32; 3], object: u32,
        v2: [f32; 3], _pad0: u32,
    }
    struct GpuCuboid as "Cuboid" {
        min_corner: [f32; 3], material: u32,
        max_corner: [f32; 3], object: u32,
    }
    /// Cylinders and cones share one layout: for a cone `top` is the apex.
    struct GpuCapped as "Capped" {
        bottom: [f32; 3], radius: f32,
        top: [f32; 3], material: u32,
        object: u32, _pad0: u32, _pad1: u32, _pad2: u32,
    }
    /// A BVH node (src/bvh.rs): `count` 0 for an inner node whose children are nodes `first` and
    /// `first + 1`, else a leaf of `count` references from `bvh_refs[first]`. 32 bytes, in both
    /// kernels (the f64 kernel reads the same outward-rounded float boxes).
    struct GpuBvhNode as "BvhNode" {
        min_corner: [f32; 3], first: u32,
        max_corner: [f32; 3], count: u32,
    }
    /// `row_offset`: the dispatch's first image row; `target_row`: the first row the render
    /// targets hold (a tile of a frame too large for one buffer); `row_end`: the row after the
    /// dispatch's last (a lane's later pixels stop there, glsl/render.comp). A submission is a band
    /// (src/gpu/band.rs): whole rows with columns 0..width, or columns `col_offset..col_end` of
    /// one row; samples `sample_begin..sample_end` of each pixel's spp (all of them unless the
    /// band's pixels are too costly for one submission: then the partial sums wait in ACCUM).
    struct GpuPush as "Push" {
        frame: u32, width: u32, height: u32, row_offset: u32,
        target_row: u32, row_end: u32, col_offset: u32, col_end: u32,
        sample_begin: u32, sample_end: u32,
    }
    /// A probe ray (direction need not be unit: the kernel normalises it).
    struct GpuProbeRay as "ProbeRay" {
        origin: [f32; 3], _pad0: u32,
        dir: [f32; 3], _pad1: u32,
    }
    /// A probe result: object NO_OBJECT when nothing was hit.
    /// `err`: the hit's spawn error bound (glsl/spawn.glsl), for spawning rays from it.
    struct GpuProbeHit as "ProbeHit" {
        point: [f32; 3], t: f32,
        normal: [f32; 3], object: u32,
        err: f32, _pad0: u32, _pad1: u32, _pad2: u32,
    }
    struct GpuProbePush as "ProbePush" {
        count: u32,
    }
}

/// The scene structs of the double kernel (render.comp built with VKRAY_F64, where types.glsl's
/// `real` and `vec3r` are double and dvec3): the same members as the f32 structs above, at
/// std430's double offsets (a dvec3 is 24 bytes aligned to 32, so a struct holding one is a
/// multiple of 32 bytes). The f64 kernel reads the very numbers the f64 reference renders.
pub mod f64_layout {
    use super::StructLayout;

    gpu_structs! {
        struct GpuGlobals as "Globals" {
            eye: [f64; 3], eps: f64,
            forward: [f64; 3], max_depth: u32, _pad0: u32,
            right: [f64; 3], num_lights: u32, _pad1: u32,
            up: [f64; 3], tir_reflect: u32,
            counts: [u32; super::code::SHAPE_KINDS as usize], shadow_samples: u32, shadow_pattern: u32, _pad2: u32,
            shadow_radius: f64, spp: u32, spp_columns: u32, _pad3: [f64; 2],
        }
        struct GpuMaterial as "Material" {
            color: [f64; 3], kind: u32, _pad0: u32,
            specular: [f64; 3], shininess: f32, reflect_type: u32,
            reflectivity: f64, refraction_ratio: f64, special: u32, _pad1: u32,
            checker_size: f64, noise_frequency: f64, noise_octaves: u32, _pad2: u32, _pad3: [f64; 2],
        }
        struct GpuLight as "Light" {
            pos: [f64; 3], intensity: f64,
            color: [f64; 3], attenuate: f64,
        }
        struct GpuPlane as "Plane" {
            normal: [f64; 3], dist: f64,
            material: u32, object: u32, _pad0: [f64; 3],
        }
        struct GpuSphere as "Sphere" {
            center: [f64; 3], radius: f64,
            material: u32, object: u32, bounce_k1: f64, bounce_k2: f64, _pad0: f64,
        }
        struct GpuTriangle as "Triangle" {
            v0: [f64; 3], material: u32, _pad0: u32,
            v1: [f64; 3], object: u32, _pad1: u32,
            v2: [f64; 3], _pad2: f64,
        }
        struct GpuCuboid as "Cuboid" {
            min_corner: [f64; 3], material: u32, _pad0: u32,
            max_corner: [f64; 3], object: u32, _pad1: u32,
        }
        struct GpuCapped as "Capped" {
            bottom: [f64; 3], radius: f64,
            top: [f64; 3], material: u32, object: u32,
        }
    }
}

/// Descriptor sets of the render and ray-probe kernels: the scene (uploaded once, shared by every
/// kernel that reads it) and each kernel's own inputs and outputs (emitted as `SCENE_SET`, `IO_SET`).
pub mod set {
    named_u32s! {
        SCENE_SET = 0,
        IO_SET = 1,
        /// The ray-query kernels' acceleration structures (gpu/accel.rs).
        ACCEL_SET = 2,
    }
}

/// Binding numbers of the scene set, emitted as `BINDING_<NAME>`.
pub mod binding {
    named_u32s! {
        GLOBALS = 0,
        MATERIALS = 1,
        LIGHTS = 2,
        PLANES = 3,
        SPHERES = 4,
        TRIANGLES = 5,
        CUBOIDS = 6,
        CYLINDERS = 7,
        CONES = 8,
        /// Perlin's permutation table (256 entries), a constant the scene set carries.
        PERM_TABLE = 9,
        BVH_NODES = 10,
        /// BVH leaves' primitive references, SHAPE_* << BVH_KIND_SHIFT | index.
        BVH_REFS = 11,
    }
}

/// Binding numbers of the render kernel's IO set (its targets), emitted as `TARGET_BINDING_<NAME>`.
pub mod target_binding {
    named_u32s! {
        /// Linear RGBA per pixel (vec4; alpha 1, or 0 where the loop cap stopped the pixel),
        /// written when OUT_LINEAR.
        COLOR_OUT = 0,
        /// The primary object per pixel, written when OUT_OBJECT.
        OBJECT_OUT = 1,
        /// 8-bit RGBA per pixel packed r | g << 8 | b << 16 | a << 24 (`quantize`; alpha 255, or
        /// 0 where the loop cap stopped the pixel): the PNG's bytes, always written.
        RGBA8_OUT = 2,
        /// The primary ray's hit distance (INF for none), written when OUT_DEPTH.
        DEPTH_OUT = 3,
        /// The primary hit's normal facing the ray (vec4, w 0; zero for none), when OUT_NORMAL.
        NORMAL_OUT = 4,
        /// A band's partial colour sums where a pixel's samples span submissions: per column of
        /// the row being rendered, r, g, b and the samples summed (exact: spp ≤ MAX_SPP), as
        /// reals of the kernel's precision, so the sum is the one-submission sum bit for bit.
        ACCUM = 5,
    }
}

/// Binding numbers of the ray probe's IO set, emitted as `RAY_BINDING_<NAME>`.
pub mod ray_binding {
    named_u32s! {
        RAYS = 0,
        HITS = 1,
    }
}

/// Binding numbers of the vec4 probe kernels (texture_probe.comp, optics_probe.comp), emitted as
/// `PROBE_BINDING_<NAME>`.
/// The ray-query kernels' ACCEL_SET: the scene's top-level structure, and each box's primitive
/// (SHAPE_* << BVH_KIND_SHIFT | index) by its primitive index in the box structure.
pub mod accel_binding {
    named_u32s! {
        TLAS = 0,
        BOX_REFS = 1,
    }
}

pub mod probe_binding {
    named_u32s! {
        INPUT = 0,
        OUTPUT = 1,
        /// The texture probe's permutation table.
        PERM_TABLE = 2,
    }
}

/// What a descriptor binding holds: one struct, or a runtime array with this element size.
#[derive(Debug)]
pub enum BindingKind {
    Single(&'static str),
    Array(&'static str, usize),
    /// An acceleration structure (`accelerationStructureEXT`), not a buffer.
    AccelerationStructure,
}

/// The ray-query kernels' ACCEL_SET.
pub const ACCEL_BINDINGS: &[(u32, BindingKind)] = &[
    (accel_binding::TLAS, BindingKind::AccelerationStructure),
    (accel_binding::BOX_REFS, BindingKind::Array("uint", 4)),
];

/// The scene bindings of the render and ray-probe kernels, for the scene structs of one precision
/// (`$m`: this module or `f64_layout`).
macro_rules! scene_bindings {
    ($m:path) => {{
        use $m as m;
        &[
            (binding::GLOBALS, BindingKind::Single("Globals")),
            (binding::MATERIALS, BindingKind::Array("Material", std::mem::size_of::<m::GpuMaterial>())),
            (binding::LIGHTS, BindingKind::Array("Light", std::mem::size_of::<m::GpuLight>())),
            (binding::PLANES, BindingKind::Array("Plane", std::mem::size_of::<m::GpuPlane>())),
            (binding::SPHERES, BindingKind::Array("Sphere", std::mem::size_of::<m::GpuSphere>())),
            (binding::TRIANGLES, BindingKind::Array("Triangle", std::mem::size_of::<m::GpuTriangle>())),
            (binding::CUBOIDS, BindingKind::Array("Cuboid", std::mem::size_of::<m::GpuCuboid>())),
            (binding::CYLINDERS, BindingKind::Array("Capped", std::mem::size_of::<m::GpuCapped>())),
            (binding::CONES, BindingKind::Array("Capped", std::mem::size_of::<m::GpuCapped>())),
            (binding::PERM_TABLE, BindingKind::Array("uint", 4)),
            (binding::BVH_NODES, BindingKind::Array("BvhNode", std::mem::size_of::<GpuBvhNode>())),
            (binding::BVH_REFS, BindingKind::Array("uint", 4)),
        ]
    }};
}

pub const SCENE_BINDINGS: &[(u32, BindingKind)] = scene_bindings!(self);
/// The double kernel's scene bindings: the same numbers, with f64_layout's strides.
pub const SCENE_BINDINGS_F64: &[(u32, BindingKind)] = scene_bindings!(f64_layout);

/// The render kernel's IO set (its targets), with ACCUM's reals of the kernel's precision.
macro_rules! render_target_bindings {
    ($real:literal, $size:expr) => {
        &[
            (target_binding::COLOR_OUT, BindingKind::Array("vec4", 16)),
            (target_binding::OBJECT_OUT, BindingKind::Array("uint", 4)),
            (target_binding::RGBA8_OUT, BindingKind::Array("uint", 4)),
            (target_binding::DEPTH_OUT, BindingKind::Array("float", 4)),
            (target_binding::NORMAL_OUT, BindingKind::Array("vec4", 16)),
            (target_binding::ACCUM, BindingKind::Array($real, $size)),
        ]
    };
}
pub const RENDER_TARGET_BINDINGS: &[(u32, BindingKind)] = render_target_bindings!("float", 4);
pub const RENDER_TARGET_BINDINGS_F64: &[(u32, BindingKind)] = render_target_bindings!("double", 8);

/// The ray probe kernel's IO set (glsl/ray_probe.comp).
pub const RAY_PROBE_BINDINGS: &[(u32, BindingKind)] = &[
    (ray_binding::RAYS, BindingKind::Array("ProbeRay", std::mem::size_of::<GpuProbeRay>())),
    (ray_binding::HITS, BindingKind::Array("ProbeHit", std::mem::size_of::<GpuProbeHit>())),
];

/// Bindings of the texture probe kernel: points in, values out, and Perlin's permutation table.
pub const TEXTURE_PROBE_BINDINGS: &[(u32, BindingKind)] = &[
    (probe_binding::INPUT, BindingKind::Array("vec4", 16)),
    (probe_binding::OUTPUT, BindingKind::Array("vec4", 16)),
    (probe_binding::PERM_TABLE, BindingKind::Array("uint", 4)),
];

/// Bindings of the optics probe kernel: directions in, results out.
pub const OPTICS_PROBE_BINDINGS: &[(u32, BindingKind)] =
    &[(probe_binding::INPUT, BindingKind::Array("vec4", 16)), (probe_binding::OUTPUT, BindingKind::Array("vec4", 16))];

/// Workgroup size of the probe kernels (one invocation per query).
pub const PROBE_WORKGROUP: u32 = 64;

/// Specialisation constant ids of the render kernel, by GLSL name (emitted as `SPEC_ID_<NAME>`).
pub mod spec {
    named_u32s! {
        TRIANGLE_GEOMETRIC = 0,
        HAS_PLANES = 1,
        HAS_SPHERES = 2,
        HAS_TRIANGLES = 3,
        HAS_CUBOIDS = 4,
        HAS_CYLINDERS = 5,
        HAS_CONES = 6,
        TRIANGLE_WATERTIGHT = 7,
        SPHERE_STABLE = 8,
        QUADRIC_SHIFT = 9,
        SPAWN_OFFSET = 10,
        USE_BVH = 11,
        /// Loop iterations (weighted, see glsl/loop_cap.glsl) an invocation may take before it
        /// stops and flags its pixel LOOP_CUT; u32::MAX where the driver has no loop limit.
        LOOP_CAP = 12,
        /// Which optional targets the kernel writes (`frame::Outputs`); RGBA8 always.
        OUT_LINEAR = 13,
        OUT_OBJECT = 14,
        OUT_DEPTH = 15,
        OUT_NORMAL = 16,
        /// What the scene's materials and settings use (all true in the generic pipeline).
        HAS_CHECKER = 17,
        HAS_PERLIN = 18,
        HAS_PHONG = 19,
        HAS_SOFT_SHADOWS = 20,
        /// Mirror or glass.
        HAS_REFLECT = 21,
        /// Pixels each invocation renders one after another (glsl/render.comp).
        PIXELS_PER_LANE = 22,
        /// The BVH traversal with a restart trail and a short stack (src/gpu/traversal.rs).
        BVH_TRAIL = 23,
    }
}

/// Workgroup size of the render kernel (naga mis-reads `local_size_x_id`, so it is fixed).
pub const WORKGROUP: (u32, u32) = (8, 8);

/// Enumeration codes shared by host and kernel (emitted as `#define`s into `codes.glsl`, so the
/// GLSL never spells a number of its own; the host names them as `code::KIND_BASIC`).
pub mod code {
    named_u32s! {
        KIND_BASIC = 0,
        KIND_LAMBERT = 1,
        KIND_PHONG = 2,
        REFLECT_NONE = 0,
        REFLECT_MIRROR = 1,
        REFLECT_GLASS = 2,
        SPECIAL_NONE = 0,
        SPECIAL_CHECKERBOARD = 1,
        SPECIAL_PERLIN = 2,
        /// The object index of "no hit", in the kernel's hit records and the per-pixel output.
        NO_OBJECT = u32::MAX,
        /// The per-pixel (or per-probe-ray) output of an invocation that reached LOOP_CAP: its
        /// result is not valid, and the host computes it with the reference instead.
        LOOP_CUT = u32::MAX - 1,
        /// The random-number key of camera samples within a pixel (`--spp`); soft shadows key by
        /// light | depth << 16, which never reaches it.
        PIXEL_SAMPLE_KEY = u32::MAX,
        SHAPE_PLANE = 0,
        SHAPE_SPHERE = 1,
        SHAPE_TRIANGLE = 2,
        SHAPE_CUBOID = 3,
        SHAPE_CYLINDER = 4,
        SHAPE_CONE = 5,
        /// How many kinds there are (src/shape_kind.rs): the length of Globals.counts, the
        /// primitives of each kind indexed by its SHAPE_* code.
        SHAPE_KINDS = 6,
        PATTERN_GRID = 0,
        PATTERN_JITTERED = 1,
        PATTERN_SPHERE_ANGLES = 2,
        PATTERN_SPHERE_SOLID_ANGLE = 3,
        /// A BVH reference's kind (a SHAPE_* code) sits above this bit, its index below.
        BVH_KIND_SHIFT = 29,
        BVH_INDEX_MASK = (1 << 29) - 1,
        /// The traversal stack's size: the tree's depth must stay below it (checked on the host).
        BVH_STACK = 64,
        /// traverse_bvh_trail's stack: its entries in registers, the newest first.
        BVH_SHORT_STACK = 4,
        /// A trail-stack entry: the node below this bit, its depth − 1 above (so a tree of at
        /// most 2^26 nodes, checked on the host).
        BVH_TRAIL_DEPTH_SHIFT = 26,
        BVH_TRAIL_NODE_MASK = (1 << 26) - 1,
    }
}

/// The object index of "no hit".
pub const NO_OBJECT: u32 = code::NO_OBJECT;

/// Real-valued constants of the kernel and the reference, each written once: `build.rs` emits them
/// into `codes.glsl` as `#define`s with a `lf` suffix in the double build (an unsuffixed GLSL
/// literal is a float, which would round 2.22e-16 or π to f32 before the double kernel sees
/// it), and the reference reads them from here through `Real::from_f64`.
pub const REAL_CONSTANTS: &[(&str, f64)] = &[
    // The kernel's "infinity": large but finite, so it survives arithmetic.
    ("INF", 1.0e30),
    ("PI", std::f64::consts::PI),
    // Spawned rays start SPAWN_ERROR_ULPS units of roundoff of the hit's magnitude off the surface
    // (glsl/spawn.glsl gives the derivation; docs/accuracy.md the measurements).
    ("SPAWN_ERROR_ULPS", 16.0),
    // Shadow rays end at (1 − SHADOW_EPSILON)·distance, so a light lying on a surface is not
    // shadowed by that surface at t ≈ distance (pbrt-v4's ShadowEpsilon). 1e-4 is ~840 ulps of
    // the distance in f32, well above the rounding of t.
    ("SHADOW_EPSILON", 1.0e-4),
    // Caps of cylinders and cones reach this many units of roundoff of their magnitude past the
    // rim, closing the gap the cap and side tests' roundings leave at the edge (glsl/shapes.glsl
    // intersect_disc); a quarter of SPAWN_ERROR_ULPS, so the lip stays inside the spawn offset.
    ("CAP_OVERLAP_ULPS", 4.0),
    // Checker tiles (glsl/textures.glsl): the dark tiles' share of the colour, the offset added
    // before floor() so boundary faces are one tile, and the |n.x| above which a plane's frame
    // is built from ŷ instead of x̂.
    ("CHECKER_DARK", 0.5),
    ("CHECKER_OFFSET", 1.0e-3),
    ("PLANE_AXIS_SWITCH", 0.9),
];

/// The value of a REAL_CONSTANTS entry (a typo is a panic in every test, not a silent zero).
pub const fn real_constant(name: &str) -> f64 {
    let mut i = 0;
    while i < REAL_CONSTANTS.len() {
        if const_str_eq(REAL_CONSTANTS[i].0, name) {
            return REAL_CONSTANTS[i].1;
        }
        i += 1;
    }
    panic!("no such REAL_CONSTANTS entry");
}

const fn const_str_eq(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}
