// Where secondary rays start (numerics.md, "Self-intersection"); mirrored in
// src/reference/spawn.rs. With SPAWN_OFFSET (the default) a new ray leaves from the recomputed
// hit point moved off the surface by a fixed number of ulps (Wächter & Binder, Ray Tracing Gems
// ch. 6) and accepts any t > 0; without it, it leaves from o + t·d and relies on t > eps, as the
// assignment did.

const real SPAWN_ORIGIN = real(1.0 / 32.0);
const real SPAWN_FLOAT_SCALE = real(1.0 / 65536.0);
const real SPAWN_INT_SCALE = real(256.0);

// p moved by `of` units in the last place, away from zero for of > 0.
real add_ulps(real p, int of) {
#ifdef VKRAY_F64
    // naga 31 cannot read unpackDouble2x32, so doubles move their magnitude by of·|p|·2^-52
    // instead (between one half and one ulp per unit, the same scale): p + of·p·2^-52.
    return p + real(of) * p * real(2.220446049250313e-16);
#else
    return intBitsToFloat(floatBitsToInt(p) + of);
#endif
}

// One coordinate moved towards the side n points to.
real offset_coord(real p, real n) {
    int of = int(SPAWN_INT_SCALE * n);
    real moved = add_ulps(p, p < real(0.0) ? -of : of);
    return abs(p) < SPAWN_ORIGIN ? p + SPAWN_FLOAT_SCALE * n : moved;
}

// The origin of a ray leaving the surface at p on the side that n (unit) points to.
// (No `!SPAWN_OFFSET`: negating a specialisation constant is a SpecConstantOp, which naga 31
// cannot parse.)
vec3r spawn_origin(vec3r p, vec3r n) {
    if (SPAWN_OFFSET)
        return vec3r(offset_coord(p.x, n.x), offset_coord(p.y, n.y), offset_coord(p.z, n.z));
    return p;
}

// The t_min of a ray that spawn_origin started.
real spawn_t_min(real eps) {
    return SPAWN_OFFSET ? real(0.0) : eps;
}
