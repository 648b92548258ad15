//! Probes: the checks that call into the FMU's binary run in a child
//! process (`mgfmu __check-probe NAME DIR`, the current executable again),
//! one per probe, so a crash or a hang in the FMU is a finding, not the
//! end of the checker.
//!
//! The child writes one JSON object per line to stdout as it goes
//! (`{"at": ...}` before each risky call, findings, checks, skips, and
//! `{"done": true}` last); the parent reads them back and reports where a
//! child that died without `done` was.

use super::md::{base_type_of, causality_of, initial_of};
use super::report::{Finding, Report, Severity};
use mgfmu_fmi2::md::ScalarVariable;
use mgfmu_fmi2::strict::{self, SourceMap};
use mgfmu_fmi2::{BaseType, Causality, Initial, ModelDescription};
use mgfmu_import::binary::Platform;
use mgfmu_sandbox::Policy;
use std::io::{BufRead, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The hidden subcommand the checker re-executes itself with.
pub const COMMAND: &str = "__check-probe";

/// The rule of a finding about the confinement: a refused call, or a
/// sandbox that could not be set up.
pub(crate) const SANDBOX_RULE: &str = "mgfmu sandbox";

/// The writer a probe reports through (JSON lines on stdout).
pub(crate) struct Out {
    sink: Box<dyn Write>,
    once: std::collections::HashSet<(String, String)>,
}

impl Out {
    fn stdout() -> Out {
        Out { sink: Box::new(std::io::stdout()), once: Default::default() }
    }

    /// A finding reported at most once per (rule, location) in this probe:
    /// a variable that cannot be read fails at every read.
    pub(crate) fn finding_once(&mut self, severity: Severity, rule: &str, location: String, message: String) {
        if self.once.insert((rule.to_string(), location.clone())) {
            self.finding(severity, rule, location, message)
        }
    }

    fn line(&mut self, value: serde_json::Value) {
        // Flushed per line: the parent must see the last `at` if we crash.
        let _ = writeln!(self.sink, "{value}");
        let _ = self.sink.flush();
    }

    pub(crate) fn at(&mut self, what: &str) {
        self.line(serde_json::json!({ "at": what }));
    }

    fn finding(&mut self, severity: Severity, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        let finding = Finding { severity, rule: rule.into(), location: location.into(), message: message.into() };
        self.line(serde_json::json!({ "finding": finding }));
    }

    pub(crate) fn error(&mut self, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        self.finding(Severity::Error, rule, location, message)
    }

    pub(crate) fn warning(&mut self, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        self.finding(Severity::Warning, rule, location, message)
    }

    pub(crate) fn checked(&mut self, what: &str) {
        self.line(serde_json::json!({ "check": what }));
    }

    pub(crate) fn skip(&mut self, what: &str) {
        self.line(serde_json::json!({ "skip": what }));
    }

    fn done(&mut self) {
        self.line(serde_json::json!({ "done": true }));
    }
}

/// Settings passed to every probe.
#[derive(Debug, Clone, Default)]
pub struct RunSettings {
    pub stop: Option<f64>,
    pub step: Option<f64>,
    /// Libraries loaded with RTLD_GLOBAL before the FMU binary, for FMUs
    /// that expect their execution tool's libraries in the process
    /// (pythonfmu's binary needs libpython's symbols).
    pub preload: Vec<PathBuf>,
}

/// Where and how the probes of one FMU run.
pub(crate) struct ProbeEnv<'a> {
    /// The executable that understands [`COMMAND`].
    pub(crate) exe: &'a Path,
    /// The unpacked FMU.
    pub(crate) root: &'a Path,
    pub(crate) settings: &'a RunSettings,
    pub(crate) timeout: Duration,
    /// The confinement and the probe's scratch folder (its `TMPDIR`, the only
    /// folder it may write); `None` runs the probes unconfined.
    pub(crate) sandbox: Option<(&'a Policy, &'a Path)>,
}

