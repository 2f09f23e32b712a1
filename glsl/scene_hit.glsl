// Closest hit over the whole scene, one loop per primitive kind; mirrored in
// src/reference/scene_hit.rs. Loops a scene lacks are removed by specialisation.

// Keep the nearer hit; an exact tie goes to the object earlier in the file, and within one
// object (a mesh's triangles) to the primitive earlier in its buffer: a total order on
// (t, object, primitive), so the winner does not depend on the order primitives are visited.
void consider_hit(inout Hit best, SurfaceHit h, uint object, uint primitive, uint material, uint shape) {
    bool nearer = h.t < best.t;
    bool earlier = object < best.object || (object == best.object && primitive < best.primitive);
    bool tie_earlier = h.t == best.t && best.object != NO_OBJECT && earlier;
    if (nearer || tie_earlier) {
        best.t = h.t;
        best.normal = h.normal;
        best.point = h.point;
        best.object = object;
        best.primitive = primitive;
        best.material = material;
        best.shape = shape;
    }
}

// Each kind's file (glsl/shapes/NAME.glsl) and, generated from the kind table: `hit_NAME`, one
// primitive by its index in its buffer considered for the closest hit; `hit_kind`, the one
// dispatch on a kind (the BVH's leaves); `hit_magnitude`, per coordinate the magnitude of the
// numbers that made the hit point there or that the next ray's solve meets there (the point's,
// and the primitive's coordinates and extent: spawn.glsl); and the linear loops over the unbounded
// and the bounded kinds, each kind's loop removed by specialisation when the scene has none.
#include "shape_dispatch.glsl"

// Whether the ray's [t_min, t_max] meets the node's box, and where it enters it (t_near): slabs
// one axis at a time with explicit compares (no min/max, which GLSL leaves undefined for NaN); an
// axis the ray runs parallel to only tests the origin. The boxes are rounded outward on the host
// (src/bvh.rs), so no hit the linear loop would find is culled.
bool node_reached(Ray ray, BvhNode node, real t_min, real t_max, out real t_near) {
    t_near = t_min;
    real t_far = t_max;
    vec3r lo = vec3r(node.min_corner);
    vec3r hi = vec3r(node.max_corner);
    for (int a = 0; a < 3; a++) {
        if (ray.dir[a] == real(0.0)) {
            if (ray.origin[a] < lo[a] || ray.origin[a] > hi[a]) return false;
            continue;
        }
        real t0 = (lo[a] - ray.origin[a]) / ray.dir[a];
        real t1 = (hi[a] - ray.origin[a]) / ray.dir[a];
        if (t0 > t1) {
            real tmp = t0;
            t0 = t1;
            t1 = tmp;
        }
        if (t0 > t_near) t_near = t0;
        if (t1 < t_far) t_far = t1;
    }
    return t_near <= t_far;
}

