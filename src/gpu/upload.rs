//! `SceneData<f32>` packed into the std430 structs of src/layout.rs, one byte vector per binding.

use crate::layout::*;
use crate::reference::SceneData;
use crate::scene::{MaterialKind, ReflectType, ShadowPattern, Special, TirMode, TriangleTest};
use glam::Vec3;

fn a(v: Vec3) -> [f32; 3] {
    v.to_array()
}

fn code(name: &str) -> u32 {
    CODES.iter().find(|(n, _)| *n == name).map(|(_, v)| *v).expect("code defined in layout.rs")
}

/// The bytes of bindings 0..=8, in binding order.
pub fn scene_buffers(s: &SceneData<f32>) -> Vec<Vec<u8>> {
    let globals = GpuGlobals {
        eye: a(s.eye),
        eps: s.eps,
        forward: a(s.forward),
        max_depth: s.max_depth,
        right: a(s.right),
        num_lights: s.lights.len() as u32,
        up: a(s.up),
        tir_reflect: u32::from(s.tir == TirMode::Reflect),
        num_planes: s.planes.len() as u32,
        num_spheres: s.spheres.len() as u32,
        num_triangles: s.triangles.len() as u32,
        num_boxes: s.boxes.len() as u32,
        num_cylinders: s.cylinders.len() as u32,
        num_cones: s.cones.len() as u32,
        shadow_samples: s.shadow_samples,
        shadow_pattern: code(match s.shadow_pattern {
            ShadowPattern::Grid => "PATTERN_GRID",
            ShadowPattern::Jittered => "PATTERN_JITTERED",
            ShadowPattern::SphereAngles => "PATTERN_SPHERE_ANGLES",
            ShadowPattern::SphereSolidAngle => "PATTERN_SPHERE_SOLID_ANGLE",
        }),
        shadow_radius: s.shadow_radius,
        ..Default::default()
    };
    let materials: Vec<GpuMaterial> = s
        .materials
        .iter()
        .map(|m| GpuMaterial {
            color: a(m.color),
            kind: code(match m.kind {
                MaterialKind::Basic => "KIND_BASIC",
                MaterialKind::Lambert => "KIND_LAMBERT",
                MaterialKind::Phong => "KIND_PHONG",
            }),
            specular: a(m.specular),
            shininess: m.shininess,
            reflect_type: code(match m.reflect_type {
                ReflectType::None => "REFLECT_NONE",
                ReflectType::Mirror => "REFLECT_MIRROR",
                ReflectType::Glass => "REFLECT_GLASS",
            }),
            reflectivity: m.reflectivity,
            refraction_ratio: m.refraction_ratio,
            special: code(match m.special {
                Special::None => "SPECIAL_NONE",
                Special::Checkerboard => "SPECIAL_CHECKERBOARD",
                Special::Perlin => "SPECIAL_PERLIN",
            }),
            checker_size: m.checker_size,
            noise_frequency: m.noise_frequency,
            noise_octaves: m.noise_octaves,
            ..Default::default()
        })
        .collect();
    let lights: Vec<GpuLight> = s
        .lights
        .iter()
        .map(|l| GpuLight { pos: a(l.pos), intensity: l.intensity, color: a(l.color), attenuate: l.attenuate })
        .collect();
    let planes: Vec<GpuPlane> = s
        .planes
        .iter()
        .map(|p| GpuPlane {
            normal: a(p.geom.normal),
            dist: p.geom.dist,
            material: p.material,
            object: p.object,
            ..Default::default()
        })
        .collect();
    let spheres: Vec<GpuSphere> = s
        .spheres
        .iter()
        .map(|p| GpuSphere {
            center: a(p.geom.center),
            radius: p.geom.radius,
            material: p.material,
            object: p.object,
            bounce_k1: p.geom.bounce_k1,
            bounce_k2: p.geom.bounce_k2,
        })
        .collect();
    let triangles: Vec<GpuTriangle> = s
        .triangles
        .iter()
        .map(|p| GpuTriangle {
            v0: a(p.geom.v0),
            material: p.material,
            v1: a(p.geom.v1),
            object: p.object,
            v2: a(p.geom.v2),
            ..Default::default()
        })
        .collect();
    let boxes: Vec<GpuBox> = s
        .boxes
        .iter()
        .map(|p| GpuBox {
            min_corner: a(p.geom.min),
            material: p.material,
            max_corner: a(p.geom.max),
            object: p.object,
        })
        .collect();
    let capped =
        |list: &Vec<crate::reference::scene_data::Prim<crate::reference::scene_data::Capped<f32>>>| -> Vec<GpuCapped> {
            list.iter()
                .map(|p| GpuCapped {
                    bottom: a(p.geom.bottom),
                    radius: p.geom.radius,
                    top: a(p.geom.top),
                    material: p.material,
                    object: p.object,
                    ..Default::default()
                })
                .collect()
        };
    vec![
        bytemuck::bytes_of(&globals).to_vec(),
        bytemuck::cast_slice(&materials).to_vec(),
        bytemuck::cast_slice(&lights).to_vec(),
        bytemuck::cast_slice(&planes).to_vec(),
        bytemuck::cast_slice(&spheres).to_vec(),
        bytemuck::cast_slice(&triangles).to_vec(),
        bytemuck::cast_slice(&boxes).to_vec(),
        bytemuck::cast_slice(&capped(&s.cylinders)).to_vec(),
        bytemuck::cast_slice(&capped(&s.cones)).to_vec(),
    ]
}

/// Specialisation constants in SPEC_CONSTANTS order (VkBool32 for the booleans).
pub fn spec_constants(s: &SceneData<f32>) -> Vec<u32> {
    vec![
        u32::from(s.triangle == TriangleTest::Geometric),
        u32::from(!s.planes.is_empty()),
        u32::from(!s.spheres.is_empty()),
        u32::from(!s.triangles.is_empty()),
        u32::from(!s.boxes.is_empty()),
        u32::from(!s.cylinders.is_empty()),
        u32::from(!s.cones.is_empty()),
        u32::from(s.triangle == TriangleTest::Watertight),
        u32::from(s.numerics.sphere_stable),
        u32::from(s.numerics.quadric_shift),
        u32::from(s.numerics.spawn_offset),
    ]
}

/// Perlin's permutation table as the kernel's `uint perm_table[256]`.
pub fn perm_table() -> Vec<u32> {
    crate::reference::textures::PERM.iter().map(|&p| p as u32).collect()
}