/// Run one probe in a child and merge what it said into `report`.
pub(crate) fn run_child(env: &ProbeEnv, probe: &str, report: &mut Report) {
    let (exe, timeout) = (env.exe, env.timeout);
    let mut cmd = probe_command(exe, probe, env.root, env.settings);
    if let Some((policy, scratch)) = env.sandbox {
        cmd.env(mgfmu_sandbox::POLICY_ENV, mgfmu_sandbox::policy_to_env(policy)).env("TMPDIR", scratch);
    }
    let where_ = format!("probe {probe}");
    let mut child = match spawn(&mut cmd) {
        Ok(c) => c,
        Err(e) => {
            report.error("mgfmu", where_, format!("cannot start {}: {e}", exe.display()));
            return;
        }
    };
    // Readers on threads, so a chatty FMU cannot block on a full pipe.
    let (out_thread, err_thread) = read_pipes(&mut child);
    let status = wait_or_kill(&mut child, timeout, &where_, report);
    let lines = out_thread.join().unwrap_or_default();
    let stderr = err_thread.join().unwrap_or_default();
    // The sandbox's supervisor logs each refused call to the probe's stderr.
    // Each refused call once per FMU: every probe instantiates, and would
    // report the same attempt again.
    let denials: Vec<_> =
        mgfmu_sandbox::read_denials(&stderr).into_iter().filter(|d| report.first_denial_of(&d.call)).collect();
    if !denials.is_empty() {
        let message = format!(
            "the FMU attempted what a confined FMU may not; refused (the call failed with EPERM): {}",
            mgfmu_sandbox::describe(&denials)
        );
        report.error(SANDBOX_RULE, where_.clone(), message);
    }
    let Some(last_at) = merge_probe_lines(&lines, &where_, report) else { return };
    let tail: String = stderr
        .lines()
        .filter(|l| !l.starts_with("denied "))
        .rev()
        .take(3)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect::<Vec<_>>()
        .join(" | ");
    let stderr_note = if tail.is_empty() { String::new() } else { format!("; stderr: {tail}") };
    let how = match status {
        None => format!("did not finish within {} s (hang?)", timeout.as_secs_f64()),
        Some(s) => match exit_signal(&s) {
            Some(sig) => format!("crashed with signal {sig}{}", signal_name(sig)),
            None => format!("exited with code {:?} before finishing", s.code()),
        },
    };
    report.error("FMI2 2.1", where_, format!("the FMU {how} during: {last_at}{stderr_note}"));
}

/// `exe __check-probe PROBE ROOT` with the run settings, its output piped.
fn probe_command(exe: &Path, probe: &str, root: &Path, settings: &RunSettings) -> Command {
    let mut cmd = Command::new(exe);
    cmd.arg(COMMAND).arg(probe).arg(root);
    if let Some(s) = settings.stop {
        cmd.arg("--stop").arg(s.to_string());
    }
    if let Some(s) = settings.step {
        cmd.arg("--step").arg(s.to_string());
    }
    for p in &settings.preload {
        cmd.arg("--preload").arg(p);
    }
    cmd.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped());
    cmd
}

/// The child's stdout lines and stderr text, each read on a thread.
fn read_pipes(child: &mut Child) -> (JoinHandle<Vec<String>>, JoinHandle<String>) {
    let stdout = child.stdout.take();
    let stderr = child.stderr.take();
    let out_thread = std::thread::spawn(move || {
        let mut lines = Vec::new();
        if let Some(s) = stdout {
            for l in std::io::BufReader::new(s).lines() {
                match l {
                    Ok(l) => lines.push(l),
                    Err(_) => break,
                }
            }
        }
        lines
    });
    let err_thread = std::thread::spawn(move || {
        let mut text = String::new();
        if let Some(mut s) = stderr {
            let _ = s.read_to_string(&mut text);
        }
        text
    });
    (out_thread, err_thread)
}

/// The child's exit status; None when it was killed, after `timeout` or
/// because it could not be waited for (reported).
fn wait_or_kill(child: &mut Child, timeout: Duration, where_: &str, report: &mut Report) -> Option<ExitStatus> {
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(s)) => return Some(s),
            Ok(None) if start.elapsed() > timeout => {
                // Our own child, by its id.
                let _ = child.kill();
                let _ = child.wait();
                return None;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(e) => {
                report.error("mgfmu", where_, format!("cannot wait for the probe: {e}"));
                let _ = child.kill();
                return None;
            }
        }
    }
}

/// The child's JSON lines into `report` (findings located at the probe);
/// the last `at` the child reached, None when it said it was done.
fn merge_probe_lines(lines: &[String], where_: &str, report: &mut Report) -> Option<String> {
    let mut last_at = String::from("start-up");
    let mut done = false;
    for l in lines {
        let Ok(v) = serde_json::from_str::<serde_json::Value>(l) else { continue };
        if let Some(a) = v.get("at").and_then(|a| a.as_str()) {
            last_at = a.to_string();
        } else if let Some(f) = v.get("finding") {
            if let Ok(mut f) = serde_json::from_value::<Finding>(f.clone()) {
                if !f.location.starts_with("probe ") {
                    f.location = format!("{} ({where_})", f.location);
                }
                report.findings.push(f);
            }
        } else if let Some(c) = v.get("check").and_then(|c| c.as_str()) {
            report.checked(c);
        } else if let Some(s) = v.get("skip").and_then(|s| s.as_str()) {
            report.skip(s);
        } else if let Some(sandbox) = v.get("sandbox") {
            report.sandbox_applied(
                sandbox.get("in_force").and_then(|s| s.as_str()).unwrap_or_default(),
                sandbox.get("missing").and_then(|m| m.as_array()).into_iter().flatten().filter_map(|m| m.as_str()),
            );
        } else if v.get("done").is_some() {
            done = true;
        }
    }
    (!done).then_some(last_at)
}

