// Scalar types, uploaded structs and the ray/hit records. Struct layouts must match
// src/layout.rs member for member: build.rs checks them through naga's reflection.
#include "codes.glsl"

// `real` is the working precision; a double kernel is the same source built with VKRAY_F64.
#ifdef VKRAY_F64
#define real double
#define vec3r dvec3
#else
#define real float
#define vec3r vec3
#endif

const real INF = real(1.0e30);

struct Globals {
    vec3 eye; float eps;
    vec3 forward; uint max_depth;
    vec3 right; uint num_lights;
    vec3 up; uint tir_reflect;
    uint num_planes; uint num_spheres; uint num_triangles; uint num_boxes;
    uint num_cylinders; uint num_cones; uint shadow_samples; uint shadow_pattern;
    float shadow_radius;
};

struct Material {
    vec3 color; uint kind;
    vec3 specular; float shininess;
    uint reflect_type; float reflectivity; float refraction_ratio; uint special;
    float checker_size; float noise_frequency; uint noise_octaves;
};

struct Light {
    vec3 pos; float intensity;
    vec3 color; float attenuate;
};

struct Plane { vec3 normal; float dist; uint material; uint object; };
struct Sphere { vec3 center; float radius; uint material; uint object; float bounce_k1; float bounce_k2; };
struct Triangle { vec3 v0; uint material; vec3 v1; uint object; vec3 v2; };
struct Box { vec3 min_corner; uint material; vec3 max_corner; uint object; };
// A capped cylinder, or a cone whose `top` is its apex.
struct Capped { vec3 bottom; float radius; vec3 top; uint material; uint object; };

struct Ray { vec3r origin; vec3r dir; };

// The closest hit so far. `normal` is the geometric outward normal (not yet turned to the ray);
// `point` the hit point recomputed from the surface.
struct Hit {
    real t;
    vec3r normal;
    vec3r point;
    uint object;
    uint material;
    uint shape;
};

Hit no_hit(real t_max) {
    Hit h;
    h.t = t_max;
    h.normal = vec3r(0.0);
    h.point = vec3r(0.0);
    h.object = NO_OBJECT;
    h.material = 0u;
    h.shape = SHAPE_PLANE;
    return h;
}
