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
