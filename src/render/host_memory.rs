//! What the host can hold: a frame's outputs are refused up front when the system cannot give
//! their memory (a clear error instead of an allocation failure mid-render).

use crate::frame::{Frame, Outputs};
use anyhow::Result;

/// Bytes of memory the system can still give (Linux: MemAvailable), if known.
pub fn available() -> Option<u64> {
    let info = std::fs::read_to_string("/proc/meminfo").ok()?;
    let kib: u64 =
        info.lines().find_map(|l| l.strip_prefix("MemAvailable:"))?.trim().strip_suffix("kB")?.trim().parse().ok()?;
    Some(kib * 1024)
}

/// Refuses, up front, a frame whose outputs the host cannot hold (`available`: bytes, if known).
pub fn check_host_memory(width: u32, height: u32, outputs: Outputs, available: Option<u64>) -> Result<()> {
    let need = Frame::bytes(width, height, outputs);
    let gib = |b: u64| b as f64 / (1u64 << 30) as f64;
    match available {
        Some(have) if need > have => anyhow::bail!(
            "a {width}x{height} frame needs {:.2} GiB of host memory for its outputs, more than the {:.2} GiB available; render smaller (or with fewer --aov outputs)",
            gib(need),
            gib(have)
        ),
        _ => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_frame_the_host_cannot_hold_is_refused_with_the_memory_it_needs() {
        let e = check_host_memory(16384, 16384, Outputs::ALL, Some(1 << 30)).unwrap_err().to_string();
        assert!(e.contains("16384x16384") && e.contains("10.00 GiB") && e.contains("1.00 GiB available"), "{e}");
        check_host_memory(16384, 16384, Outputs::IMAGE, Some(2 << 30)).expect("1 GiB fits in 2");
        check_host_memory(16384, 16384, Outputs::ALL, None).expect("unknown memory is not refused");
        assert!(available().is_some_and(|b| b > 0), "this Linux machine reports MemAvailable");
    }
}
