// The per-pixel outputs' encodings; mirrored in src/reference/output.rs.

// Linear colour clamped to [0, 1], times 255, rounded half away from zero as Rust's f32::round
// (scene-format.md §2 "Output": no gamma). Written out rather than packUnorm4x8, which leaves the
// rounding of ties to the implementation. v - float(q) is exact, so the tie test is too.
uint quantize(float c) {
    float v = clamp(c, 0.0, 1.0) * 255.0;
    uint q = uint(v);
    return v - float(q) >= 0.5 ? q + 1u : q;
}

// A pixel's 8-bit RGBA as its PNG bytes (little-endian r, g, b, a); alpha 0 flags a pixel the loop
// cap stopped, which the host finishes with the reference.
uint pack_rgba8(vec3 c, bool cut) {
    return quantize(c.r) | quantize(c.g) << 8 | quantize(c.b) << 16 | (cut ? 0u : 255u) << 24;
}
