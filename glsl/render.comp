#version 450
#extension GL_GOOGLE_include_directive : require
// The render kernel: one invocation per pixel (workgroup size = WORKGROUP in src/layout.rs).
layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "types.glsl"
#include "bindings.glsl"

// The render kernel's targets. Not `writeonly`: naga 31 rejects that qualifier on storage buffers.
layout(std430, set = IO_SET, binding = TARGET_BINDING_COLOR_OUT) buffer ColorBuffer { vec4 out_color[]; };
layout(std430, set = IO_SET, binding = TARGET_BINDING_OBJECT_OUT) buffer ObjectBuffer { uint out_object[]; };
#include "loop_cap.glsl"
#include "random.glsl"
#include "animation.glsl"
#include "shapes.glsl"
#include "spawn.glsl"
#include "scene_hit.glsl"
#include "optics.glsl"
#include "textures.glsl"
#include "shadows.glsl"
#include "shading.glsl"
#include "trace.glsl"

void main() {
    uint x = gl_GlobalInvocationID.x;
    uint y = gl_GlobalInvocationID.y + push.row_offset;
    if (x >= push.width || y >= push.height) return;
    uint index = y * push.width + x;
    uint spp = max(globals.spp, 1u);
    uint primary = NO_OBJECT;
    vec3r color = vec3r(0.0);
    // Camera samples average; the primary object is sample 0's. Sample s keys its soft shadows
    // by index + s * pixels (wrapping), so sample 0 draws what a one-sample render draws.
    for (uint s = 0u; s < spp; s++) {
        if (!loop_step(1u)) break;
        real ox, oy;
        pixel_sample(index, push.frame, s, spp, globals.spp_columns, ox, oy);
        Ray ray = camera_ray(vec3r(globals.eye), vec3r(globals.forward), vec3r(globals.right),
                             vec3r(globals.up), x, y, push.width, push.height, ox, oy);
        uint object;
        color += trace_ray(ray, index + s * push.width * push.height, object);
        if (s == 0u) primary = object;
    }
    color /= real(spp);
    out_color[index] = vec4(vec3(color), 1.0);
    out_object[index] = loop_cut ? LOOP_CUT : primary;
}
