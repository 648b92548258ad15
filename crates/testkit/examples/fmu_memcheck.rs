//! Memory check of the exported FMUs as an importer sees them: the FMU's
//! shared library is dlopened from the unpacked archive (libloading) and
//! driven through its fmi2 symbols only.
//!
//! For each of the three FMUs: `--cycles` times instantiate, initialize,
//! `--steps` steps (inputs set, outputs read each step), terminate, free;
//! then `--states` rounds of fmi2GetFMUstate / fmi2SetFMUstate /
//! fmi2FreeFMUstate and of serialize / deserialize / free, measuring the
//! resident set size (/proc/self/statm) after a warm-up and at the end.
//!
//! Run under valgrind by `scripts/valgrind.sh`; natively it prints the RSS
//! figures:
//!
//! ```text
//! cargo build --workspace && cargo run -p mgfmu-testkit --example fmu_memcheck -- --export /tmp/fmus
//! cargo run -p mgfmu-testkit --example fmu_memcheck -- --fmus /tmp/fmus --states 20000
//! ```

use libloading::Library;
use mgfmu_import::binding::*;
use mgfmu_import::LogEnv;
use mgfmu_model::fmi2::{BaseType, Causality};
use mgfmu_model::Start;
use mgfmu_system::{Kind, System};
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::ptr::null_mut;

/// The fmi2 functions this program calls, resolved from one library.
struct Api {
    _lib: Library,
    instantiate: fmi2InstantiateTYPE,
    free_instance: fmi2FreeInstanceTYPE,
    setup: fmi2SetupExperimentTYPE,
    enter_init: fmi2EnterInitializationModeTYPE,
    exit_init: fmi2ExitInitializationModeTYPE,
    terminate: fmi2TerminateTYPE,
    set_real: fmi2SetRealTYPE,
    get_real: fmi2GetRealTYPE,
    do_step: fmi2DoStepTYPE,
    get_state: fmi2GetFMUstateTYPE,
    set_state: fmi2SetFMUstateTYPE,
    free_state: fmi2FreeFMUstateTYPE,
    state_size: fmi2SerializedFMUstateSizeTYPE,
    serialize: fmi2SerializeFMUstateTYPE,
    deserialize: fmi2DeSerializeFMUstateTYPE,
}

fn load(path: &Path) -> Result<Api, String> {
    // SAFETY: our own FMU library; its initializers are Rust statics.
    let lib = unsafe { Library::new(path) }.map_err(|e| format!("dlopen {}: {e}", path.display()))?;
    macro_rules! sym {
        ($name:literal) => {
            // SAFETY: the symbol has the standard's signature (the export
            // layer checks each against fmi-sys' typedef at compile time).
            *unsafe { lib.get($name) }.map_err(|e| format!("{}: {e}", String::from_utf8_lossy($name)))?
        };
    }
    Ok(Api {
        instantiate: sym!(b"fmi2Instantiate"),
        free_instance: sym!(b"fmi2FreeInstance"),
        setup: sym!(b"fmi2SetupExperiment"),
        enter_init: sym!(b"fmi2EnterInitializationMode"),
        exit_init: sym!(b"fmi2ExitInitializationMode"),
        terminate: sym!(b"fmi2Terminate"),
        set_real: sym!(b"fmi2SetReal"),
        get_real: sym!(b"fmi2GetReal"),
        do_step: sym!(b"fmi2DoStep"),
        get_state: sym!(b"fmi2GetFMUstate"),
        set_state: sym!(b"fmi2SetFMUstate"),
        free_state: sym!(b"fmi2FreeFMUstate"),
        state_size: sym!(b"fmi2SerializedFMUstateSize"),
        serialize: sym!(b"fmi2SerializeFMUstate"),
        deserialize: sym!(b"fmi2DeSerializeFMUstate"),
        _lib: lib,
    })
}

/// An unpacked FMU and what is needed to drive it.
struct Fmu {
    kind: Kind,
    api: Api,
    guid: CString,
    resources: CString,
    inputs: Vec<(u32, f64)>,
    outputs: Vec<u32>,
}

fn check(what: &str, s: fmi2Status) -> Result<(), String> {
    if s == fmi2Status_fmi2OK {
        Ok(())
    } else {
        Err(format!("{what} returned status {s}"))
    }
}

