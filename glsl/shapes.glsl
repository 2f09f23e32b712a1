// Ray-primitive intersectors. Pure functions of the ray and the primitive's parameters, shared by
// the render and probe kernels; mirrored one-to-one in src/reference/shapes.rs.
// Each returns the nearest valid hit with t > t_min (scene-format.md §2) through `t`, the outward
// geometric normal through `normal` (never turned towards the ray here), and through `point` the
// hit point recomputed from the surface (projected onto it) rather than o + t·d, whose rounding
// grows with t: secondary rays start from it (numerics.md, "Self-intersection").

// normalize(v), or `fallback` where v is zero (or too small to square): never NaN. A sphere
// smaller than the coordinates' ulp, or a needle triangle, can produce such a v.
vec3r safe_normalize(vec3r v, vec3r fallback) {
    real len2 = dot(v, v);
    return len2 > real(0.0) ? v * (real(1.0) / sqrt(len2)) : fallback;
}

// p moved onto the plane through `anchor` with unit normal n.
vec3r project_to_plane(vec3r p, vec3r anchor, vec3r n) {
    precise real off = dot(p - anchor, n);
    return p - off * n;
}

bool intersect_plane(Ray ray, vec3r plane_normal, real dist, real t_min,
                     out real t, out vec3r normal, out vec3r point) {
    normal = plane_normal;
    t = INF;
    point = vec3r(0.0);
    real denom = dot(plane_normal, ray.dir);
    if (denom == real(0.0)) return false;
    t = (dist - dot(plane_normal, ray.origin)) / denom;
    if (!(t > t_min)) return false;
    point = project_to_plane(ray.origin + t * ray.dir, dist * plane_normal, plane_normal);
    return true;
}

// "Nearest valid" (scene-format.md §2): t_near if it is past t_min, else t_far if it is.
bool pick_root(real t_near, real t_far, real t_min, out real t) {
    t = t_near > t_min ? t_near : t_far;
    return t > t_min;
}

// The sphere's hit point and normal from t: re-projected onto the sphere.
void sphere_surface(Ray ray, vec3r center, real radius, real t, out vec3r normal,
                    out vec3r point) {
    normal = safe_normalize(ray.origin + t * ray.dir - center, -ray.dir);
    point = center + radius * normal;
}

// Textbook quadratic: t = -b ± sqrt(b² - ac) with b = f·d (kept to measure the stable form).
bool intersect_sphere_naive(Ray ray, vec3r center, real radius, real t_min,
                            out real t, out vec3r normal, out vec3r point) {
    normal = vec3r(0.0);
    point = vec3r(0.0);
    t = INF;
    vec3r f = ray.origin - center;
    real a = dot(ray.dir, ray.dir);
    real b = dot(f, ray.dir);
    real c = dot(f, f) - radius * radius;
    precise real disc = b * b - a * c;
    if (disc < real(0.0)) return false;
    real s = sqrt(disc);
    if (!pick_root((-b - s) / a, (-b + s) / a, t_min, t)) return false;
    sphere_surface(ray, center, radius, t, normal, point);
    return true;
}

// Haines et al., Ray Tracing Gems ch. 7: the discriminant from the perpendicular distance keeps
// r's bits for far spheres, and q = b' + sign(b')·sqrt(aΔ) avoids cancellation in the near root.
bool intersect_sphere_stable(Ray ray, vec3r center, real radius, real t_min,
                             out real t, out vec3r normal, out vec3r point) {
    normal = vec3r(0.0);
    point = vec3r(0.0);
    t = INF;
    vec3r f = ray.origin - center;
    real a = dot(ray.dir, ray.dir);
    real b = -dot(f, ray.dir);
    vec3r perp = f + (b / a) * ray.dir;
    precise real delta = radius * radius - dot(perp, perp);
    if (delta < real(0.0)) return false;
    real c = dot(f, f) - radius * radius;
    real q = b + (b >= real(0.0) ? real(1.0) : real(-1.0)) * sqrt(a * delta);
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
    if (!pick_root(min(t0, t1), max(t0, t1), t_min, t)) return false;
    sphere_surface(ray, center, radius, t, normal, point);
    return true;
}