#[cfg(unix)]
fn exit_signal(status: &std::process::ExitStatus) -> Option<i32> {
    use std::os::unix::process::ExitStatusExt;
    status.signal()
}

#[cfg(not(unix))]
fn exit_signal(_: &std::process::ExitStatus) -> Option<i32> {
    None
}

/// Spawn, retrying while the executable is "busy": a process another thread
/// forked may briefly hold a just-written executable open for writing
/// (ETXTBSY) until it execs.
fn spawn(cmd: &mut Command) -> std::io::Result<std::process::Child> {
    const ETXTBSY: i32 = 26;
    let mut tries = 0;
    loop {
        match cmd.spawn() {
            Err(e) if e.raw_os_error() == Some(ETXTBSY) && tries < 50 => {
                tries += 1;
                std::thread::sleep(Duration::from_millis(10));
            }
            other => return other,
        }
    }
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        4 => " (SIGILL)",
        6 => " (SIGABRT)",
        7 => " (SIGBUS)",
        8 => " (SIGFPE)",
        9 => " (SIGKILL)",
        11 => " (SIGSEGV)",
        24 => " (SIGXCPU: the CPU-time limit)",
        25 => " (SIGXFSZ: the file-size limit)",
        31 => " (SIGSYS)",
        _ => "",
    }
}

/// The model description as the probes see it: the typed model, and where
/// each part is and what could not be read (a variable whose value
/// reference or type could not be read is not called with a guess).
pub(crate) struct Model {
    pub(crate) md: ModelDescription,
    map: SourceMap,
}

impl Model {
    /// Read the unpacked `modelDescription.xml`; the parent reports its
    /// findings, the probe only needs its content.
    fn read(bytes: &[u8]) -> Model {
        let mut findings = Vec::new();
        let (md, map) = strict::read(bytes, &mut findings);
        Model { md, map }
    }

    pub(crate) fn variables(&self) -> &[ScalarVariable] {
        self.md.variables()
    }

    /// `ScalarVariable "x" (line 12)`.
    pub(crate) fn location(&self, k: usize) -> String {
        self.map.variable_location(&self.md, k)
    }

    pub(crate) fn value_reference(&self, k: usize) -> Option<u32> {
        let v = self.variables().get(k)?;
        self.map.variable(k).readable("valueReference").then_some(v.value_reference)
    }

    pub(crate) fn base_type(&self, k: usize) -> Option<BaseType> {
        base_type_of(self.variables().get(k)?, self.map.variable(k))
    }

    pub(crate) fn causality(&self, k: usize) -> Option<Causality> {
        causality_of(self.variables().get(k)?, self.map.variable(k))
    }

    pub(crate) fn initial(&self, k: usize) -> Option<Initial> {
        initial_of(self.variables().get(k)?, self.map.variable(k))
    }
}

