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

// The scene's soft-shadow settings (k = 0 where the pipeline has no soft shadows).
LightSampling scene_light_sampling() {
    // Specialisation constants only as plain conditions: naga 31 cannot parse `!HAS_...`.
    uint k = 0u;
    if (HAS_SOFT_SHADOWS) k = globals.shadow_samples;
    return LightSampling(real(globals.shadow_radius), globals.shadow_pattern, k);
}

// Shadow rays per light: one to its centre for hard shadows, k x k for soft ones.
uint shadow_samples(LightSampling soft) {
    return soft.k == 0u ? 1u : soft.k * soft.k;
}

// Where shadow rays from surface s towards a light at light_pos start: off the side that faces
// the light (s.normal faces the viewer).
vec3r shadow_origin(Surface s, vec3r light_pos) {
    vec3r side = dot(s.normal, light_pos - s.point) >= real(0.0) ? s.normal : -s.normal;
    return spawn_origin(s.point, side, s.err);
}

// The point shadow ray s aims at: the light's centre for hard shadows, else light_sample_point
// (drawn from `key`; `axis` points from the surface to the light).
vec3r shadow_target(vec3r light_pos, vec3r axis, LightSampling soft, uint s, RandomKey key) {
    if (soft.k == 0u) return light_pos;
    return light_sample_point(light_pos, axis, soft, s, key);
}

// The shadow query from origin towards target: anything with t in (t_min, (1 − SHADOW_EPSILON)
// of the way there blocks it, so a light on a surface is not hidden by that surface. False when
// the target is at the origin itself: unblocked, nothing to ask.
bool shadow_query(vec3r origin, vec3r target, real t_min, out Query q) {
    vec3r to_target = target - origin;
    real dist = length(to_target);
    q = Query(Ray(origin, to_target), t_min, real(0.0), true);
    if (dist == real(0.0)) return false;
    q = Query(Ray(origin, to_target / dist), t_min, dist * (real(1.0) - SHADOW_EPSILON), true);
    return true;
}

// The unblocked fraction of a light whose `unblocked` of `samples` shadow rays met nothing.
real light_visibility(uint unblocked, uint samples) {
    return real(unblocked) / real(samples);
}
