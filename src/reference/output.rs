//! The per-pixel outputs' encodings, mirroring glsl/output.glsl.

/// Linear colour clamped to [0, 1], times 255, rounded half away from zero (scene-format.md §2
/// "Output": no gamma). The same steps as the kernel's; `v - q` is exact, so this is `round()`.
pub fn quantize(c: f32) -> u8 {
    let v = c.clamp(0.0, 1.0) * 255.0;
    let q = v as u32;
    (if v - q as f32 >= 0.5 { q + 1 } else { q }) as u8
}

/// A pixel's 8-bit RGBA (alpha 0 flags a pixel the kernel's loop cap stopped; never here).
pub fn pack_rgba8(c: [f32; 3], cut: bool) -> [u8; 4] {
    [quantize(c[0]), quantize(c[1]), quantize(c[2]), if cut { 0 } else { 255 }]
}

#[cfg(test)]
mod tests {
    use super::quantize;

    /// The written-out rounding is f32::round on every f32 in [-0.01, 1.01] near a tie, and at the
    /// ends and NaN as before.
    #[test]
    fn quantize_is_round_half_away() {
        let old = |c: f32| (c.clamp(0.0, 1.0) * 255.0).round() as u8;
        for k in 0..=255u32 {
            let tie = (k as f32 + 0.5) / 255.0;
            let mut c = tie;
            for _ in 0..64 {
                c = c.next_down();
            }
            for _ in 0..128 {
                assert_eq!(quantize(c), old(c), "c = {c:e}");
                c = c.next_up();
            }
        }
        for c in [-1.0, -0.0, 0.0, 1.0, 2.0, f32::INFINITY, f32::NEG_INFINITY, f32::NAN] {
            assert_eq!(quantize(c), old(c), "c = {c}");
        }
    }
}
