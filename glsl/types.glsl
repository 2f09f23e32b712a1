// Scalar types, the uploaded records (generated: records.glsl), the ray/hit records and the small
// vector helpers every file uses (selects, unit). build.rs holds the compiled layouts to
// src/layout.rs through naga's reflection; the helpers' twins are in src/real.rs.
#include "codes.glsl"

// `real` is the working precision; a double kernel is the same source built with VKRAY_F64.
#ifdef VKRAY_F64
#define real double
#define vec3r dvec3
#define vec4r dvec4
#else
#define real float
#define vec3r vec3
#define vec4r vec4
#endif

// INF, PI and the other real constants come from codes.glsl (src/layout.rs REAL_CONSTANTS).

// The uploaded records (scene values are `real`: the double kernel reads doubles, the very
// numbers the f64 reference renders), generated from their one declaration in src/layout.rs. The
// BVH node (pbrt-v4's LinearBVHNode, 32 bytes) keeps float boxes, rounded outward, in both kernels.
#include "records.glsl"

struct Ray { vec3r origin; vec3r dir; };
// One traversal of the scene (twin: src/reference/scene_hit.rs `Query`): the hit with t in
// (t_min, t_max) that consider_hit keeps, or with `any` (a shadow ray) the first one found.
struct Query { Ray ray; real t_min; real t_max; bool any; };
// What an intersector returns for a primitive (twin: src/reference/shapes.rs `SurfaceHit`): its
// t, outward geometric normal and the hit point recomputed from the surface.
struct SurfaceHit { real t; vec3r normal; vec3r point; };

// The camera basis in the kernel's precision (twin: src/reference/trace.rs `Camera`): `right` and
// `up` carry the field-of-view and aspect scale (src/scene/camera.rs).
struct Camera { vec3r eye; vec3r forward; vec3r right; vec3r up; };

// Where a path segment shades and continues from (twin: src/reference/trace.rs `Surface`): the
// point, the normal turned towards the incoming ray, whether it had to be turned (the ray was
// inside), the geometric normal as the intersector gave it, the shape and the point's spawn error.
struct Surface { vec3r point; vec3r normal; bool inside; vec3r geometric_normal; uint shape; real err; };

// Explicit selects instead of min/max/clamp, which GLSL leaves undefined for NaN while Rust's
// return the other operand: with these a NaN takes the same branch in the kernel and the
// reference (src/real.rs `select_max`, `select_min`).
real select_max(real a, real b) {
    return a > b ? a : b;
}

real select_min(real a, real b) {
    return a < b ? a : b;
}

// Per component, the largest magnitude of a, b and c.
vec3r max_abs3(vec3r a, vec3r b, vec3r c) {
    vec3r x = abs(a);
    vec3r y = abs(b);
    vec3r z = abs(c);
    return vec3r(select_max(select_max(x.x, y.x), z.x), select_max(select_max(x.y, y.y), z.y),
                 select_max(select_max(x.z, y.z), z.z));
}

// GLSL's normalize written out, so the reference (src/real.rs `Vector::unit`) can follow it
// exactly: the built-in may be v·inversesqrt(v·v) on one device and v/sqrt(v·v) on another.
vec3r unit(vec3r v) {
    precise real len = sqrt(dot(v, v));
    return v / len;
}

// The closest hit so far. `normal` is the geometric outward normal (not yet turned to the ray);
// `point` the hit point recomputed from the surface.
struct Hit {
    real t;
    vec3r normal;
    vec3r point;
    uint object;
    uint primitive;  // index in its kind's buffer: the tie-break key after object
    uint material;
    uint shape;
    real err;  // spawn_error of the hit: how far off the surface spawned rays start
};

// What the primary ray met, for the per-pixel outputs: its object (NO_OBJECT for none), the
// distance along the unit camera ray (INF for none) and the normal turned towards the ray.
struct Primary { uint object; real t; vec3r normal; };

Hit no_hit(real t_max) {
    Hit h;
    h.t = t_max;
    h.normal = vec3r(0.0);
    h.point = vec3r(0.0);
    h.object = NO_OBJECT;
    h.primitive = 0u;
    h.material = 0u;
    h.shape = SHAPE_PLANE;
    h.err = real(0.0);
    return h;
}
