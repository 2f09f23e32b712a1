#version 460
#extension GL_GOOGLE_include_directive : require
// Built twice: ray_probe.spv (the software traversal) and, with VKRAY_RAY_QUERY, ray_probe_rq.spv
// (through the device's acceleration structures: glsl/ray_query.glsl).
#ifdef VKRAY_RAY_QUERY
#extension GL_EXT_ray_query : require
#endif
// The ray probe: closest hits of arbitrary rays through the renderer's own intersect_scene
// (shared includes), so every numerical hard case runs on the GPU exactly as the renderer sees
// it. globals.eps is the probe's t_min; push.width the number of rays.
layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;

#include "types.glsl"
#include "bindings.glsl"

layout(std430, set = IO_SET, binding = RAY_BINDING_RAYS) readonly buffer ProbeRays { ProbeRay probe_rays[]; };
layout(std430, set = IO_SET, binding = RAY_BINDING_HITS) buffer ProbeHits { ProbeHit probe_hits[]; };

#include "loop_cap.glsl"
#include "animation.glsl"
#include "shapes.glsl"
#include "spawn.glsl"
#include "scene_hit.glsl"
#ifdef VKRAY_RAY_QUERY
#include "ray_query.glsl"
#endif

void main() {
    // Dispatches of at most maxComputeWorkGroupCount groups each: row_offset is the first ray's.
    uint i = gl_GlobalInvocationID.x + push.row_offset;
    if (i >= push.width) return;
    ProbeRay r = probe_rays[i];
    Ray ray = Ray(vec3r(r.origin), unit(vec3r(r.dir)));
#ifdef VKRAY_RAY_QUERY
    Hit h = intersect_scene_rq(ray, real(globals.eps), INF);
#else
    Hit h = intersect_scene(ray, real(globals.eps), INF);
#endif
    probe_hits[i] = ProbeHit(vec3(h.point), float(h.t), vec3(h.normal), loop_cut ? LOOP_CUT : h.object, float(h.err));
}
