//! Floating-point behaviour the kernels rely on, asked of the device where it can promise it
//! (issue 23 item 3).
//!
//! The kernels use infinity and NaN on purpose: `no_hit` is t = INF, a miss's slab test gives
//! ±INF, and selects are written so that a NaN compares false. Without the SPIR-V execution mode
//! SignedZeroInfNanPreserve a Vulkan compiler may assume no operand is ever NaN or infinite (as
//! a fast-math C compiler does) and fold those tests away. Where the device reports
//! `shaderSignedZeroInfNanPreserveFloat32` (and `…Float64` for the f64 kernel;
//! VK_KHR_shader_float_controls, core in Vulkan 1.2) the context adds the mode to every kernel
//! before making its pipeline; elsewhere it cannot be asked for, and `vkray info` says so.
//!
//! Denormals are left to the device: lavapipe flushes them (tests/bitwise_twin.rs allows for
//! exactly that), and no image depends on a colour below 2⁻¹²⁶.

use ash::vk;

/// What the device can promise (VkPhysicalDeviceFloatControlsProperties).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FloatControls {
    /// shaderSignedZeroInfNanPreserveFloat32 / …Float64.
    pub preserve32: bool,
    pub preserve64: bool,
    /// A Vulkan 1.1 device with VK_KHR_shader_float_controls: the extension must be enabled.
    pub needs_extension: bool,
}

impl FloatControls {
    /// One line for `vkray info`: per width, whether the kernels of that width ask for the mode
    /// (`apply` adds it for each width the device promises, independently).
    pub fn describe(&self) -> String {
        let width = |on: bool, w: u32| {
            if on {
                format!("f{w} requested")
            } else {
                format!("f{w} cannot be requested (the device may assume no inf or NaN in {w}-bit floats)")
            }
        };
        format!(
            "inf/NaN preservation (SignedZeroInfNanPreserve): {}; {}",
            width(self.preserve32, 32),
            width(self.preserve64, 64)
        )
    }
}

/// What `pd` (of Vulkan version `api`) offers.
pub fn query(instance: &ash::Instance, pd: vk::PhysicalDevice, api: u32) -> FloatControls {
    let needs_extension = api < vk::API_VERSION_1_2;
    if needs_extension {
        let available = unsafe { instance.enumerate_device_extension_properties(pd) }.unwrap_or_default();
        let name = ash::khr::shader_float_controls::NAME;
        if api < vk::API_VERSION_1_1 || !available.iter().any(|e| e.extension_name_as_c_str() == Ok(name)) {
            return FloatControls::default();
        }
    }
    let mut fc = vk::PhysicalDeviceFloatControlsProperties::default();
    let mut props = vk::PhysicalDeviceProperties2::default().push_next(&mut fc);
    unsafe { instance.get_physical_device_properties2(pd, &mut props) };
    FloatControls {
        preserve32: fc.shader_signed_zero_inf_nan_preserve_float32 == vk::TRUE,
        preserve64: fc.shader_signed_zero_inf_nan_preserve_float64 == vk::TRUE,
        needs_extension,
    }
}

const OP_EXTENSION: u32 = 10;
const OP_MEMORY_MODEL: u32 = 14;
const OP_ENTRY_POINT: u32 = 15;
const OP_EXECUTION_MODE: u32 = 16;
const OP_CAPABILITY: u32 = 17;
const CAPABILITY_FLOAT64: u32 = 10;
const CAPABILITY_SIGNED_ZERO_INF_NAN_PRESERVE: u32 = 4466;
const EXECUTION_MODE_SIGNED_ZERO_INF_NAN_PRESERVE: u32 = 4461;

