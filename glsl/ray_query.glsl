// find_hit through the device's acceleration structures (issue 22; src/gpu/accel.rs builds
// them): planes in their own loop as in find_hit, then one ray query over the top level. A box
// candidate is resolved by vkray's own intersector for its primitive (box_refs names it, as the
// BVH's refs do); triangles are opaque, tested and kept by the device, and the nearest one meets
// the boxes' best in consider_hit after traversal, so the tie rule is find_hit's but between two
// triangles at exactly the same t. A box hit shrinks the query's range only to the float above
// its t, so a candidate at exactly that t is still seen. Only in ray-query kernels
// (VKRAY_RAY_QUERY), f32. Kernel-only: the reference has no hardware traversal (a box
// candidate's resolution is hit_kind, which is mirrored).

layout(set = ACCEL_SET, binding = ACCEL_BINDING_TLAS) uniform accelerationStructureEXT scene_tlas;
layout(std430, set = ACCEL_SET, binding = ACCEL_BINDING_BOX_REFS) readonly buffer BoxRefBuffer { uint box_refs[]; };

// The device's triangle hit as a SurfaceHit: the geometric normal as the intersectors give it
// and the point from the barycentrics.
SurfaceHit device_triangle_hit(Ray ray, uint i, float t, vec2 b) {
    Triangle tri = triangles[i];
    SurfaceHit h;
    h.t = t;
    h.normal = safe_normalize(cross(tri.v1 - tri.v0, tri.v2 - tri.v0), -ray.dir);
    h.point = tri.v0 + b.x * (tri.v1 - tri.v0) + b.y * (tri.v2 - tri.v0);
    return h;
}

Hit find_hit_rq(Ray ray, real t_min, real t_max, bool any) {
    Hit best = no_hit(t_max);
    if (HAS_PLANES) {
        for (uint i = 0u; i < globals.counts[SHAPE_PLANE]; i++) {
            hit_plane(ray, t_min, i, best);
            if (any && best.object != NO_OBJECT) return best;
        }
    }
    // rayQueryInitializeEXT's valid usage: a finite origin and direction, 0 <= t_min <= t_max,
    // no NaN. A ray outside it (a NaN direction from a degenerate normal, a point at infinity)
    // would be undefined behaviour there; it gets no hit from the tree instead.
    // (`any` is the parameter here, so the vectors are compared whole.)
    bvec3 none = bvec3(false);
    bool finite_ray = isnan(ray.origin) == none && isinf(ray.origin) == none && isnan(ray.dir) == none && isinf(ray.dir) == none;
    if (!finite_ray || !(t_min >= 0.0) || !(t_min < best.t)) return best;
    // The query's closed range is the floats strictly inside (t_min, t_max), the hits
    // consider_hit keeps: the device commits an opaque triangle anywhere in its range, ends
    // included, and one at t_min would hide those behind it. (Boxes are padded far beyond a
    // float: the range's ends change none of their hits.)
    real lo = uintBitsToFloat(floatBitsToUint(t_min) + 1u);
    real hi = uintBitsToFloat(floatBitsToUint(best.t) - 1u);
    if (!(lo <= hi)) return best;
    rayQueryEXT q;
    uint flags = any ? gl_RayFlagsTerminateOnFirstHitEXT : gl_RayFlagsNoneEXT;
    rayQueryInitializeEXT(q, scene_tlas, flags, 0xFFu, ray.origin, lo, ray.dir, hi);
    // Triangles are opaque (src/gpu/accel.rs): the device keeps the nearest itself, and only
    // boxes come here.
    while (rayQueryProceedEXT(q)) {
        if (rayQueryGetIntersectionTypeEXT(q, false) != gl_RayQueryCandidateIntersectionAABBEXT) continue;
        uint r = box_refs[rayQueryGetIntersectionPrimitiveIndexEXT(q, false)];
        real before = best.t;
        uint was = best.object;
        hit_kind(r >> BVH_KIND_SHIFT, ray, t_min, r & BVH_INDEX_MASK, best);
        if (best.t < before) {
            // Committed at the float above t, so candidates at exactly best.t still come (the
            // tie rule), and only where that shrinks the range: a triangle committed nearer, or
            // at the float above, stays committed, for the comparison below.
            bool committed = rayQueryGetIntersectionTypeEXT(q, true) != gl_RayQueryCommittedIntersectionNoneEXT;
            real limit = committed ? rayQueryGetIntersectionTEXT(q, true) : hi;
            real above = uintBitsToFloat(floatBitsToUint(best.t) + 1u);
            if (above < limit) rayQueryGenerateIntersectionEXT(q, above);
        }
        if (any && best.object != NO_OBJECT && was == NO_OBJECT) {
            rayQueryTerminateEXT(q);
        }
    }
    // The nearest triangle meets the nearest box by the tie rule after traversal, so a box and a
    // triangle at the same t resolve whatever the order; between triangles at exactly the same t
    // the device keeps one (docs/ray-queries.md).
    if (rayQueryGetIntersectionTypeEXT(q, true) == gl_RayQueryCommittedIntersectionTriangleEXT) {
        uint prim = rayQueryGetIntersectionPrimitiveIndexEXT(q, true);
        Triangle tri = triangles[prim];
        real t = rayQueryGetIntersectionTEXT(q, true);
        SurfaceHit h = device_triangle_hit(ray, prim, t, rayQueryGetIntersectionBarycentricsEXT(q, true));
        consider_hit(best, h, tri.object, prim, tri.material, SHAPE_TRIANGLE);
    }
    return best;
}

// The closest hit through the ray query, with the spawn error of its point.
Hit intersect_scene_rq(Ray ray, real t_min, real t_max) {
    return with_spawn_error(find_hit_rq(ray, t_min, t_max, false));
}
