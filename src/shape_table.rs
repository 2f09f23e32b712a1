// The table of primitive kinds, each declared once (issue 34), in SHAPE_* code order. This file
// is `include!`d by build.rs beside src/layout.rs and is one of the crate's first modules
// (`#[macro_use]`), so each site below sees the table. A line gives:
// - the kind (`ShapeKind::Cuboid`, the host's flat `Cuboid<R>` in src/shapes/, the kernel's
//   struct `Cuboid`), its name (`SHAPE_CUBOID`, `hit_cuboid`, and its files
//   glsl/shapes/NAME.glsl, src/shapes/NAME.rs, src/reference/shapes/NAME.rs), its list
//   (`SceneData::prims.cuboids`, the kernel's buffer `cuboids`, `HAS_CUBOIDS`), its record;
// - its `type` in a scene file, whether the BVH bounds it (a plane is looped over outside it),
//   and the loop cost of its test in the kernel's linear loops (glsl/loop_cap.glsl);
// - its record's GLSL members, from which build.rs also makes the kernel's struct.
// The sites that read it: src/layout.rs (the kind, its codes, bindings and specialisation ids,
// the records and the scene set), build.rs (the kernel's buffers, HAS_* constants and dispatch:
// src/layout.rs `shapes_glsl`), src/scene/model.rs (the model's `Shape`), src/scene/load.rs (the
// reader), src/flat/scene_data.rs (the lists), src/flat/mod.rs, src/gpu/pack.rs and
// src/reference/scene_hit.rs (the dispatches). A new kind is a line here and its three files.
macro_rules! shape_kinds {
    ($then:ident) => {
        $then! {
            Plane plane planes GpuPlane "plane" unbounded 1 {
                normal: vec3r, dist: real,
                material: uint, object: uint,
            }
            /// `bounce_k1`, `bounce_k2`: the animation's triangle wave (k1 = 0: the sphere stays put).
            Sphere sphere spheres GpuSphere "sphere" bounded 1 {
                center: vec3r, radius: real,
                material: uint, object: uint, bounce_k1: real, bounce_k2: real,
            }
            Triangle triangle triangles GpuTriangle "triangle" bounded 1 {
                v0: vec3r, material: uint,
                v1: vec3r, object: uint,
                v2: vec3r,
            }
            /// A box: its test takes up to 3 slabs.
            Cuboid cuboid cuboids GpuCuboid "box" bounded 4 {
                min_corner: vec3r, material: uint,
                max_corner: vec3r, object: uint,
            }
            Cylinder cylinder cylinders GpuCylinder "cylinder" bounded 3 {
                bottom: vec3r, radius: real,
                top: vec3r, material: uint,
                object: uint,
            }
            /// `top` is the apex.
            Cone cone cones GpuCone "cone" bounded 3 {
                bottom: vec3r, radius: real,
                top: vec3r, material: uint,
                object: uint,
            }
        }
    };
}
