//! lavapipe's silent loop limit. llvmpipe (Mesa's gallivm) before Mesa 25.0 counts the loop
//! iterations of an invocation against one limit, `LP_MAX_TGSI_LOOP_ITERATIONS` = 65,535, and then
//! simply ends the loop: a long intersection loop returns "no hit" and the image is wrong without
//! a word (../shared/toolchain-notes.md). The counter is one per shader function, decremented at
//! every loop back-edge and never reset, one per batch of subgroup-size invocations (Debian's 22.3.6
//! and 24.3 sources, lp_bld_ir_common.c `lp_exec_endloop`); Mesa 25.0.0 removed it ("gallivm:
//! Remove loop limiting" in its release notes).
//!
//! vkray is safe by construction there: the kernel counts its own loop iterations
//! (glsl/loop_cap.glsl), stops at `loop_cap`, which keeps a whole batch under the limit, and flags
//! the pixel; the renderer finishes flagged pixels with the reference twin (bit-identical to the f32
//! kernel on lavapipe outside pow/sin/cos). No pixel is ever a truncated loop's result.

use super::context::DeviceInfo;

/// Loop iterations per batch after which gallivm ends loops.
pub const LLVMPIPE_LOOP_LIMIT: u64 = 65_535;

/// The first Mesa release without the limiter (its 25.0.0 release notes; 24.3 still has it;
/// docs/kernel-speed.md has the measurement on 22.3.6 and 25.0.7).
pub const FIRST_UNTRUNCATED_MESA: (u32, u32) = (25, 0);

/// (major, minor) of the Mesa release in a driver string such as "Mesa 22.3.6 (LLVM 15.0.6)".
pub fn mesa_version(driver: &str) -> Option<(u32, u32)> {
    let rest = driver.split("Mesa ").nth(1)?;
    let mut parts = rest.split(|c: char| !c.is_ascii_digit());
    Some((parts.next()?.parse().ok()?, parts.next()?.parse().ok()?))
}

/// Whether the device ends loops silently past LLVMPIPE_LOOP_LIMIT: llvmpipe before
/// FIRST_UNTRUNCATED_MESA, or llvmpipe whose Mesa version cannot be read.
pub fn truncates_loops(info: &DeviceInfo) -> bool {
    info.name.contains("llvmpipe") && mesa_version(&info.driver).is_none_or(|v| v < FIRST_UNTRUNCATED_MESA)
}

/// The kernel's LOOP_CAP on this device: u32::MAX where loops are not truncated; else the limit
/// shared by a batch of subgroup-size invocations, less the largest single step (4) and a margin:
/// a batch's count is at most the sum of its invocations' counts.
pub fn loop_cap(info: &DeviceInfo) -> u32 {
    if !truncates_loops(info) {
        return u32::MAX;
    }
    (LLVMPIPE_LOOP_LIMIT / u64::from(info.subgroup_size.max(1))) as u32 - 8
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mesa_versions_are_read_from_the_driver_string() {
        assert_eq!(mesa_version("Mesa 22.3.6 (LLVM 15.0.6)"), Some((22, 3)));
        assert_eq!(mesa_version("Mesa 25.0.7-1~bpo12+1 (LLVM 15.0.6)"), Some((25, 0)));
        assert_eq!(mesa_version("NVIDIA 550.54"), None);
    }
}
