// The box (Cuboid): its intersector(s), its record's hit and its magnitude; included
// through shape_dispatch.glsl (generated from the kind table, src/shape_table.rs). Mirrored in
// src/reference/shapes/cuboid.rs.

// Slabs, one axis at a time; an axis the ray runs parallel to only tests the origin.
bool intersect_cuboid(Ray ray, vec3r lo, vec3r hi, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    real t_near = -INF;
    real t_far = INF;
    int near_axis = 0;
    int far_axis = 0;
    for (int i = 0; i < 3; i++) {
        if (ray.dir[i] == real(0.0)) {
            if (ray.origin[i] < lo[i] || ray.origin[i] > hi[i]) return false;
            continue;
        }
        // plane_t on the face's axis normal (the zero terms are exact): same t as a plane.
        real t0 = (lo[i] - ray.origin[i]) / ray.dir[i];
        real t1 = (hi[i] - ray.origin[i]) / ray.dir[i];
        if (t0 > t1) {
            real tmp = t0;
            t0 = t1;
            t1 = tmp;
        }
        if (t0 > t_near) {
            t_near = t0;
            near_axis = i;
        }
        if (t1 < t_far) {
            t_far = t1;
            far_axis = i;
        }
    }
    if (t_near > t_far) return false;
    // Entering through the near face its normal opposes the ray; leaving, it follows the ray.
    int axis;
    if (t_near > t_min) {
        hit.t = t_near;
        axis = near_axis;
        hit.normal[axis] = ray.dir[axis] > real(0.0) ? real(-1.0) : real(1.0);
    } else if (t_far > t_min) {
        hit.t = t_far;
        axis = far_axis;
        hit.normal[axis] = ray.dir[axis] > real(0.0) ? real(1.0) : real(-1.0);
    } else {
        return false;
    }
    // On the face, the face's coordinate exactly.
    hit.point = ray.origin + hit.t * ray.dir;
    hit.point[axis] = hit.normal[axis] > real(0.0) ? hi[axis] : lo[axis];
    return true;
}

// The record's hit (dispatched by hit_cuboid, generated from the kind table).
bool hit(Cuboid b, Ray ray, real t_min, out SurfaceHit h) {
    return intersect_cuboid(ray, vec3r(b.min_corner), vec3r(b.max_corner), t_min, h);
}

// `m` plus the corners' magnitude (scene_hit.glsl's hit_magnitude). A face's own coordinate is
// exact, so along its normal only that coordinate counts.
vec3r magnitude(Cuboid b, vec3r m) {
    return m + max_abs3(vec3r(b.min_corner), vec3r(b.max_corner), vec3r(0.0));
}
