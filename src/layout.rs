// The byte layout of everything the host uploads to the kernel (std430 storage buffers and the
// push-constant block). This file is also `include!`d by `build.rs`, which compares every struct
// here against what naga reflects from the compiled SPIR-V: sizes, member names, member offsets,
// array strides, binding numbers and specialisation-constant ids. A std430 mismatch is therefore a
// build error, never a wrong image. Keep it free of crate-internal paths so both sides compile it.
// Over the 400 lines the project keeps to: build.rs `include!`s this one file, so every record,
// binding table, code and specialisation id the kernels are checked against lives here.
//
// Each record is declared once, below: a scene record (`scene_records!`) by its GLSL field types,
// from which the f32 and the f64 kernel's std430 layouts (offsets, padding, size), the host's
// writer of those bytes and the GLSL struct (build.rs emits it into the generated
// `records.glsl`) all follow; a single-precision record (`gpu_structs!`: BVH nodes, push
// constants, probe rays) as a `Pod` Rust struct whose padding fields start with `_pad`, from
// which its GLSL follows the same way.

/// One reflected-layout record per uploaded struct: what build.rs holds naga's reflection to.
#[derive(Debug)]
pub struct StructLayout {
    pub rust: &'static str,
    pub glsl: &'static str,
    pub size: usize,
    pub members: Vec<(&'static str, usize)>,
}

/// A record field's GLSL type. `Real` and `Vec3r` are the kernel's working precision (`real`,
/// `vec3r`: float and vec3 in the f32 kernel, double and dvec3 in the f64 one); the rest are the
/// same in both.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FieldType {
    Real,
    Vec3r,
    Uint,
    Float,
    Vec3,
    /// `uint name[N]`.
    UintArray(usize),
}

impl FieldType {
    /// std430's (size, alignment) in bytes, in the f64 kernel or the f32 one.
    pub const fn size_align(self, f64: bool) -> (usize, usize) {
        match (self, f64) {
            (FieldType::Real, false) | (FieldType::Uint, _) | (FieldType::Float, _) => (4, 4),
            (FieldType::Real, true) => (8, 8),
            (FieldType::Vec3r, false) | (FieldType::Vec3, _) => (12, 16),
            (FieldType::Vec3r, true) => (24, 32),
            (FieldType::UintArray(n), _) => (4 * n, 4),
        }
    }

    /// The type as types.glsl spells it (an array's length goes after the name).
    pub const fn glsl(self) -> &'static str {
        match self {
            FieldType::Real => "real",
            FieldType::Vec3r => "vec3r",
            FieldType::Uint | FieldType::UintArray(_) => "uint",
            FieldType::Float => "float",
            FieldType::Vec3 => "vec3",
        }
    }
}

/// How a record's GLSL is emitted: a struct, or the members of a push-constant block
/// (`#define <NAME>_MEMBERS`, which the block's declaration spells out).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecordUse {
    Struct,
    PushBlock,
}

/// A record as declared: its GLSL name, its fields in order, and whether it is written in the
/// kernel's working precision (a scene record) or in f32 only.
#[derive(Debug)]
pub struct Record {
    pub rust: &'static str,
    pub glsl: &'static str,
    pub fields: &'static [(&'static str, FieldType)],
    pub emit: RecordUse,
    pub per_precision: bool,
}

impl Record {
    /// Each field's std430 offset and the record's size (rounded to its alignment: an array
    /// element's stride), in the f64 kernel's layout or the f32 one.
    pub fn offsets(&self, f64: bool) -> (Vec<usize>, usize) {
        let (mut at, mut align) = (0usize, 4usize);
        let mut offsets = Vec::with_capacity(self.fields.len());
        for (_, ty) in self.fields {
            let (size, a) = ty.size_align(f64 && self.per_precision);
            at = at.div_ceil(a) * a;
            offsets.push(at);
            at += size;
            align = align.max(a);
        }
        (offsets, at.div_ceil(align) * align)
    }

    /// What build.rs checks the kernel's reflected struct against.
    pub fn layout(&self, f64: bool) -> StructLayout {
        let (offsets, size) = self.offsets(f64);
        let members = self.fields.iter().zip(offsets).map(|((n, _), o)| (*n, o)).collect();
        StructLayout { rust: self.rust, glsl: self.glsl, size, members }
    }

