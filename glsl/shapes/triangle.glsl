// The triangle (Triangle): its intersector(s), its record's hit and its magnitude; included
// through shape_dispatch.glsl (generated from the kind table, src/shape_table.rs). Mirrored in
// src/reference/shapes/triangle.rs.

// Möller–Trumbore: t, u, v by Cramer's rule.
bool intersect_triangle_algebraic(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    vec3r e1 = v1 - v0;
    vec3r e2 = v2 - v0;
    vec3r p = cross(ray.dir, e2);
    precise real det = dot(e1, p);
    if (det == real(0.0)) return false;
    real inv_det = real(1.0) / det;
    vec3r s = ray.origin - v0;
    real u = dot(s, p) * inv_det;
    if (u < real(0.0) || u > real(1.0)) return false;
    vec3r q = cross(s, e1);
    real v = dot(ray.dir, q) * inv_det;
    if (v < real(0.0) || u + v > real(1.0)) return false;
    // The normal only for a ray that meets the triangle: most tests end above.
    hit.normal = safe_normalize(cross(e1, e2), -ray.dir);
    hit.t = plane_t(hit.normal, v0, ray);
    if (!(hit.t > t_min)) return false;
    hit.point = project_to_plane(ray.origin + hit.t * ray.dir, v0, hit.normal);
    return true;
}

// Plane first, then the inside test by the signs of the three signed areas.
bool intersect_triangle_geometric(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    vec3r n = cross(v1 - v0, v2 - v0);
    real denom = dot(n, ray.dir);
    if (denom == real(0.0)) return false;
    hit.normal = safe_normalize(n, -ray.dir);
    hit.t = plane_t(hit.normal, v0, ray);
    if (!(hit.t > t_min)) return false;
    vec3r p = ray.origin + hit.t * ray.dir;
    if (dot(cross(v1 - v0, p - v0), n) < real(0.0)) return false;
    if (dot(cross(v2 - v1, p - v1), n) < real(0.0)) return false;
    if (dot(cross(v0 - v2, p - v2), n) < real(0.0)) return false;
    hit.point = project_to_plane(p, v0, hit.normal);
    return true;
}

// Woop, Benthin and Wald, JCGT 2(1) 2013 (as pbrt-v4's IntersectTriangle): translate to the ray
// origin, permute so the ray's largest component is z, shear, evaluate edge functions. A point
// on a shared edge gets e = 0 in both triangles and is inside both, so no ray escapes a closed
// mesh. (pbrt re-evaluates zero edges in double; not every Vulkan device has doubles, and the
// zero-inclusive test is already watertight.)
bool intersect_triangle_watertight(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    vec3r ad = abs(ray.dir);
    int kz = ad.x > ad.y ? (ad.x > ad.z ? 0 : 2) : (ad.y > ad.z ? 1 : 2);
    int kx = kz == 2 ? 0 : kz + 1;
    int ky = kx == 2 ? 0 : kx + 1;
    vec3r d = vec3r(ray.dir[kx], ray.dir[ky], ray.dir[kz]);
    vec3r p0 = v0 - ray.origin;
    vec3r p1 = v1 - ray.origin;
    vec3r p2 = v2 - ray.origin;
    p0 = vec3r(p0[kx], p0[ky], p0[kz]);
    p1 = vec3r(p1[kx], p1[ky], p1[kz]);
    p2 = vec3r(p2[kx], p2[ky], p2[kz]);
    real sx = -d.x / d.z;
    real sy = -d.y / d.z;
    p0.x += sx * p0.z;
    p0.y += sy * p0.z;
    p1.x += sx * p1.z;
    p1.y += sy * p1.z;
    p2.x += sx * p2.z;
    p2.y += sy * p2.z;
    precise real e0 = p1.x * p2.y - p1.y * p2.x;
    precise real e1 = p2.x * p0.y - p2.y * p0.x;
    precise real e2 = p0.x * p1.y - p0.y * p1.x;
    if ((e0 < real(0.0) || e1 < real(0.0) || e2 < real(0.0)) &&
        (e0 > real(0.0) || e1 > real(0.0) || e2 > real(0.0))) return false;
    real det = e0 + e1 + e2;
    if (det == real(0.0)) return false;
    // The normal only for a ray inside the edges: most tests end above.
    hit.normal = safe_normalize(cross(v1 - v0, v2 - v0), -ray.dir);
    hit.t = plane_t(hit.normal, v0, ray);
    if (!(hit.t > t_min)) return false;
    hit.point = (e0 * v0 + e1 * v1 + e2 * v2) / det;
    return true;
}

// The record's hit by the scene's triangle test (dispatched by hit_triangle, generated from the
// kind table).
bool hit(Triangle tri, Ray ray, real t_min, out SurfaceHit h) {
    vec3r v0 = vec3r(tri.v0);
    vec3r v1 = vec3r(tri.v1);
    vec3r v2 = vec3r(tri.v2);
    if (TRIANGLE_WATERTIGHT) return intersect_triangle_watertight(ray, v0, v1, v2, t_min, h);
    if (TRIANGLE_GEOMETRIC) return intersect_triangle_geometric(ray, v0, v1, v2, t_min, h);
    return intersect_triangle_algebraic(ray, v0, v1, v2, t_min, h);
}

// `m` plus the largest vertex coordinate (scene_hit.glsl's hit_magnitude).
vec3r magnitude(Triangle tri, vec3r m) {
    return m + max_abs3(vec3r(tri.v0), vec3r(tri.v1), vec3r(tri.v2));
}
