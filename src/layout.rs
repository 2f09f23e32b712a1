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

gpu_structs! {
    /// Per-scene constants: camera basis, counts, tolerances.
    struct GpuGlobals as "Globals" {
        eye: [f32; 3], eps: f32,
        forward: [f32; 3], max_depth: u32,
        right: [f32; 3], num_lights: u32,
        up: [f32; 3], tir_reflect: u32,
        num_planes: u32, num_spheres: u32, num_triangles: u32, num_boxes: u32,
        num_cylinders: u32, num_cones: u32, shadow_samples: u32, shadow_pattern: u32,
        shadow_radius: f32, _pad0: u32, _pad1: u32, _pad2: u32,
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
    struct GpuBox as "Box" {
        min_corner: [f32; 3], material: u32,
        max_corner: [f32; 3], object: u32,
    }
    /// Cylinders and cones share one layout: for a cone `top` is the apex.
    struct GpuCapped as "Capped" {
        bottom: [f32; 3], radius: f32,
        top: [f32; 3], material: u32,
        object: u32, _pad0: u32, _pad1: u32, _pad2: u32,
    }
    struct GpuPush as "Push" {
        frame: u32, width: u32, height: u32, row_offset: u32,
    }
    /// A probe ray (direction need not be unit: the kernel normalises it).
    struct GpuProbeRay as "ProbeRay" {
        origin: [f32; 3], _pad0: u32,
        dir: [f32; 3], _pad1: u32,
    }
    /// A probe result: object NO_OBJECT when nothing was hit.
    struct GpuProbeHit as "ProbeHit" {
        point: [f32; 3], t: f32,
        normal: [f32; 3], object: u32,
    }
    struct GpuProbePush as "ProbePush" {
        count: u32,
    }
}

/// What a descriptor binding holds: one struct, or a runtime array with this element size.
#[derive(Debug)]
pub enum BindingKind {
    Single(&'static str),
    Array(&'static str, usize),
}

/// The descriptor set 0 bindings of the render kernel, in binding order.
pub const RENDER_BINDINGS: &[(u32, BindingKind)] = &[
    (0, BindingKind::Single("Globals")),
    (1, BindingKind::Array("Material", std::mem::size_of::<GpuMaterial>())),
    (2, BindingKind::Array("Light", std::mem::size_of::<GpuLight>())),
    (3, BindingKind::Array("Plane", std::mem::size_of::<GpuPlane>())),
    (4, BindingKind::Array("Sphere", std::mem::size_of::<GpuSphere>())),
    (5, BindingKind::Array("Triangle", std::mem::size_of::<GpuTriangle>())),
    (6, BindingKind::Array("Box", std::mem::size_of::<GpuBox>())),
    (7, BindingKind::Array("Capped", std::mem::size_of::<GpuCapped>())),
    (8, BindingKind::Array("Capped", std::mem::size_of::<GpuCapped>())),
    // Output: linear RGBA per pixel, then the primary object index per pixel (debug output).
    (9, BindingKind::Array("vec4", 16)),
    (10, BindingKind::Array("uint", 4)),
    // Perlin's permutation table (256 entries).
    (11, BindingKind::Array("uint", 4)),
];

/// Bindings of the texture probe kernel (glsl/texture_probe.comp): points in, values out, and
/// Perlin's permutation table.
pub const TEXTURE_PROBE_BINDINGS: &[(u32, BindingKind)] =
    &[(0, BindingKind::Array("vec4", 16)), (1, BindingKind::Array("vec4", 16)), (2, BindingKind::Array("uint", 4))];

/// Bindings the ray probe kernel (glsl/ray_probe.comp) adds after RENDER_BINDINGS, which it
/// shares (bindings.glsl: the scene as the renderer sees it; the outputs 9-11 get placeholders).
pub const RAY_PROBE_EXTRA_BINDINGS: &[(u32, BindingKind)] = &[
    (12, BindingKind::Array("ProbeRay", std::mem::size_of::<GpuProbeRay>())),
    (13, BindingKind::Array("ProbeHit", std::mem::size_of::<GpuProbeHit>())),
];

/// Bindings of the optics probe kernel (glsl/optics_probe.comp): directions in, results out.
pub const OPTICS_PROBE_BINDINGS: &[(u32, BindingKind)] =
    &[(0, BindingKind::Array("vec4", 16)), (1, BindingKind::Array("vec4", 16))];

/// Workgroup size of the probe kernels (one invocation per query).
pub const PROBE_WORKGROUP: u32 = 64;

/// Specialisation constants of the render kernel: (id, GLSL name).
pub const SPEC_CONSTANTS: &[(u32, &str)] = &[
    (0, "TRIANGLE_GEOMETRIC"),
    (1, "HAS_PLANES"),
    (2, "HAS_SPHERES"),
    (3, "HAS_TRIANGLES"),
    (4, "HAS_BOXES"),
    (5, "HAS_CYLINDERS"),
    (6, "HAS_CONES"),
    (7, "TRIANGLE_WATERTIGHT"),
    (8, "SPHERE_STABLE"),
    (9, "QUADRIC_SHIFT"),
    (10, "SPAWN_OFFSET"),
];

/// Workgroup size of the render kernel (naga mis-reads `local_size_x_id`, so it is fixed).
pub const WORKGROUP: (u32, u32) = (8, 8);

/// The object index of "no hit", in the kernel's hit records and the per-pixel object output.
pub const NO_OBJECT: u32 = u32::MAX;

/// Enumeration codes shared by host and kernel; `build.rs` emits them as `#define`s into the
/// virtual include `codes.glsl`, so the GLSL never spells a number of its own.
pub const CODES: &[(&str, u32)] = &[
    ("KIND_BASIC", 0),
    ("KIND_LAMBERT", 1),
    ("KIND_PHONG", 2),
    ("REFLECT_NONE", 0),
    ("REFLECT_MIRROR", 1),
    ("REFLECT_GLASS", 2),
    ("SPECIAL_NONE", 0),
    ("SPECIAL_CHECKERBOARD", 1),
    ("SPECIAL_PERLIN", 2),
    ("NO_OBJECT", NO_OBJECT),
    ("SHAPE_PLANE", 0),
    ("SHAPE_SPHERE", 1),
    ("SHAPE_TRIANGLE", 2),
    ("SHAPE_BOX", 3),
    ("SHAPE_CYLINDER", 4),
    ("SHAPE_CONE", 5),
    ("PATTERN_GRID", 0),
    ("PATTERN_JITTERED", 1),
    ("PATTERN_SPHERE_ANGLES", 2),
    ("PATTERN_SPHERE_SOLID_ANGLE", 3),
];
