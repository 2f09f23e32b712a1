// Ray-primitive intersectors. Pure functions of the ray and the primitive's parameters, shared by
// the render and probe kernels; mirrored one-to-one in src/reference/shapes.rs.
// Each returns whether there is a hit with t > t_min (scene-format.md §2) and, through `hit`, the
// nearest one (a SurfaceHit, as the twin's Option<SurfaceHit>): its t, the outward geometric normal
// (never turned towards the ray here), and the hit point recomputed from the surface (projected
// onto it) rather than o + t·d, whose rounding grows with t: secondary rays start from it
// (numerics.md, "Self-intersection").

// +1 for x >= 0 (zero included), else -1: GLSL's sign() gives 0 at 0, which the q forms of the
// quadratics below cannot use.
real sign_of(real x) {
    return x >= real(0.0) ? real(1.0) : real(-1.0);
}

// normalize(v), or `fallback` where v is zero (or too small to square): never NaN. A sphere
// smaller than the coordinates' ulp, or a needle triangle, can produce such a v.
vec3r safe_normalize(vec3r v, vec3r fallback) {
    real len2 = dot(v, v);
    return len2 > real(0.0) ? v / sqrt(len2) : fallback;
}

// p moved onto the plane through `anchor` with unit normal n.
vec3r project_to_plane(vec3r p, vec3r anchor, vec3r n) {
    precise real off = dot(p - anchor, n);
    return p - off * n;
}

// The one t formula of every planar face (planes, triangles in all three tests, caps; box faces
// evaluate the same expression on their axis normal): coplanar faces of different primitives
// then get the same t to the bit, and the tie rule of consider_hit decides between them. Zero
// or NaN where the ray runs in the plane; callers test the denominator or t > t_min.
real plane_t(vec3r n, vec3r anchor, Ray ray) {
    return dot(n, anchor - ray.origin) / dot(n, ray.dir);
}

bool intersect_plane(Ray ray, vec3r plane_normal, real dist, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, plane_normal, vec3r(0.0));
    real denom = dot(plane_normal, ray.dir);
    if (denom == real(0.0)) return false;
    hit.t = plane_t(plane_normal, dist * plane_normal, ray);
    if (!(hit.t > t_min)) return false;
    hit.point = project_to_plane(ray.origin + hit.t * ray.dir, dist * plane_normal, plane_normal);
    return true;
}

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

// Möller–Trumbore: t, u, v by Cramer's rule.
bool intersect_triangle_algebraic(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    vec3r e1 = v1 - v0;
    vec3r e2 = v2 - v0;
    hit.normal = safe_normalize(cross(e1, e2), -ray.dir);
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
    hit.t = plane_t(hit.normal, v0, ray);
    if (!(hit.t > t_min)) return false;
    hit.point = project_to_plane(ray.origin + hit.t * ray.dir, v0, hit.normal);
    return true;
}

// Plane first, then the inside test by the signs of the three signed areas.
bool intersect_triangle_geometric(Ray ray, vec3r v0, vec3r v1, vec3r v2, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    vec3r n = cross(v1 - v0, v2 - v0);
    hit.normal = safe_normalize(n, -ray.dir);
    real denom = dot(n, ray.dir);
    if (denom == real(0.0)) return false;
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
    hit.normal = safe_normalize(cross(v1 - v0, v2 - v0), -ray.dir);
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
    hit.t = plane_t(hit.normal, v0, ray);
    if (!(hit.t > t_min)) return false;
    hit.point = (e0 * v0 + e1 * v1 + e2 * v2) / det;
    return true;
}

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

