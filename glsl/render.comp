#version 450
#extension GL_GOOGLE_include_directive : require
// The render kernel: one invocation per pixel (workgroup size = WORKGROUP in src/layout.rs).
layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;

#include "types.glsl"
#include "bindings.glsl"

// The render kernel's targets: 8-bit RGBA always; the rest only where the host asked for them
// (frame::Outputs), else a placeholder is bound and the specialisation removes the store.
// Not `writeonly`: naga 31 rejects that qualifier on storage buffers.
layout(std430, set = IO_SET, binding = TARGET_BINDING_RGBA8_OUT) buffer Rgba8Buffer { uint out_rgba8[]; };
layout(std430, set = IO_SET, binding = TARGET_BINDING_COLOR_OUT) buffer ColorBuffer { vec4 out_color[]; };
layout(std430, set = IO_SET, binding = TARGET_BINDING_OBJECT_OUT) buffer ObjectBuffer { uint out_object[]; };
layout(std430, set = IO_SET, binding = TARGET_BINDING_DEPTH_OUT) buffer DepthBuffer { float out_depth[]; };
layout(std430, set = IO_SET, binding = TARGET_BINDING_NORMAL_OUT) buffer NormalBuffer { vec4 out_normal[]; };
layout(constant_id = SPEC_ID_OUT_LINEAR) const bool OUT_LINEAR = true;
layout(constant_id = SPEC_ID_OUT_OBJECT) const bool OUT_OBJECT = true;
layout(constant_id = SPEC_ID_OUT_DEPTH) const bool OUT_DEPTH = true;
layout(constant_id = SPEC_ID_OUT_NORMAL) const bool OUT_NORMAL = true;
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
#include "output.glsl"

void main() {
    uint x = gl_GlobalInvocationID.x;
    uint y = gl_GlobalInvocationID.y + push.row_offset;
    if (x >= push.width || y >= push.height) return;
    uint index = y * push.width + x;
    uint spp = max(globals.spp, 1u);
    Primary first = Primary(NO_OBJECT, INF, vec3r(0.0));
    vec3r color = vec3r(0.0);
    Camera cam = Camera(vec3r(globals.eye), vec3r(globals.forward), vec3r(globals.right), vec3r(globals.up));
    // Camera samples average; the per-pixel outputs are sample 0's. Sample s keys its soft
    // shadows by index + s * pixels (wrapping), so sample 0 draws what a one-sample render draws.
    for (uint s = 0u; s < spp; s++) {
        if (!loop_step(1u)) break;
        real ox, oy;
        pixel_sample(index, push.frame, s, spp, globals.spp_columns, ox, oy);
        Ray ray = camera_ray(cam, uvec2(x, y), uvec2(push.width, push.height), ox, oy);
        Primary primary;
        color += trace_ray(ray, index + s * push.width * push.height, primary);
        if (s == 0u) first = primary;
    }
    vec3 c = vec3(color / real(spp));
    // The targets hold the tile from row push.target_row on.
    uint at = index - push.target_row * push.width;
    out_rgba8[at] = pack_rgba8(c, loop_cut);
    if (OUT_LINEAR) out_color[at] = vec4(c, loop_cut ? 0.0 : 1.0);
    if (OUT_OBJECT) out_object[at] = first.object;
    if (OUT_DEPTH) out_depth[at] = float(first.t);
    if (OUT_NORMAL) out_normal[at] = vec4(vec3(first.normal), 0.0);
}