macro_rules! call {
    ($f:expr, $($arg:expr),*) => {
        // SAFETY: resolved from the FMU; arguments valid for the call.
        unsafe { $f.expect("symbol")($($arg),*) }
    };
}

impl Fmu {
    fn open(kind: Kind, fmu_file: &Path, into: &Path) -> Result<Fmu, String> {
        let root = into.join(kind.name());
        let file = std::fs::File::open(fmu_file).map_err(|e| e.to_string())?;
        zip::ZipArchive::new(file).and_then(|mut z| z.extract(&root)).map_err(|e| e.to_string())?;
        let xml = std::fs::read_to_string(root.join("modelDescription.xml")).map_err(|e| e.to_string())?;
        let guid = xml.split("guid=\"").nth(1).and_then(|s| s.split('"').next()).ok_or("no guid")?;
        let so = root.join(format!("binaries/linux64/{}.so", kind.model_identifier()));
        let (_, table) = mgfmu_package::describe(kind, &System::reference()).map_err(|e| e.to_string())?;
        let of = |c: Causality| table.iter().filter(move |v| v.causality == c && v.ty == BaseType::Real);
        let start = |v: &mgfmu_model::Variable| match v.start {
            Some(Start::Real(x)) => x,
            _ => 0.0,
        };
        Ok(Fmu {
            kind,
            api: load(&so)?,
            guid: CString::new(guid).map_err(|e| e.to_string())?,
            resources: CString::new(format!("file://{}/resources", root.display())).map_err(|e| e.to_string())?,
            inputs: of(Causality::Input).map(|v| (v.vr, start(v))).collect(),
            outputs: of(Causality::Output).map(|v| v.vr).collect(),
        })
    }

    fn instantiate(&self, env: &LogEnv) -> Result<fmi2Component, String> {
        let callbacks = env.callbacks();
        let name = CString::new(self.kind.name()).expect("name");
        let c = call!(
            self.api.instantiate,
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            self.guid.as_ptr(),
            self.resources.as_ptr(),
            &callbacks,
            0,
            0
        );
        if c.is_null() {
            return Err(format!("{}: fmi2Instantiate failed: {:?}", self.kind.name(), env.take()));
        }
        check("fmi2SetupExperiment", call!(self.api.setup, c, 0, 0.0, 0.0, 0, 0.0))?;
        check("fmi2EnterInitializationMode", call!(self.api.enter_init, c))?;
        check("fmi2ExitInitializationMode", call!(self.api.exit_init, c))?;
        Ok(c)
    }

    fn step(&self, c: fmi2Component, k: usize, u: &mut Vec<f64>, y: &mut Vec<f64>) -> Result<(), String> {
        let h = 1e-3;
        let t = k as f64 * h;
        u.clear();
        u.extend(self.inputs.iter().enumerate().map(|(j, &(_, x0))| x0 * (1.0 + 1e-3 * (t * (j as f64 + 1.0)).sin())));
        let vrs: Vec<u32> = self.inputs.iter().map(|&(vr, _)| vr).collect();
        check("fmi2SetReal", call!(self.api.set_real, c, vrs.as_ptr(), vrs.len(), u.as_ptr()))?;
        check("fmi2DoStep", call!(self.api.do_step, c, t, h, 1))?;
        y.resize(self.outputs.len(), 0.0);
        check("fmi2GetReal", call!(self.api.get_real, c, self.outputs.as_ptr(), self.outputs.len(), y.as_mut_ptr()))
    }

    /// instantiate -> `steps` steps -> terminate -> free.
    fn life(&self, env: &LogEnv, steps: usize) -> Result<f64, String> {
        let c = self.instantiate(env)?;
        let (mut u, mut y) = (Vec::new(), Vec::new());
        for k in 0..steps {
            self.step(c, k, &mut u, &mut y)?;
        }
        check("fmi2Terminate", call!(self.api.terminate, c))?;
        call!(self.api.free_instance, c);
        Ok(y.first().copied().unwrap_or(0.0))
    }

