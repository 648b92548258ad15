//! `mgfmu bench`: the performance tables of docs/performance.md, measured
//! side by side with the peers in one run. Prints figures; asserts nothing.
//!
//! 1. Master overhead per macro step (mgfmu, FMPy's `simulate_ssp`,
//!    libcosim through libcosimpy) on the same exported `.ssp`: the attack
//!    FMU alone and the full reference system. Master time = wall time of
//!    the stepping loop minus the time inside fmi2DoStep, which mgfmu
//!    measures per call; the FMUs' work does not depend on the master, so
//!    the peers' master time is their stepping wall time minus the same
//!    fmi2DoStep time per step.
//! 2. Real-time factor of the paper's case 3 (80 s), phasor and averaged dq,
//!    at the 1 ms macro step and at 10 ms, with the figures that show the
//!    results did not change.
//! 3. Scale: generated systems of 4..1024 DGs, each in a child process
//!    (`mgfmu __bench-scale`) so its peak memory (VmHWM) is its own.
//! 4. Sweep throughput on 1 and 2 worker threads.
//! 5. Output and the whole run: `mgfmu run` of the reference SSP as a
//!    process (CSV, Parquet, one column) against FMPy's `simulate_ssp` as a
//!    process on the same file, and the CSV and Parquet writers' own cost
//!    per 151-column row.

pub mod sweep;

use anyhow::{anyhow, Context, Result};
use mgfmu_import::ssp::{self, ComponentDef, Connector, Experiment, Ssd};
use mgfmu_master::observer::Recorder;
use mgfmu_master::scenario::{Event, EventValue, Scenario};
use mgfmu_master::{NoHooks, RunOptions};
use mgfmu_package::{reference, Binaries};
use mgfmu_system::{Kind, System};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// What `mgfmu bench` is told.
#[derive(Debug, Clone)]
pub struct BenchOptions {
    /// Scratch folder (FMUs, SSPs, CSVs).
    pub dir: PathBuf,
    /// Python with fmpy and libcosimpy for the peers; None: MGFMU_PYTHON,
    /// then .venv/bin/python, then python3.
    pub python: Option<PathBuf>,
    pub lib_dir: Option<PathBuf>,
    /// Which tables (1..=4); empty = all.
    pub tables: Vec<u8>,
    /// Largest generated system of table 3.
    pub max_dg: usize,
}

/// "Intel(R) Xeon(R) Processor, 2 cores" from /proc/cpuinfo.
pub fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, m)| m.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    format!("{cpu}, {cores} cores, {} {}", std::env::consts::OS, std::env::consts::ARCH)
}

/// Peak resident memory of this process (VmHWM), in MB.
pub fn peak_memory_mb() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let kb: f64 = s.lines().find(|l| l.starts_with("VmHWM:"))?.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1024.0)
}

/// CPU time (user + system, all threads) of this process so far, in
/// seconds, from /proc/self/stat (clock ticks of 1/100 s).
pub fn cpu_seconds() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (which is in parentheses).
    let rest = &s[s.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let (utime, stime): (f64, f64) = (f.get(11)?.parse().ok()?, f.get(12)?.parse().ok()?);
    Some((utime + stime) / 100.0)
}

fn python(opts: &BenchOptions) -> PathBuf {
    if let Some(p) = &opts.python {
        return p.clone();
    }
    if let Some(p) = std::env::var_os("MGFMU_PYTHON") {
        return p.into();
    }
    let venv = Path::new(".venv/bin/python");
    if venv.exists() {
        return venv.to_path_buf();
    }
    "python3".into()
}

fn peers_script() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("scripts/bench_peers.py")
}

/// Export the three FMUs of `system` and its SSP into `dir`.
pub fn export_system(system: &System, lib_dir: Option<&Path>, dir: &Path) -> Result<PathBuf> {
    let binaries = Binaries::host(&Kind::ALL, lib_dir)?;
    let (_, ssp) = mgfmu_package::export_with_ssp(system, &Kind::ALL, &binaries, dir)?;
    ssp.ok_or_else(|| anyhow::anyhow!("the system's SSP was not written"))
}

/// An SSP with the attack FMU of `dir` alone (its outputs declared, no
/// connections): the master's cost around one cheap FMU.
fn attack_only_ssp(system: &System, dir: &Path) -> Result<PathBuf> {
    let (_, table) = mgfmu_package::describe(Kind::Attack, system)?;
    let connectors = table
        .iter()
        // Outputs only: FMPy's runner requires every declared input to be
        // connected.
        .filter(|v| v.causality == mgfmu_fmi2::Causality::Output)
        .map(|v| Connector { name: v.name.clone(), kind: "output".into(), var_type: Some(mgfmu_fmi2::BaseType::Real) })
        .collect();
    let ssd = Ssd {
        name: "attack_only".into(),
        system_name: "attack_only".into(),
        components: vec![ComponentDef {
            name: "attack".into(),
            source: format!("resources/{}", reference::fmu_file(Kind::Attack)),
            connectors,
            parameters: Vec::new(),
        }],
        connections: Vec::new(),
        experiment: Experiment { start: Some(0.0), stop: Some(10.0), step: Some(1e-3) },
    };
    let fmu = std::fs::read(dir.join(reference::fmu_file(Kind::Attack)))?;
    let out = dir.join("attack_only.ssp");
    mgfmu_package::write_zip(
        &out,
        &[
            (ssp::SSD_FILE.to_string(), ssp::write_ssd(&ssd).into_bytes()),
            (format!("resources/{}", reference::fmu_file(Kind::Attack)), fmu),
        ],
    )?;
    Ok(out)
}