    /// The GLSL members, `type name;` each.
    pub fn glsl_members(&self) -> String {
        let member = |(name, ty): &(&str, FieldType)| match ty {
            FieldType::UintArray(n) => format!("{} {name}[{n}];", ty.glsl()),
            _ => format!("{} {name};", ty.glsl()),
        };
        self.fields.iter().filter(|(n, _)| !n.starts_with("_pad")).map(member).collect::<Vec<_>>().join(" ")
    }

    /// The size `offsets` gives, for the binding tables' strides.
    pub const fn size(&self, f64: bool) -> usize {
        let (mut at, mut align, mut i) = (0usize, 4usize, 0usize);
        while i < self.fields.len() {
            let (size, a) = self.fields[i].1.size_align(f64 && self.per_precision);
            at = at.div_ceil(a) * a + size;
            if a > align {
                align = a;
            }
            i += 1;
        }
        at.div_ceil(align) * align
    }
}

/// The working precision a scene record is written in: the f32 kernel's or the f64 one's.
pub trait RecordReal: Copy + std::fmt::Debug + PartialEq + 'static {
    const F64: bool;
}
impl RecordReal for f32 {
    const F64: bool = false;
}
impl RecordReal for f64 {
    const F64: bool = true;
}

/// A scene record field's value, written as its std430 bytes (little-endian, as every Vulkan
/// device this runs on is) at the start of `out`.
pub trait Put {
    fn put(&self, out: &mut [u8]);
}
impl Put for u32 {
    fn put(&self, out: &mut [u8]) {
        out[..4].copy_from_slice(&self.to_le_bytes());
    }
}
impl Put for f32 {
    fn put(&self, out: &mut [u8]) {
        out[..4].copy_from_slice(&self.to_le_bytes());
    }
}
impl Put for f64 {
    fn put(&self, out: &mut [u8]) {
        out[..8].copy_from_slice(&self.to_le_bytes());
    }
}
impl<T: Put, const N: usize> Put for [T; N] {
    fn put(&self, out: &mut [u8]) {
        let step = std::mem::size_of::<T>();
        for (i, v) in self.iter().enumerate() {
            v.put(&mut out[i * step..]);
        }
    }
}

/// The Rust type of a scene record field of GLSL type `$ft` in precision `$r`.
macro_rules! scene_field {
    ($r:ident, real) => {
        $r
    };
    ($r:ident, vec3r) => {
        [$r; 3]
    };
    ($r:ident, uint) => {
        u32
    };
    ($r:ident, float) => {
        f32
    };
    ($r:ident, vec3) => {
        [f32; 3]
    };
    ($r:ident, uint [$n:expr]) => {
        [u32; $n]
    };
}

macro_rules! scene_field_type {
    (real) => {
        FieldType::Real
    };
    (vec3r) => {
        FieldType::Vec3r
    };
    (uint) => {
        FieldType::Uint
    };
    (float) => {
        FieldType::Float
    };
    (vec3) => {
        FieldType::Vec3
    };
    (uint [$n:expr]) => {
        FieldType::UintArray($n)
    };
}

