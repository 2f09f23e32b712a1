// The scene's descriptor set (shared by the render and ray-probe kernels, uploaded once per scene),
// the push constants and the specialisation constants. Set and binding numbers and spec ids come
// from src/layout.rs through codes.glsl (SCENE_SET, BINDING_*, SPEC_ID_*); build.rs checks the
// reflected layout against it. Each kernel's own inputs and outputs are in IO_SET.

layout(std430, set = SCENE_SET, binding = BINDING_GLOBALS) readonly buffer GlobalsBuffer { Globals globals; };
layout(std430, set = SCENE_SET, binding = BINDING_MATERIALS) readonly buffer MaterialBuffer { Material materials[]; };
layout(std430, set = SCENE_SET, binding = BINDING_LIGHTS) readonly buffer LightBuffer { Light lights[]; };
// Each kind's primitives and its HAS_* constant (generated from the kind table).
#include "shape_buffers.glsl"
layout(std430, set = SCENE_SET, binding = BINDING_PERM_TABLE) readonly buffer PermBuffer { uint perm_table[]; };
// The BVH over every bounded primitive; a reference is SHAPE_* << BVH_KIND_SHIFT | index.
layout(std430, set = SCENE_SET, binding = BINDING_BVH_NODES) readonly buffer BvhNodeBuffer { BvhNode bvh_nodes[]; };
layout(std430, set = SCENE_SET, binding = BINDING_BVH_REFS) readonly buffer BvhRefBuffer { uint bvh_refs[]; };

// The dispatch's values (src/layout.rs GpuPush).
layout(push_constant) uniform Push { RECORD_MEMBERS_Push } push;

// Per-scene specialisation: a pipeline only contains the loops and the triangle test its scene
// uses. Plain boolean uses only: naga 31 cannot parse arithmetic on specialisation constants.
layout(constant_id = SPEC_ID_TRIANGLE_GEOMETRIC) const bool TRIANGLE_GEOMETRIC = false;
// What the materials and settings use: a pipeline leaves out the textures, highlights, soft-shadow
// loop and bounces its scene never reaches (the images are the same; `--pipeline generic` keeps
// them all, for measurement).
layout(constant_id = SPEC_ID_HAS_CHECKER) const bool HAS_CHECKER = true;
layout(constant_id = SPEC_ID_HAS_PERLIN) const bool HAS_PERLIN = true;
layout(constant_id = SPEC_ID_HAS_PHONG) const bool HAS_PHONG = true;
layout(constant_id = SPEC_ID_HAS_SOFT_SHADOWS) const bool HAS_SOFT_SHADOWS = true;
layout(constant_id = SPEC_ID_HAS_REFLECT) const bool HAS_REFLECT = true;
// Numerics (numerics.md): each robust method beside the naive one it replaced, so both can be
// measured. Defaults are the robust choices.
layout(constant_id = SPEC_ID_TRIANGLE_WATERTIGHT) const bool TRIANGLE_WATERTIGHT = false;
layout(constant_id = SPEC_ID_SPHERE_STABLE) const bool SPHERE_STABLE = true;
layout(constant_id = SPEC_ID_QUADRIC_SHIFT) const bool QUADRIC_SHIFT = true;
layout(constant_id = SPEC_ID_SPAWN_OFFSET) const bool SPAWN_OFFSET = true;
// Acceleration: the BVH (default) or the linear loops over every primitive (kept for tests and
// the bench; the images are the same).
layout(constant_id = SPEC_ID_USE_BVH) const bool USE_BVH = true;
// The BVH's traversal: a restart trail and a short stack (GPUs: src/gpu/traversal.rs), or the
// 64-entry stack (CPU drivers, where it is faster). The same hit either way.
layout(constant_id = SPEC_ID_BVH_TRAIL) const bool BVH_TRAIL = false;