/// One mgfmu run: (wall of the stepping loop, time in fmi2DoStep, steps).
struct Timed {
    wall: f64,
    in_do_step: f64,
    /// Each component's time in its fmi2DoStep, in the system's order.
    by_component: Vec<(String, f64)>,
    steps: usize,
    recorder: Recorder,
}

impl Timed {
    /// The part of `in_do_step` inside the plant's fmi2DoStep (the
    /// component named `plant`; 0 when there is none).
    fn plant_do_step(&self) -> f64 {
        self.by_component.iter().find(|(name, _)| name == "plant").map_or(0.0, |&(_, s)| s)
    }
}

fn run_mgfmu(ssp: &Path, scenario: &Scenario, opts: RunOptions) -> Result<Timed> {
    let system = mgfmu_master::system::load(ssp)?;
    let o = mgfmu_master::run_checked(&system, scenario, &opts, &mut Recorder::default(), &mut NoHooks, None)
        .map_err(|e| anyhow!("{e}"))?;
    Ok(Timed {
        wall: o.stats.wall.as_secs_f64(),
        in_do_step: o.stats.in_do_step.as_secs_f64(),
        by_component: (o.stats.in_do_step_by_component.iter())
            .map(|(name, d)| (name.clone(), d.as_secs_f64()))
            .collect(),
        steps: o.stats.steps,
        recorder: o.recorder,
    })
}

fn peer(opts: &BenchOptions, tool: &str, ssp: &Path, stop: f64, step: f64) -> Result<(f64, usize, String), String> {
    let out = std::process::Command::new(python(opts))
        .arg(peers_script())
        .args([tool, &ssp.display().to_string(), &stop.to_string(), &step.to_string()])
        .stderr(std::process::Stdio::null())
        .output()
        .map_err(|e| format!("cannot run {}: {e}", python(opts).display()))?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line =
        text.lines().rev().find(|l| l.starts_with('{')).ok_or_else(|| format!("no result (exit {})", out.status))?;
    let v: serde_json::Value = serde_json::from_str(line).map_err(|e| e.to_string())?;
    if let Some(e) = v.get("error").and_then(|e| e.as_str()) {
        return Err(e.to_string());
    }
    let wall = v.get("wall_s").and_then(|x| x.as_f64()).ok_or("no wall_s")?;
    let steps = v.get("steps").and_then(|x| x.as_u64()).ok_or("no steps")? as usize;
    let version = v.get("version").and_then(|x| x.as_str()).unwrap_or("?").to_string();
    Ok((wall, steps, version))
}

/// A run with one recorded column, observed at start and stop only.
fn quiet_opts(stop: f64, step: f64, column: &str) -> RunOptions {
    RunOptions {
        stop: Some(stop),
        step: Some(step),
        output_interval: Some(stop),
        outputs: vec![column.into()],
        fmu_logging: false,
        ..Default::default()
    }
}

/// Table 1: master overhead.
pub fn table_overhead(opts: &BenchOptions, fmus: &Path, system: &System) -> Result<String> {
    let attack_ssp = attack_only_ssp(system, fmus)?;
    let full_ssp = fmus.join(format!("{}.ssp", system.name));
    let n_conn = mgfmu_master::system::load(&full_ssp)?.connections.len();
    let mut t = String::new();
    writeln!(t, "### 1. Master overhead per macro step (h = 1 ms, Gauss-Seidel for mgfmu, Jacobi for the peers)\n")?;
    writeln!(t, "Machine: {}\n", machine())?;
    writeln!(t, "| system | master | steps | in fmi2DoStep (us/step) | master (us/step) | master per FMU (us/step) | mgfmu faster by |")?;
    writeln!(t, "|---|---|---|---|---|---|---|")?;
    for (label, ssp, n_fmu, column, stop, fmpy_stop) in [
        ("attack FMU alone (pass-through, no connections)", &attack_ssp, 1usize, "attack.rx[1,2].omega", 20.0, 2.0),
        ("reference system (3 FMUs, connections below)", &full_ssp, 3, "plant.dg[1].omega", 20.0, 1.0),
    ] {
        let step = 1e-3;
        // Best of three: the machine is shared.
        let mut best: Option<Timed> = None;
        for _ in 0..3 {
            let r = run_mgfmu(ssp, &Scenario::default(), quiet_opts(stop, step, column))?;
            if best.as_ref().is_none_or(|b| r.wall - r.in_do_step < b.wall - b.in_do_step) {
                best = Some(r);
            }
        }
        let ours = best.expect("three runs");
        let do_step = ours.in_do_step / ours.steps as f64;
        let master = (ours.wall - ours.in_do_step) / ours.steps as f64;
        let label =
            if n_fmu == 3 { format!("reference system (3 FMUs, {n_conn} connections)") } else { label.to_string() };
        writeln!(
            t,
            "| {label} | mgfmu | {} | {:.2} | {:.2} | **{:.3}** | |",
            ours.steps,
            do_step * 1e6,
            master * 1e6,
            master * 1e6 / n_fmu as f64
        )?;
        for (tool, stop, tries, busy) in
            [("libcosim", stop, 3, false), ("libcosim", stop, 3, true), ("fmpy", fmpy_stop, 2, false)]
        {
            // libcosim steps the FMUs on worker threads; on this VM an idle
            // core wakes slowly, which costs it tens of us per step. The
            // second libcosim row keeps one core busy with a spinning thread
            // of ours, its best case.
            let spin = std::sync::atomic::AtomicBool::new(busy);
            let result = std::thread::scope(|scope| {
                if busy {
                    scope.spawn(|| {
                        while spin.load(std::sync::atomic::Ordering::Relaxed) {
                            std::hint::spin_loop();
                        }
                    });
                }
                let mut result = peer(opts, tool, ssp, stop, step);
                for _ in 1..tries {
                    if let (Ok(a), Ok(b)) = (&result, peer(opts, tool, ssp, stop, step)) {
                        if b.0 < a.0 {
                            result = Ok(b);
                        }
                    }
                }
                spin.store(false, std::sync::atomic::Ordering::Relaxed);
                result
            });
            match result {
                Ok((wall, steps, version)) => {
                    let m = (wall / steps as f64 - do_step).max(0.0);
                    let name = match (tool, busy) {
                        ("fmpy", _) => format!("FMPy {version} simulate_ssp"),
                        (_, false) => format!("libcosim (libcosimpy {version})"),
                        (_, true) => format!("libcosim (libcosimpy {version}), other core kept busy"),
                    };
                    writeln!(
                        t,
                        "| | {name} | {steps} | {:.2} (mgfmu's) | {:.2} | {:.3} | {:.0}x |",
                        do_step * 1e6,
                        m * 1e6,
                        m * 1e6 / n_fmu as f64,
                        m / master.max(1e-12)
                    )?;
                }
                Err(e) => writeln!(t, "| | {tool} | | | not measured: {e} | | |")?,
            }
        }
    }
    writeln!(t, "\nmgfmu's master time includes the fmi2Get/SetReal calls' own cost inside the FMUs and the two clock reads around every fmi2DoStep. FMPy runs to the stop time shown in its steps column and to a fifth of it; the difference removes its unpacking and instantiation. Best of three runs for mgfmu and libcosim, of two for FMPy (the machine is shared). libcosim hands each step to worker threads: with the second core idle, waking it costs tens of us per step on this VM; 'other core kept busy' runs a spinning thread beside it, libcosim's best case and the one the ratios of docs/performance.md's goals use.")?;
    Ok(t)
}

