//! Speed of the plant model, driven through `SimModel` without the FMI
//! layer: `cargo bench -p mgfmu-plant --bench plant`. Prints figures;
//! asserts nothing.
//!
//! Each run starts at the secondary equilibrium and steps load 1 by +20 %
//! at t = 0, so the frequency moves and the network is refactored at every
//! stage (a run at rest would reuse one factorisation and flatter the model).

use mgfmu_model::{Built, SimModel, Values, VecLog};
use mgfmu_plant::Plant;
use mgfmu_system::{generated_system, Kind, ModelConfig, System};
use std::time::Instant;

struct Row {
    label: String,
    n_dg: usize,
    buses: usize,
    fill: usize,
    build_s: f64,
    init_s: f64,
    sim_s: f64,
    wall_s: f64,
    /// CPU time of the stepping thread (s), where Linux tells it: the
    /// machine is shared, and wall time then counts the other processes too.
    cpu_s: Option<f64>,
    steps: usize,
}

/// CPU time this thread has run (s), where Linux tells it: clock_gettime's
/// per-thread clock (exact; /proc's schedstat lags by up to a scheduler tick,
/// 10 % of a 40 ms run).
#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
fn thread_cpu_s() -> Option<f64> {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    /// CLOCK_THREAD_CPUTIME_ID in Linux's <time.h>.
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec (two 64-bit fields on the
    // 64-bit Linux targets) through a valid pointer.
    let ok = unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) } == 0;
    ok.then_some(ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9)
}

#[cfg(not(all(target_os = "linux", target_pointer_width = "64")))]
fn thread_cpu_s() -> Option<f64> {
    None
}

fn run(label: &str, system: &System, fidelity: i32, method_dq: i32, sim_s: f64, h: f64) -> Row {
    let t0 = Instant::now();
    // The secondary operating point is solved when the system is resolved;
    // it is part of what building the plant costs.
    let ModelConfig::Plant(config) = mgfmu_system::resolve::resolve_one(system, Kind::Plant).expect("resolve") else {
        unreachable!("resolve_one(Plant) gives the plant's configuration")
    };
    let Built { model: mut plant, table, .. } = Plant::build(&config).expect("build");
    let build_s = t0.elapsed().as_secs_f64();
    let mut values: Values = table.start_values();
    let real = |name: &str| table.vr::<f64>(name).expect(name);
    values.set(table.vr::<i32>("fidelity").expect("fidelity"), fidelity);
    values.set(table.vr::<i32>("solver.method_dq").expect("solver.method_dq"), method_dq);
    let mut log = VecLog::default();
    let t1 = Instant::now();
    plant.initialize(&mut values, 0.0, &mut log).expect("initialize");
    let init_s = t1.elapsed().as_secs_f64();
    values.set(real("load[1].scale"), 1.2);
    let steps = (sim_s / h).round() as usize;
    let t2 = Instant::now();
    let cpu0 = thread_cpu_s();
    let mut t = 0.0;
    // The on-demand outputs (bus voltages, load powers, dx) as a recorder
    // every 10 ms reads them, `mgfmu run`'s CSV at its default interval.
    let every = ((0.01 / h).round() as usize).max(1);
    for k in 1..=steps {
        plant.do_step(&mut values, t, h, &mut log).expect("step");
        if k % every == 0 {
            plant.complete_outputs(&mut values).expect("outputs");
        }
        t += h;
    }
    let wall_s = t2.elapsed().as_secs_f64();
    let cpu_s = thread_cpu_s().zip(cpu0).map(|(b, a)| b - a);
    let net = plant.network();
    let label = match plant.dq_solver_counts() {
        Some(c) if method_dq == 2 => format!("{label} [{} steps, {} rejected, {} J]", c.steps, c.rejected, c.jacobians),
        _ => label.to_string(),
    };
    Row {
        label,
        n_dg: net.n_dg(),
        buses: net.n_bus,
        fill: net.analyse().factor_nnz(),
        build_s,
        init_s,
        sim_s,
        wall_s,
        cpu_s,
        steps,
    }
}

