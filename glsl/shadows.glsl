// Hard and soft shadows (scene-format.md §2 "Soft shadows"); mirrored in src/reference/shadows.rs.

// Shadow sample s (of k x k) around a light centred at `center`, seen along `axis` (unit, from the
// shaded point to the light). grid/jittered: a square of side 2·radius facing the point, cell
// centres or one uniform point per cell. sphereAngles: θ, φ stratified on k x k cells (denser at
// the poles, on purpose). sphereSolidAngle: u = cos φ and θ stratified, uniform on the sphere.
// Random numbers are keyed by (pixel, frame, light_key, 2s or 2s + 1).
vec3r light_sample_point(vec3r center, vec3r axis, real radius, uint pattern, uint k, uint s,
                         uint pixel, uint frame, uint light_key) {
    uint i = s % k;
    uint j = s / k;
    real kf = real(k);
    real r1 = random01(pixel, frame, light_key, 2u * s);
    real r2 = random01(pixel, frame, light_key, 2u * s + 1u);
    if (pattern == PATTERN_GRID || pattern == PATTERN_JITTERED) {
        real a = pattern == PATTERN_GRID ? real(0.5) : r1;
        real b = pattern == PATTERN_GRID ? real(0.5) : r2;
        real u = ((real(i) + a) / kf * real(2.0) - real(1.0)) * radius;
        real v = ((real(j) + b) / kf * real(2.0) - real(1.0)) * radius;
        vec3r ax = plane_axis(axis);
        vec3r ay = cross(axis, ax);
        return center + u * ax + v * ay;
    }
    real theta = real(2.0) * PI * (real(i) + r1) / kf;
    // GLSL has no double sin/cos: trigonometry is float in every kernel.
    real ct = real(cos(float(theta)));
    real st = real(sin(float(theta)));
    vec3r offset;
    if (pattern == PATTERN_SPHERE_ANGLES) {
        real phi = PI * (real(j) + r2) / kf;
        real sp = real(sin(float(phi)));
        offset = vec3r(sp * ct, sp * st, real(cos(float(phi))));
    } else {
        real u = (real(j) + r2) / kf * real(2.0) - real(1.0);
        real rho = sqrt(select_max(real(1.0) - u * u, real(0.0)));
        offset = vec3r(rho * ct, rho * st, u);
    }
    return center + radius * offset;
}

// Whether nothing lies between origin and (1 − SHADOW_EPSILON) of the way to target, so a light
// on a surface is not hidden by that surface; a target at the origin itself is unblocked.
bool sample_unblocked(vec3r origin, vec3r target, real t_min) {
    vec3r to_target = target - origin;
    real dist = length(to_target);
    if (dist == real(0.0)) return true;
    real reach = dist * (real(1.0) - SHADOW_EPSILON);
    return !occluded(Ray(origin, to_target / dist), t_min, reach);
}

// The unblocked fraction of the light seen from the surface point p with normal n (facing the
// viewer): one ray to its centre for hard shadows, k x k rays to its samples for soft ones.
real light_visibility(vec3r p, vec3r n, real err, vec3r light_pos, real eps, uint pixel, uint light_key) {
    uint k = globals.shadow_samples;
    vec3r side = dot(n, light_pos - p) >= real(0.0) ? n : -n;
    vec3r origin = spawn_origin(p, side, err);
    real t_min = spawn_t_min(eps);
    // Specialisation constants only as plain conditions: naga 31 cannot parse `!HAS_...`.
    bool soft = false;
    if (HAS_SOFT_SHADOWS) soft = k != 0u;
    if (!soft) return sample_unblocked(origin, light_pos, t_min) ? real(1.0) : real(0.0);
    // A light at p itself has no direction: any axis serves, n is at hand.
    vec3r axis = safe_normalize(light_pos - p, n);
    uint unblocked = 0u;
    for (uint s = 0u; s < k * k; s++) {
        if (!loop_step(1u)) break;
        vec3r q = light_sample_point(light_pos, axis, real(globals.shadow_radius), globals.shadow_pattern,
                                     k, s, pixel, push.frame, light_key);
        if (sample_unblocked(origin, q, t_min)) unblocked++;
    }
    return real(unblocked) / real(k * k);
}