fn event(set: &str, value: EventValue) -> Event {
    Event { time: 0.0, set: set.into(), value, note: String::new() }
}

/// Means of the recorded columns matching `pattern` over [a, b].
fn window_mean(rec: &Recorder, pattern: &str, a: f64, b: f64) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for (_, col) in rec.matching(pattern) {
        for (k, &t) in rec.time.iter().enumerate() {
            if t >= a - 1e-9 && t <= b + 1e-9 {
                sum += col[k];
                n += 1;
            }
        }
    }
    sum / n.max(1) as f64
}

/// The dq state error of `got` against `reference` at the recorded times
/// from `from` on: (the largest |x - x_ref| over the largest |x_ref| of the
/// state's kind, the same over the largest |x_ref| of all states). A kind
/// is a physical quantity (`plant.dq.dg[*].v_od` and `v_oq` together, every
/// branch current together), as in the plant's tests (docs/plant.md).
fn dq_state_error(got: &Recorder, reference: &Recorder, from: f64) -> (f64, f64) {
    let kind = |name: &str| -> String {
        let leaf = name.rsplit('.').next().unwrap_or(name);
        match leaf {
            "i_re" | "i_im" => "branch current",
            "phi_d" | "phi_q" => "phi",
            "gamma_d" | "gamma_q" => "gamma",
            "i_ld" | "i_lq" => "i_l",
            "v_od" | "v_oq" => "v_o",
            other => other,
        }
        .to_string()
    };
    let rows: Vec<usize> = (0..reference.time.len()).filter(|&k| reference.time[k] >= from - 1e-9).collect();
    let states = reference.matching("plant.dq.*");
    let mut kind_max: std::collections::BTreeMap<String, f64> = Default::default();
    let mut overall: f64 = 0.0;
    for (name, col) in &states {
        let m = rows.iter().fold(0.0f64, |m, &k| m.max(col[k].abs()));
        let e = kind_max.entry(kind(name)).or_insert(0.0);
        *e = e.max(m);
        overall = overall.max(m);
    }
    let (mut per_kind, mut abs): (f64, f64) = (0.0, 0.0);
    for (name, col) in &states {
        let Some((_, mine)) = got.matching(name).into_iter().next() else { return (f64::NAN, f64::NAN) };
        let scale = kind_max[&kind(name)];
        for &k in &rows {
            let (Some(a), Some(b)) = (mine.get(k), col.get(k)) else { return (f64::NAN, f64::NAN) };
            let e = (a - b).abs();
            if scale > 0.0 {
                per_kind = per_kind.max(e / scale);
            }
            abs = abs.max(e);
        }
    }
    (per_kind, abs / overall)
}