    /// One round of get/set/free and serialize/deserialize/set/free.
    fn state_round(&self, c: fmi2Component, k: usize) -> Result<(), String> {
        let (mut u, mut y) = (Vec::new(), Vec::new());
        let mut s: fmi2FMUstate = null_mut();
        check("fmi2GetFMUstate", call!(self.api.get_state, c, &mut s))?;
        self.step(c, k, &mut u, &mut y)?;
        check("fmi2SetFMUstate", call!(self.api.set_state, c, s))?;
        let mut size = 0usize;
        check("fmi2SerializedFMUstateSize", call!(self.api.state_size, c, s, &mut size))?;
        let mut bytes = vec![0 as fmi2Byte; size];
        check("fmi2SerializeFMUstate", call!(self.api.serialize, c, s, bytes.as_mut_ptr(), size))?;
        check("fmi2FreeFMUstate", call!(self.api.free_state, c, &mut s))?;
        let mut r: fmi2FMUstate = null_mut();
        check("fmi2DeSerializeFMUstate", call!(self.api.deserialize, c, bytes.as_ptr(), size, &mut r))?;
        check("fmi2SetFMUstate", call!(self.api.set_state, c, r))?;
        check("fmi2FreeFMUstate", call!(self.api.free_state, c, &mut r))
    }
}

/// Resident set size in KiB, from /proc/self/statm (pages).
fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: u64 = statm.split_whitespace().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0);
    pages * page_size() / 1024
}

fn page_size() -> u64 {
    extern "C" {
        fn sysconf(name: i32) -> i64;
    }
    const SC_PAGESIZE: i32 = 30; // Linux
                                 // SAFETY: sysconf has no preconditions.
    unsafe { sysconf(SC_PAGESIZE) }.max(4096) as u64
}

fn arg(args: &[String], name: &str, default: usize) -> usize {
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn main() {
    if let Err(e) = run() {
        eprintln!("fmu_memcheck: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let cycles = arg(&args, "--cycles", 100);
    let steps = arg(&args, "--steps", 1000);
    let states = arg(&args, "--states", 1000);
    let path_arg = |name: &str| args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).map(PathBuf::from);
    if let Some(out) = path_arg("--export") {
        // Packaging is not what is checked: the script exports natively.
        let binaries =
            mgfmu_package::Binaries::host(&Kind::ALL, path_arg("--lib-dir").as_deref()).map_err(|e| e.to_string())?;
        std::fs::create_dir_all(&out).map_err(|e| e.to_string())?;
        mgfmu_package::export(&System::reference(), &Kind::ALL, &binaries, &out).map_err(|e| e.to_string())?;
        println!("exported to {}", out.display());
        return Ok(());
    }
    let fmus = path_arg("--fmus").ok_or("--fmus DIR (FMUs written by --export DIR) is required")?;
    // Unpacked beside the FMUs (no tempfile: its RNG's thread handle is a
    // "possibly lost" block of std's under valgrind, which is not the FMU's).
    let dir = fmus.join(format!("unpacked-{}", std::process::id()));
    let result = check_fmus(&fmus, &dir, cycles, steps, states);
    let _ = std::fs::remove_dir_all(&dir);
    result
}

fn check_fmus(fmus: &Path, dir: &Path, cycles: usize, steps: usize, states: usize) -> Result<(), String> {
    let env = LogEnv::new(None);
    for kind in Kind::ALL {
        let file = fmus.join(format!("{}.fmu", kind.model_identifier()));
        let fmu = Fmu::open(kind, &file, dir)?;
        let fmu_run = || -> Result<(), String> {
            let name = kind.name();
            let mut last = 0.0;
            for _ in 0..cycles {
                last = fmu.life(&env, steps)?;
            }
            println!("{name:10} {cycles} x (instantiate, {steps} steps, terminate, free): done, first output {last}");

            let c = fmu.instantiate(&env)?;
            let warm = (states / 10).max(1);
            for _ in 0..warm {
                fmu.state_round(c, 0)?;
            }
            let before = rss_kib();
            for _ in 0..states {
                fmu.state_round(c, 0)?;
            }
            let after = rss_kib();
            call!(fmu.api.free_instance, c);
            println!(
                "{name:10} {states} x (get/step/set/free + serialize/deserialize/set/free) after {warm} warm-up: \
             RSS {before} KiB -> {after} KiB ({:+} KiB)",
                after as i64 - before as i64
            );
            let log = env.take();
            if log.iter().any(|r| r.status >= 3) {
                return Err(format!("{name}: error lines: {log:?}"));
            }
            Ok(())
        };
        fmu_run().map_err(|e| format!("{}: {e}; log: {:?}", kind.name(), env.take()))?;
    }
    Ok(())
}
