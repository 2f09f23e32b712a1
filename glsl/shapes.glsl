// Ray-primitive intersectors. Pure functions of the ray and the primitive's parameters, so the
// renderer and (later) the probe kernel share them; mirrored one-to-one in src/reference/shapes.rs.
// Each returns the nearest valid hit with t > t_min (scene-format.md §2) through `t`, and the
// outward geometric normal through `normal` (never turned towards the ray here).

bool intersect_plane(Ray ray, vec3r plane_normal, real dist, real t_min,
                     out real t, out vec3r normal) {
    normal = plane_normal;
    t = INF;
    real denom = dot(plane_normal, ray.dir);
    if (denom == real(0.0)) return false;
    t = (dist - dot(plane_normal, ray.origin)) / denom;
    return t > t_min;
}

bool intersect_sphere(Ray ray, vec3r center, real radius, real t_min,
                      out real t, out vec3r normal) {
    normal = vec3r(0.0);
    t = INF;
    vec3r f = ray.origin - center;
    real a = dot(ray.dir, ray.dir);
    real b = dot(f, ray.dir);
    real c = dot(f, f) - radius * radius;
    real disc = b * b - a * c;
    if (disc < real(0.0)) return false;
    real s = sqrt(disc);
    real t1 = (-b - s) / a;
    real t2 = (-b + s) / a;
    if (t1 > t_min) {
        t = t1;
    } else if (t2 > t_min) {
        t = t2;
    } else {
        return false;
    }
    normal = (ray.origin + t * ray.dir - center) / radius;
    return true;
}

// Möller–Trumbore: t, u, v by Cramer's rule.
bool intersect_triangle_algebraic(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min,
                                  out real t, out vec3r normal) {
    t = INF;
    vec3r e1 = v1 - v0;
    vec3r e2 = v2 - v0;
    normal = normalize(cross(e1, e2));
    vec3r p = cross(ray.dir, e2);
    real det = dot(e1, p);
    if (det == real(0.0)) return false;
    real inv_det = real(1.0) / det;
    vec3r s = ray.origin - v0;
    real u = dot(s, p) * inv_det;
    if (u < real(0.0) || u > real(1.0)) return false;
    vec3r q = cross(s, e1);
    real v = dot(ray.dir, q) * inv_det;
    if (v < real(0.0) || u + v > real(1.0)) return false;
    t = dot(e2, q) * inv_det;
    return t > t_min;
}

// Plane first, then the inside test by the signs of the three signed areas.
bool intersect_triangle_geometric(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min,
                                  out real t, out vec3r normal) {
    t = INF;
    vec3r n = cross(v1 - v0, v2 - v0);
    normal = normalize(n);
    real denom = dot(n, ray.dir);
    if (denom == real(0.0)) return false;
    t = dot(n, v0 - ray.origin) / denom;
    if (!(t > t_min)) return false;
    vec3r p = ray.origin + t * ray.dir;
    if (dot(cross(v1 - v0, p - v0), n) < real(0.0)) return false;
    if (dot(cross(v2 - v1, p - v1), n) < real(0.0)) return false;
    if (dot(cross(v0 - v2, p - v2), n) < real(0.0)) return false;
    return true;
}