/// Table 2: real-time factor of case 3.
pub fn table_rtf(fmus: &Path, system: &System) -> Result<String> {
    let ssp = fmus.join(format!("{}.ssp", system.name));
    let base = Scenario::built_in("case3-load-steps").ok_or_else(|| anyhow!("case3-load-steps is not built in"))?;
    let stop = 80.0;
    let mut t = String::new();
    writeln!(t, "### 2. Real-time factor, the paper's case 3 (80 simulated seconds; best of two runs)\n")?;
    writeln!(t, "Machine: {}\n", machine())?;
    writeln!(t, "| fidelity | macro step | plant integrator | output | wall (s) | real-time factor | in fmi2DoStep (s) | the plant's fmi2DoStep (s; 80 s over it) | master (us/step) | DG1,2 P 45-50 s (kW) | DG3,4 P 45-50 s (kW) | max abs(omega - 314) 10-80 s (rad/s) | first alarm (s) | dq state error vs RK4 0.05 ms, 30-80 s: per kind; of the largest state |")?;
    writeln!(t, "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    let csv = fmus.join("case3.csv");
    // (fidelity, code, macro step, plant solver settings); no settings: the
    // plant's defaults (phasor RK4 at 1 ms, dq ROS34PW2 at rtol 1e-6). Each
    // dq ROS34PW2 row follows the RK4 0.05 ms row of its macro step, the
    // reference its state error is measured against.
    type Config<'a> = (&'a str, i64, f64, &'a [(&'a str, f64)]);
    const RK4_005: &[(&str, f64)] = &[("plant.solver.method_dq", 1.0)];
    const RK4_01: &[(&str, f64)] = &[("plant.solver.method_dq", 1.0), ("plant.solver.h_max_dq", 1e-4)];
    let configs: [Config; 7] = [
        ("phasor", 1, 1e-3, &[]),
        ("phasor", 1, 1e-2, &[("plant.solver.h_max_phasor", 1e-2)]),
        ("averaged dq", 2, 1e-3, RK4_005),
        ("averaged dq", 2, 1e-3, &[]),
        ("averaged dq", 2, 1e-2, RK4_005),
        ("averaged dq", 2, 1e-2, &[]),
        ("averaged dq", 2, 1e-2, RK4_01),
    ];
    let mut reference: Option<Recorder> = None;
    let mut budgets: Vec<String> = Vec::new();
    for (fid, code, h, settings) in configs {
        {
            for with_csv in [true, false] {
                let mut sc = base.clone();
                sc.events.push(event("plant.fidelity", EventValue::Int(code)));
                for &(var, v) in settings {
                    let value =
                        if var.ends_with("method_dq") { EventValue::Int(v as i64) } else { EventValue::Real(v) };
                    sc.events.push(event(var, value));
                }
                let opts = RunOptions {
                    stop: Some(stop),
                    step: Some(h),
                    output_interval: Some(0.01),
                    outputs: if with_csv {
                        Vec::new()
                    } else {
                        let mut o: Vec<String> =
                            vec!["plant.dg[*].P".into(), "plant.dg[*].omega".into(), "controller.rx[*].t_alarm".into()];
                        if code == 2 {
                            o.push("plant.dq.*".into());
                        }
                        o
                    },
                    results: with_csv.then(|| csv.clone()),
                    fmu_logging: false,
                    ..Default::default()
                };
                // Best of two: the machine is shared.
                let mut r = run_mgfmu(&ssp, &sc, opts.clone())?;
                let again = run_mgfmu(&ssp, &sc, opts)?;
                if again.wall < r.wall {
                    r = again;
                }
                let rec = &r.recorder;
                let p12 = (window_mean(rec, "plant.dg[1].P", 45.0, 50.0)
                    + window_mean(rec, "plant.dg[2].P", 45.0, 50.0))
                    / 2e3;
                let p34 = (window_mean(rec, "plant.dg[3].P", 45.0, 50.0)
                    + window_mean(rec, "plant.dg[4].P", 45.0, 50.0))
                    / 2e3;
                let mut dev: f64 = 0.0;
                for (_, col) in rec.matching("plant.dg[*].omega") {
                    for (k, &tt) in rec.time.iter().enumerate() {
                        if tt >= 10.0 {
                            dev = dev.max((col[k] - system.omega_star).abs());
                        }
                    }
                }
                let first_alarm = rec
                    .matching("controller.rx[*].t_alarm")
                    .iter()
                    .filter_map(|(_, c)| c.last().copied())
                    .filter(|&x| x >= 0.0)
                    .fold(f64::INFINITY, f64::min);
                let sub = match (code, settings) {
                    (1, []) => "RK4, 1 ms substeps".to_string(),
                    (1, [(_, s)]) => format!("RK4, {} ms substeps", s * 1e3),
                    (_, []) => "ROS34PW2, rtol 1e-6 (default)".to_string(),
                    (_, [_]) => "RK4, 0.05 ms substeps".to_string(),
                    (_, [_, (_, s)]) => format!("RK4, {} ms substeps", s * 1e3),
                    _ => "?".to_string(),
                };
                let accuracy = if code != 2 || with_csv {
                    "-".to_string()
                } else if settings == RK4_005 {
                    reference = Some(r.recorder.clone());
                    "(the reference)".to_string()
                } else {
                    match (&reference, settings.is_empty()) {
                        (Some(rf), true) => {
                            let (kind, overall) = dq_state_error(&r.recorder, rf, 30.0);
                            format!("{kind:.1e}; {overall:.1e}")
                        }
                        _ => "-".to_string(),
                    }
                };
                if settings.is_empty() && h == 1e-3 && !with_csv {
                    budgets.push(step_budget(fid, h, &r, stop / 500.0));
                }
                let output = match (with_csv, code) {
                    (true, _) => "CSV, 151 columns every 10 ms",
                    (false, 1) => "3 signal groups in memory",
                    (false, _) => "3 signal groups and the dq states in memory",
                };
                writeln!(
                    t,
                    "| {fid} | {} ms | {sub} | {output} | {:.3} | **{:.0}x** | {:.3} | {:.3} ({:.0}x) | {:.2} | {p12:.3} | {p34:.3} | {dev:.3} | {first_alarm:.3} | {accuracy} |",
                    h * 1e3,
                    r.wall,
                    stop / r.wall,
                    r.in_do_step,
                    r.plant_do_step(),
                    stop / r.plant_do_step(),
                    (r.wall - r.in_do_step) / r.steps as f64 * 1e6
                )?;
            }
        }
    }
    writeln!(
        t,
        "\nGoal (issue 13): averaged dq case 3 at >= 500x real time at the plant's default settings, with the \
         state error against RK4 at 0.05 ms <= 1e-6 after the load step (30 s), on the basis of the issue's 67x: the \
         whole run at case 3's benchmark step h = 10 ms with the signals in memory (docs/performance.md, \"The macro \
         step and the plant substeps chosen for case 3\"); at h = 1 ms, the step of `mgfmu demo`, the plant's own \
         fmi2DoStep carries the goal and the whole run is bounded by the per-step budget below. \"The plant's fmi2DoStep\" is the time \
         inside the plant FMU's fmi2DoStep alone (the FMI layer's checks included; the plant bench, without \
         FMI and without the other FMUs sharing the caches, is faster); the whole run also pays the controller, \
         the attack FMU and the master, which cap even the phasor plant at 1 ms macro steps. State error: the recorded dq states every 10 ms from 30 s to 80 s; per kind = over the largest \
         |x_ref| of the same quantity (d and q axes together, all branch currents together), and over the \
         largest |x_ref| of all states."
    )?;
    for b in budgets {
        writeln!(t, "\n{b}")?;
    }
    Ok(t)
}

