// Counter-based random numbers: a pure function of integer keys, so CPU and GPU draw identical
// bits; mirrored in src/reference/random.rs. PCG's output permutation (O'Neill 2014, as the
// "pcg_hash" of Jarzynski & Olano, JCGT 9(3), 2020).
uint pcg_hash(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

uint hash4(uint a, uint b, uint c, uint d) {
    return pcg_hash(a + pcg_hash(b + pcg_hash(c + pcg_hash(d))));
}

// The keys of a stream of random numbers, the three random01 takes before a draw's index: the
// pixel, the animation frame and the stream's purpose (a light and bounce; the camera samples).
struct RandomKey { uint pixel; uint frame; uint stream; };

// A uniform number in [0, 1) with 24 bits, exact in both float and double.
real random01(uint a, uint b, uint c, uint d) {
    return real(hash4(a, b, c, d) >> 8u) * real(1.0 / 16777216.0);
}
