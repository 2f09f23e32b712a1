//! The device a context opens, chosen among the devices' descriptions (pure: tested with
//! made-up descriptions, no device needed): the one `--device` names (an error listing them all
//! where none matches), never one below Vulkan 1.1 (an error naming it where all are), never a
//! RADV null device unless only kernel statistics are wanted, then by `rank`; and a CPU driver is
//! declined where `--backend auto` asks (`ContextOptions::decline_cpu_driver`).

use super::context_options::ContextOptions;
use super::device_info::{device_matches, rank, DeviceInfo};
use super::error::NoDevice;
use anyhow::{bail, Result};
use ash::vk;

/// The chosen candidate: its description, and what the caller keeps beside it (the physical
/// device handle, its queue family).
pub fn choose<P, Q>(mut candidates: Vec<(DeviceInfo, P, Q)>, options: &ContextOptions) -> Result<(DeviceInfo, P, Q)> {
    if let Some(want) = &options.device {
        check_named(want, candidates.iter().map(|c| &c.0))?;
        candidates.retain(|(info, _, _)| device_matches(want, info.index, &info.name));
    }
    if let Some((old, _, _)) = candidates.first().filter(|_| candidates.iter().all(|c| !c.0.supported)) {
        return Err(NoDevice::TooOld(old.name.clone(), old.api.clone()).into());
    }
    candidates.retain(|c| c.0.supported);
    if !options.kernel_statistics {
        let null = candidates.iter().find(|c| c.0.is_null_device()).map(|c| c.0.name.clone());
        candidates.retain(|c| !c.0.is_null_device());
        if let (Some(name), true) = (null, candidates.is_empty()) {
            return Err(NoDevice::NullDevice(name).into());
        }
    }
    // An f64 render prefers a device with shaderFloat64 (an Intel Arc has none) over a more
    // preferred kind without it; a named device is taken as named.
    candidates.sort_by_key(|c| rank(&c.0, options.float64));
    let (info, physical, queue_family) = candidates.into_iter().next().ok_or(NoDevice::NoDevice)?;
    if options.decline_cpu_driver && info.kind == vk::PhysicalDeviceType::CPU {
        return Err(NoDevice::OnlyCpuDriver(info.name).into());
    }
    Ok((info, physical, queue_family))
}

/// An error listing `devices` where `--device want` matches none of them: what `choose` says, and
/// what a backend that opens no device (the CPU) says too, so that a mistyped name is refused
/// whatever the backend.
pub fn check_named<'a>(want: &str, devices: impl IntoIterator<Item = &'a DeviceInfo>) -> Result<()> {
    let devices: Vec<&DeviceInfo> = devices.into_iter().collect();
    if !devices.iter().any(|d| device_matches(want, d.index, &d.name)) {
        let all: Vec<String> = devices.iter().map(|d| format!("{}: {}", d.index, d.name)).collect();
        bail!("no Vulkan device matches --device {want:?}; devices: [{}]", all.join(", "));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn device(index: usize, name: &str, kind: vk::PhysicalDeviceType) -> (DeviceInfo, usize, ()) {
        (DeviceInfo::for_tests(index, name, kind, true), index, ())
    }

    #[test]
    fn a_named_device_is_taken_and_an_unmatched_name_lists_them() {
        let all = || {
            vec![
                device(0, "llvmpipe", vk::PhysicalDeviceType::CPU),
                device(1, "A GPU", vk::PhysicalDeviceType::DISCRETE_GPU),
            ]
        };
        let named = |d: &str| ContextOptions { device: Some(d.into()), ..Default::default() };
        assert_eq!(choose(all(), &named("llvm")).unwrap().1, 0);
        let e = choose(all(), &named("7")).unwrap_err().to_string();
        assert!(e.contains("--device \"7\"") && e.contains("0: llvmpipe") && e.contains("1: A GPU"), "{e}");
        assert_eq!(choose(all(), &ContextOptions::default()).unwrap().1, 1, "a GPU before a CPU driver");
    }

    #[test]
    fn auto_declines_a_cpu_driver_and_nothing_is_no_device() {
        let cpu_only = vec![device(0, "llvmpipe", vk::PhysicalDeviceType::CPU)];
        let auto = ContextOptions { decline_cpu_driver: true, ..Default::default() };
        let e = choose(cpu_only, &auto).unwrap_err();
        assert!(matches!(e.downcast_ref::<NoDevice>(), Some(NoDevice::OnlyCpuDriver(n)) if n == "llvmpipe"), "{e}");
        let none: Vec<(DeviceInfo, usize, ())> = vec![];
        let e = choose(none, &ContextOptions::default()).unwrap_err();
        assert!(matches!(e.downcast_ref::<NoDevice>(), Some(NoDevice::NoDevice)), "{e}");
    }
}
