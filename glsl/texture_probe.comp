#version 450
#extension GL_GOOGLE_include_directive : require
// Evaluates the renderer's texture functions (textures.glsl, the very same source) at given
// points, so they can be checked on the GPU against the reference: x = perlin_noise(p),
// y = perlin_factor(p, w, 4) with w the fourth input component, z = checker_factor(p) in 3-D
// with tile size 1.
layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;

#include "types.glsl"

layout(std430, set = 0, binding = PROBE_BINDING_INPUT) readonly buffer ProbeIn { vec4 probe_in[]; };
layout(std430, set = 0, binding = PROBE_BINDING_OUTPUT) buffer ProbeOut { vec4 probe_out[]; };
layout(std430, set = 0, binding = PROBE_BINDING_PERM_TABLE) readonly buffer PermBuffer { uint perm_table[]; };
layout(push_constant) uniform ProbePush { RECORD_MEMBERS_ProbePush } probe_push;

#include "loop_cap.glsl"
#include "textures.glsl"

void main() {
    uint i = probe_push.first + gl_GlobalInvocationID.x;
    if (i >= probe_push.count) return;
    vec4 q = probe_in[i];
    vec3r p = vec3r(q.xyz);
    probe_out[i] = vec4(float(perlin_noise(p)), float(perlin_factor(p, real(q.w), 4u)),
                        float(checker_factor(p, vec3r(0.0, 1.0, 0.0), false, real(1.0))), 0.0);
}
