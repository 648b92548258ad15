//! A tick counter cheap enough to time every fmi2DoStep.
//!
//! A run at 1 ms macro steps reads the clock twice around each of some
//! 240,000 fmi2DoStep calls: with `Instant` (clock_gettime through the
//! vDSO) that is about 40 ns a pair, 3 % of a whole case-3 run; the CPU's
//! time-stamp counter costs about 8 ns a read. Ticks are turned into time
//! by the ratio of wall time to ticks over the same span, so the counter's
//! frequency need not be known.

use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// Whether the time-stamp counter runs at a constant rate in every power
/// state (CPUID 8000_0007h, EDX bit 8), so that ticks measure time, and,
/// on Linux, the kernel keeps it as its clock source (it falls back to
/// another when it finds the cores' counters out of step).
#[cfg(target_arch = "x86_64")]
fn invariant_tsc() -> bool {
    static INVARIANT: OnceLock<bool> = OnceLock::new();
    *INVARIANT.get_or_init(|| {
        use std::arch::x86_64::__cpuid;
        #[allow(unused_unsafe)]
        // SAFETY: CPUID exists on every x86_64 CPU; leaves past the highest
        // reported one are not read.
        let invariant = unsafe { __cpuid(0x8000_0000).eax >= 0x8000_0007 && __cpuid(0x8000_0007).edx & (1 << 8) != 0 };
        let kernel_uses_it = !cfg!(target_os = "linux")
            || std::fs::read_to_string("/sys/devices/system/clocksource/clocksource0/current_clocksource")
                .is_ok_and(|s| s.trim() == "tsc");
        invariant && kernel_uses_it
    })
}

/// Decide the tick source now: the check reads the kernel's clock source
/// from /sys, which a confined process may not read (the confinement
/// policies do not grant it), so the confined run and sweep children call
/// this before their policy applies.
pub fn choose_source() {
    #[cfg(target_arch = "x86_64")]
    invariant_tsc();
}

fn epoch() -> Instant {
    static EPOCH: OnceLock<Instant> = OnceLock::new();
    *EPOCH.get_or_init(Instant::now)
}

/// The current tick: the time-stamp counter where it is invariant, else
/// nanoseconds from a process-wide epoch. Differences of two ticks are
/// taken with `saturating_sub`: a thread moved to another core between
/// them may read a counter a little behind.
#[inline]
pub(crate) fn ticks() -> u64 {
    #[cfg(target_arch = "x86_64")]
    if invariant_tsc() {
        // SAFETY: RDTSC exists on every x86_64 CPU.
        return unsafe { std::arch::x86_64::_rdtsc() };
    }
    epoch().elapsed().as_nanos() as u64
}

/// A span of wall time and ticks, from its start to each conversion.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Span {
    wall: Instant,
    ticks: u64,
}

impl Span {
    pub(crate) fn start() -> Span {
        Span { wall: Instant::now(), ticks: ticks() }
    }

    /// `counted` ticks (measured within this span) as time, at the span's
    /// ratio of wall time to ticks so far.
    pub(crate) fn duration(&self, counted: u64) -> Duration {
        let wall = self.wall.elapsed();
        let elapsed = ticks().saturating_sub(self.ticks);
        if elapsed == 0 {
            return Duration::ZERO;
        }
        wall.mul_f64((counted as f64 / elapsed as f64).min(1.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Ticks counted over a timed sleep convert back to about its length,
    /// and a whole span converts to its wall time.
    #[test]
    fn ticks_convert_to_the_time_they_span() {
        let span = Span::start();
        let t0 = ticks();
        std::thread::sleep(Duration::from_millis(30));
        let counted = ticks() - t0;
        std::thread::sleep(Duration::from_millis(10));
        let d = span.duration(counted);
        assert!(d >= Duration::from_millis(29) && d <= Duration::from_millis(60), "{d:?}");
        assert_eq!(span.duration(0), Duration::ZERO);
        assert!(ticks() >= t0, "ticks do not run backwards");
    }
}
