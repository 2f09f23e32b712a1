#version 450
#extension GL_GOOGLE_include_directive : require
// Evaluates the renderer's refract_dir (optics.glsl, the very same source) for given incident
// directions against the normal (0, 0, 1): in (d.xyz, eta), out (refracted.xyz, 1 if total
// internal reflection else 0).
layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;

#include "types.glsl"

layout(std430, set = 0, binding = PROBE_BINDING_INPUT) readonly buffer ProbeIn { vec4 probe_in[]; };
layout(std430, set = 0, binding = PROBE_BINDING_OUTPUT) buffer ProbeOut { vec4 probe_out[]; };
layout(push_constant) uniform ProbePush { RECORD_MEMBERS_ProbePush } probe_push;

#include "optics.glsl"

void main() {
    uint i = probe_push.first + gl_GlobalInvocationID.x;
    if (i >= probe_push.count) return;
    vec4 q = probe_in[i];
    vec3r refracted;
    bool ok = refract_dir(vec3r(q.xyz), vec3r(0.0, 0.0, 1.0), real(q.w), refracted);
    probe_out[i] = vec4(vec3(refracted), ok ? 0.0 : 1.0);
}
