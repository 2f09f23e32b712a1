// The cylinder (Cylinder): its intersector(s), its record's hit and its magnitude; included
// through shape_dispatch.glsl (generated from the kind table, src/shape_table.rs). Mirrored in
// src/reference/shapes/cylinder.rs.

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

bool intersect_cylinder_shifted(Ray ray, vec3r bottom, vec3r top, real radius, real t_min, out SurfaceHit hit) {
    real t_shift;
    Ray solve_ray = near_ray(ray, real(0.5) * (bottom + top), capped_reach2(top - bottom, radius), t_shift);
    bool found = intersect_cylinder(solve_ray, bottom, top, radius, t_min - t_shift, hit);
    hit.t += t_shift;
    return found;
}

// The record's hit (dispatched by hit_cylinder, generated from the kind table).
bool hit(Cylinder c, Ray ray, real t_min, out SurfaceHit h) {
    vec3r b0 = vec3r(c.bottom);
    vec3r b1 = vec3r(c.top);
    return QUADRIC_SHIFT ? intersect_cylinder_shifted(ray, b0, b1, real(c.radius), t_min, h)
                         : intersect_cylinder(ray, b0, b1, real(c.radius), t_min, h);
}

// `m` plus the ends' and the radius's magnitude (scene_hit.glsl's hit_magnitude).
vec3r magnitude(Cylinder c, vec3r m) {
    return m + abs(vec3r(c.bottom)) + abs(vec3r(c.top)) + vec3r(real(c.radius));
}
