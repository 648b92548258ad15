//! A macro step allocates nothing: the master's loop (inputs, fmi2DoStep,
//! outputs, the recorded rows) and mgfmu's three models, in this process,
//! on the paper's case 3 in both plant fidelities. An allocation per step
//! is tens of nanoseconds of a step that costs 3-4 us (docs/performance.md);
//! this keeps one from creeping back in unseen.

use mgfmu_master::observer::{Observer, ObserverError};
use mgfmu_master::scenario::Scenario;
use mgfmu_master::{NoHooks, RunOptions};
use mgfmu_system::System;
use std::alloc::{GlobalAlloc, Layout, System as Os};
use std::cell::Cell;

/// The system allocator, counting the allocations of each thread (a run is
/// on the thread that starts it; the other tests of this binary on theirs).
struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn count() {
    // try_with: nothing to count in a thread being torn down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is passed on to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { Os.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { Os.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { Os.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { Os.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(Cell::get)
}

/// The allocations of the macro steps that end in (from, to].
struct Window {
    from: f64,
    to: f64,
    at_from: Option<u64>,
    at_to: u64,
    steps: u64,
}

/// Counts per window at each communication point; allocates nothing itself.
struct Counter {
    windows: [Window; 2],
}

impl Observer for Counter {
    fn row(&mut self, _t: f64, _values: &[f64]) -> Result<(), ObserverError> {
        Ok(())
    }

    fn step_complete(&mut self, t: f64) {
        let now = allocations();
        for w in &mut self.windows {
            if w.at_from.is_none() && t >= w.from {
                w.at_from = Some(now);
            } else if w.at_from.is_some() && t <= w.to {
                w.at_to = now;
                w.steps += 1;
            }
        }
    }
}

fn allocations_per_window(fidelity: i64) -> Vec<(f64, f64, u64, u64)> {
    let checked = mgfmu_master::system::in_process(&System::reference()).expect("the reference system in process");
    let scenario = Scenario::built_in("case3-load-steps").expect("case 3 is built in");
    let opts = RunOptions {
        stop: Some(29.0),
        output_interval: Some(0.01),
        outputs: vec!["plant.dg[*].P".into(), "plant.dg[*].omega".into(), "controller.rx[*].alarm".into()],
        set: vec![("plant.fidelity".into(), mgfmu_master::scenario::EventValue::Int(fidelity))],
        ..Default::default()
    };
    // Before the attack at 10 s: secondary control settling; after its
    // onset and the alarms it raises (logged, so allocating), to just
    // before the load steps at 30 s: the LTI attack running, the links
    // isolated.
    let window = |from: f64, to: f64| Window { from, to, at_from: None, at_to: 0, steps: 0 };
    let mut counter = Counter { windows: [window(1.0, 9.9), window(12.0, 28.9)] };
    mgfmu_master::run_checked(&checked, &scenario, &opts, &mut counter, &mut NoHooks, None).expect("case 3 runs");
    counter
        .windows
        .iter()
        .map(|w| (w.from, w.to, w.steps, w.at_to - w.at_from.expect("the window was reached")))
        .collect()
}

#[test]
fn a_macro_step_allocates_nothing_in_either_fidelity() {
    for (fidelity, name) in [(1, "phasor"), (2, "averaged dq")] {
        for (from, to, steps, n) in allocations_per_window(fidelity) {
            println!("{name}: {steps} macro steps in ({from}, {to}] s: {n} allocations");
            assert!(steps > 5000, "{name}: only {steps} steps counted in ({from}, {to}] s");
            assert_eq!(n, 0, "{name}: {n} allocations in the {steps} macro steps of ({from}, {to}] s");
        }
    }
}