/// `spirv` with SignedZeroInfNanPreserve on every entry point for each width `fc` promises: 32-bit
/// floats, and 64-bit ones where the module declares Float64 (each on its own: a device may
/// promise one width and not the other); unchanged where that leaves none or the module already
/// has the capability.
pub fn apply(spirv: &[u32], fc: &FloatControls) -> Vec<u32> {
    if !(fc.preserve32 || fc.preserve64) || spirv.len() < 5 {
        return spirv.to_vec();
    }
    let mut instructions = vec![];
    let mut at = 5;
    while at < spirv.len() {
        let count = (spirv[at] >> 16) as usize;
        if count == 0 || at + count > spirv.len() {
            return spirv.to_vec();
        }
        instructions.push(&spirv[at..at + count]);
        at += count;
    }
    let op = |i: &[u32]| i[0] & 0xffff;
    let capability = |i: &[u32], c: u32| op(i) == OP_CAPABILITY && i[1] == c;
    if instructions.iter().any(|i| capability(i, CAPABILITY_SIGNED_ZERO_INF_NAN_PRESERVE)) {
        return spirv.to_vec();
    }
    let float64 = instructions.iter().any(|i| capability(i, CAPABILITY_FLOAT64));
    let widths: Vec<u32> = [(32, fc.preserve32), (64, float64 && fc.preserve64)]
        .into_iter()
        .filter(|&(_, on)| on)
        .map(|(w, _)| w)
        .collect();
    if widths.is_empty() {
        return spirv.to_vec();
    }
    let entry_points: Vec<u32> = instructions.iter().filter(|i| op(i) == OP_ENTRY_POINT).map(|i| i[2]).collect();
    let last = |f: &dyn Fn(&[u32]) -> bool| instructions.iter().rposition(|i| f(i));
    let (Some(caps), Some(modes)) =
        (last(&|i| op(i) == OP_CAPABILITY), last(&|i| op(i) == OP_EXECUTION_MODE || op(i) == OP_ENTRY_POINT))
    else {
        return spirv.to_vec();
    };
    // SPIR-V before 1.4 needs the extension declared; from 1.4 it is core and declaring it is
    // still valid.
    let mut extension = words("SPV_KHR_float_controls");
    extension.insert(0, (1 + extension.len() as u32) << 16 | OP_EXTENSION);
    let mut out = spirv[..5].to_vec();
    for (n, i) in instructions.iter().enumerate() {
        if op(i) == OP_MEMORY_MODEL && n <= caps {
            return spirv.to_vec();
        }
        out.extend_from_slice(i);
        if n == caps {
            out.extend([2 << 16 | OP_CAPABILITY, CAPABILITY_SIGNED_ZERO_INF_NAN_PRESERVE]);
            out.extend_from_slice(&extension);
        }
        if n == modes {
            for &e in &entry_points {
                for &w in &widths {
                    out.extend([4 << 16 | OP_EXECUTION_MODE, e, EXECUTION_MODE_SIGNED_ZERO_INF_NAN_PRESERVE, w]);
                }
            }
        }
    }
    out
}

/// A SPIR-V literal string: UTF-8, NUL-terminated, padded to whole words.
fn words(s: &str) -> Vec<u32> {
    let mut bytes = s.as_bytes().to_vec();
    bytes.push(0);
    while !bytes.len().is_multiple_of(4) {
        bytes.push(0);
    }
    bytes.chunks(4).map(|c| u32::from_le_bytes([c[0], c[1], c[2], c[3]])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn render_spv() -> Vec<u32> {
        let bytes = include_bytes!(concat!(env!("OUT_DIR"), "/render_f64.spv"));
        ash::util::read_spv(&mut std::io::Cursor::new(&bytes[..])).unwrap()
    }

    #[test]
    fn the_mode_is_added_once_per_width_after_the_entry_point_modes() {
        let spv = render_spv();
        let all = FloatControls { preserve32: true, preserve64: true, needs_extension: false };
        let out = apply(&spv, &all);
        assert_eq!(out.len(), spv.len() + 2 + 7 + 2 * 4, "a capability, the extension, two modes");
        // Applying twice changes nothing; a device that promises nothing gets the module as is.
        assert_eq!(apply(&out, &all), out);
        assert_eq!(apply(&spv, &FloatControls::default()), spv);
        let only32 = apply(&spv, &FloatControls { preserve64: false, ..all });
        assert_eq!(only32.len(), spv.len() + 2 + 7 + 4);
        // A device that promises doubles only still gets the mode for them (issue 37 item 3:
        // nothing was added), with width 64.
        let only64 = apply(&spv, &FloatControls { preserve32: false, ..all });
        assert_eq!(only64.len(), spv.len() + 2 + 7 + 4);
        let mode = [4 << 16 | OP_EXECUTION_MODE, EXECUTION_MODE_SIGNED_ZERO_INF_NAN_PRESERVE];
        let widths = |m: &[u32]| -> Vec<u32> {
            m.windows(4).filter(|w| w[0] == mode[0] && w[2] == mode[1]).map(|w| w[3]).collect()
        };
        assert_eq!((widths(&only32), widths(&only64), widths(&out)), (vec![32], vec![64], vec![32, 64]));
        // Every instruction's word count still walks the module to its end.
        let mut at = 5;
        while at < out.len() {
            at += (out[at] >> 16) as usize;
        }
        assert_eq!(at, out.len());
    }

    /// `vkray info` says per width what the kernels ask for: a device that promises f32 only
    /// runs the f64 kernel unprotected, and the line says so (it said "every kernel").
    #[test]
    fn the_description_names_each_width() {
        let d = |preserve32, preserve64| FloatControls { preserve32, preserve64, needs_extension: false }.describe();
        assert!(d(true, false).contains("f32 requested") && d(true, false).contains("f64 cannot be requested"));
        assert!(d(false, true).contains("f64 requested") && d(false, true).contains("f32 cannot be requested"));
        assert!(!d(true, false).contains("every kernel"));
        assert!(d(true, true).contains("f32 requested; f64 requested"));
    }

    #[test]
    fn strings_are_nul_terminated_and_padded() {
        assert_eq!(words("abc"), vec![u32::from_le_bytes(*b"abc\0")]);
        assert_eq!(words("abcd").len(), 2);
        assert_eq!(words("SPV_KHR_float_controls").len(), 6);
    }
}