// A disc (a cap) of the given centre, normal and radius.
bool intersect_disc(Ray ray, vec3r center, vec3r disc_normal, real radius, real t_min,
                    out SurfaceHit hit) {
    hit = SurfaceHit(INF, disc_normal, vec3r(0.0));
    real denom = dot(disc_normal, ray.dir);
    if (denom == real(0.0)) return false;
    hit.t = plane_t(disc_normal, center, ray);
    if (!(hit.t > t_min)) return false;
    hit.point = project_to_plane(ray.origin + hit.t * ray.dir, center, disc_normal);
    vec3r r = hit.point - center;
    real d2 = dot(r, r);
    if (d2 <= radius * radius) return true;
    // The cap reaches past its rim by CAP_OVERLAP_ULPS units of roundoff of the coordinates along
    // the radial direction, so it overlaps the side by more than either test rounds: a ray
    // through the rim edge meets one of them (the nearer wins), as zero edge values are inside
    // both neighbours of a watertight mesh; in f32 the two tests left a gap there. The lip is a
    // quarter of the spawn offset a side hit there gets, so rays leaving the side miss it.
    real len = sqrt(d2);
    real lip = CAP_OVERLAP_ULPS * UNIT_ROUNDOFF * dot(abs(r / len), abs(hit.point) + abs(center));
    return len <= radius + lip;
}

// Roots of a t² + 2 b t + c = 0 given disc = b² − ac ≥ 0, in the q form: no cancellation in the
// smaller root, nor when a is tiny (a ray nearly parallel to the axis or a generator).
real[2] q_roots(real a, real b, real disc, real c) {
    real q = -b - sign_of(b) * sqrt(disc);
    return real[2](q / a, q != real(0.0) ? c / q : real(0.0));
}

// A ray in a cylinder's or cone's own frame: the unit axis from `start` to `end` and its
// length, and the ray's origin (taken from `start`) and direction split into their parts along
// the axis (o_a, d_a) and across it (o_p, d_p).
struct AxialRay { vec3r axis; real height; real o_a; real d_a; vec3r o_p; vec3r d_p; };

AxialRay axial_ray(Ray ray, vec3r start, vec3r end) {
    AxialRay f;
    vec3r axis_v = end - start;
    f.height = length(axis_v);
    f.axis = axis_v / f.height;
    vec3r o = ray.origin - start;
    f.d_a = dot(ray.dir, f.axis);
    f.o_a = dot(o, f.axis);
    f.d_p = ray.dir - f.d_a * f.axis;
    f.o_p = o - f.o_a * f.axis;
    return f;
}

// Capped cylinder: the open side between the two cap planes, plus both caps. The side is solved
// in the cylinder's own frame (axial and perpendicular parts from the bottom centre) with the
// perpendicular-distance discriminant (pbrt-v4's Cylinder::BasicIntersect): b² − ac = a·(r − ℓ)(r + ℓ)
// with ℓ the distance of the ray's projected line from the axis, and c = (|o⊥| − r)(|o⊥| + r), so
// neither loses r's bits for a far ray nor the sign of c for an origin just off the wall. Both
// roots are tested against the height range; a ray parallel to the axis (a = 0) only hits caps.
bool intersect_cylinder(Ray ray, vec3r bottom, vec3r top, real radius, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    bool found = false;
    AxialRay f = axial_ray(ray, bottom, top);
    real a = dot(f.d_p, f.d_p);
    if (a > real(0.0)) {
        real b = dot(f.d_p, f.o_p);
        vec3r perp = f.o_p - (b / a) * f.d_p;
        real ell = length(perp);
        precise real disc = a * ((radius - ell) * (radius + ell));
        if (disc >= real(0.0)) {
            real rho = length(f.o_p);
            precise real c = (rho - radius) * (rho + radius);
            real roots[2] = q_roots(a, b, disc, c);
            for (int k = 0; k < 2; k++) {
                real tc = roots[k];
                real h = f.o_a + tc * f.d_a;
                if (tc > t_min && tc < hit.t && h >= real(0.0) && h <= f.height) {
                    hit.t = tc;
                    hit.normal = safe_normalize(f.o_p + tc * f.d_p, -f.d_p);
                    // On the side: at f.height h on the f.axis, exactly radius away from it.
                    hit.point = bottom + h * f.axis + radius * hit.normal;
                    found = true;
                }
            }
        }
    }
    SurfaceHit cap;
    if (intersect_disc(ray, bottom, -f.axis, radius, t_min, cap) && cap.t < hit.t) {
        hit = cap;
        found = true;
    }
    if (intersect_disc(ray, top, f.axis, radius, t_min, cap) && cap.t < hit.t) {
        hit = cap;
        found = true;
    }
    return found;
}