/// Where a macro step (`h`, s) goes in a run of table 2 with the plant at
/// its defaults and the signals in memory, against the time per step at
/// which the run would meet `goal_wall` (s).
fn step_budget(fidelity: &str, h: f64, r: &Timed, goal_wall: f64) -> String {
    let per_step = |s: f64| s / r.steps as f64 * 1e6;
    let parts: Vec<String> =
        r.by_component.iter().map(|(name, s)| format!("the {name}'s fmi2DoStep {:.2}", per_step(*s))).collect();
    format!(
        "Per {} ms macro step, {fidelity} plant at its defaults, signals in memory (us): whole run {:.2}, of which {}, \
         and the master with the FMI calls around the steps and the recording {:.2}. 500x real time leaves {:.2} \
         for all of it.",
        h * 1e3,
        per_step(r.wall),
        parts.join(", "),
        per_step(r.wall - r.in_do_step),
        per_step(goal_wall),
    )
}

/// The generated system of table 3 (seed 7) and of `mgfmu generate`:
/// `generated_system(n, seed)` with a communication chord every 8 DGs, a
/// leader every 64 DGs, and the LTI attack cut to its first 8 components
/// (see docs/performance.md: the attack FMU declares F and G densely,
/// m^2 + m n parameters each).
pub fn scale_system(n: usize, seed: u64) -> System {
    let mut s = mgfmu_system::generated_system(n, seed);
    s.name = format!("generated_{n}");
    if n >= 16 {
        for i in (1..=n).step_by(8) {
            let j = (i + n / 2 - 1) % n + 1;
            let e = [i.min(j), i.max(j)];
            if i != j && !s.communication.edges.iter().any(|&[a, b]| [a.min(b), a.max(b)] == e) {
                s.communication.edges.push(e);
            }
        }
        if let Some(w) = &mut s.communication.weights {
            w.resize(s.communication.edges.len(), 1.0);
        }
        for i in (0..n).step_by(64) {
            s.communication.pinning[i] = 1.0;
        }
    }
    s.attack.keep_components(8);
    s
}

/// One run of `mgfmu __bench-scale`.
pub struct ScaleRun {
    pub n: usize,
    pub stop: f64,
    pub step: f64,
    /// `plant.solver.h_max_phasor`, set at the start; `None`: the plant's default.
    pub phasor_substep: Option<f64>,
    /// Load `dir/generated_<n>.ssp` as an earlier run exported it.
    pub reuse_export: bool,
    /// Only export (as `mgfmu export` does, in a process of its own).
    pub export_only: bool,
}

/// `mgfmu __bench-scale`: one size, in this (child) process. Returns a
/// JSON line.
pub fn scale_child(run: &ScaleRun, dir: &Path, library: Option<&Path>) -> Result<String> {
    let ScaleRun { n, stop, step, phasor_substep, reuse_export, export_only } = *run;
    let t0 = Instant::now();
    let system = scale_system(n, 7);
    std::fs::create_dir_all(dir)?;
    let earlier = dir.join(format!("{}.ssp", system.name));
    let reused = reuse_export && earlier.is_file();
    let ssp = if reused { earlier } else { export_system(&system, library, dir)? };
    let export_s = t0.elapsed().as_secs_f64();
    if export_only {
        return Ok(serde_json::json!({"n": n, "export_s": export_s, "peak_mb": peak_memory_mb()}).to_string());
    }
    let t1 = Instant::now();
    let cpu1 = cpu_seconds();
    // As `mgfmu run` loads: each FMU instantiated as soon as it is open.
    let (checked, instances) = mgfmu_master::system::load_for_run(&ssp, &Default::default())?;
    let load_s = t1.elapsed().as_secs_f64();
    let links = system.communication.directed_links().len();
    let opts = quiet_opts(stop, step, "plant.dg[1].omega");
    let mut scenario = Scenario::default();
    if let Some(h) = phasor_substep {
        scenario.events.push(event("plant.solver.h_max_phasor", EventValue::Real(h)));
    }
    let mut recorder = Recorder::default();
    let o = mgfmu_master::run_loaded(&checked, instances, &scenario, &opts, &mut recorder, &mut NoHooks, None)
        .map_err(|e| anyhow!("{e}"))?;
    // The result, to compare substeps and builds by.
    let omega_1_end = recorder.column("plant.dg[1].omega").and_then(|c| c.last().copied());
    let total = t1.elapsed().as_secs_f64();
    let cpu_total = cpu_seconds().zip(cpu1).map(|(b, a)| b - a);
    let run_s = o.stats.wall.as_secs_f64();
    Ok(serde_json::json!({
        "n": n,
        "buses": system.electrical.buses,
        "links": links,
        "connections": checked.connections.len(),
        "export_s": (!reused).then_some(export_s),
        "load_s": load_s,
        "init_s": total - run_s,
        // CPU (all threads) of load + init + run: on a busy machine the wall
        // figures above include waiting for a core.
        "load_init_run_cpu_s": cpu_total,
        "run_s": run_s,
        "in_do_step_s": o.stats.in_do_step.as_secs_f64(),
        "sim_s": stop,
        "phasor_substep_s": phasor_substep,
        "omega_1_end": omega_1_end,
        "peak_mb": peak_memory_mb(),
    })
    .to_string())
}

