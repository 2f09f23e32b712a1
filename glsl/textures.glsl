// Procedural textures (scene-format.md §2 "Checkerboard", "Special"); mirrored in
// src/reference/textures.rs.

// CHECKER_DARK: dark checker tiles keep this share of the material colour. CHECKER_OFFSET (both
// in codes.glsl, from src/layout.rs) is added (in tile units) before floor(): a face lying
// exactly on a tile boundary then falls wholly on one side instead of speckling with the rounding
// of each hit point. 1e-3 tile is far above the f32 rounding of hit coordinates up to ~1e3 tiles
// from the origin (~6e-5 tile) and far below anything visible.

// A unit vector orthogonal to n: the plane's local x axis (with n as z). Fixed rule, so every
// backend builds the same frame.
vec3r plane_axis(vec3r n) {
    vec3r helper = abs(n.x) < PLANE_AXIS_SWITCH ? vec3r(1.0, 0.0, 0.0) : vec3r(0.0, 1.0, 0.0);
    return unit(cross(helper, n));
}

// 1 on light tiles, CHECKER_DARK on dark ones. Planes get a 2-D checker in their own frame,
// everything else the 3-D parity of floor(x) + floor(y) + floor(z).
real checker_factor(vec3r p, vec3r n, bool on_plane, real size) {
    vec3r q = p / size;
    real sum;
    if (on_plane) {
        vec3r ax = plane_axis(n);
        vec3r ay = cross(n, ax);
        sum = floor(dot(q, ax) + CHECKER_OFFSET) + floor(dot(q, ay) + CHECKER_OFFSET);
    } else {
        sum = floor(q.x + CHECKER_OFFSET) + floor(q.y + CHECKER_OFFSET) + floor(q.z + CHECKER_OFFSET);
    }
    // Parity in floating point: exact while |sum| < 2^24.
    real parity = sum - real(2.0) * floor(sum * real(0.5));
    return parity == real(0.0) ? real(1.0) : CHECKER_DARK;
}

// Ken Perlin's reference permutation ("Improving Noise", SIGGRAPH 2002) lives in the storage
// buffer `perm_table` (bindings.glsl), uploaded from src/reference/textures.rs PERM: as a GLSL
// const array llvmpipe rebuilt it in every invocation, which made the whole kernel 7x slower.
uint perm(uint i) {
    return perm_table[i & 255u];
}

real fade(real t) {
    return t * t * t * (t * (t * real(6.0) - real(15.0)) + real(10.0));
}

real lerp(real t, real a, real b) {
    return a + t * (b - a);
}

// The 12 gradient directions (±1,±1,0), (±1,0,±1), (0,±1,±1), four of them twice (h & 15).
real grad(uint hash, real x, real y, real z) {
    uint h = hash & 15u;
    real u = h < 8u ? x : y;
    real v = h < 4u ? y : ((h == 12u || h == 14u) ? x : z);
    return ((h & 1u) == 0u ? u : -u) + ((h & 2u) == 0u ? v : -v);
}

// x mod 256 in [0, 256] (closed: a tiny negative x rounds up to 256 exactly; the lattice lookup
// wraps it): the noise has period 256, and wrapping first keeps the fraction exact far from the
// origin (the subtraction is exact in binary floating point).
real wrap256(real x) {
    return x - real(256.0) * floor(x / real(256.0));
}

real perlin_noise(vec3r p) {
    real x = wrap256(p.x);
    real y = wrap256(p.y);
    real z = wrap256(p.z);
    uint xi = uint(floor(x)) & 255u;
    uint yi = uint(floor(y)) & 255u;
    uint zi = uint(floor(z)) & 255u;
    x -= floor(x);
    y -= floor(y);
    z -= floor(z);
    real u = fade(x);
    real v = fade(y);
    real w = fade(z);
    uint a = perm(xi) + yi;
    uint aa = perm(a) + zi;
    uint ab = perm(a + 1u) + zi;
    uint b = perm(xi + 1u) + yi;
    uint ba = perm(b) + zi;
    uint bb = perm(b + 1u) + zi;
    return lerp(w, lerp(v, lerp(u, grad(perm(aa), x, y, z), grad(perm(ba), x - real(1.0), y, z)),
                           lerp(u, grad(perm(ab), x, y - real(1.0), z),
                                   grad(perm(bb), x - real(1.0), y - real(1.0), z))),
                   lerp(v, lerp(u, grad(perm(aa + 1u), x, y, z - real(1.0)),
                                   grad(perm(ba + 1u), x - real(1.0), y, z - real(1.0))),
                           lerp(u, grad(perm(ab + 1u), x, y - real(1.0), z - real(1.0)),
                                   grad(perm(bb + 1u), x - real(1.0), y - real(1.0), z - real(1.0)))));
}

// Fractal sum of `octaves` octaves, each at twice the frequency and half the amplitude, normalised
// back to about [-1, 1]; the colour is scaled by 0.5 + 0.5 * that, clamped to [0, 1].
real perlin_factor(vec3r p, real frequency, uint octaves) {
    real sum = real(0.0);
    real amplitude = real(1.0);
    real norm = real(0.0);
    real f = frequency;
    for (uint i = 0u; i < octaves; i++) {
        if (!loop_step(1u)) break;
        sum += amplitude * perlin_noise(p * f);
        norm += amplitude;
        amplitude *= real(0.5);
        f *= real(2.0);
    }
    return select_min(select_max(real(0.5) + real(0.5) * sum / norm, real(0.0)), real(1.0));
}
