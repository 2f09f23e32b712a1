// The bouncing sphere (scene-format.md §2 "Animation"); mirrored in src/reference/animation.rs.

// Centre raised by k1 * |round(f/k2) - f/k2|: a triangle wave of amplitude k1/2, period k2 frames.
// roundEven, not round: GLSL leaves round's halfway direction open (both give the same |.| here,
// but only roundEven is specified bit for bit).
vec3r animated_center(vec3r center, real k1, real k2, uint frame) {
    if (k1 == real(0.0)) return center;
    real phase = real(frame) / k2;
    center.y += k1 * abs(roundEven(phase) - phase);
    return center;
}