// Möller–Trumbore: t, u, v by Cramer's rule.
bool intersect_triangle_algebraic(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min,
                                  out real t, out vec3r normal, out vec3r point) {
    t = INF;
    point = vec3r(0.0);
    vec3r e1 = v1 - v0;
    vec3r e2 = v2 - v0;
    normal = safe_normalize(cross(e1, e2), -ray.dir);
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
    t = dot(e2, q) * inv_det;
    if (!(t > t_min)) return false;
    point = project_to_plane(ray.origin + t * ray.dir, v0, normal);
    return true;
}

// Plane first, then the inside test by the signs of the three signed areas.
bool intersect_triangle_geometric(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min,
                                  out real t, out vec3r normal, out vec3r point) {
    t = INF;
    point = vec3r(0.0);
    vec3r n = cross(v1 - v0, v2 - v0);
    normal = safe_normalize(n, -ray.dir);
    real denom = dot(n, ray.dir);
    if (denom == real(0.0)) return false;
    t = dot(n, v0 - ray.origin) / denom;
    if (!(t > t_min)) return false;
    vec3r p = ray.origin + t * ray.dir;
    if (dot(cross(v1 - v0, p - v0), n) < real(0.0)) return false;
    if (dot(cross(v2 - v1, p - v1), n) < real(0.0)) return false;
    if (dot(cross(v0 - v2, p - v2), n) < real(0.0)) return false;
    point = project_to_plane(p, v0, normal);
    return true;
}

// Woop, Benthin and Wald, JCGT 2(1) 2013 (as pbrt-v4's IntersectTriangle): translate to the ray
// origin, permute so the ray's largest component is z, shear, evaluate edge functions. A point
// on a shared edge gets e = 0 in both triangles and is inside both, so no ray escapes a closed
// mesh. (pbrt re-evaluates zero edges in double; not every Vulkan device has doubles, and the
// zero-inclusive test is already watertight.)
bool intersect_triangle_watertight(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min,
                                   out real t, out vec3r normal, out vec3r point) {
    t = INF;
    point = vec3r(0.0);
    normal = safe_normalize(cross(v1 - v0, v2 - v0), -ray.dir);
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
    real sz = real(1.0) / d.z;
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
    real z0 = p0.z * sz;
    real z1 = p1.z * sz;
    real z2 = p2.z * sz;
    real t_scaled = e0 * z0 + e1 * z1 + e2 * z2;
    t = t_scaled / det;
    if (!(t > t_min)) return false;
    point = (e0 * v0 + e1 * v1 + e2 * v2) / det;
    return true;
}

// Slabs, one axis at a time; an axis the ray runs parallel to only tests the origin.
bool intersect_box(Ray ray, vec3r lo, vec3r hi, real t_min,
                   out real t, out vec3r normal, out vec3r point) {
    t = INF;
    normal = vec3r(0.0);
    point = vec3r(0.0);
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
    int axis;
    if (t_near > t_min) {
        t = t_near;
        axis = near_axis;
        normal[axis] = ray.dir[axis] > real(0.0) ? real(-1.0) : real(1.0);
    } else if (t_far > t_min) {
        t = t_far;
        axis = far_axis;
        normal[axis] = ray.dir[axis] > real(0.0) ? real(1.0) : real(-1.0);
    } else {
        return false;
    }
    // On the face, the face's coordinate exactly.
    point = ray.origin + t * ray.dir;
    point[axis] = normal[axis] > real(0.0) ? hi[axis] : lo[axis];
    return true;
}

// A disc (a cap) of the given centre, normal and radius.
bool intersect_disc(Ray ray, vec3r center, vec3r disc_normal, real radius, real t_min,
                    out real t, out vec3r point) {
    t = INF;
    point = vec3r(0.0);
    real denom = dot(disc_normal, ray.dir);
    if (denom == real(0.0)) return false;
    t = dot(disc_normal, center - ray.origin) / denom;
    if (!(t > t_min)) return false;
    point = project_to_plane(ray.origin + t * ray.dir, center, disc_normal);
    vec3r r = point - center;
    return dot(r, r) <= radius * radius;
}