/// Table 3: scale, one child process per size.
pub fn table_scale(opts: &BenchOptions) -> Result<String> {
    let exe = std::env::current_exe()?;
    let mut t = String::new();
    writeln!(
        t,
        "### 3. Scale: generated systems, phasor, the full three-FMU co-simulation, 10 simulated s at h = 10 ms, \
         the phasor plant's RK4 substep `solver.h_max_phasor` = 10 ms (default 1 ms; see docs/performance.md, \
         \"Large systems\")\n"
    )?;
    writeln!(t, "Machine: {}\n", machine())?;
    writeln!(t, "| DGs | buses | Sigma links | connections | export (s) | load + init (s) | run 10 s (s) | wall per simulated s (s) | per DG and simulated s (ms) | relative to n log n | total (s) | load + init + run CPU (s) | peak memory (MB) |")?;
    writeln!(t, "|---|---|---|---|---|---|---|---|---|---|---|---|---|")?;
    let mut base: Option<f64> = None;
    for n in [4usize, 16, 64, 256, 1024, 10_000].into_iter().filter(|&n| n <= opts.max_dg) {
        let dir = opts.dir.join(format!("scale_{n}"));
        // Export in a process of its own, as `mgfmu export` does; then load,
        // initialize and run in a fresh one, as `mgfmu run` does.
        let child = |stage: &[&str]| -> Result<std::result::Result<serde_json::Value, String>> {
            let mut cmd = std::process::Command::new(&exe);
            cmd.args(["__bench-scale", "--n", &n.to_string(), "--stop", "10", "--step", "0.01"]);
            cmd.args(["--phasor-substep", "0.01", "--dir", &dir.display().to_string()]);
            cmd.args(stage);
            if let Some(l) = &opts.lib_dir {
                cmd.arg("--lib-dir").arg(l);
            }
            let out = cmd.output().with_context(|| format!("cannot run {}", exe.display()))?;
            let text = String::from_utf8_lossy(&out.stdout);
            Ok(match text.lines().rev().find(|l| l.starts_with('{')) {
                Some(line) => Ok(serde_json::from_str(line)?),
                None => Err(String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("no output").to_string()),
            })
        };
        let both = match child(&["--export-only"])? {
            Ok(exported) => child(&["--reuse-export"])?.map(|v| (exported, v)),
            Err(why) => Err(why),
        };
        let (exported, v) = match both {
            Ok(both) => both,
            Err(why) => {
                writeln!(t, "| {n} | failed: {why} | | | | | | | | | | | |")?;
                continue;
            }
        };
        let f = |k: &str| {
            match k {
                "export_s" => exported.get(k),
                _ => v.get(k),
            }
            .and_then(|x| x.as_f64())
            .unwrap_or(f64::NAN)
        };
        let peak_mb = f("peak_mb").max(exported.get("peak_mb").and_then(|x| x.as_f64()).unwrap_or(0.0));
        let per_s = f("run_s") / f("sim_s");
        let nlogn = n as f64 * (n as f64).log2().max(1.0);
        let rel = per_s / nlogn;
        let b = *base.get_or_insert(rel);
        writeln!(
            t,
            "| {n} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.4} | {:.3} | {:.2} | {:.2} | {:.2} | {:.0} |",
            f("buses"),
            f("links"),
            f("connections"),
            f("export_s"),
            f("init_s"),
            f("run_s"),
            per_s,
            per_s / n as f64 * 1e3,
            rel / b,
            f("export_s") + f("init_s") + f("run_s"),
            f("load_init_run_cpu_s"),
            peak_mb
        )?;
        let _ = std::fs::remove_dir_all(&dir);
    }
    writeln!(t, "\n'relative to n log n': (wall per simulated s) / (n log2 n), divided by the 4-DG value; it stays at or below 1 while the cost grows no faster than n log n. 'CPU' is load + init + run in CPU seconds (wall figures on a busy machine include waiting for a core).")?;
    writeln!(t, "\nGoals: load + init of 1024 DGs <= 0.3 s; 10,000 DGs export, load, initialize and simulate 10 s within 60 s in total, peak memory <= 4 GB.")?;
    Ok(t)
}

/// Table 4: sweep throughput on 1 and 2 threads.
pub fn table_sweep(fmus: &Path, system: &System) -> Result<String> {
    let ssp = fmus.join(format!("{}.ssp", system.name));
    let file = sweep::SweepFile::from_toml(
        "stop = 20.0\nstep = 0.01\n[parameters]\nbeta = [1.0, 2.0]\nkind = [\"bias\", \"ramp\", \"lti\", \"noise\"]\nmagnitude = [1.0, 3.0]\nlink = [\"4->1\", \"1->2\"]\nonset = [5.0, 10.0]\n",
        "bench",
    )?;
    let specs = file.runs();
    let mut t = String::new();
    writeln!(
        t,
        "### 4. Sweep throughput (`mgfmu sweep`, {} runs of 20 simulated s at h = 10 ms, reference system)\n",
        specs.len()
    )?;
    writeln!(t, "Machine: {}\n", machine())?;
    writeln!(t, "Each worker thread loads (unpacks, dlopens) the system once, then runs its share; wall time includes that. Best of three sweeps per thread count.\n")?;
    writeln!(t, "| threads | wall (s) | runs/s | speed-up | cores obtained (CPU s / wall s) | failed runs |")?;
    writeln!(t, "|---|---|---|---|---|---|")?;
    let mut one = None;
    for threads in [1usize, 2] {
        // Best of three: the machine is shared; the cores column says how
        // much of it the sweep got.
        let mut best: Option<(sweep::SweepOutcome, f64)> = None;
        for _ in 0..3 {
            let cpu0 = cpu_seconds().unwrap_or(f64::NAN);
            let o = sweep::run_sweep(&ssp, &file, &specs, threads, &mut Vec::new(), false)?;
            let cores = (cpu_seconds().unwrap_or(f64::NAN) - cpu0) / o.wall_s;
            if best.as_ref().is_none_or(|(b, _)| o.wall_s < b.wall_s) {
                best = Some((o, cores));
            }
        }
        let (o, cores) = best.expect("three sweeps");
        let rate = o.runs as f64 / o.wall_s;
        let base = *one.get_or_insert(rate);
        writeln!(
            t,
            "| {threads} | {:.2} | {rate:.1} | **{:.2}x** | {cores:.2} | {} |",
            o.wall_s,
            rate / base,
            o.failed
        )?;
    }
    Ok(t)
}

