//! The binary's allocator: the system's, with every block of at least 2 MiB marked for
//! transparent huge pages (`madvise(MADV_HUGEPAGE)`) before it is first touched. Where the kernel
//! gives huge pages only when asked (THP "madvise", the default of many distributions), a large
//! mesh's buffers (triangles, tree, leaf blocks, the build's scratch) otherwise fault in 4 KiB at
//! a time: 2.7·10⁵ faults on the 1.78·10⁶-triangle bunny, about a third of its whole process
//! (docs/cpu-speed.md). Nothing else changes: the same memory, freed as before (peak RSS as
//! glibc's), and where the kernel refuses, the advice is simply not taken.

use std::alloc::{GlobalAlloc, Layout, System};

/// Blocks from this size on are advised.
pub const HUGE_FROM: usize = 2 << 20;

pub struct HugePages;

#[cfg(target_os = "linux")]
fn advise(ptr: *mut u8, size: usize) {
    extern "C" {
        fn madvise(addr: *mut std::ffi::c_void, length: usize, advice: i32) -> i32;
    }
    const MADV_HUGEPAGE: i32 = 14;
    const PAGE: usize = 4096;
    if ptr.is_null() || size < HUGE_FROM {
        return;
    }
    // madvise wants a page-aligned start: the whole pages inside the block.
    let start = (ptr as usize).next_multiple_of(PAGE);
    let end = (ptr as usize + size) & !(PAGE - 1);
    if end > start {
        // SAFETY: the range lies inside a block the system allocator just gave; the advice
        // changes how its pages are backed, never their contents. A refusal is harmless.
        unsafe { madvise(start as *mut std::ffi::c_void, end - start, MADV_HUGEPAGE) };
    }
}

#[cfg(not(target_os = "linux"))]
fn advise(_ptr: *mut u8, _size: usize) {}

// SAFETY: every call is the system allocator's with the same arguments; `advise` only adds a
// hint on the memory it returned.
unsafe impl GlobalAlloc for HugePages {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        advise(p, layout.size());
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // Zeroed blocks this large are fresh mappings the kernel zeroes as it faults them in:
        // advised after the call, their pages are not touched yet.
        let p = unsafe { System.alloc_zeroed(layout) };
        advise(p, layout.size());
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        advise(p, new_size);
        p
    }
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;

    /// The VmFlags of the mapping that holds `p` (/proc/self/smaps): "hg" is MADV_HUGEPAGE's.
    fn vm_flags(p: *const u8) -> String {
        let smaps = std::fs::read_to_string("/proc/self/smaps").unwrap();
        let mut inside = false;
        for line in smaps.lines() {
            if let Some((range, _)) = line.split_once(' ').filter(|(r, _)| r.contains('-')) {
                if let Some((a, b)) = range.split_once('-') {
                    if let (Ok(a), Ok(b)) = (usize::from_str_radix(a, 16), usize::from_str_radix(b, 16)) {
                        inside = (a..b).contains(&(p as usize));
                        continue;
                    }
                }
            }
            if inside {
                if let Some(flags) = line.strip_prefix("VmFlags:") {
                    return flags.trim().to_string();
                }
            }
        }
        panic!("no mapping holds {p:?}")
    }

    /// A large block, allocated, zeroed or grown, is advised; a small one is left as it is.
    #[test]
    fn large_blocks_ask_for_huge_pages() {
        // A kernel built without THP refuses the advice (EINVAL): nothing to check there.
        if !std::path::Path::new("/sys/kernel/mm/transparent_hugepage").exists() {
            eprintln!("skipped: this kernel has no transparent huge pages");
            return;
        }
        let a = HugePages;
        for (what, size) in [("alloc", 64 << 20), ("alloc_zeroed", 64 << 20), ("realloc", 64 << 20)] {
            let layout = Layout::from_size_align(size, 64).unwrap();
            // SAFETY: a non-zero layout, freed below with the layout it has then.
            unsafe {
                let (p, layout) = match what {
                    "alloc" => (a.alloc(layout), layout),
                    "alloc_zeroed" => (a.alloc_zeroed(layout), layout),
                    _ => {
                        let small = Layout::from_size_align(1 << 10, 64).unwrap();
                        let p = a.alloc(small);
                        (a.realloc(p, small, size), layout)
                    }
                };
                assert!(!p.is_null());
                let flags = vm_flags(p.add(size / 2));
                assert!(flags.split(' ').any(|f| f == "hg"), "{what}: VmFlags {flags}");
                a.dealloc(p, layout);
            }
        }
        let small = Layout::from_size_align(64 << 10, 64).unwrap();
        // SAFETY: as above.
        unsafe {
            let p = a.alloc(small);
            let boxed = vec![0u8; 64 << 20];
            assert!(
                !vm_flags(boxed.as_ptr().add(32 << 20)).split(' ').any(|f| f == "hg"),
                "the system allocator's own block is not advised"
            );
            a.dealloc(p, small);
        }
    }
}