// The closest hit among the bounded primitives through the BVH, nearer child first (Aila and
// Laine 2009): an inner node tests both children's boxes, descends into the one the ray enters
// first and keeps the other on the stack with its t_near. A kept node is skipped when the ray
// cannot reach it before the best hit found since (t_near > best.t: the very test node_reached
// would make with t_max = best.t, so the same nodes are seen as in any order; equal-t ties are
// still seen and resolved by consider_hit's total order, so the hit does not depend on the
// order). With `any` it stops at the first hit (a shadow ray needs no more). A node keeps at
// most one child on the stack, so depth − 1 entries suffice: sized from the tree's depth,
// checked on the host (BVH_STACK).
void traverse_bvh(Ray ray, real t_min, bool any, inout Hit best) {
    uint stack[BVH_STACK];
    real stack_t[BVH_STACK];
    uint top = 0u;
    real t_root;
    if (!node_reached(ray, bvh_nodes[0], t_min, best.t, t_root)) return;
    uint index = 0u;
    while (true) {
        // A node: both children's 3-axis tests, or a leaf's loop exit.
        if (!loop_step(8u)) return;
        BvhNode node = bvh_nodes[index];
        if (node.count == 0u) {
            real t0, t1;
            bool hit0 = node_reached(ray, bvh_nodes[node.first], t_min, best.t, t0);
            bool hit1 = node_reached(ray, bvh_nodes[node.first + 1u], t_min, best.t, t1);
            if (hit0 && hit1) {
                bool second_first = t1 < t0;
                stack[top] = second_first ? node.first : node.first + 1u;
                stack_t[top] = second_first ? t0 : t1;
                top++;
                index = second_first ? node.first + 1u : node.first;
                continue;
            }
            if (hit0 || hit1) {
                index = hit0 ? node.first : node.first + 1u;
                continue;
            }
        } else {
            for (uint k = 0u; k < node.count; k++) {
                // A primitive and the fixed loops of its test (a cuboid's 3 slabs at most).
                if (!loop_step(4u)) return;
                uint ref = bvh_refs[node.first + k];
                hit_kind(ref >> BVH_KIND_SHIFT, ray, t_min, ref & BVH_INDEX_MASK, best);
                if (any && best.object != NO_OBJECT) return;
            }
        }
        // The nearest kept node the ray still reaches before the best hit.
        bool found = false;
        while (top > 0u && !found) {
            if (!loop_step(1u)) return;
            top--;
            found = stack_t[top] <= best.t;
        }
        if (!found) return;
        index = stack[top];
    }
}

// The restart trail (Laine 2010) of traverse_bvh_trail: one bit per depth d = 1..64 of the path
// from the root, held as a 64-bit number (x: depths 1..32, y: 33..64, the shallower depths in the
// higher bits). Bit d set: the node at depth d − 1 on the path has handed over to its last child
// to visit (the farther of two, or its only one). Finishing a subtree adds one at its depth, and
// the carry runs up through the levels whose last child that was, so the lowest set bit is always
// the next level with work left.
bool trail_bit(uvec2 trail, uint d) {
    return d <= 32u ? ((trail.x >> (32u - d)) & 1u) != 0u : ((trail.y >> (64u - d)) & 1u) != 0u;
}

uvec2 trail_set(uvec2 trail, uint d) {
    if (d <= 32u) {
        trail.x |= 1u << (32u - d);
    } else {
        trail.y |= 1u << (64u - d);
    }
    return trail;
}

// The trail once the subtree at depth d is finished: the bits below d cleared and one added at d.
// Returns the depth whose last child comes next (the new lowest set bit), 0 when the whole tree
// is done (as it is when the subtree was the root's).
uint trail_pop(inout uvec2 trail, uint d) {
    if (d == 0u) return 0u;
    if (d <= 32u) {
        trail.y = 0u;
        trail.x &= ~((1u << (32u - d)) - 1u);
    } else {
        trail.y &= ~((1u << (64u - d)) - 1u);
    }
    uint add_hi = d <= 32u ? 1u << (32u - d) : 0u;
    uint add_lo = d > 32u ? 1u << (64u - d) : 0u;
    uint lo = trail.y + add_lo;
    uint carry = lo < trail.y ? 1u : 0u;
    uint hi = trail.x + (add_hi + carry);
    bool out_of_root = hi < trail.x || (hi == trail.x && add_hi + carry != 0u);
    trail = uvec2(hi, lo);
    if (out_of_root) return 0u;
    if (lo != 0u) return 64u - uint(findLSB(lo));
    return 32u - uint(findLSB(hi));
}

