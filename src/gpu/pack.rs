//! `SceneData<f32>` and `SceneData<f64>` packed into the records of src/layout.rs (each written
//! in its precision's std430 layout), one byte vector per binding number.

use crate::flat::{Material, Prim, SceneData};
use crate::frame::Outputs;
use crate::layout::*;
use crate::real::{Real, Vector};
use crate::scene::{MaterialKind, ReflectType, ShadowPattern, Special, TirMode, TriangleTest};
use crate::shape_kind::ShapeKind;
use crate::shapes::arr;

/// A precision the render kernel is built in: its SPIR-V and its bindings; its scene upload is
/// `scene_buffers`, the same code in both (the records write each precision's layout).
pub trait KernelReal: Real + RecordReal + Put {
    /// The render kernel of this precision, and its name (the pipeline cache's key).
    const RENDER_SPV: &'static [u8];
    const RENDER_KERNEL: &'static str;
    /// Which precision this is, as the rest of the program names it.
    const PRECISION: crate::choices::Precision;
    /// The scene's bindings in this precision's layout.
    const SCENE_BINDINGS: &'static [(u32, BindingKind)];
    /// The render kernel's targets, its partial sums in this precision.
    const TARGET_BINDINGS: &'static [(u32, BindingKind)];
    /// The render kernel's binding tables per set; with ray queries, ACCEL_SET's after them.
    const SETS: &'static [&'static [&'static [(u32, BindingKind)]]] =
        &[&[Self::SCENE_BINDINGS], &[Self::TARGET_BINDINGS]];
    const RQ_SETS: &'static [&'static [&'static [(u32, BindingKind)]]] =
        &[&[Self::SCENE_BINDINGS], &[Self::TARGET_BINDINGS], &[crate::layout::ACCEL_BINDINGS]];
}

impl KernelReal for f32 {
    const RENDER_SPV: &'static [u8] = include_bytes!(concat!(env!("OUT_DIR"), "/render.spv"));
    const RENDER_KERNEL: &'static str = "render.spv";
    const PRECISION: crate::choices::Precision = crate::choices::Precision::F32;
    const SCENE_BINDINGS: &'static [(u32, BindingKind)] = SCENE_BINDINGS;
    const TARGET_BINDINGS: &'static [(u32, BindingKind)] = RENDER_TARGET_BINDINGS;
}

// The same kernel source built with VKRAY_F64, over f64 buffers.
impl KernelReal for f64 {
    const RENDER_SPV: &'static [u8] = include_bytes!(concat!(env!("OUT_DIR"), "/render_f64.spv"));
    const RENDER_KERNEL: &'static str = "render_f64.spv";
    const PRECISION: crate::choices::Precision = crate::choices::Precision::F64;
    const SCENE_BINDINGS: &'static [(u32, BindingKind)] = SCENE_BINDINGS_F64;
    const TARGET_BINDINGS: &'static [(u32, BindingKind)] = RENDER_TARGET_BINDINGS_F64;
}

/// Each kind's records, packed for its binding (each kind's `record` is in its file in
/// src/shapes/), generated from the kind table.
macro_rules! shape_bytes {
    ($( $(#[$meta:meta])* $kind:ident $name:ident $list:ident $rec:ident $json:literal $bounded:ident $cost:literal
        { $($field:ident : $ft:ident),* $(,)? } )*) => {
        fn shape_bytes<R: KernelReal>(s: &SceneData<R>, kind: ShapeKind) -> Vec<u8> {
            match kind {
                $(ShapeKind::$kind => $rec::bytes(&map(&s.prims.$list, |p| p.geom.record(p.object, p.material))),)*
            }
        }
    };
}

shape_kinds!(shape_bytes);

/// A material parameter's record value: a vector as an array, a `uint` by its code.
macro_rules! record_value {
    (vec3r, $x:expr) => {
        arr($x)
    };
    (uint, $x:expr) => {
        AsUint::as_uint($x)
    };
    ($ft:ident, $x:expr) => {
        $x
    };
}

macro_rules! gpu_material {
    ($($(#[$meta:meta])* $field:ident : $ft:ident $($model:ident)? = $key:literal $read:ident $(($($arg:expr),*))? or $default:expr;)*) => {
        fn gpu_material<R: KernelReal>(m: &Material<R>) -> GpuMaterial<R> {
            GpuMaterial { $($field: record_value!($ft, m.$field)),* }
        }
    };
}

material_params!(gpu_material);

/// The GLOBALS record (camera, counts, tolerances): rewritten alone when the camera moves.
pub fn globals<R: KernelReal>(s: &SceneData<R>) -> GpuGlobals<R> {
    GpuGlobals {
        eye: arr(s.eye),
        eps: s.eps,
        forward: arr(s.forward),
        max_depth: s.max_depth,
        right: arr(s.right),
        num_lights: s.lights.len() as u32,
        up: arr(s.up),
        tir_reflect: u32::from(s.tir == TirMode::Reflect),
        counts: ShapeKind::ALL.map(|k| s.count(k) as u32),
        shadow_samples: s.shadow_samples,
        shadow_pattern: match s.shadow_pattern {
            ShadowPattern::Grid => code::PATTERN_GRID,
            ShadowPattern::Jittered => code::PATTERN_JITTERED,
            ShadowPattern::SphereAngles => code::PATTERN_SPHERE_ANGLES,
            ShadowPattern::SphereSolidAngle => code::PATTERN_SPHERE_SOLID_ANGLE,
        },
        shadow_radius: s.shadow_radius,
        spp: s.spp,
        spp_columns: s.spp_columns,
    }
}

/// `g` looking from camera `c` (a basis at the frame's size), as SceneData::set_camera does.
pub fn aim<R: KernelReal>(g: &mut GpuGlobals<R>, c: &crate::scene::CameraBasis) {
    let v = |d: glam::DVec3| arr(R::V::from_dvec3(d));
    (g.eye, g.forward, g.right, g.up) = (v(c.eye), v(c.forward), v(c.right), v(c.up));
}

/// The scene set's buffers, Perlin's permutation table included: (binding number, bytes).
pub fn scene_buffers<R: KernelReal>(s: &SceneData<R>) -> Vec<(u32, Vec<u8>)> {
    let materials: Vec<GpuMaterial<R>> = s.materials.iter().map(gpu_material).collect();
    let lights: Vec<GpuLight<R>> = s
        .lights
        .iter()
        .map(|l| GpuLight { pos: arr(l.pos), intensity: l.intensity, color: arr(l.color), attenuate: l.attenuate })
        .collect();
    let mut buffers = vec![
        (binding::GLOBALS, GpuGlobals::bytes(&[globals(s)])),
        (binding::MATERIALS, GpuMaterial::bytes(&materials)),
        (binding::LIGHTS, GpuLight::bytes(&lights)),
    ];
    buffers.extend(ShapeKind::ALL.map(|kind| (kind.binding(), shape_bytes(s, kind))));
    buffers.extend([
        (binding::PERM_TABLE, bytemuck::cast_slice(&perm_table()).to_vec()),
        (binding::BVH_NODES, bytemuck::cast_slice(&s.bvh.nodes).to_vec()),
        (binding::BVH_REFS, bytemuck::cast_slice(&s.bvh.refs).to_vec()),
    ]);
    buffers
}

fn map<G, T>(list: &[Prim<G>], form: impl Fn(&Prim<G>) -> T) -> Vec<T> {
    list.iter().map(form).collect()
}

/// The render kernel's specialisation constants for this scene and the device's loop cap
/// (gpu::loop_budget::loop_cap) and pixels a lane (gpu::lane_work): (id, value), VkBool32 values
/// for the switches.
pub fn spec_constants<R: Real>(
    s: &SceneData<R>,
    loop_cap: u32,
    pixels_per_lane: u32,
    outputs: Outputs,
    traversal: super::traversal::Traversal,
) -> Vec<(u32, u32)> {
    // A generic pipeline (`--pipeline generic`, for measurement) keeps every path.
    let uses = |used: bool| used || !s.specialise;
    let material = |f: &dyn Fn(&crate::flat::Material<R>) -> bool| uses(s.materials.iter().any(f));
    let mut spec: Vec<(u32, u32)> = [
        (spec::TRIANGLE_GEOMETRIC, s.triangle == TriangleTest::Geometric),
        (spec::TRIANGLE_WATERTIGHT, s.triangle == TriangleTest::Watertight),
        (spec::SPHERE_STABLE, s.numerics.sphere_stable),
        (spec::QUADRIC_SHIFT, s.numerics.quadric_shift),
        (spec::SPAWN_OFFSET, s.numerics.spawn_offset),
        (spec::USE_BVH, s.use_bvh),
        (spec::OUT_LINEAR, outputs.linear),
        (spec::OUT_OBJECT, outputs.object),
        (spec::OUT_DEPTH, outputs.depth),
        (spec::OUT_NORMAL, outputs.normal),
        (spec::HAS_CHECKER, material(&|m| m.special == Special::Checkerboard)),
        (spec::HAS_PERLIN, material(&|m| m.special == Special::Perlin)),
        (spec::HAS_PHONG, material(&|m| m.kind == MaterialKind::Phong)),
        (spec::HAS_SOFT_SHADOWS, uses(s.shadow_samples > 0)),
        (spec::HAS_REFLECT, material(&|m| m.reflect_type != ReflectType::None)),
        (spec::BVH_TRAIL, traversal == super::traversal::Traversal::Trail),
    ]
    .map(|(id, on)| (id, u32::from(on)))
    .to_vec();
    // HAS_<kind>s: whether the scene has any (ids derived from the kinds' codes).
    spec.extend(ShapeKind::ALL.map(|k| (spec::HAS_SHAPE + k.code(), u32::from(uses(s.count(k) > 0)))));
    spec.push((spec::LOOP_CAP, loop_cap));
    spec.push((spec::PIXELS_PER_LANE, pixels_per_lane));
    spec
}

/// Perlin's permutation table as the kernel's `uint perm_table[256]`.
pub fn perm_table() -> Vec<u32> {
    crate::reference::textures::PERM.iter().map(|&p| p as u32).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::parse_scene;
    use std::path::Path;

    /// Every specialisation constant the kernel declares gets exactly one value, by its id.
    #[test]
    fn spec_constants_cover_every_id_once() {
        let scene = parse_scene(r#"{"lights": [], "objects": []}"#, Path::new("empty.json")).unwrap();
        let data = SceneData::<f32>::new(&scene, 4, 4);
        let mut ids: Vec<u32> =
            spec_constants(&data, u32::MAX, 1, Outputs::ALL, crate::gpu::traversal::Traversal::Stack)
                .iter()
                .map(|(id, _)| *id)
                .collect();
        ids.sort_unstable();
        let mut want: Vec<u32> = spec::ALL.iter().map(|(_, id)| *id).collect();
        want.extend(ShapeKind::ALL.map(ShapeKind::has_spec_id));
        want.sort_unstable();
        assert_eq!(ids, want);
    }

    /// The records' layouts follow std430 as the hand-written structs they replaced did (a
    /// dvec3 aligned to 32, a double to 8, the struct rounded to its largest alignment), and
    /// `bytes` puts each field there with zero padding.
    #[test]
    fn records_follow_std430_in_both_precisions() {
        // Records as the hand-written structs stood (the material's and the globals' fields
        // then, six kinds' counts), so a parameter or a kind added to a table does not move them.
        use FieldType::*;
        let record = |fields: &'static [(&'static str, FieldType)]| Record {
            rust: "T",
            glsl: "T",
            fields,
            emit: RecordUse::Struct,
            per_precision: true,
        };
        let material = record(&[
            ("color", Vec3r),
            ("kind", Uint),
            ("specular", Vec3r),
            ("shininess", Float),
            ("reflect_type", Uint),
            ("reflectivity", Real),
            ("refraction_ratio", Real),
            ("special", Uint),
            ("checker_size", Real),
            ("noise_frequency", Real),
            ("noise_octaves", Uint),
        ]);
        assert_eq!(material.offsets(false), (vec![0, 12, 16, 28, 32, 36, 40, 44, 48, 52, 56], 64));
        assert_eq!(material.offsets(true), (vec![0, 24, 32, 56, 60, 64, 72, 80, 88, 96, 104], 128));
        assert_eq!(material.size(true), 128);
        let globals = record(&[
            ("eye", Vec3r),
            ("eps", Real),
            ("forward", Vec3r),
            ("max_depth", Uint),
            ("right", Vec3r),
            ("num_lights", Uint),
            ("up", Vec3r),
            ("tir_reflect", Uint),
            ("counts", UintArray(6)),
            ("shadow_samples", Uint),
            ("shadow_pattern", Uint),
            ("shadow_radius", Real),
            ("spp", Uint),
            ("spp_columns", Uint),
        ]);
        let (offsets, size) = globals.offsets(true);
        assert_eq!(offsets, [0, 24, 32, 56, 64, 88, 96, 120, 124, 148, 152, 160, 168, 172]);
        assert_eq!((size, globals.size(true)), (192, 192));
        let capped =
            record(&[("bottom", Vec3r), ("radius", Real), ("top", Vec3r), ("material", Uint), ("object", Uint)]);
        assert_eq!(capped.offsets(false), (vec![0, 12, 16, 28, 32], 48));
        assert_eq!(capped.size(true), 64);
        assert_eq!(GpuCylinder::<f32>::RECORD.offsets(true), capped.offsets(true));
        let light = GpuLight { pos: [1.0f64, 2.0, 3.0], intensity: 4.0, color: [5.0, 6.0, 7.0], attenuate: 8.0 };
        let bytes = GpuLight::bytes(&[light, light]);
        assert_eq!(bytes.len(), 2 * 64);
        let at = |o: usize| f64::from_le_bytes(bytes[o..o + 8].try_into().unwrap());
        assert_eq!(
            [at(0), at(8), at(16), at(24), at(32), at(40), at(48), at(56)],
            [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
        );
        assert_eq!(at(64 + 56), 8.0, "the second record at the stride");
        let plane = GpuPlane { normal: [1.0f32, 2.0, 3.0], dist: 4.0, material: 5, object: 6 };
        let bytes = GpuPlane::bytes(&[plane]);
        assert_eq!(bytes.len(), 32);
        assert_eq!(&bytes[16..24], &[5, 0, 0, 0, 6, 0, 0, 0]);
        assert!(bytes[24..].iter().all(|&b| b == 0), "padding is zero");
    }

    /// The scene upload fills exactly the scene bindings of its precision's table.
    #[test]
    fn scene_buffers_fill_the_scene_bindings() {
        let scene = parse_scene(r#"{"lights": [], "objects": []}"#, Path::new("empty.json")).unwrap();
        let sorted = |mut n: Vec<u32>| {
            n.sort_unstable();
            n
        };
        let numbers = |t: &[(u32, BindingKind)]| sorted(t.iter().map(|(n, _)| *n).collect());
        let got32 = sorted(scene_buffers(&SceneData::<f32>::new(&scene, 4, 4)).iter().map(|(n, _)| *n).collect());
        let got64 = sorted(scene_buffers(&SceneData::<f64>::new(&scene, 4, 4)).iter().map(|(n, _)| *n).collect());
        assert_eq!(got32, numbers(SCENE_BINDINGS));
        assert_eq!(got64, numbers(SCENE_BINDINGS_F64));
    }
}