// Capped cylinder: the open side between the two cap planes, plus both caps. Both side roots
// are tested against the height range; a ray parallel to the axis (a = 0) can only hit the caps.
bool intersect_cylinder(Ray ray, vec3r bottom, vec3r top, real radius, real t_min,
                        out real t, out vec3r normal, out vec3r point) {
    t = INF;
    normal = vec3r(0.0);
    point = vec3r(0.0);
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
    precise real disc = b * b - a * c;
    if (a > real(0.0) && disc >= real(0.0)) {
        // The q form: no cancellation in the smaller root, nor when a is tiny (nearly parallel).
        real q = -b - (b >= real(0.0) ? real(1.0) : real(-1.0)) * sqrt(disc);
        real roots[2] = real[2](q / a, q != real(0.0) ? c / q : real(0.0));
        for (int k = 0; k < 2; k++) {
            real tc = roots[k];
            real h = o_a + tc * d_a;
            if (tc > t_min && tc < t && h >= real(0.0) && h <= height) {
                t = tc;
                normal = safe_normalize(o_p + tc * d_p, -d_p);
                // On the side: at height h on the axis, exactly radius away from it.
                point = bottom + h * axis + radius * normal;
                found = true;
            }
        }
    }
    real tc;
    vec3r pc;
    if (intersect_disc(ray, bottom, -axis, radius, t_min, tc, pc) && tc < t) {
        t = tc;
        normal = -axis;
        point = pc;
        found = true;
    }
    if (intersect_disc(ray, top, axis, radius, t_min, tc, pc) && tc < t) {
        t = tc;
        normal = axis;
        point = pc;
        found = true;
    }
    return found;
}

// Outward normal of a cone side at E = P - apex: normalize(E - |E|/cos(alpha) * axis), with the
// axis pointing from the apex to the base. At the apex itself it points away from the base.
vec3r cone_normal(vec3r e, vec3r axis, real cos_alpha) {
    real len = length(e);
    if (len == real(0.0)) return -axis;
    return safe_normalize(e - (len / cos_alpha) * axis, -axis);
}

// Capped cone: the open side from apex to base (one nappe), plus the base cap. Both roots are
// tested against the height range, which also rejects the mirrored nappe.
bool intersect_cone(Ray ray, vec3r base, vec3r apex, real radius, real t_min,
                    out real t, out vec3r normal, out vec3r point) {
    t = INF;
    normal = vec3r(0.0);
    point = vec3r(0.0);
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
        precise real disc = b * b - a * c;
        if (disc >= real(0.0)) {
            // The q form: no cancellation in the smaller root, nor when a is tiny.
            real q = -b - (b >= real(0.0) ? real(1.0) : real(-1.0)) * sqrt(disc);
            roots[0] = q / a;
            roots[1] = q != real(0.0) ? c / q : real(0.0);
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
            point = ray.origin + tc * ray.dir;
            found = true;
        }
    }
    real tc;
    vec3r pc;
    if (intersect_disc(ray, base, axis, radius, t_min, tc, pc) && tc < t) {
        t = tc;
        normal = axis;
        point = pc;
        found = true;
    }
    return found;
}

// The ray restarted at the point of its line nearest `center`, so quadrics far from the origin
// are solved with small coordinates (numerics.md, "Cylinders and cones"); t_shift is added back.
Ray shifted_ray(Ray ray, vec3r center, out real t_shift) {
    t_shift = dot(center - ray.origin, ray.dir) / dot(ray.dir, ray.dir);
    return Ray(ray.origin + t_shift * ray.dir, ray.dir);
}

bool intersect_cylinder_shifted(Ray ray, vec3r bottom, vec3r top, real radius, real t_min,
                                out real t, out vec3r normal, out vec3r point) {
    real t_shift;
    Ray near_ray = shifted_ray(ray, real(0.5) * (bottom + top), t_shift);
    bool hit = intersect_cylinder(near_ray, bottom, top, radius, t_min - t_shift, t, normal, point);
    t += t_shift;
    return hit;
}

bool intersect_cone_shifted(Ray ray, vec3r base, vec3r apex, real radius, real t_min,
                            out real t, out vec3r normal, out vec3r point) {
    real t_shift;
    Ray near_ray = shifted_ray(ray, real(0.5) * (base + apex), t_shift);
    bool hit = intersect_cone(near_ray, base, apex, radius, t_min - t_shift, t, normal, point);
    t += t_shift;
    return hit;
}