/// All tables, printed as they finish; returns the markdown.
pub fn run(opts: &BenchOptions) -> Result<String> {
    let want = |k: u8| opts.tables.is_empty() || opts.tables.contains(&k);
    let system = System::reference();
    let fmus = opts.dir.join("fmus");
    std::fs::create_dir_all(&fmus)?;
    export_system(&system, opts.lib_dir.as_deref(), &fmus)?;
    let mut all = format!("## mgfmu bench\n\nMachine: {}\n\n", machine());
    let mut emit = |s: String| {
        println!("{s}");
        all.push_str(&s);
        all.push('\n');
    };
    if want(1) {
        emit(table_overhead(opts, &fmus, &system)?);
    }
    if want(2) {
        emit(table_rtf(&fmus, &system)?);
    }
    if want(3) {
        emit(table_scale(opts)?);
    }
    if want(4) {
        emit(table_sweep(&fmus, &system)?);
    }
    if want(5) {
        emit(table_output(opts, &fmus, &system)?);
    }
    Ok(all)
}

#[repr(C)]
struct Timeval {
    sec: i64,
    usec: i64,
}

/// `struct rusage` of Linux (two timevals, then 14 longs).
#[repr(C)]
struct Rusage {
    utime: Timeval,
    stime: Timeval,
    rest: [i64; 14],
}

extern "C" {
    fn getrusage(who: std::ffi::c_int, usage: *mut Rusage) -> std::ffi::c_int;
}

/// User + system CPU seconds of `who`: RUSAGE_CHILDREN (-1, the waited-for
/// children and their descendants) or RUSAGE_THREAD (1, this thread).
fn rusage_cpu(who: std::ffi::c_int) -> f64 {
    let mut u = Rusage { utime: Timeval { sec: 0, usec: 0 }, stime: Timeval { sec: 0, usec: 0 }, rest: [0; 14] };
    // SAFETY: getrusage writes one struct rusage, which `u` is.
    if unsafe { getrusage(who, &mut u) } != 0 {
        return f64::NAN;
    }
    let t = |v: &Timeval| v.sec as f64 + v.usec as f64 * 1e-6;
    t(&u.utime) + t(&u.stime)
}

fn children_cpu() -> f64 {
    rusage_cpu(-1)
}

/// A whole process, best of `tries` (the machine is shared): (wall, CPU
/// of the process and everything it started), each the smallest seen.
fn best_process(tries: usize, mut command: impl FnMut() -> std::process::Command) -> Result<(f64, f64), String> {
    let (mut wall, mut cpu) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..tries {
        let mut cmd = command();
        let (t, c) = (Instant::now(), children_cpu());
        let out = cmd.output().map_err(|e| format!("cannot start: {e}"))?;
        wall = wall.min(t.elapsed().as_secs_f64());
        cpu = cpu.min(children_cpu() - c);
        if !out.status.success() {
            let err = String::from_utf8_lossy(&out.stderr);
            return Err(format!("exit {}: {}", out.status, err.lines().last().unwrap_or("")));
        }
    }
    Ok((wall, cpu))
}

