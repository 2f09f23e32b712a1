//! How many pixels one invocation of the render kernel renders (glsl/render.comp's lane loop).
//!
//! On a CPU Vulkan driver (lavapipe, SwiftShader) a subgroup is SIMD lanes of one core: a batch of
//! lanes runs until its longest path ends, and a lane whose pixel was background idles through its
//! neighbours' shadow rays and bounces. Giving each lane several pixels, the next started the turn
//! its last path ends, keeps the batch's lanes busy (path regeneration; Novák, Havran and
//! Dachsbacher 2010). docs/kernel-speed.md (issue 19, second round) has the figures: 16 pixels a
//! lane clearly faster than one on lavapipe 25, 8 and 32 within noise of 16.
//!
//! A GPU hides a path's length behind other warps and wants many invocations, so it keeps one
//! pixel an invocation. A driver with a loop limit (lavapipe before Mesa 25) gets several too:
//! the loop cap counts a lane's whole workload, so a lane stops sooner and more pixels are
//! finished by the reference on the CPU, yet the frame was faster there in every scene measured
//! (docs/kernel-speed.md). Correct either way: the
//! host clears the colour target to alpha 0 ("finish on the CPU") and a lane stores a pixel only
//! once its every sample ended before the cap.

use super::context::DeviceInfo;
use anyhow::{bail, Result};
use ash::vk;

/// Pixels a lane on a CPU driver without a loop limit.
pub const CPU_PIXELS_PER_LANE: u32 = 16;

/// The environment variable that overrides the choice where the kernel allows it (measurement;
/// src/settings.rs reads it).
pub const OVERRIDE_VAR: &str = "VKRAY_PIXELS_PER_LANE";

/// Pixels each invocation renders on `info`: `asked`, else the override (the variable's value),
/// else the rule above. An override that is not a whole number from 1 up is an error, not ignored.
pub fn pixels_per_lane(info: &DeviceInfo, asked: Option<u32>, overridden: Option<&str>) -> Result<u32> {
    let asked = match (asked, overridden) {
        (Some(n), _) => Some(n),
        (None, Some(v)) => match v.trim().parse::<u32>() {
            Ok(n) if n >= 1 => Some(n),
            _ => bail!("{OVERRIDE_VAR}={v:?}: want a whole number of pixels per lane, 1 or more"),
        },
        (None, None) => None,
    };
    Ok(asked.unwrap_or(if info.kind == vk::PhysicalDeviceType::CPU { CPU_PIXELS_PER_LANE } else { 1 }).max(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn device(kind: vk::PhysicalDeviceType) -> DeviceInfo {
        DeviceInfo::for_tests(0, "a device", kind, true)
    }

    #[test]
    fn cpu_drivers_give_lanes_several_pixels_and_gpus_one() {
        let cpu = device(vk::PhysicalDeviceType::CPU);
        assert_eq!(pixels_per_lane(&cpu, None, None).unwrap(), CPU_PIXELS_PER_LANE);
        assert_eq!(pixels_per_lane(&device(vk::PhysicalDeviceType::DISCRETE_GPU), None, None).unwrap(), 1);
        assert_eq!(pixels_per_lane(&cpu, Some(3), Some("5")).unwrap(), 3, "asked wins");
        assert_eq!(pixels_per_lane(&cpu, None, Some("5")).unwrap(), 5);
        assert!(pixels_per_lane(&cpu, None, Some("0")).is_err(), "0 is refused, not ignored");
    }
}