// Slabs, one axis at a time; an axis the ray runs parallel to only tests the origin.
bool intersect_box(Ray ray, vec3r lo, vec3r hi, real t_min, out real t, out vec3r normal) {
    t = INF;
    normal = vec3r(0.0);
    real t_near = -INF;
    real t_far = INF;
    int near_axis = 0;
    int far_axis = 0;
    for (int i = 0; i < 3; i++) {
        if (ray.dir[i] == real(0.0)) {
            if (ray.origin[i] < lo[i] || ray.origin[i] > hi[i]) return false;
            continue;
        }
        real inv = real(1.0) / ray.dir[i];
        real t0 = (lo[i] - ray.origin[i]) * inv;
        real t1 = (hi[i] - ray.origin[i]) * inv;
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
    if (t_near > t_min) {
        t = t_near;
        normal[near_axis] = ray.dir[near_axis] > real(0.0) ? real(-1.0) : real(1.0);
    } else if (t_far > t_min) {
        t = t_far;
        normal[far_axis] = ray.dir[far_axis] > real(0.0) ? real(1.0) : real(-1.0);
    } else {
        return false;
    }
    return true;
}

// A disc (a cap) of the given centre, normal and radius.
bool intersect_disc(Ray ray, vec3r center, vec3r disc_normal, real radius, real t_min,
                    out real t) {
    t = INF;
    real denom = dot(disc_normal, ray.dir);
    if (denom == real(0.0)) return false;
    t = dot(disc_normal, center - ray.origin) / denom;
    if (!(t > t_min)) return false;
    vec3r r = ray.origin + t * ray.dir - center;
    return dot(r, r) <= radius * radius;
}

// Capped cylinder: the open side between the two cap planes, plus both caps.
bool intersect_cylinder(Ray ray, vec3r bottom, vec3r top, real radius, real t_min,
                        out real t, out vec3r normal) {
    t = INF;
    normal = vec3r(0.0);
    bool found = false;
    vec3r axis_v = top - bottom;
    real height = length(axis_v);
    vec3r axis = axis_v / height;
    vec3r oc = ray.origin - bottom;
    real d_a = dot(ray.dir, axis);
    real o_a = dot(oc, axis);
    vec3r d_p = ray.dir - d_a * axis;
    vec3r o_p = oc - o_a * axis;
    real a = dot(d_p, d_p);
    real b = dot(d_p, o_p);
    real c = dot(o_p, o_p) - radius * radius;
    real disc = b * b - a * c;
    if (a > real(0.0) && disc >= real(0.0)) {
        real s = sqrt(disc);
        real roots[2] = real[2]((-b - s) / a, (-b + s) / a);
        for (int k = 0; k < 2; k++) {
            real tc = roots[k];
            real h = o_a + tc * d_a;
            if (tc > t_min && tc < t && h >= real(0.0) && h <= height) {
                t = tc;
                normal = normalize(o_p + tc * d_p);
                found = true;
            }
        }
    }
    real tc;
    if (intersect_disc(ray, bottom, -axis, radius, t_min, tc) && tc < t) {
        t = tc;
        normal = -axis;
        found = true;
    }
    if (intersect_disc(ray, top, axis, radius, t_min, tc) && tc < t) {
        t = tc;
        normal = axis;
        found = true;
    }
    return found;
}

// Outward normal of a cone side at E = P - apex: normalize(E - |E|/cos(alpha) * axis), with the
// axis pointing from the apex to the base. At the apex itself it points away from the base.
vec3r cone_normal(vec3r e, vec3r axis, real cos_alpha) {
    real len = length(e);
    if (len == real(0.0)) return -axis;
    return normalize(e - (len / cos_alpha) * axis);
}

// Capped cone: the open side from apex to base (one nappe), plus the base cap.
bool intersect_cone(Ray ray, vec3r base, vec3r apex, real radius, real t_min,
                    out real t, out vec3r normal) {
    t = INF;
    normal = vec3r(0.0);
    bool found = false;
    vec3r axis_v = base - apex;
    real height = length(axis_v);
    vec3r axis = axis_v / height;
    real slant2 = height * height + radius * radius;
    real cos2 = height * height / slant2;
    real cos_alpha = height / sqrt(slant2);
    vec3r co = ray.origin - apex;
    real d_a = dot(ray.dir, axis);
    real o_a = dot(co, axis);
    // a t^2 + 2 b t + c = 0 for points with (E.axis)^2 = |E|^2 cos^2(alpha).
    real a = d_a * d_a - cos2 * dot(ray.dir, ray.dir);
    real b = d_a * o_a - cos2 * dot(ray.dir, co);
    real c = o_a * o_a - cos2 * dot(co, co);
    real roots[2] = real[2](INF, INF);
    if (a != real(0.0)) {
        real disc = b * b - a * c;
        if (disc >= real(0.0)) {
            real s = sqrt(disc);
            roots[0] = (-b - s) / a;
            roots[1] = (-b + s) / a;
        }
    } else if (b != real(0.0)) {
        // The ray runs parallel to a generator: the quadratic is linear.
        roots[0] = -c / (real(2.0) * b);
    }
    for (int k = 0; k < 2; k++) {
        real tc = roots[k];
        real h = o_a + tc * d_a;
        if (tc > t_min && tc < t && h >= real(0.0) && h <= height) {
            t = tc;
            normal = cone_normal(co + tc * ray.dir, axis, cos_alpha);
            found = true;
        }
    }
    real tc;
    if (intersect_disc(ray, base, axis, radius, t_min, tc) && tc < t) {
        t = tc;
        normal = axis;
        found = true;
    }
    return found;
}