// The cone side's outward normal and its hit point re-projected onto the surface (as the
// cylinder's is): at axial coordinate h from the apex, exactly slope·h from the axis in the
// direction of the hit's radial part `radial`. The normal is that of ρ − slope·a_x = 0,
// normalize(ρ̂ − slope·axis); at the apex itself (no radial direction) it points away from the base.
void cone_surface(vec3r radial, real h, vec3r apex, vec3r axis, real slope, out vec3r normal,
                  out vec3r point) {
    vec3r out_dir = safe_normalize(radial, -axis);
    normal = safe_normalize(out_dir - slope * axis, -axis);
    point = apex + h * axis + (slope * h) * out_dir;
}

// Capped cone: the open side from apex to base (one nappe), plus the base cap, solved in the
// cone's own frame: with k = radius/height and (a_x, ρ) a point's axial coordinate from the apex
// and its distance from the axis, the side is ρ = k·a_x, i.e. |o⊥ + t·d⊥|² − k²(o_a + t·d_a)² = 0.
// a and c are written as differences of squares factored, (|d⊥| − k·d_a)(|d⊥| + k·d_a) and
// (|o⊥| − k·o_a)(|o⊥| + k·o_a): the expanded c = o_a² − cos²α·|co|² cancels catastrophically on
// slender cones and loses the side of the wall an offset origin is on. The discriminant is the
// cone's perpendicular-distance form: with the moment w = d × co (|w| is the line's distance from
// the apex), b² − ac = k²|w⊥|² − w_a² (Lagrange's identity), factored again, so a ray passing
// near the apex, whose two nappe crossings nearly coincide, keeps its hit. Both roots are tested
// against the height range, which also rejects the mirrored nappe.
bool intersect_cone(Ray ray, vec3r base, vec3r apex, real radius, real t_min, out SurfaceHit hit) {
    hit = SurfaceHit(INF, vec3r(0.0), vec3r(0.0));
    bool found = false;
    AxialRay f = axial_ray(ray, apex, base);
    real slope = radius / f.height;
    vec3r co = ray.origin - apex;
    real d_len = length(f.d_p);
    real o_len = length(f.o_p);
    precise real a = (d_len - slope * f.d_a) * (d_len + slope * f.d_a);
    precise real b = dot(f.d_p, f.o_p) - slope * slope * (f.d_a * f.o_a);
    precise real c = (o_len - slope * f.o_a) * (o_len + slope * f.o_a);
    real roots[2] = real[2](INF, INF);
    if (a != real(0.0)) {
        vec3r w = cross(ray.dir, co);
        real w_a = abs(dot(w, f.axis));
        real w_p = slope * length(w - dot(w, f.axis) * f.axis);
        precise real disc = (w_p - w_a) * (w_p + w_a);
        if (disc >= real(0.0)) {
            roots = q_roots(a, b, disc, c);
        }
    } else if (b != real(0.0)) {
        // The ray runs parallel to a generator: the quadratic is linear.
        roots[0] = -c / (real(2.0) * b);
    }
    for (int k = 0; k < 2; k++) {
        real tc = roots[k];
        real h = f.o_a + tc * f.d_a;
        if (tc > t_min && tc < hit.t && h >= real(0.0) && h <= f.height) {
            hit.t = tc;
            cone_surface(f.o_p + tc * f.d_p, h, apex, f.axis, slope, hit.normal, hit.point);
            found = true;
        }
    }
    SurfaceHit cap;
    if (intersect_disc(ray, base, f.axis, radius, t_min, cap) && cap.t < hit.t) {
        hit = cap;
        found = true;
    }
    return found;
}

