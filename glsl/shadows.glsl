// Hard and soft shadows (scene-format.md §2 "Soft shadows"); mirrored in src/reference/shadows.rs.

// A scene's soft-shadow settings (twin: src/reference/shadows.rs `LightSampling`): k x k samples
// (k = 0: hard shadows) on a light of this radius, in this pattern.
struct LightSampling { real radius; uint pattern; uint k; };

// Shadow sample s (of k x k) around a light centred at `center`, seen along `axis` (unit, from the
// shaded point to the light). grid/jittered: a square of side 2·radius facing the point, cell
// centres or one uniform point per cell. sphereAngles: θ, φ stratified on k x k cells (denser at
// the poles, on purpose). sphereSolidAngle: u = cos φ and θ stratified, uniform on the sphere.
// Random numbers are drawn from `key` at indices 2s and 2s + 1.
vec3r light_sample_point(vec3r center, vec3r axis, LightSampling soft, uint s, RandomKey key) {
    uint i = s % soft.k;
    uint j = s / soft.k;
    real kf = real(soft.k);
    real r1 = random01(key.pixel, key.frame, key.stream, 2u * s);
    real r2 = random01(key.pixel, key.frame, key.stream, 2u * s + 1u);
    if (soft.pattern == PATTERN_GRID || soft.pattern == PATTERN_JITTERED) {
        real a = soft.pattern == PATTERN_GRID ? real(0.5) : r1;
        real b = soft.pattern == PATTERN_GRID ? real(0.5) : r2;
        real u = ((real(i) + a) / kf * real(2.0) - real(1.0)) * soft.radius;
        real v = ((real(j) + b) / kf * real(2.0) - real(1.0)) * soft.radius;
        vec3r ax = plane_axis(axis);
        vec3r ay = cross(axis, ax);
        return center + u * ax + v * ay;
    }
    real theta = real(2.0) * PI * (real(i) + r1) / kf;
    // GLSL has no double sin/cos: trigonometry is float in every kernel.
    real ct = real(cos(float(theta)));
    real st = real(sin(float(theta)));
    vec3r offset;
    if (soft.pattern == PATTERN_SPHERE_ANGLES) {
        real phi = PI * (real(j) + r2) / kf;
        real sp = real(sin(float(phi)));
        offset = vec3r(sp * ct, sp * st, real(cos(float(phi))));
    } else {
        real u = (real(j) + r2) / kf * real(2.0) - real(1.0);
        real rho = sqrt(select_max(real(1.0) - u * u, real(0.0)));
        offset = vec3r(rho * ct, rho * st, u);
    }
    return center + soft.radius * offset;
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

// The unblocked fraction of the light seen from surface s (its normal facing the viewer): one ray
// to its centre for hard shadows, k x k rays to its samples (drawn from `key`) for soft ones.
real light_visibility(Surface s, vec3r light_pos, RandomKey key) {
    LightSampling soft = LightSampling(real(globals.shadow_radius), globals.shadow_pattern, globals.shadow_samples);
    vec3r side = dot(s.normal, light_pos - s.point) >= real(0.0) ? s.normal : -s.normal;
    vec3r origin = spawn_origin(s.point, side, s.err);
    real t_min = spawn_t_min(real(globals.eps));
    // Specialisation constants only as plain conditions: naga 31 cannot parse `!HAS_...`.
    bool is_soft = false;
    if (HAS_SOFT_SHADOWS) is_soft = soft.k != 0u;
    if (!is_soft) return sample_unblocked(origin, light_pos, t_min) ? real(1.0) : real(0.0);
    // A light at p itself has no direction: any axis serves, n is at hand.
    vec3r axis = safe_normalize(light_pos - s.point, s.normal);
    uint unblocked = 0u;
    for (uint i = 0u; i < soft.k * soft.k; i++) {
        if (!loop_step(1u)) break;
        if (sample_unblocked(origin, light_sample_point(light_pos, axis, soft, i, key), t_min)) unblocked++;
    }
    return real(unblocked) / real(soft.k * soft.k);
}
