//! Which of a device's memory types a buffer takes (pure: tested without a device).

use ash::vk;

/// The first of `types` allowed by `bits` with `required | preferred`, else with `required`;
/// never protected memory (a plain queue cannot use it) nor AMD's device-coherent or uncached
/// types (slow, and only for what asks for them by name).
pub fn pick_memory_type(
    types: &[vk::MemoryType],
    bits: u32,
    required: vk::MemoryPropertyFlags,
    preferred: vk::MemoryPropertyFlags,
) -> Option<u32> {
    let shunned = vk::MemoryPropertyFlags::PROTECTED
        | vk::MemoryPropertyFlags::DEVICE_COHERENT_AMD
        | vk::MemoryPropertyFlags::DEVICE_UNCACHED_AMD;
    let ok = |i: usize, f: vk::MemoryPropertyFlags| {
        bits & (1 << i) != 0 && types[i].property_flags.contains(f) && !types[i].property_flags.intersects(shunned)
    };
    (0..types.len())
        .find(|&i| ok(i, required | preferred))
        .or_else(|| (0..types.len()).find(|&i| ok(i, required)))
        .map(|i| i as u32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn protected_and_device_coherent_types_are_never_picked() {
        let t = |f: vk::MemoryPropertyFlags| vk::MemoryType { property_flags: f, heap_index: 0 };
        let local = vk::MemoryPropertyFlags::DEVICE_LOCAL;
        let types = [
            t(local | vk::MemoryPropertyFlags::PROTECTED),
            t(local | vk::MemoryPropertyFlags::DEVICE_COHERENT_AMD),
            t(vk::MemoryPropertyFlags::HOST_VISIBLE),
            t(local),
        ];
        let none = vk::MemoryPropertyFlags::empty();
        assert_eq!(pick_memory_type(&types, 0b1111, none, local), Some(3));
        assert_eq!(pick_memory_type(&types, 0b0111, none, local), Some(2), "the plain host type, not a shunned one");
        assert_eq!(pick_memory_type(&types, 0b0011, none, local), None);
    }
}
