//! The CPU time this process has used, all threads together: what `plt converge --clock cpu`
//! measures a render by. On a shared machine a render's wall time grows with everyone else's load,
//! while the CPU time its own threads spend changes far less, so ratios of CPU times compare two
//! settings fairly even when they ran minutes apart under different loads.

/// User + system CPU seconds of this process so far (`getrusage(RUSAGE_SELF)`), or `None` where
/// the platform does not report it.
pub fn process_cpu_seconds() -> Option<f64> {
    #[cfg(unix)]
    {
        usage_seconds(libc::RUSAGE_SELF)
    }
    #[cfg(not(unix))]
    {
        None
    }
}

/// User + system CPU seconds of `getrusage(who)`.
#[cfg(unix)]
fn usage_seconds(who: libc::c_int) -> Option<f64> {
    // SAFETY: getrusage only writes the struct it is given, which is plain data.
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(who, &mut u) } != 0 {
        return None;
    }
    let secs = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    Some(secs(u.ru_utime) + secs(u.ru_stime))
}

#[cfg(all(test, target_os = "linux"))]
mod tests {
    use super::*;

    /// The CPU seconds of the calling thread alone (Linux's `RUSAGE_THREAD`).
    fn thread_cpu_seconds() -> f64 {
        usage_seconds(libc::RUSAGE_THREAD).unwrap()
    }

    /// Two threads that each spend 0.1 s of their own CPU time make the process's count grow by
    /// at least 0.2 s: every thread is counted, however loaded the machine (each thread waits
    /// for its own CPU time, not for the clock). And the count never runs backwards.
    #[test]
    fn counts_every_thread_and_only_grows() {
        let t0 = process_cpu_seconds().unwrap();
        let spin = || {
            let start = thread_cpu_seconds();
            let mut x = 1u64;
            while thread_cpu_seconds() - start < 0.1 {
                for _ in 0..10_000 {
                    x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                }
            }
            x
        };
        std::thread::scope(|s| {
            let a = s.spawn(spin);
            spin();
            a.join().unwrap();
        });
        let t1 = process_cpu_seconds().unwrap();
        // getrusage rounds to the microsecond.
        assert!(t1 - t0 >= 0.2 - 1e-5, "{t0} -> {t1}");
    }
}
