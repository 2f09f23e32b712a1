// The plane (Plane): its intersector(s), its record's hit and its magnitude; included
// through shape_dispatch.glsl (generated from the kind table, src/shape_table.rs). Mirrored in
// src/reference/shapes/plane.rs.

bool intersect_plane(Ray ray, vec3r plane_normal, real dist, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, plane_normal, vec3r(0.0));
    real denom = dot(plane_normal, ray.dir);
    if (denom == real(0.0)) return false;
    hit.t = plane_t(plane_normal, dist * plane_normal, ray);
    if (!(hit.t > t_min)) return false;
    hit.point = project_to_plane(ray.origin + hit.t * ray.dir, dist * plane_normal, plane_normal);
    return true;
}

// The record's hit (dispatched by hit_plane, generated from the kind table).
bool hit(Plane pl, Ray ray, real t_min, out SurfaceHit h) {
    return intersect_plane(ray, vec3r(pl.normal), real(pl.dist), t_min, h);
}

// The magnitude of the numbers that made a hit point on it (scene_hit.glsl's hit_magnitude):
// `m`, the point's own, plus the primitive's.
vec3r magnitude(Plane pl, vec3r m) {
    return m + abs(real(pl.dist) * vec3r(pl.normal));
}