/// Table 5: the output path and the whole run against FMPy.
pub fn table_output(opts: &BenchOptions, fmus: &Path, system: &System) -> Result<String> {
    let ssp = fmus.join(format!("{}.ssp", system.name));
    let exe = std::env::current_exe()?;
    let scratch = opts.dir.join("output");
    let checked = mgfmu_master::system::load(&ssp)?;
    let (stop, step) = (checked.experiment.stop.unwrap_or(10.0), checked.experiment.step.unwrap_or(1e-3));
    let rows = (stop / step).round() as usize + 1;
    let mut t = String::new();
    writeln!(
        t,
        "### 5. Output and the whole run: `mgfmu run {}` ({stop} s at h = {} ms, {rows} rows, `--no-plots`)\n",
        ssp.file_name().map_or(String::new(), |n| n.to_string_lossy().into_owned()),
        step * 1e3
    )?;
    writeln!(t, "Machine: {}\n", machine())?;
    writeln!(
        t,
        "| run (whole process) | wall (s) | CPU (s) | output, us/row: CPU; wall | FMPy / this (wall; CPU) | goal |"
    )?;
    writeln!(t, "|---|---|---|---|---|---|")?;
    let run = |out: &str, extra: &[&str]| {
        let extra: Vec<String> = extra.iter().map(|s| s.to_string()).collect();
        let (exe, ssp, out) = (exe.clone(), ssp.clone(), scratch.join(out));
        best_process(5, move || {
            let mut c = std::process::Command::new(&exe);
            c.arg("run").arg(&ssp).args(["--quiet", "--no-plots", "--out"]).arg(&out).args(&extra);
            c
        })
    };
    let one = run("one", &["--outputs", "plant.dg[1].omega"]);
    let csv = run("csv", &[]);
    let parquet = run("parquet", &["--format", "parquet"]);
    let py = python(opts);
    let script = peers_script();
    let fmpy = best_process(2, || {
        let mut c = std::process::Command::new(&py);
        c.arg(&script).args(["fmpy-whole", &ssp.display().to_string(), &stop.to_string(), &step.to_string()]);
        c
    });
    let columns = |dir: &str| -> String {
        mgfmu_master::observer::read_csv(&scratch.join(dir).join("results.csv"))
            .map_or(String::new(), |r| format!(", {} columns", r.names.len() + 1))
    };
    let per_row = |full: &Result<(f64, f64), String>| match (full, &one) {
        (Ok(f), Ok(o)) => {
            format!("**{:.2}**; {:.2}", (f.1 - o.1) / rows as f64 * 1e6, (f.0 - o.0) / rows as f64 * 1e6)
        }
        _ => String::new(),
    };
    for (label, r, goal, cost) in [
        (
            format!("mgfmu, CSV, every output{}", columns("csv")),
            &csv,
            "**<= 4 us**/row, CPU and wall; **>= 30x** FMPy",
            per_row(&csv),
        ),
        ("mgfmu, Parquet, every output".to_string(), &parquet, "**>= 30x** FMPy", per_row(&parquet)),
        ("mgfmu, CSV, one column (`--outputs plant.dg[1].omega`)".to_string(), &one, "", "(the baseline)".to_string()),
    ] {
        match (r, &fmpy) {
            (Ok(w), Ok(f)) => writeln!(
                t,
                "| {label} | {:.3} | {:.3} | {cost} | **{:.1}x**; {:.1}x | {goal} |",
                w.0,
                w.1,
                f.0 / w.0,
                f.1 / w.1
            )?,
            (Ok(w), Err(e)) => {
                writeln!(t, "| {label} | {:.3} | {:.3} | {cost} | FMPy not measured: {e} | {goal} |", w.0, w.1)?
            }
            (Err(e), _) => writeln!(t, "| {label} | not measured: {e} | | | | {goal} |")?,
        }
    }
    match &fmpy {
        Ok(f) => writeln!(t, "| FMPy simulate_ssp (python process: start, import, unpack, run, results in memory) | {:.3} | {:.3} | | 1x | |", f.0, f.1)?,
        Err(e) => writeln!(t, "| FMPy simulate_ssp | not measured: {e} | | | | |")?,
    }

    // The writers alone, in this process, on the rows of a real run.
    let recorded = mgfmu_master::run_checked(
        &checked,
        &Scenario::default(),
        &RunOptions { stop: Some(2.0), fmu_logging: false, ..Default::default() },
        &mut Recorder::default(),
        &mut NoHooks,
        None,
    )
    .map_err(|e| anyhow!("{e}"))?
    .recorder;
    let types: Vec<Option<mgfmu_fmi2::BaseType>> = recorded
        .names
        .iter()
        .map(|n| {
            let (c, v) = n.split_once('.')?;
            checked.components.iter().find(|k| k.name == c)?.variable(v)?.base_type()
        })
        .collect();
    let table: Vec<Vec<f64>> = (0..recorded.rows())
        .map(|k| std::iter::once(recorded.time[k]).chain(recorded.data.iter().map(|c| c[k])).collect())
        .collect();
    writeln!(t, "\n| writer alone ({} rows of {} columns from a 2 s run, this thread) | CPU us/row | wall us/row | bytes/row | goal |", table.len(), recorded.names.len() + 1)?;
    writeln!(t, "|---|---|---|---|---|")?;
    for (format, goal) in [(mgfmu_master::output::Format::Csv, ""), (mgfmu_master::output::Format::Parquet, "")] {
        let path = scratch.join(format.file_name());
        std::fs::create_dir_all(&scratch)?;
        // The thread's CPU time moves in scheduler ticks: the writes are
        // repeated for at least 0.3 s and the CPU time is their mean; the
        // wall time is the best single write.
        let (start, mut repeats, mut wall) = (rusage_cpu(1), 0usize, f64::INFINITY);
        let begun = Instant::now();
        while repeats < 5 || begun.elapsed().as_secs_f64() < 0.3 {
            let d = mgfmu_master::output::time_writer(&path, format, &recorded.names, &types, &table)
                .map_err(|e| anyhow!("{e}"))?;
            wall = wall.min(d.as_secs_f64());
            repeats += 1;
        }
        let cpu = (rusage_cpu(1) - start) / repeats as f64;
        let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
        let per_row = |x: f64| x / table.len() as f64 * 1e6;
        writeln!(
            t,
            "| {} | {:.2} | {:.2} | {:.0} | {goal} |",
            format.name(),
            per_row(cpu),
            per_row(wall),
            size as f64 / table.len() as f64
        )?;
    }
    writeln!(t, "\nWhole processes, best of five (FMPy: of two) for wall clock and CPU (user + system of the process and its children, getrusage) each: the mgfmu rows include unpacking the SSP, loading the FMUs, the guarded child process and writing the file; FMPy's includes Python's start and imports, and keeps its results in memory (it writes no file). 'output' is the whole path's cost per row, the run's CPU (and wall) time minus the one-column run's: the FMUs' getters for every column, formatting, the hand-off and the file's write(2)s (about 1.3 us of system time per row to put 1.8 kB in the page cache). Under the guard the child formats each CSV row into memory it shares with the parent and commits it there (no system call), and writes it out itself in 256 KiB writes; the parent writes only what a child that crashed or stalls left unwritten. Parquet rows' values go through a shared ring to the parent, which runs the Parquet writer on the other core. 'writer alone' is the CSV or Parquet writer in one thread on recorded rows: its CPU time (getrusage(RUSAGE_THREAD), the write(2) calls' system time included) the mean of as many writes as fill 0.3 s, its wall time the best of them. CPU times are the figures to compare on a shared machine: wall times move with the other jobs.")?;
    Ok(t)
}
