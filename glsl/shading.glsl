// Local shading (scene-format.md §2 "Light model"): the surface colour and the lights' direct
// contribution; mirrored in src/reference/shading.rs (the bounce directions are in optics.glsl).

// The surface colour at p, with its texture. `n` is the geometric (unflipped) normal, so both
// sides of a plane show the same checker.
vec3r material_color(Material m, vec3r p, vec3r n, uint shape) {
    vec3r c = vec3r(m.color);
    if (HAS_CHECKER) {
        if (m.special == SPECIAL_CHECKERBOARD)
            return c * checker_factor(p, n, shape == SHAPE_PLANE, real(m.checker_size));
    }
    if (HAS_PERLIN) {
        if (m.special == SPECIAL_PERLIN)
            return c * perlin_factor(p, real(m.noise_frequency), m.noise_octaves);
    }
    return c;
}

// One light's direct contribution at a point of normal n, the light at unit direction l and
// distance dist. Mirror and glass surfaces only get the specular term.
vec3r light_contribution(Material m, Light light, vec3r base_color, vec3r n, vec3r l, real dist, vec3r view) {
    if (m.kind == KIND_BASIC) return base_color;
    bool phong_only = m.reflect_type != REFLECT_NONE;
    real attenuation = real(light.attenuate) * dist;
    vec3r radiance = real(light.intensity) * vec3r(light.color) / attenuation;
    vec3r c = vec3r(0.0);
    if (!phong_only) c += base_color * select_max(dot(n, l), real(0.0)) * radiance;
    if (HAS_PHONG) {
        if (m.kind == KIND_PHONG) {
            vec3r r = reflect_dir(-l, n);
            float rv = float(select_max(dot(r, view), real(0.0)));
            // pow has no double overload in GLSL: the highlight is evaluated in float.
            real highlight = rv > 0.0 ? real(pow(rv, m.shininess)) : real(0.0);
            c += vec3r(m.specular) * highlight * radiance;
        }
    }
    return c;
}

// Sum over all lights at surface s seen along `view` by path segment `depth` of `pixel`'s path.
// N·L and the attenuation use the light's centre; soft shadows change only its visibility.
vec3r shade_local(Material m, Surface s, vec3r view, uint pixel, uint depth) {
    vec3r base_color = material_color(m, s.point, s.geometric_normal, s.shape);
    vec3r color = vec3r(0.0);
    for (uint i = 0u; i < globals.num_lights; i++) {
        if (!loop_step(1u)) break;
        Light light = lights[i];
        vec3r to_light = vec3r(light.pos) - s.point;
        real dist = length(to_light);
        // A light exactly at p has no direction to shade with: it adds nothing (never NaN).
        if (dist == real(0.0)) continue;
        vec3r l = to_light / dist;
        real visibility = light_visibility(s, vec3r(light.pos), RandomKey(pixel, push.frame, i | (depth << 16u)));
        if (visibility == real(0.0)) continue;
        color += visibility * light_contribution(m, light, base_color, s.normal, l, dist, view);
    }
    return color;
}