/// Scene records, each declared once by its GLSL members: a Rust struct generic over the
/// working precision with exactly those fields (so a construction that forgets one does not
/// compile), its Record, and `bytes`, its std430 form in that precision's layout.
macro_rules! scene_records {
    ($( $(#[$meta:meta])* record $name:ident as ($glsl:expr) { $($field:ident : $ft:ident $([$n:expr])?),* $(,)? } )*) => {
        $(
            $(#[$meta])*
            pub struct $name<R> { $(pub $field: scene_field!(R, $ft $([$n])?)),* }

            // By hand: a derive cannot see through the field types' macro.
            impl<R: Copy> Clone for $name<R> {
                fn clone(&self) -> Self {
                    *self
                }
            }
            impl<R: Copy> Copy for $name<R> {}
            impl<R: std::fmt::Debug> std::fmt::Debug for $name<R> {
                fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                    f.debug_struct(stringify!($name))$(.field(stringify!($field), &self.$field))*.finish()
                }
            }

            impl<R: RecordReal> $name<R> {
                pub const RECORD: Record = Record {
                    rust: stringify!($name),
                    glsl: $glsl,
                    fields: &[$((stringify!($field), scene_field_type!($ft $([$n])?))),*],
                    emit: RecordUse::Struct,
                    per_precision: true,
                };

                /// `items` in std430, each at its stride, padding zero.
                pub fn bytes(items: &[Self]) -> Vec<u8>
                where
                    R: Put,
                {
                    let (offsets, size) = Self::RECORD.offsets(R::F64);
                    let mut out = vec![0u8; items.len() * size];
                    for (item, dst) in items.iter().zip(out.chunks_exact_mut(size)) {
                        let mut at = offsets.iter();
                        $( item.$field.put(&mut dst[*at.next().expect("an offset a field")..]); )*
                    }
                    out
                }
            }
        )*
    };
}

scene_records! {
    /// Per-scene constants: camera basis, counts (`counts[SHAPE_*]`: primitives of each kind),
    /// tolerances.
    record GpuGlobals as ("Globals") {
        eye: vec3r, eps: real,
        forward: vec3r, max_depth: uint,
        right: vec3r, num_lights: uint,
        up: vec3r, tir_reflect: uint,
        counts: uint[SHAPE_KINDS], shadow_samples: uint, shadow_pattern: uint,
        shadow_radius: real, spp: uint, spp_columns: uint,
    }
    record GpuLight as ("Light") {
        pos: vec3r, intensity: real,
        color: vec3r, attenuate: real,
    }
}

/// The material record, its fields as src/material_params.rs declares them.
macro_rules! material_record {
    ($($(#[$meta:meta])* $field:ident : $ft:ident $($model:ident)? = $key:literal $read:ident $(($($arg:expr),*))? or $default:expr;)*) => {
        scene_records! {
            /// One material: what src/material_params.rs declares, in its order.
            record GpuMaterial as ("Material") { $($field: $ft),* }
        }
    };
}
material_params!(material_record);

/// The kinds of primitive, their records and the scene set (src/shape_table.rs declares them).
macro_rules! shape_table {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        /// Which kind of primitive a hit or BVH reference is: its SHAPE_* code is its place in
        /// the table.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        #[repr(u32)]
        pub enum ShapeKind {
            $($(#[$meta])* $kind,)*
        }

        impl ShapeKind {
            /// Every kind, in SHAPE_* code order.
            pub const ALL: [ShapeKind; SHAPE_KINDS] = [$(ShapeKind::$kind),*];
            /// The kinds with a bounding box (in the BVH), in the order the linear loops visit them.
            pub const BOUNDED: [ShapeKind; BOUNDED_KINDS] = {
                let mut out = [ShapeKind::ALL[0]; BOUNDED_KINDS];
                let (mut i, mut j) = (0, 0);
                while i < SHAPE_KINDS {
                    if ShapeKind::ALL[i].bounded() {
                        out[j] = ShapeKind::ALL[i];
                        j += 1;
                    }
                    i += 1;
                }
                out
            };

            /// The kernel's SHAPE_* code.
            pub const fn code(self) -> u32 {
                self as u32
            }

            pub fn from_code(c: u32) -> Option<ShapeKind> {
                ShapeKind::ALL.get(c as usize).copied()
            }

            /// The scene set's binding that holds this kind's primitives.
            pub const fn binding(self) -> u32 {
                binding::SHAPES + self.code()
            }

            /// Its HAS_* specialisation id: whether the scene has primitives of it.
            pub const fn has_spec_id(self) -> u32 {
                spec::HAS_SHAPE + self.code()
            }

            /// The kind's name in the kernel and the host: `hit_NAME`, `SHAPE_NAME`, its files.
            pub const fn name(self) -> &'static str {
                match self {
                    $(ShapeKind::$kind => stringify!($name),)*
                }
            }

            /// Its list: the kernel's buffer, `HAS_LIST`, SceneData's field.
            pub const fn list(self) -> &'static str {
                match self {
                    $(ShapeKind::$kind => stringify!($list),)*
                }
            }

            /// The kernel's struct for it.
            pub const fn glsl_struct(self) -> &'static str {
                match self {
                    $(ShapeKind::$kind => stringify!($kind),)*
                }
            }

            /// The scene file's `"type"` for it (scene-format.md; a mesh's triangles are `"mesh"`).
            pub const fn json_type(self) -> &'static str {
                match self {
                    $(ShapeKind::$kind => $json,)*
                }
            }

            /// Whether it has a bounding box, so the BVH holds it.
            pub const fn bounded(self) -> bool {
                match self {
                    $(ShapeKind::$kind => shape_bounded!($bounded),)*
                }
            }

            /// The weight of its test in the kernel's linear loops (glsl/loop_cap.glsl).
            pub const fn loop_cost(self) -> u32 {
                match self {
                    $(ShapeKind::$kind => $cost,)*
                }
            }

            /// Its record.
            pub const fn record(self) -> &'static Record {
                match self {
                    $(ShapeKind::$kind => &$rec::<f32>::RECORD,)*
                }
            }
        }

        /// How many kinds there are: the length of Globals.counts, the primitives of each kind
        /// indexed by its SHAPE_* code.
        pub const SHAPE_KINDS: usize = [$(stringify!($kind)),*].len();
        const BOUNDED_KINDS: usize = 0 $(+ shape_bounded!($bounded) as usize)*;

        scene_records! {
            $( $(#[$meta])* record $rec as (stringify!($kind)) { $($field: $ft),* } )*
        }

        /// Every scene record.
        pub const SCENE_RECORDS: &[Record] = &[
            GpuGlobals::<f32>::RECORD,
            GpuMaterial::<f32>::RECORD,
            GpuLight::<f32>::RECORD,
            $($rec::<f32>::RECORD,)*
        ];

        /// The scene bindings of the render and ray-probe kernels, with the strides of the f64
        /// kernel's records or the f32 one's.
        macro_rules! scene_bindings {
            ($f64:literal) => {
                &[
                    (binding::GLOBALS, BindingKind::Single("Globals")),
                    (binding::MATERIALS, BindingKind::Array("Material", GpuMaterial::<f32>::RECORD.size($f64))),
                    (binding::LIGHTS, BindingKind::Array("Light", GpuLight::<f32>::RECORD.size($f64))),
                    (binding::PERM_TABLE, BindingKind::Array("uint", 4)),
                    (binding::BVH_NODES, BindingKind::Array("BvhNode", std::mem::size_of::<GpuBvhNode>())),
                    (binding::BVH_REFS, BindingKind::Array("uint", 4)),
                    $((ShapeKind::$kind.binding(), BindingKind::Array(stringify!($kind), $rec::<f32>::RECORD.size($f64))),)*
                ]
            };
        }
    };
}

macro_rules! shape_bounded {
    (bounded) => {
        true
    };
    (unbounded) => {
        false
    };
}

shape_kinds!(shape_table);

/// A value a record holds as a GLSL `uint`: a count, or an enum by its `code::` number.
pub trait AsUint: Copy {
    fn as_uint(self) -> u32;
}
impl AsUint for u32 {
    fn as_uint(self) -> u32 {
        self
    }
}

/// A Rust field type's GLSL type, for the single-precision records (`gpu_structs!`).
pub trait GlslField {
    const TYPE: FieldType;
}
impl GlslField for u32 {
    const TYPE: FieldType = FieldType::Uint;
}
impl GlslField for f32 {
    const TYPE: FieldType = FieldType::Float;
}
impl GlslField for [f32; 3] {
    const TYPE: FieldType = FieldType::Vec3;
}

/// Single-precision records: `Pod` Rust structs with their padding spelled out, and their
/// Record (the fields whose names do not start with `_pad`).
macro_rules! gpu_structs {
    ($( $(#[$meta:meta])* struct $name:ident as $use:ident $glsl:literal { $($field:ident : $ty:ty),* $(,)? } )*) => {
        $(
            $(#[$meta])*
            #[repr(C)]
            #[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
            pub struct $name { $(pub $field: $ty),* }
        )*
        /// Every single-precision record, and where its Rust fields lie (padding included).
        pub const POD_RECORDS: &[(Record, &[(&str, usize)], usize)] = &[$(
            (
                Record {
                    rust: stringify!($name),
                    glsl: $glsl,
                    fields: &[$((stringify!($field), <$ty as PodField>::TYPE)),*],
                    emit: RecordUse::$use,
                    per_precision: false,
                },
                &[$((stringify!($field), std::mem::offset_of!($name, $field))),*],
                std::mem::size_of::<$name>(),
            )
        ),*];
    };
}

/// A field of a single-precision record: its GLSL type, or padding (`[u32; N]` appears only as
/// padding there, so its type is never emitted).
pub trait PodField {
    const TYPE: FieldType;
}
impl<T: GlslField> PodField for T {
    const TYPE: FieldType = T::TYPE;
}
impl<const N: usize> PodField for [u32; N] {
    const TYPE: FieldType = FieldType::UintArray(N);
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
    /// A BVH node (src/flat/bvh.rs): `count` 0 for an inner node whose children are nodes `first` and
    /// `first + 1`, else a leaf of `count` references from `bvh_refs[first]`. 32 bytes, in both
    /// kernels (the f64 kernel reads the same outward-rounded float boxes).
    struct GpuBvhNode as Struct "BvhNode" {
        min_corner: [f32; 3], first: u32,
        max_corner: [f32; 3], count: u32,
    }
    /// `row_offset`: the dispatch's first image row; `target_row`: the first row the render
    /// targets hold (a tile of a frame too large for one buffer); `row_end`: the row after the
    /// dispatch's last (a lane's later pixels stop there, glsl/render.comp). A submission is a band
    /// (src/gpu/band.rs): whole rows with columns 0..width, or columns `col_offset..col_end` of
    /// one row; samples `sample_begin..sample_end` of each pixel's spp (all of them unless the
    /// band's pixels are too costly for one submission: then the partial sums wait in ACCUM).
    struct GpuPush as PushBlock "Push" {
        frame: u32, width: u32, height: u32, row_offset: u32,
        target_row: u32, row_end: u32, col_offset: u32, col_end: u32,
        sample_begin: u32, sample_end: u32,
    }
    /// A probe ray (direction need not be unit: the kernel normalises it).
    struct GpuProbeRay as Struct "ProbeRay" {
        origin: [f32; 3], _pad0: u32,
        dir: [f32; 3], _pad1: u32,
    }
    /// A probe result: object NO_OBJECT when nothing was hit.
    /// `err`: the hit's spawn error bound (glsl/spawn.glsl), for spawning rays from it.
    struct GpuProbeHit as Struct "ProbeHit" {
        point: [f32; 3], t: f32,
        normal: [f32; 3], object: u32,
        err: f32, _pad0: u32, _pad1: u32, _pad2: u32,
    }
    /// `first`: the dispatch's first input (dispatches of at most maxComputeWorkGroupCount
    /// groups each), `count`: all inputs.
    struct GpuProbePush as PushBlock "ProbePush" {
        count: u32, first: u32,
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

/// Binding numbers of the scene set, emitted as `BINDING_<NAME>`: the tables, then each kind's
/// primitives at SHAPES + its SHAPE_* code (emitted as `BINDING_<LIST>`), so a new kind takes the
/// next number and renumbers nothing.
pub mod binding {
    named_u32s! {
        GLOBALS = 0,
        MATERIALS = 1,
        LIGHTS = 2,
        /// Perlin's permutation table (256 entries), a constant the scene set carries.
        PERM_TABLE = 3,
        BVH_NODES = 4,
        /// BVH leaves' primitive references, SHAPE_* << BVH_KIND_SHIFT | index.
        BVH_REFS = 5,
    }
    /// The first kind's binding.
    pub const SHAPES: u32 = 6;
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

pub const SCENE_BINDINGS: &[(u32, BindingKind)] = scene_bindings!(false);
/// The double kernel's scene bindings: the same numbers, with the f64 records' strides.
pub const SCENE_BINDINGS_F64: &[(u32, BindingKind)] = scene_bindings!(true);

/// Every record's layout in the f32 kernel (`f64`: false) or the f64 one: what build.rs holds the
/// kernels' reflected structs to.
pub fn struct_layouts(f64: bool) -> Vec<StructLayout> {
    let scene = SCENE_RECORDS.iter().map(|r| r.layout(f64));
    let pod = POD_RECORDS.iter().map(|(r, members, size)| StructLayout {
        rust: r.rust,
        glsl: r.glsl,
        size: *size,
        members: members.to_vec(),
    });
    scene.chain(pod).collect()
}

/// The GLSL of every record (build.rs serves it as `records.glsl`, which types.glsl includes
/// after defining `real` and `vec3r`): a struct each, or for a push-constant block
/// `RECORD_MEMBERS_<name>`, its members for the block's declaration.
pub fn records_glsl() -> String {
    let mut s = String::from("// Generated by build.rs from the records of src/layout.rs.\n");
    for r in SCENE_RECORDS.iter().chain(POD_RECORDS.iter().map(|(r, _, _)| r)) {
        match r.emit {
            RecordUse::Struct => s += &format!("struct {} {{ {} }};\n", r.glsl, r.glsl_members()),
            RecordUse::PushBlock => s += &format!("#define RECORD_MEMBERS_{} {}\n", r.glsl, r.glsl_members()),
        }
    }
    s
}

/// The kernel's side of the kind table, generated into `shapes.glsl` for build.rs: each kind's
/// buffer and HAS_* constant (`buffers`), or (`dispatch`) its file glsl/shapes/NAME.glsl (which
/// defines `bool hit(Kind p, Ray, real t_min, out SurfaceHit)` and `vec3r magnitude(Kind p,
/// vec3r m)`), `hit_NAME`, and the dispatches over kinds: `hit_kind`, `hit_magnitude`, and the
/// linear loops over the unbounded and the bounded kinds (true where `find_hit` is done: an `any`
/// hit, or the loop cap).
pub fn shapes_glsl(dispatch: bool) -> String {
    let mut s = String::from("// Generated by build.rs from the kind table (src/shape_table.rs).\n");
    if !dispatch {
        for k in ShapeKind::ALL {
            let (ty, list) = (k.glsl_struct(), k.list());
            let up = list.to_uppercase();
            s += &format!(
                "layout(std430, set = SCENE_SET, binding = BINDING_{up}) readonly buffer {ty}Buffer {{ {ty} {list}[]; }};\n"
            );
        }
        for k in ShapeKind::ALL {
            let up = k.list().to_uppercase();
            s += &format!("layout(constant_id = SPEC_ID_HAS_{up}) const bool HAS_{up} = true;\n");
        }
        return s;
    }
    for k in ShapeKind::ALL {
        s += &format!("#include \"shapes/{}.glsl\"\n", k.name());
    }
    for k in ShapeKind::ALL {
        let (n, ty, list) = (k.name(), k.glsl_struct(), k.list());
        let up = n.to_uppercase();
        s += &format!(
            "void hit_{n}(Ray ray, real t_min, uint i, inout Hit best) {{\n    SurfaceHit h;\n    {ty} p = {list}[i];\n    \
             if (hit(p, ray, t_min, h)) consider_hit(best, h, p.object, i, p.material, SHAPE_{up});\n}}\n"
        );
    }
    s += "void hit_kind(uint kind, Ray ray, real t_min, uint i, inout Hit best) {\n";
    for (j, k) in ShapeKind::ALL.into_iter().enumerate() {
        let n = k.name();
        let up = n.to_uppercase();
        let el = if j == 0 { "" } else { "else " };
        s += &format!("    {el}if (kind == SHAPE_{up}) hit_{n}(ray, t_min, i, best);\n");
    }
    s += "}\nvec3r hit_magnitude(Hit h) {\n    vec3r m = abs(h.point);\n";
    for k in ShapeKind::ALL {
        let up = k.name().to_uppercase();
        s += &format!("    if (h.shape == SHAPE_{up}) return magnitude({}[h.primitive], m);\n", k.list());
    }
    s += "    return m;\n}\n";
    for (name, bounded) in [("unbounded", false), ("bounded", true)] {
        s += &format!("bool hit_linear_{name}(Ray ray, real t_min, bool any, inout Hit best) {{\n");
        for k in ShapeKind::ALL.into_iter().filter(|k| k.bounded() == bounded) {
            let (n, up) = (k.name(), k.name().to_uppercase());
            s += &format!(
                "    if (HAS_{}) {{\n        for (uint i = 0u; i < globals.counts[SHAPE_{up}]; i++) {{\n            \
                 if (!loop_step({}u)) return true;\n            hit_{n}(ray, t_min, i, best);\n            \
                 if (any && best.object != NO_OBJECT) return true;\n        }}\n    }}\n",
                k.list().to_uppercase(),
                k.loop_cost()
            );
        }
        s += "    return false;\n}\n";
    }
    s
}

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
    /// The first kind's HAS_* id (`ShapeKind::has_spec_id`: HAS_SHAPE + its SHAPE_* code,
    /// emitted as `SPEC_ID_HAS_<LIST>`), clear of the ids below.
    pub const HAS_SHAPE: u32 = 64;
    named_u32s! {
        TRIANGLE_GEOMETRIC = 0,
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
