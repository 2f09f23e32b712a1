//! Which BVH traversal the render kernel runs on a device (glsl/scene_hit.glsl): the 64-entry
//! stack, or the restart trail with a short stack (BVH_TRAIL). The hit is the same either way.
//!
//! A GPU keeps an invocation's private arrays in its register file: the stack's 64 node indices
//! and 64 entry distances took 128 of the 252–256 VGPRs RADV gave the kernel on every AMD family
//! (docs/real-gpus.md), so a GPU gets the trail. A CPU driver keeps them in memory, where the
//! plain stack does less work (docs/kernel-speed.md, issue 33).

use super::context::DeviceInfo;
use ash::vk;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Traversal {
    /// traverse_bvh: a stack of BVH_STACK entries.
    Stack,
    /// traverse_bvh_trail: a restart trail and BVH_SHORT_STACK entries in registers.
    Trail,
}

impl Traversal {
    /// The traversal for `info`'s kind of device.
    pub fn for_device(info: &DeviceInfo) -> Traversal {
        if info.kind == vk::PhysicalDeviceType::CPU {
            Traversal::Stack
        } else {
            Traversal::Trail
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gpus_take_the_trail_and_cpu_drivers_the_stack() {
        let device = |kind| DeviceInfo::for_tests(0, "a device", kind, true);
        assert_eq!(Traversal::for_device(&device(vk::PhysicalDeviceType::CPU)), Traversal::Stack);
        for kind in [
            vk::PhysicalDeviceType::DISCRETE_GPU,
            vk::PhysicalDeviceType::INTEGRATED_GPU,
            vk::PhysicalDeviceType::VIRTUAL_GPU,
        ] {
            assert_eq!(Traversal::for_device(&device(kind)), Traversal::Trail);
        }
    }
}
