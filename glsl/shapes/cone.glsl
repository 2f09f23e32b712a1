// The cone (Cone): its intersector(s), its record's hit and its magnitude; included
// through shape_dispatch.glsl (generated from the kind table, src/shape_table.rs). Mirrored in
// src/reference/shapes/cone.rs.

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

// The record's hit (dispatched by hit_cone, generated from the kind table).
bool hit(Cone c, Ray ray, real t_min, out SurfaceHit h) {
    vec3r b0 = vec3r(c.bottom);
    vec3r b1 = vec3r(c.top);
    return QUADRIC_SHIFT ? intersect_cone_shifted(ray, b0, b1, real(c.radius), t_min, h)
                         : intersect_cone(ray, b0, b1, real(c.radius), t_min, h);
}

// `m` plus the base's, the apex's and the radius's magnitude (scene_hit.glsl's hit_magnitude).
vec3r magnitude(Cone c, vec3r m) {
    return m + abs(vec3r(c.bottom)) + abs(vec3r(c.top)) + vec3r(real(c.radius));
}