// Far origins are restarted at the point of their line nearest the shape's centre, so the quadric
// is solved with small coordinates (numerics.md, "Cylinders and cones"); t_shift is added back.
// An origin within the shape's bounding diameter of its centre (reach2 = that diameter squared)
// is left where it is: every spawned ray starts there, and a shifted solve would round its
// self-intersection root (t ≈ 0) to ±ulp(t_shift), which t > 0 accepts. Beyond it every hit has
// t ≥ half the distance to the centre, far above that rounding.
Ray near_ray(Ray ray, vec3r center, real reach2, out real t_shift) {
    vec3r f = center - ray.origin;
    t_shift = real(0.0);
    if (dot(f, f) <= reach2) return ray;
    t_shift = dot(f, ray.dir) / dot(ray.dir, ray.dir);
    return Ray(ray.origin + t_shift * ray.dir, ray.dir);
}

// The squared diameter of the bounding sphere about the midpoint of a cylinder or cone of axis
// `axis_v` (end to end) and cap radius `radius`: |axis_v|² + 4·radius².
real capped_reach2(vec3r axis_v, real radius) {
    return dot(axis_v, axis_v) + real(4.0) * radius * radius;
}

bool intersect_cylinder_shifted(Ray ray, vec3r bottom, vec3r top, real radius, real t_min, out SurfaceHit hit) {
    real t_shift;
    Ray solve_ray = near_ray(ray, real(0.5) * (bottom + top), capped_reach2(top - bottom, radius), t_shift);
    bool found = intersect_cylinder(solve_ray, bottom, top, radius, t_min - t_shift, hit);
    hit.t += t_shift;
    return found;
}

// Where a far ray is restarted for the cone solve: the point of its line closest to the axis,
// moved along the line into the cone's axial range [apex, base] (the point nearest the apex if
// the ray runs along the axis). A hitting ray crosses the side within a local radius of that
// point, so b and c are computed from small numbers there and b² − ac keeps its bits: from a
// point 0.9 away, a 200:1 cone's quadratic cancelled to 3 digits in f32, and a ray passing its
// apex saw both nappes at nearly the same t.
real cone_shift(Ray ray, vec3r base, vec3r apex) {
    AxialRay f = axial_ray(ray, apex, base);
    real dd = dot(f.d_p, f.d_p);
    if (f.d_a == real(0.0)) return dd > real(0.0) ? -dot(f.o_p, f.d_p) / dd : real(0.0);
    real t_apex = -f.o_a / f.d_a;
    real t_base = (f.height - f.o_a) / f.d_a;
    real t_axis = dd > real(0.0) ? -dot(f.o_p, f.d_p) / dd : t_apex;
    return select_min(select_max(t_axis, select_min(t_apex, t_base)), select_max(t_apex, t_base));
}

// Origins within reach are solved where they are, as for the cylinder: a spawned ray's
// self-intersection root would otherwise carry the shift's rounding, which on a slender cone
// grows with |t_shift| along the axis, beyond what the spawn offset along the normal covers.
bool intersect_cone_shifted(Ray ray, vec3r base, vec3r apex, real radius, real t_min, out SurfaceHit hit) {
    real t_shift = real(0.0);
    vec3r f = real(0.5) * (base + apex) - ray.origin;
    if (dot(f, f) > capped_reach2(apex - base, radius)) t_shift = cone_shift(ray, base, apex);
    Ray solve_ray = Ray(ray.origin + t_shift * ray.dir, ray.dir);
    bool found = intersect_cone(solve_ray, base, apex, radius, t_min - t_shift, hit);
    hit.t += t_shift;
    return found;
}