// traverse_bvh for GPUs (BVH_TRAIL): the same nearer-child-first descent and the same test for
// skipping a kept node, with a restart trail and a stack of BVH_SHORT_STACK entries in registers
// instead of 64 (a GPU keeps a private array in its register file, so 64 entries of node and t
// cost 128 registers a lane). A node pushed off the bottom of the short stack is found again by
// descending from the root along the trail. Which nodes are reached differs from traverse_bvh's
// only by the restart's repeated box tests; the hit is the same (consider_hit's total order).
// An entry is its node | (its depth − 1) << BVH_TRAIL_DEPTH_SHIFT, the newest first.
void traverse_bvh_trail(Ray ray, real t_min, bool any, inout Hit best) {
    real t_root;
    if (!node_reached(ray, bvh_nodes[0], t_min, best.t, t_root)) return;
    uvec2 trail = uvec2(0u);
    uint depth = 0u;
    uint index = 0u;
    uvec4 kept = uvec4(0u);
    vec4r kept_t = vec4r(0.0);
    uint kept_n = 0u;
    while (true) {
        // A node: both children's 3-axis tests, or a leaf's loop exit.
        if (!loop_step(8u)) return;
        BvhNode node = bvh_nodes[index];
        if (node.count == 0u) {
            real t0, t1;
            bool hit0 = node_reached(ray, bvh_nodes[node.first], t_min, best.t, t0);
            bool hit1 = node_reached(ray, bvh_nodes[node.first + 1u], t_min, best.t, t1);
            uint d = depth + 1u;
            bool last = trail_bit(trail, d);
            if (hit0 && hit1) {
                bool second_first = t1 < t0;
                uint near = second_first ? node.first + 1u : node.first;
                uint far = second_first ? node.first : node.first + 1u;
                if (last) {
                    index = far;
                } else {
                    kept = uvec4(far | ((d - 1u) << BVH_TRAIL_DEPTH_SHIFT), kept.xyz);
                    kept_t = vec4r(second_first ? t0 : t1, kept_t.xyz);
                    kept_n = min(kept_n + 1u, BVH_SHORT_STACK);
                    index = near;
                }
                depth = d;
                continue;
            }
            if (hit0 || hit1) {
                trail = trail_set(trail, d);
                index = hit0 ? node.first : node.first + 1u;
                depth = d;
                continue;
            }
        } else {
            for (uint k = 0u; k < node.count; k++) {
                // A primitive and the fixed loops of its test (a cuboid's 3 slabs at most).
                if (!loop_step(4u)) return;
                uint ref = bvh_refs[node.first + k];
                hit_kind(ref >> BVH_KIND_SHIFT, ray, t_min, ref & BVH_INDEX_MASK, best);
                if (any && best.object != NO_OBJECT) return;
            }
        }
        // The subtree at `depth` is done: the next level with work left, its last child from the
        // short stack where it is still there (skipped, as traverse_bvh skips it, when the ray
        // cannot reach it before the best hit), else from a descent along the trail.
        bool found = false;
        while (!found) {
            if (!loop_step(1u)) return;
            depth = trail_pop(trail, depth);
            if (depth == 0u) return;
            if (kept_n == 0u || (kept.x >> BVH_TRAIL_DEPTH_SHIFT) + 1u != depth) {
                index = 0u;
                depth = 0u;
                found = true;
            } else {
                index = kept.x & BVH_TRAIL_NODE_MASK;
                found = kept_t.x <= best.t;
                kept = uvec4(kept.yzw, 0u);
                kept_t = vec4r(kept_t.yzw, 0.0);
                kept_n--;
            }
        }
    }
}

// The hit with t in (t_min, t_max) that consider_hit keeps (`any`: the first one found, for
// shadow rays, which only ask whether there is one), without its spawn error.
Hit find_hit(Ray ray, real t_min, real t_max, bool any) {
    Hit best = no_hit(t_max);
    if (hit_linear_unbounded(ray, t_min, any, best)) return best;
    if (USE_BVH) {
        if (BVH_TRAIL) {
            traverse_bvh_trail(ray, t_min, any, best);
        } else {
            traverse_bvh(ray, t_min, any, best);
        }
        return best;
    }
    hit_linear_bounded(ray, t_min, any, best);
    return best;
}

// The hit with the spawn error of its point (none for no hit).
Hit with_spawn_error(Hit h) {
    if (h.object != NO_OBJECT) h.err = spawn_error(dot(abs(h.normal), hit_magnitude(h)));
    return h;
}

// The closest hit, with the spawn error of its point.
Hit intersect_scene(Ray ray, real t_min, real t_max) {
    return with_spawn_error(find_hit(ray, t_min, t_max, false));
}
