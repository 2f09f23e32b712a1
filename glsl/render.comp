#version 460
#extension GL_GOOGLE_include_directive : require
// Built as render.spv, render_f64.spv (VKRAY_F64) and render_rq.spv (VKRAY_RAY_QUERY: the one
// traversal through the device's acceleration structures, glsl/ray_query.glsl).
#ifdef VKRAY_RAY_QUERY
#extension GL_EXT_ray_query : require
#endif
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
// A pixel's partial colour sum between submissions (src/gpu/band.rs): per pixel of the band, from
// its first row (sums_index), r, g, b and the count of samples summed (exact: spp <= MAX_SPP), in
// the working precision.
layout(std430, set = IO_SET, binding = TARGET_BINDING_ACCUM) buffer AccumBuffer { real accum[]; };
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
#ifdef VKRAY_RAY_QUERY
#include "ray_query.glsl"
#endif
#include "optics.glsl"
#include "textures.glsl"
#include "shadows.glsl"
#include "shading.glsl"
#include "trace.glsl"
#include "output.glsl"

// How many pixels an invocation renders, one path after another (src/gpu/lane_work.rs): 1 on a
// GPU, more where a subgroup is SIMD lanes of one CPU core and a lane whose path ended would idle
// until its batch's longest path ends.
layout(constant_id = SPEC_ID_PIXELS_PER_LANE) const uint PIXELS_PER_LANE = 1u;

// Pixel j of this invocation's. A band of whole rows (push.row_offset to push.row_end): the
// dispatch covers it PIXELS_PER_LANE times over, so neighbouring lanes start on neighbouring pixels
// and every workgroup gets rows from the whole band. A band of one row (columns push.col_offset
// to push.col_end, all of them or part): one pixel a lane, the workgroup's lanes in a line.
uvec2 lane_pixel(uint j) {
    if (push.row_end == push.row_offset + 1u) {
        uint lane = gl_GlobalInvocationID.y * gl_NumWorkGroups.x * gl_WorkGroupSize.x + gl_GlobalInvocationID.x;
        return uvec2(push.col_offset + lane, j == 0u ? push.row_offset : push.row_end);
    }
    uint stride = gl_NumWorkGroups.y * gl_WorkGroupSize.y;
    return uvec2(gl_GlobalInvocationID.x, push.row_offset + gl_GlobalInvocationID.y + j * stride);
}

// Where pixel `index`'s partial sum is kept: its place in the band, counted from the band's first
// row (a run of sample passes covers the same rows in every band).
uint sums_index(uint index) {
    return index - push.row_offset * push.width;
}

// Pixel `index`'s partial sum of `count` samples, for the band that sums its next samples.
void put_partial(uint index, vec3r color, uint count) {
    uint x = sums_index(index);
    accum[4u * x] = color.r;
    accum[4u * x + 1u] = color.g;
    accum[4u * x + 2u] = color.b;
    accum[4u * x + 3u] = real(count);
}

// Pixel `index`'s partial sum, if it holds the `count` samples before this band's: the host zeroes
// a run's sums before its first pass, so a pixel whose earlier band the loop cap stopped does not,
// and stays alpha 0 for the reference.
bool get_partial(uint index, uint count, out vec3r color) {
    uint x = sums_index(index);
    color = vec3r(accum[4u * x], accum[4u * x + 1u], accum[4u * x + 2u]);
    return accum[4u * x + 3u] == real(count);
}

// Pixel `index`'s targets where this band ends its samples: the mean of its samples' colours, and
// what sample 0's first segment met (stored by the band that traced sample 0). Only a pixel whose
// every sample ended is stored; the rest keep alpha 0 (the loop cap).
void store_pixel(uint index, vec3r color, uint spp, Primary first) {
    // The targets hold the tile from row push.target_row on.
    uint at = index - push.target_row * push.width;
    if (push.sample_begin == 0u) {
        if (OUT_OBJECT) out_object[at] = first.object;
        if (OUT_DEPTH) out_depth[at] = float(first.t);
        if (OUT_NORMAL) out_normal[at] = vec4(vec3(first.normal), 0.0);
    }
    if (push.sample_end < spp) {
        put_partial(index, color, push.sample_end);
        return;
    }
    vec3 c = vec3(color / real(spp));
    out_rgba8[at] = pack_rgba8(c, false);
    if (OUT_LINEAR) out_color[at] = vec4(c, 1.0);
}

// The lane's pixels, each's camera samples in order, each sample a path of path_step turns (the
// reference's render_pixel, pixel by pixel). One loop turn is one query: a lane whose path ended
// starts its next sample or pixel in the same turn, so lanes of a batch stay busy until their last
// pixel. Sample s keys its soft shadows by index + s * pixels (wrapping), so sample 0 draws what
// a one-sample render draws.
void main() {
    uvec2 px = lane_pixel(0u);
    if (px.x >= push.col_end || px.y >= push.row_end) return;
    uint spp = max(globals.spp, 1u);
    Camera cam = Camera(vec3r(globals.eye), vec3r(globals.forward), vec3r(globals.right), vec3r(globals.up));
    Primary none = Primary(NO_OBJECT, INF, vec3r(0.0));
    uint j = 0u;
    uint s = push.sample_begin;
    uint index = px.y * push.width + px.x;
    vec3r color = vec3r(0.0);
    if (s > 0u && !get_partial(index, s, color)) return;
    Primary first = none;
    Primary primary = none;
    PathState p;
    Query q;
    bool started = false;
    bool more = false;
    while (true) {
        // A query, and the exits of find_hit's and next_query's loops, which loop_step does not see.
        if (!loop_step(4u)) break;
        if (!more) {
            if (started) {
                color += p.color;
                if (s == 0u) first = primary;
                s++;
                if (s == push.sample_end) {
                    store_pixel(index, color, spp, first);
                    j++;
                    if (j == PIXELS_PER_LANE) break;
                    px = lane_pixel(j);
                    if (px.y >= push.row_end) break;
                    index = px.y * push.width + px.x;
                    s = push.sample_begin;
                    color = vec3r(0.0);
                    if (s > 0u && !get_partial(index, s, color)) break;
                    first = none;
                }
            }
            started = true;
            real ox, oy;
            pixel_sample(index, push.frame, s, spp, globals.spp_columns, ox, oy);
            Ray ray = camera_ray(cam, px, uvec2(push.width, push.height), ox, oy);
            primary = none;
            p = path_start(ray);
            // Primary rays reject t <= eps (the assignment's rule).
            q = Query(ray, real(globals.eps), INF, false);
            more = globals.max_depth > 0u;
            if (!more) continue;
        }
        more = path_step(p, q, index + s * push.width * push.height, primary);
    }
    // Stopped by the loop cap (loop_cut): this pixel and the lane's later ones keep the alpha 0 the
    // host cleared the target to, and the host finishes them with the reference; no loop runs
    // after the cap, so no count can pass the driver's limit.
}