fn main() {
    // `cargo bench -p mgfmu-plant --bench plant -- WORD` runs only the rows
    // whose label contains WORD (e.g. "ROS34PW2"): the full run takes tens
    // of seconds, too long to repeat while measuring one integrator.
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with('-'));
    let wanted = |label: &str| filter.as_ref().is_none_or(|f| label.contains(f.as_str()));
    let reference = System::reference();
    let h = 1e-3;
    // solver.method_dq: 1 = RK4, 2 = ROS34PW2 (0, the default, picks by size).
    let (rk4, rosw) = (1, 2);
    let mut rows = Vec::new();
    let add = |rows: &mut Vec<Row>, label: &str, system: &dyn Fn() -> System, fidelity, method, sim_s, h| {
        if wanted(label) {
            rows.push(run(label, &system(), fidelity, method, sim_s, h));
        }
    };
    let reference_system = || reference.clone();
    add(&mut rows, "reference, phasor", &reference_system, 1, rk4, 20.0, h);
    add(&mut rows, "reference, dq, RK4 0.05 ms", &reference_system, 2, rk4, 5.0, h);
    add(&mut rows, "reference, dq, ROS34PW2", &reference_system, 2, rosw, 20.0, h);
    for (n, sim) in [(16, 10.0), (64, 5.0), (256, 2.0), (1024, 1.0)] {
        add(&mut rows, "generated, phasor", &|| generated_system(n, 1), 1, rk4, sim, h);
    }
    for (n, sim) in [(16, 1.0), (64, 0.5)] {
        add(&mut rows, "generated, dq, RK4 0.05 ms", &|| generated_system(n, 1), 2, rk4, sim, h);
    }
    for (n, sim) in [(16, 5.0), (64, 1.0)] {
        add(&mut rows, "generated, dq, ROS34PW2", &|| generated_system(n, 1), 2, rosw, sim, h);
    }
    // Macro step 10 ms, as table 2's second dq rows: the adaptive steps grow to it.
    let mut wide = Vec::new();
    add(&mut wide, "reference, dq, RK4 0.05 ms, h 10 ms", &reference_system, 2, rk4, 5.0, 1e-2);
    add(&mut wide, "reference, dq, ROS34PW2, h 10 ms", &reference_system, 2, rosw, 80.0, 1e-2);
    println!("plant benchmark, macro step {h} s (release build, one core)");
    println!(
        "{:<72} {:>5} {:>6} {:>7} {:>9} {:>9} {:>8} {:>11} {:>12} {:>11} {:>11}",
        "case",
        "DGs",
        "buses",
        "L nnz",
        "build s",
        "init s",
        "sim s",
        "us/step",
        "sim s/wall s",
        "CPU us/step",
        "sim s/CPU s"
    );
    for (k, r) in rows.iter().chain(&wide).enumerate() {
        if k == rows.len() {
            println!("macro step 1e-2 s:");
        }
        let cpu = |per: fn(&Row, f64) -> f64| r.cpu_s.map_or("-".to_string(), |c| format!("{:.2}", per(r, c)));
        println!(
            "{:<72} {:>5} {:>6} {:>7} {:>9.4} {:>9.4} {:>8.1} {:>11.2} {:>12.1} {:>11} {:>11}",
            r.label,
            r.n_dg,
            r.buses,
            r.fill,
            r.build_s,
            r.init_s,
            r.sim_s,
            r.wall_s / r.steps as f64 * 1e6,
            r.sim_s / r.wall_s,
            cpu(|r, c| c / r.steps as f64 * 1e6),
            cpu(|r, c| r.sim_s / c)
        );
    }
    println!("build = steady state (power flow) + variable table; init = power flow of the inputs + state.");
    println!(
        "Goal (issue 13): the averaged dq plant at >= 500x real time at its default settings (ROS34PW2, rtol 1e-6); \
         its accuracy on case 3 is in `mgfmu bench --table 2`, on a load step in `cargo test -p mgfmu-plant \
         dq_rosenbrock -- --nocapture`."
    );
}
