//! `SceneData<f32>` and `SceneData<f64>` packed into the std430 structs of src/layout.rs (the
//! f32 kernel's, and `f64_layout`'s for the double kernel), one byte vector per binding number.

use crate::flat::{Prim, SceneData};
use crate::frame::Outputs;
use crate::layout::*;
use crate::real::{Real, Vector};
use crate::scene::{MaterialKind, ReflectType, ShadowPattern, Special, TirMode, TriangleTest};
use crate::shape_kind::ShapeKind;

/// A precision the render kernel is built in: its SPIR-V, its bindings and its scene upload.
pub trait KernelReal: Real {
    /// The render kernel of this precision, and its name (the pipeline cache's key).
    const RENDER_SPV: &'static [u8];
    const RENDER_KERNEL: &'static str;
    /// The scene's bindings in this precision's layout.
    const SCENE_BINDINGS: &'static [(u32, BindingKind)];
    /// The render kernel's targets, its partial sums in this precision.
    const TARGET_BINDINGS: &'static [(u32, BindingKind)];
    /// The render kernel's binding tables per set; with ray queries, ACCEL_SET's after them.
    const SETS: &'static [&'static [&'static [(u32, BindingKind)]]] =
        &[&[Self::SCENE_BINDINGS], &[Self::TARGET_BINDINGS]];
    const RQ_SETS: &'static [&'static [&'static [(u32, BindingKind)]]] =
        &[&[Self::SCENE_BINDINGS], &[Self::TARGET_BINDINGS], &[crate::layout::ACCEL_BINDINGS]];
    /// The scene set's buffers, Perlin's permutation table included: (binding number, bytes).
    fn scene_buffers(s: &SceneData<Self>) -> Vec<(u32, Vec<u8>)>;
    /// The GLOBALS struct of this precision's layout.
    type Globals: bytemuck::Pod;
    /// The GLOBALS buffer alone (camera, counts, tolerances): rewritten when the camera moves.
    fn globals(s: &SceneData<Self>) -> Self::Globals;
    /// `g` looking from camera `c` (a basis at the frame's size), as SceneData::set_camera does.
    fn aim(g: &mut Self::Globals, c: &crate::scene::CameraBasis);
}

macro_rules! kernel_real {
    ($r:ty, $layout:ident, $spv:literal, $bindings:expr, $targets:expr) => {
        impl KernelReal for $r {
            const RENDER_SPV: &'static [u8] = include_bytes!(concat!(env!("OUT_DIR"), "/", $spv));
            const RENDER_KERNEL: &'static str = $spv;
            const SCENE_BINDINGS: &'static [(u32, BindingKind)] = $bindings;
            const TARGET_BINDINGS: &'static [(u32, BindingKind)] = $targets;

            type Globals = $layout::GpuGlobals;

            #[allow(clippy::needless_update)]
            fn globals(s: &SceneData<$r>) -> Self::Globals {
                use $layout as l;
                l::GpuGlobals {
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
                    ..Default::default()
                }
            }

            fn aim(g: &mut Self::Globals, c: &crate::scene::CameraBasis) {
                let v = |d: glam::DVec3| arr(<$r as Real>::V::from_dvec3(d));
                (g.eye, g.forward, g.right, g.up) = (v(c.eye), v(c.forward), v(c.right), v(c.up));
            }

            // The f64 structs carry padding that the f32 ones do not: one body serves both.
            #[allow(clippy::needless_update)]
            fn scene_buffers(s: &SceneData<$r>) -> Vec<(u32, Vec<u8>)> {
                use $layout as l;
                let materials: Vec<l::GpuMaterial> = s
                    .materials
                    .iter()
                    .map(|m| l::GpuMaterial {
                        color: arr(m.color),
                        kind: match m.kind {
                            MaterialKind::Basic => code::KIND_BASIC,
                            MaterialKind::Lambert => code::KIND_LAMBERT,
                            MaterialKind::Phong => code::KIND_PHONG,
                        },
                        specular: arr(m.specular),
                        shininess: m.shininess,
                        reflect_type: match m.reflect_type {
                            ReflectType::None => code::REFLECT_NONE,
                            ReflectType::Mirror => code::REFLECT_MIRROR,
                            ReflectType::Glass => code::REFLECT_GLASS,
                        },
                        reflectivity: m.reflectivity,
                        refraction_ratio: m.refraction_ratio,
                        special: match m.special {
                            Special::None => code::SPECIAL_NONE,
                            Special::Checkerboard => code::SPECIAL_CHECKERBOARD,
                            Special::Perlin => code::SPECIAL_PERLIN,
                        },
                        checker_size: m.checker_size,
                        noise_frequency: m.noise_frequency,
                        noise_octaves: m.noise_octaves,
                        ..Default::default()
                    })
                    .collect();
                let lights: Vec<l::GpuLight> = s
                    .lights
                    .iter()
                    .map(|l| l::GpuLight {
                        pos: arr(l.pos),
                        intensity: l.intensity,
                        color: arr(l.color),
                        attenuate: l.attenuate,
                    })
                    .collect();
                // Each kind's GPU form, packed into its binding: one arm per kind, checked by
                // the compiler (the kernel's layout by build.rs).
                fn pack<G, T: bytemuck::Pod>(list: &[Prim<G>], form: impl Fn(&Prim<G>) -> T) -> Vec<u8> {
                    bytemuck::cast_slice(&list.iter().map(form).collect::<Vec<T>>()).to_vec()
                }
                // Cylinders and cones share the kernel's Capped (a cone's top is its apex).
                let capped = |bottom, top, radius, material, object| l::GpuCapped {
                    bottom: arr(bottom),
                    radius,
                    top: arr(top),
                    material,
                    object,
                    ..Default::default()
                };
                let shape_bytes = |kind: ShapeKind| match kind {
                    ShapeKind::Plane => pack(&s.planes, |p| l::GpuPlane {
                        normal: arr(p.geom.normal),
                        dist: p.geom.dist,
                        material: p.material,
                        object: p.object,
                        ..Default::default()
                    }),
                    ShapeKind::Sphere => pack(&s.spheres, |p| l::GpuSphere {
                        center: arr(p.geom.center),
                        radius: p.geom.radius,
                        material: p.material,
                        object: p.object,
                        bounce_k1: p.geom.bounce_k1,
                        bounce_k2: p.geom.bounce_k2,
                        ..Default::default()
                    }),
                    ShapeKind::Triangle => pack(&s.triangles, |p| l::GpuTriangle {
                        v0: arr(p.geom.v0),
                        material: p.material,
                        v1: arr(p.geom.v1),
                        object: p.object,
                        v2: arr(p.geom.v2),
                        ..Default::default()
                    }),
                    ShapeKind::Cuboid => pack(&s.cuboids, |p| l::GpuCuboid {
                        min_corner: arr(p.geom.min),
                        material: p.material,
                        max_corner: arr(p.geom.max),
                        object: p.object,
                        ..Default::default()
                    }),
                    ShapeKind::Cylinder => {
                        pack(&s.cylinders, |p| capped(p.geom.bottom, p.geom.top, p.geom.radius, p.material, p.object))
                    }
                    ShapeKind::Cone => {
                        pack(&s.cones, |p| capped(p.geom.bottom, p.geom.top, p.geom.radius, p.material, p.object))
                    }
                };
                let mut buffers = vec![
                    (binding::GLOBALS, bytemuck::bytes_of(&Self::globals(s)).to_vec()),
                    (binding::MATERIALS, bytemuck::cast_slice(&materials).to_vec()),
                    (binding::LIGHTS, bytemuck::cast_slice(&lights).to_vec()),
                ];
                buffers.extend(ShapeKind::ALL.map(|kind| (kind.binding(), shape_bytes(kind))));
                buffers.extend([
                    (binding::PERM_TABLE, bytemuck::cast_slice(&perm_table()).to_vec()),
                    (binding::BVH_NODES, bytemuck::cast_slice(&s.bvh.nodes).to_vec()),
                    (binding::BVH_REFS, bytemuck::cast_slice(&s.bvh.refs).to_vec()),
                ]);
                buffers
            }
        }
    };
}

fn arr<V: crate::real::Vector<R>, R: Real>(v: V) -> [R; 3] {
    [v.get(0), v.get(1), v.get(2)]
}

/// The f32 kernel's structs under one name, as `f64_layout` holds the double kernel's (every
/// `Gpu*` struct, so a new one needs no line here).
mod f32_structs {
    pub use crate::layout::*;
}

kernel_real!(f32, f32_structs, "render.spv", SCENE_BINDINGS, RENDER_TARGET_BINDINGS);
// The same kernel source built with VKRAY_F64, over f64 buffers.
kernel_real!(f64, f64_layout, "render_f64.spv", SCENE_BINDINGS_F64, RENDER_TARGET_BINDINGS_F64);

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
        (spec::HAS_PLANES, uses(!s.planes.is_empty())),
        (spec::HAS_SPHERES, uses(!s.spheres.is_empty())),
        (spec::HAS_TRIANGLES, uses(!s.triangles.is_empty())),
        (spec::HAS_CUBOIDS, uses(!s.cuboids.is_empty())),
        (spec::HAS_CYLINDERS, uses(!s.cylinders.is_empty())),
        (spec::HAS_CONES, uses(!s.cones.is_empty())),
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
        want.sort_unstable();
        assert_eq!(ids, want);
    }

    /// The scene upload fills exactly the scene bindings of its precision's table.
    #[test]
    fn scene_buffers_fill_the_scene_bindings() {
        let scene = parse_scene(r#"{"lights": [], "objects": []}"#, Path::new("empty.json")).unwrap();
        let numbers = |t: &[(u32, BindingKind)]| t.iter().map(|(n, _)| *n).collect::<Vec<_>>();
        let got32: Vec<u32> =
            f32::scene_buffers(&SceneData::<f32>::new(&scene, 4, 4)).iter().map(|(n, _)| *n).collect();
        let got64: Vec<u32> =
            f64::scene_buffers(&SceneData::<f64>::new(&scene, 4, 4)).iter().map(|(n, _)| *n).collect();
        assert_eq!(got32, numbers(SCENE_BINDINGS));
        assert_eq!(got64, numbers(SCENE_BINDINGS_F64));
    }
}
