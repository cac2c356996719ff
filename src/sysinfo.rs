//! What Linux's /proc says about this process and machine: free memory
//! (which decides how many cells run at once), peak resident memory and the
//! current thread's CPU time (the benchmarks' figures). One place reads
//! /proc, so each figure is parsed one way; every reader returns `None`
//! where the file or field is missing (off Linux), and callers fall back.

/// A `Key:   123 kB` field of a /proc file such as /proc/meminfo, in KiB.
fn proc_kib(path: &str, key: &str) -> Option<u64> {
    let text = std::fs::read_to_string(path).ok()?;
    let line = text
        .lines()
        .find(|l| l.strip_prefix(key).is_some_and(|r| r.starts_with(':')))?;
    line.split_whitespace().nth(1)?.parse().ok()
}

/// The memory available to new work (`MemAvailable` of /proc/meminfo), in
/// MiB.
pub fn available_mib() -> Option<u64> {
    proc_kib("/proc/meminfo", "MemAvailable").map(|kib| kib / 1024)
}

/// Peak resident memory of this process (`VmHWM` of /proc/self/status)
/// since it started or since the last [`reset_peak`], in MiB.
pub fn peak_rss_mib() -> Option<f64> {
    proc_kib("/proc/self/status", "VmHWM").map(|kib| kib as f64 / 1024.0)
}

/// Resets the peak [`peak_rss_mib`] reports to the current resident size
/// (writing 5 to /proc/self/clear_refs; a no-op where that is refused).
pub fn reset_peak() {
    let _ = std::fs::write("/proc/self/clear_refs", "5");
}

/// This thread's user + system CPU time in seconds
/// (`/proc/thread-self/stat`, clock ticks of 1/100 s), so that a busy
/// machine does not inflate the benchmarks' figures.
pub fn thread_cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").ok()?;
    // the fields after the parenthesised command name; utime, stime are the 12th and 13th
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks: f64 = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn proc_figures_are_read_where_linux_has_them() {
        if !std::path::Path::new("/proc/meminfo").exists() {
            return;
        }
        let free = available_mib().expect("MemAvailable");
        assert!(free > 0);
        // the peak is at least a buffer touched page by page (other tests
        // may have raised it further)
        let mut v = vec![0u8; 64 << 20];
        for i in (0..v.len()).step_by(4096) {
            v[i] = 1;
        }
        std::hint::black_box(&v);
        let after = peak_rss_mib().expect("VmHWM");
        assert!(after >= 64.0, "peak {after} MiB");
        // busy work advances this thread's CPU time (within 10 s of wall time)
        let (t0, wall) = (
            thread_cpu_seconds().expect("thread stat"),
            std::time::Instant::now(),
        );
        let mut x = 0u64;
        while thread_cpu_seconds().unwrap() < t0 + 0.02 && wall.elapsed().as_secs() < 10 {
            x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
        }
        let t1 = thread_cpu_seconds().unwrap();
        assert!(
            t1 >= t0 + 0.02,
            "CPU time {t0} -> {t1} s in 10 s of busy work"
        );
    }

    #[test]
    fn a_missing_file_or_field_reads_as_none() {
        assert_eq!(proc_kib("/nonexistent/meminfo", "MemAvailable"), None);
        if std::path::Path::new("/proc/meminfo").exists() {
            assert_eq!(proc_kib("/proc/meminfo", "NoSuchField"), None);
            // a key must match whole: "MemAvail" is not "MemAvailable"
            assert_eq!(proc_kib("/proc/meminfo", "MemAvail"), None);
        }
    }
}
