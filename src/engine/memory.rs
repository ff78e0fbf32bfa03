//! The process's resident memory, for `--max-memory`. Read from `/proc/self/statm` (one short
//! line, a few microseconds), so the engine can poll it every few thousand instructions.
//! Where that file does not exist (not Linux) the bound is not checked.

use std::io::Read;
use std::sync::OnceLock;

/// Resident set size in bytes, or `None` where the kernel does not tell.
pub fn resident_bytes() -> Option<u64> {
    let mut buf = [0u8; 128];
    let n = std::fs::File::open("/proc/self/statm").ok()?.read(&mut buf).ok()?;
    let text = std::str::from_utf8(&buf[..n]).ok()?;
    let pages: u64 = text.split_ascii_whitespace().nth(1)?.parse().ok()?;
    Some(pages * page_size())
}

/// Resets the process's peak resident set size (`VmHWM`), so that [`peak_bytes`] measures
/// from now on; false where the kernel does not support it. Freed heap is returned to the
/// system first (glibc keeps it otherwise), so that an earlier run's peak does not linger in
/// the resident set the new peak starts from.
pub fn reset_peak() -> bool {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn malloc_trim(pad: usize) -> i32;
        }
        // SAFETY: glibc's malloc_trim only releases free memory of the allocator's arenas.
        unsafe {
            malloc_trim(0);
        }
    }
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// The peak resident set size in bytes since the process started or the last [`reset_peak`].
pub fn peak_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let kib: u64 =
        status.lines().find_map(|l| l.strip_prefix("VmHWM:"))?.trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kib * 1024)
}

/// The page size, learnt once by comparing `statm` (pages) with `VmRSS` of
/// `/proc/self/status` (KiB); 4 KiB if that fails.
fn page_size() -> u64 {
    static PAGE: OnceLock<u64> = OnceLock::new();
    *PAGE.get_or_init(|| {
        let measured = (|| {
            let status = std::fs::read_to_string("/proc/self/status").ok()?;
            let statm = std::fs::read_to_string("/proc/self/statm").ok()?;
            let kib: u64 = status
                .lines()
                .find_map(|l| l.strip_prefix("VmRSS:"))?
                .trim()
                .trim_end_matches("kB")
                .trim()
                .parse()
                .ok()?;
            let pages: u64 = statm.split_ascii_whitespace().nth(1)?.parse().ok()?;
            let ratio = (kib * 1024).checked_div(pages)?;
            // Round to the nearest power of two (the two files are read a moment apart).
            [4096u64, 16384, 65536].into_iter().min_by_key(|p| p.abs_diff(ratio))
        })();
        measured.unwrap_or(4096)
    })
}

#[cfg(test)]
mod tests {
    #[test]
    fn resident_memory_is_measured_and_grows_with_allocation() {
        let Some(before) = super::resident_bytes() else { return };
        assert!(before > 0);
        let mut big = vec![0u8; 64 << 20];
        for i in (0..big.len()).step_by(4096) {
            big[i] = 1;
        }
        std::hint::black_box(&mut big);
        let after = super::resident_bytes().unwrap_or(0);
        assert!(after >= before + (32 << 20), "{before} → {after}");
        drop(big);
    }
}
