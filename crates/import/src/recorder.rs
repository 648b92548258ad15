//! A flight recorder of fmi2 calls: before every call an [`Instance`]
//! notes which instance, which call and at which time, in atomics that a
//! signal handler can read without locks or allocation. One recorder per
//! execution (not per process), so simulations on different threads each
//! report their own instance and call.
//!
//! [`Instance`]: crate::Instance

use mgfmu_fmi2::Call;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::Mutex;

const NONE: usize = usize::MAX;

type OnRegister = Box<dyn Fn(u64, usize, &str) + Send + Sync>;

/// Recorders are numbered so that records from several (one per thread)
/// can be told apart.
static NEXT_ID: AtomicU64 = AtomicU64::new(1);

/// Four atomics: instance, call, in call, time bits.
struct Slots {
    instance: AtomicUsize,
    call: AtomicUsize,
    time: AtomicU64,
    in_call: AtomicBool,
}

impl Slots {
    fn empty() -> Slots {
        Slots {
            instance: AtomicUsize::new(NONE),
            call: AtomicUsize::new(NONE),
            time: AtomicU64::new(0),
            in_call: AtomicBool::new(false),
        }
    }

    fn load(&self) -> RawRecord {
        RawRecord {
            instance: self.instance.load(Ordering::Relaxed),
            call: self.call.load(Ordering::Relaxed),
            in_call: self.in_call.load(Ordering::Acquire),
            time_bits: self.time.load(Ordering::Relaxed),
        }
    }

    fn store(&self, r: RawRecord) {
        self.instance.store(r.instance, Ordering::Relaxed);
        self.call.store(r.call, Ordering::Relaxed);
        self.time.store(r.time_bits, Ordering::Relaxed);
        self.in_call.store(r.in_call, Ordering::Release);
    }
}

pub struct CallRecorder {
    id: u64,
    now: Slots,
    /// Where the calls were when an interrupt arrived.
    at_interrupt: Slots,
    interrupted: AtomicBool,
    names: Mutex<Vec<String>>,
    on_register: Option<OnRegister>,
}

/// Where the calls were at one moment.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub instance: Option<String>,
    /// The call in progress, or the last one made.
    pub call: Option<Call>,
    /// Was `call` in progress (false: it had returned)?
    pub in_call: bool,
    pub time: f64,
}

/// The recorder's atomics as plain numbers, for a signal handler.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RawRecord {
    pub instance: usize,
    pub call: usize,
    pub in_call: bool,
    pub time_bits: u64,
}

impl Default for CallRecorder {
    fn default() -> Self {
        CallRecorder::new(None)
    }
}

impl std::fmt::Debug for CallRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "CallRecorder({:?})", self.raw())
    }
}

impl CallRecorder {
    /// `on_register` hears of every instance as it is named (the guard
    /// writes the names where its parent process can read them).
    pub fn new(on_register: Option<OnRegister>) -> CallRecorder {
        CallRecorder {
            id: NEXT_ID.fetch_add(1, Ordering::Relaxed),
            now: Slots::empty(),
            at_interrupt: Slots::empty(),
            interrupted: AtomicBool::new(false),
            names: Mutex::new(Vec::new()),
            on_register,
        }
    }

    /// This recorder's number among the process's recorders.
    pub fn id(&self) -> u64 {
        self.id
    }

    /// A new instance's index for [`CallRecorder::enter`].
    pub fn register(&self, name: &str) -> usize {
        let mut names = self.names.lock().unwrap_or_else(|p| p.into_inner());
        names.push(name.to_string());
        let idx = names.len() - 1;
        if let Some(f) = &self.on_register {
            f(self.id, idx, name);
        }
        idx
    }

    /// Before an fmi2 call.
    #[inline]
    pub fn enter(&self, instance: usize, call: Call, time: f64) {
        self.now.store(RawRecord { instance, call: call.index(), in_call: true, time_bits: time.to_bits() });
    }

    /// After the call returned.
    #[inline]
    pub fn leave(&self) {
        self.now.in_call.store(false, Ordering::Release);
    }

    pub fn raw(&self) -> RawRecord {
        self.now.load()
    }

    /// Keep where the calls are now as the place of an interrupt (atomics
    /// only: a signal handler may call it). The first one counts.
    pub fn mark_interrupt(&self) {
        if !self.interrupted.swap(true, Ordering::AcqRel) {
            self.at_interrupt.store(self.now.load());
        }
    }

    /// Where the calls were at [`CallRecorder::mark_interrupt`].
    pub fn interrupt_snapshot(&self) -> Option<Snapshot> {
        self.interrupted.load(Ordering::Acquire).then(|| self.snapshot_of(self.at_interrupt.load()))
    }

    fn name_of(&self, idx: usize) -> Option<String> {
        self.names.lock().unwrap_or_else(|p| p.into_inner()).get(idx).cloned()
    }

    pub fn snapshot(&self) -> Snapshot {
        self.snapshot_of(self.raw())
    }

    fn snapshot_of(&self, r: RawRecord) -> Snapshot {
        Snapshot {
            instance: self.name_of(r.instance),
            call: Call::ALL.get(r.call).copied(),
            in_call: r.in_call,
            time: f64::from_bits(r.time_bits),
        }
    }
}

impl Snapshot {
    /// "during plant: fmi2DoStep at t = 0.5 s", or where it was between calls.
    pub fn describe(&self) -> String {
        match (&self.instance, self.call) {
            (Some(i), Some(c)) if self.in_call => format!("during {i}: {c} at t = {} s", self.time),
            (Some(i), Some(c)) => format!("between fmi2 calls, after {i}: {c} at t = {} s", self.time),
            _ => "before any fmi2 call".to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_the_call_in_progress_and_the_last_one() {
        let r = CallRecorder::default();
        assert_eq!(r.snapshot().describe(), "before any fmi2 call");
        let a = r.register("plant");
        let b = r.register("crasher");
        r.enter(a, Call::GetReal, 0.0);
        r.leave();
        r.enter(b, Call::DoStep, 0.25);
        assert_eq!(r.snapshot().describe(), "during crasher: fmi2DoStep at t = 0.25 s");
        r.leave();
        assert_eq!(r.snapshot().describe(), "between fmi2 calls, after crasher: fmi2DoStep at t = 0.25 s");
        let two = CallRecorder::default();
        two.register("other");
        assert_eq!(two.snapshot().instance, None, "recorders do not share state");
        assert_ne!(two.id(), r.id());
        r.enter(a, Call::DoStep, 0.5);
        r.mark_interrupt();
        r.leave();
        r.mark_interrupt();
        assert_eq!(
            r.interrupt_snapshot().unwrap().describe(),
            "during plant: fmi2DoStep at t = 0.5 s",
            "the first mark counts"
        );
        assert_eq!(two.interrupt_snapshot(), None);
    }
}
