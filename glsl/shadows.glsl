// Hard and soft shadows (scene-format.md §2 "Soft shadows"); mirrored in src/reference/shadows.rs.

const real PI = real(3.14159265358979323846);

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
        real rho = sqrt(max(real(1.0) - u * u, real(0.0)));
        offset = vec3r(rho * ct, rho * st, u);
    }
    return center + radius * offset;
}

// The unblocked fraction of the light seen from the surface point p with normal n (facing the
// viewer): one ray to its centre for hard shadows, k x k rays to its samples for soft ones. A ray
// is blocked by any hit between its start and the light.
real light_visibility(vec3r p, vec3r n, vec3r light_pos, real eps, uint pixel, uint light_key) {
    uint k = globals.shadow_samples;
    vec3r side = dot(n, light_pos - p) >= real(0.0) ? n : -n;
    vec3r origin = spawn_origin(p, side);
    real t_min = spawn_t_min(eps);
    if (k == 0u) {
        vec3r to_light = light_pos - origin;
        real dist = length(to_light);
        if (dist == real(0.0)) return real(1.0);
        return intersect_scene(Ray(origin, to_light / dist), t_min, dist).object == NO_OBJECT
            ? real(1.0) : real(0.0);
    }
    vec3r axis = normalize(light_pos - p);
    uint unblocked = 0u;
    for (uint s = 0u; s < k * k; s++) {
        vec3r q = light_sample_point(light_pos, axis, real(globals.shadow_radius), globals.shadow_pattern,
                                     k, s, pixel, push.frame, light_key);
        vec3r to_sample = q - origin;
        real d = length(to_sample);
        if (d == real(0.0) || intersect_scene(Ray(origin, to_sample / d), t_min, d).object == NO_OBJECT)
            unblocked++;
    }
    return real(unblocked) / real(k * k);
}