/// Why a probe could not start.
#[derive(Debug, thiserror::Error)]
enum SetupError {
    #[error("--preload {}: {message}", path.display())]
    Preload { path: PathBuf, message: String },
    #[error("cannot read the unpacked modelDescription.xml: {0}")]
    ModelDescription(#[from] std::io::Error),
}

/// Load a library with its symbols global, so the FMU binary loaded after
/// it resolves against them. It stays loaded (leaked) for the life of the
/// probe.
fn preload(path: &Path) -> Result<(), SetupError> {
    let failed = |e: libloading::Error| SetupError::Preload { path: path.to_path_buf(), message: e.to_string() };
    #[cfg(unix)]
    // SAFETY: the user asked for this library to be loaded; loading runs its
    // initialisers, in the probe's child process.
    let library = unsafe {
        use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
        Library::open(Some(path), RTLD_NOW | RTLD_GLOBAL)
    }
    .map_err(failed)?;
    #[cfg(not(unix))]
    // SAFETY: as above.
    let library = unsafe { libloading::Library::new(path) }.map_err(failed)?;
    std::mem::forget(library);
    Ok(())
}

fn setup(root: &Path, settings: &RunSettings) -> Result<Model, SetupError> {
    for p in &settings.preload {
        preload(p)?;
    }
    let bytes = std::fs::read(root.join("modelDescription.xml"))?;
    Ok(Model::read(&bytes))
}

/// The child side: `mgfmu __check-probe NAME DIR`. Returns the exit code.
pub fn child_main(probe: &str, root: &Path, settings: RunSettings) -> i32 {
    let mut out = Out::stdout();
    // Confined before anything of the FMU is loaded (the preloads too), while
    // this process is still single-threaded.
    match mgfmu_sandbox::apply_from_env(2) {
        Ok(None) => {}
        Ok(Some(applied)) => out.line(serde_json::json!({
            "sandbox": { "in_force": applied.summary(), "missing": applied.missing_lines() }
        })),
        Err(e) => {
            out.error(SANDBOX_RULE, format!("probe {probe}"), format!("not run: the sandbox cannot be set up: {e}"));
            out.done();
            return 0;
        }
    }
    let model = match setup(root, &settings) {
        Ok(m) => m,
        Err(e) => {
            out.error("mgfmu", format!("probe {probe}"), e.to_string());
            out.done();
            return 0;
        }
    };
    let binary = if probe == "me" { me_binary_path(&model.md, root) } else { binary_path(&model.md, root) };
    let Some(binary) = binary else {
        out.skip(&format!("probe {probe}: no binary"));
        out.done();
        return 0;
    };
    match probe {
        "binary" => super::binary::probe(&model, &binary, root, !settings.preload.is_empty(), &mut out),
        "run" => super::run::run_probe(&model, &binary, root, &settings, &mut out),
        "state" => super::run::state_probe(&model, &binary, root, &settings, &mut out),
        "me" => super::me::me_probe(&model, &binary, root, &settings, &mut out),
        other => match other.strip_prefix("illegal:") {
            Some(name) => super::run::illegal_probe(name, &model, &binary, root, &settings, &mut out),
            None => out.error("mgfmu", format!("probe {probe}"), "unknown probe"),
        },
    }
    out.done();
    0
}

/// The CoSimulation binary for this machine's platform, if the FMU has it.
fn binary_path(md: &ModelDescription, root: &Path) -> Option<PathBuf> {
    host_binary(md.co_simulation.as_ref().map(|k| k.model_identifier.as_str()), root)
}

/// The ModelExchange binary for this machine's platform, if the FMU has it.
fn me_binary_path(md: &ModelDescription, root: &Path) -> Option<PathBuf> {
    host_binary(md.model_exchange.as_ref().map(|k| k.model_identifier.as_str()), root)
}

fn host_binary(id: Option<&str>, root: &Path) -> Option<PathBuf> {
    let id = id.filter(|id| !id.is_empty())?;
    let p = root.join(Platform::host()?.binary_path(id));
    p.is_file().then_some(p)
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;
    use std::os::unix::fs::PermissionsExt;

    /// A stand-in probe executable: a shell script that behaves like a
    /// crashing, hanging or well-behaved FMU probe.
    fn script(dir: &Path, name: &str, body: &str) -> PathBuf {
        let p = dir.join(name);
        std::fs::write(&p, format!("#!/bin/sh\n{body}\n")).unwrap();
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(0o755)).unwrap();
        p
    }

    fn run(exe: &Path, timeout: Duration) -> Report {
        let mut r = Report::new("t.fmu");
        let settings = RunSettings::default();
        let env = ProbeEnv { exe, root: Path::new("/nonexistent"), settings: &settings, timeout, sandbox: None };
        run_child(&env, "run", &mut r);
        r
    }

    #[test]
    fn a_crash_is_reported_with_where_it_happened() {
        let dir = tempfile::tempdir().unwrap();
        let exe = script(dir.path(), "crash", r#"echo '{"at":"fmi2DoStep"}'; kill -SEGV $$"#);
        let r = run(&exe, Duration::from_secs(10));
        assert_eq!(r.errors(), 1, "{}", r.text());
        let m = &r.findings[0].message;
        assert!(m.contains("signal 11") && m.contains("during: fmi2DoStep"), "{m}");
    }

    #[test]
    fn a_hang_is_killed_and_reported() {
        let dir = tempfile::tempdir().unwrap();
        let exe = script(dir.path(), "hang", r#"echo '{"at":"fmi2ExitInitializationMode"}'; exec sleep 30"#);
        let start = Instant::now();
        let r = run(&exe, Duration::from_millis(300));
        assert!(start.elapsed() < Duration::from_secs(5));
        assert!(
            r.findings[0].message.contains("did not finish")
                && r.findings[0].message.contains("fmi2ExitInitializationMode"),
            "{}",
            r.text()
        );
    }

    #[test]
    fn findings_of_a_finished_probe_are_merged() {
        let dir = tempfile::tempdir().unwrap();
        let f = r#"{"finding":{"severity":"warning","rule":"FMI2 4.2.4","where":"x","message":"m"}}"#;
        let exe =
            script(dir.path(), "ok", &format!("echo '{f}'; echo '{{\"check\":\"c\"}}'; echo '{{\"done\":true}}'"));
        let r = run(&exe, Duration::from_secs(10));
        assert_eq!((r.errors(), r.warnings()), (0, 1), "{}", r.text());
        assert_eq!(r.findings[0].location, "x (probe run)");
        assert_eq!(r.checks, vec!["c"]);
    }
}
