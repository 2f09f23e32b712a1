// The sphere (Sphere): its intersector(s), its record's hit and its magnitude; included
// through shape_dispatch.glsl (generated from the kind table, src/shape_table.rs). Mirrored in
// src/reference/shapes/sphere.rs.

// "Nearest valid" (scene-format.md §2): t_near if it is past t_min, else t_far if it is.
bool pick_root(real t_near, real t_far, real t_min, out real t) {
    t = t_near > t_min ? t_near : t_far;
    return t > t_min;
}

// The sphere's hit at t: normal and point re-projected onto the sphere.
SurfaceHit sphere_surface(Ray ray, vec3r center, real radius, real t) {
    vec3r normal = safe_normalize(ray.origin + t * ray.dir - center, -ray.dir);
    return SurfaceHit(t, normal, center + radius * normal);
}

// Textbook quadratic: t = -b ± sqrt(b² - ac) with b = f·d (kept to measure the stable form).
bool intersect_sphere_naive(Ray ray, vec3r center, real radius, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    vec3r f = ray.origin - center;
    real a = dot(ray.dir, ray.dir);
    real b = dot(f, ray.dir);
    real c = dot(f, f) - radius * radius;
    precise real disc = b * b - a * c;
    if (disc < real(0.0)) return false;
    real s = sqrt(disc);
    if (!pick_root((-b - s) / a, (-b + s) / a, t_min, hit.t)) return false;
    hit = sphere_surface(ray, center, radius, hit.t);
    return true;
}

// Haines et al., Ray Tracing Gems ch. 7: the discriminant from the perpendicular distance keeps
// r's bits for far spheres, and q = b' + sign(b')·sqrt(aΔ) avoids cancellation in the near root.
bool intersect_sphere_stable(Ray ray, vec3r center, real radius, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    vec3r f = ray.origin - center;
    real a = dot(ray.dir, ray.dir);
    real b = -dot(f, ray.dir);
    vec3r perp = f + (b / a) * ray.dir;
    precise real delta = radius * radius - dot(perp, perp);
    if (delta < real(0.0)) return false;
    real c = dot(f, f) - radius * radius;
    real q = b + sign_of(b) * sqrt(a * delta);
    real t0;
    real t1;
    if (q == real(0.0)) {
        // b' = 0 and Δ = 0: the ray touches the sphere at its origin only.
        t0 = real(0.0);
        t1 = real(0.0);
    } else {
        t0 = c / q;
        t1 = q / a;
    }
    if (!pick_root(select_min(t0, t1), select_max(t0, t1), t_min, hit.t)) return false;
    hit = sphere_surface(ray, center, radius, hit.t);
    return true;
}

// The record's hit at the animation's frame (dispatched by hit_sphere, generated from the kind
// table).
bool hit(Sphere s, Ray ray, real t_min, out SurfaceHit h) {
    vec3r center = animated_center(vec3r(s.center), real(s.bounce_k1), real(s.bounce_k2), push.frame);
    return SPHERE_STABLE ? intersect_sphere_stable(ray, center, real(s.radius), t_min, h)
                         : intersect_sphere_naive(ray, center, real(s.radius), t_min, h);
}

// `m` plus the magnitude of the centre and the radius (scene_hit.glsl's hit_magnitude).
vec3r magnitude(Sphere s, vec3r m) {
    vec3r center = animated_center(vec3r(s.center), real(s.bounce_k1), real(s.bounce_k2), push.frame);
    return m + abs(center) + vec3r(real(s.radius));
}
