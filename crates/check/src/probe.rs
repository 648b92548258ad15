//! Probes: the checks that call into the FMU's binary run in a child
//! process (`mgfmu __check-probe NAME DIR`, the current executable again),
//! one per probe, so a crash or a hang in the FMU is a finding, not the
//! end of the checker.
//!
//! The child writes one JSON object per line to stdout as it goes
//! (`{"at": ...}` before each risky call, findings, checks, skips, and
//! `{"done": true}` last); the parent reads them back and reports where a
//! child that died without `done` was.

use super::md::ModelDescription;
use super::report::{Finding, Report, Severity};
use std::io::{BufRead, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The hidden subcommand the checker re-executes itself with.
pub const COMMAND: &str = "__check-probe";

/// The writer a probe reports through (JSON lines on stdout).
pub struct Out {
    sink: Box<dyn Write>,
    once: std::collections::HashSet<(String, String)>,
}

impl Out {
    pub fn stdout() -> Out {
        Out { sink: Box::new(std::io::stdout()), once: Default::default() }
    }

    /// A finding reported at most once per (rule, location) in this probe:
    /// a variable that cannot be read fails at every read.
    pub fn finding_once(&mut self, severity: Severity, rule: &str, location: String, message: String) {
        if self.once.insert((rule.to_string(), location.clone())) {
            self.finding(severity, rule, location, message)
        }
    }

    fn line(&mut self, value: serde_json::Value) {
        // Flushed per line: the parent must see the last `at` if we crash.
        let _ = writeln!(self.sink, "{value}");
        let _ = self.sink.flush();
    }

    pub fn at(&mut self, what: &str) {
        self.line(serde_json::json!({ "at": what }));
    }

    pub fn finding(&mut self, severity: Severity, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        let f = Finding { severity, rule: rule.into(), location: location.into(), message: message.into() };
        self.line(serde_json::json!({ "finding": f }));
    }

    pub fn error(&mut self, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        self.finding(Severity::Error, rule, location, message)
    }

    pub fn warning(&mut self, rule: &str, location: impl Into<String>, message: impl Into<String>) {
        self.finding(Severity::Warning, rule, location, message)
    }

    pub fn checked(&mut self, what: &str) {
        self.line(serde_json::json!({ "check": what }));
    }

    pub fn skip(&mut self, what: &str) {
        self.line(serde_json::json!({ "skip": what }));
    }

    pub fn done(&mut self) {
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

/// Run one probe in a child and merge what it said into `report`.
pub fn run_child(exe: &Path, probe: &str, root: &Path, settings: &RunSettings, timeout: Duration, report: &mut Report) {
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
    let where_ = format!("probe {probe}");
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => {
            report.error("mgfmu", where_, format!("cannot start {}: {e}", exe.display()));
            return;
        }
    };
    // Readers on threads, so a chatty FMU cannot block on a full pipe.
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
    let start = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(s)) => break Some(s),
            Ok(None) if start.elapsed() > timeout => {
                // Our own child, by its id.
                let _ = child.kill();
                let _ = child.wait();
                break None;
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(5)),
            Err(e) => {
                report.error("mgfmu", where_.clone(), format!("cannot wait for the probe: {e}"));
                let _ = child.kill();
                break None;
            }
        }
    };
    let lines = out_thread.join().unwrap_or_default();
    let stderr = err_thread.join().unwrap_or_default();
    let mut last_at = String::from("start-up");
    let mut done = false;
    for l in &lines {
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
        } else if v.get("done").is_some() {
            done = true;
        }
    }
    if done {
        return;
    }
    let tail: String = stderr.lines().rev().take(3).collect::<Vec<_>>().into_iter().rev().collect::<Vec<_>>().join(" | ");
    let stderr_note = if tail.is_empty() { String::new() } else { format!("; stderr: {tail}") };
    let how = match status {
        None => format!("did not finish within {} s (hang?)", timeout.as_secs_f64()),
        Some(s) => {
            use std::os::unix::process::ExitStatusExt;
            match s.signal() {
                Some(sig) => format!("crashed with signal {sig}{}", signal_name(sig)),
                None => format!("exited with code {:?} before finishing", s.code()),
            }
        }
    };
    report.error("FMI2 2.1", where_, format!("the FMU {how} during: {last_at}{stderr_note}"));
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        4 => " (SIGILL)",
        6 => " (SIGABRT)",
        7 => " (SIGBUS)",
        8 => " (SIGFPE)",
        9 => " (SIGKILL)",
        11 => " (SIGSEGV)",
        _ => "",
    }
}

/// The child side: `mgfmu __check-probe NAME DIR`. Returns the exit code.
pub fn child_main(probe: &str, root: &Path, settings: RunSettings) -> i32 {
    let mut out = Out::stdout();
    for p in &settings.preload {
        use libloading::os::unix::{Library, RTLD_GLOBAL, RTLD_NOW};
        // SAFETY: the user asked for this library; it stays loaded (leaked)
        // so the FMU can resolve its symbols for the life of the probe.
        match unsafe { Library::open(Some(p), RTLD_NOW | RTLD_GLOBAL) } {
            Ok(lib) => std::mem::forget(lib),
            Err(e) => {
                out.error("mgfmu", format!("probe {probe}"), format!("--preload {}: {e}", p.display()));
                out.done();
                return 0;
            }
        }
    }
    let mut scratch = Report::new("probe");
    let bytes = match std::fs::read(root.join("modelDescription.xml")) {
        Ok(b) => b,
        Err(e) => {
            out.error("mgfmu", format!("probe {probe}"), format!("cannot read the unpacked modelDescription.xml: {e}"));
            out.done();
            return 0;
        }
    };
    // The parent reports the XML's findings; the probe only needs its content.
    let md = super::md::parse(&bytes, &mut scratch);
    let Some(binary) = binary_path(&md, root) else {
        out.skip(&format!("probe {probe}: no binary"));
        out.done();
        return 0;
    };
    match probe {
        "binary" => super::binary::probe(&md, &binary, root, !settings.preload.is_empty(), &mut out),
        "run" => super::run::run_probe(&md, &binary, root, &settings, &mut out),
        "state" => super::run::state_probe(&md, &binary, root, &settings, &mut out),
        other => match other.strip_prefix("illegal:") {
            Some(name) => super::run::illegal_probe(name, &md, &binary, root, &settings, &mut out),
            None => out.error("mgfmu", format!("probe {probe}"), "unknown probe"),
        },
    }
    out.done();
    0
}

pub fn binary_path(md: &ModelDescription, root: &Path) -> Option<PathBuf> {
    let id = md.co_simulation.as_ref()?.model_identifier.as_deref()?;
    let p = root.join("binaries").join(super::archive::PLATFORM).join(format!("{id}.so"));
    p.is_file().then_some(p)
}

#[cfg(test)]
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
        run_child(exe, "run", Path::new("/nonexistent"), &RunSettings::default(), timeout, &mut r);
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
        assert!(r.findings[0].message.contains("did not finish") && r.findings[0].message.contains("fmi2ExitInitializationMode"), "{}", r.text());
    }

    #[test]
    fn findings_of_a_finished_probe_are_merged() {
        let dir = tempfile::tempdir().unwrap();
        let f = r#"{"finding":{"severity":"warning","rule":"FMI2 4.2.4","where":"x","message":"m"}}"#;
        let exe = script(dir.path(), "ok", &format!("echo '{f}'; echo '{{\"check\":\"c\"}}'; echo '{{\"done\":true}}'"));
        let r = run(&exe, Duration::from_secs(10));
        assert_eq!((r.errors(), r.warnings()), (0, 1), "{}", r.text());
        assert_eq!(r.findings[0].location, "x (probe run)");
        assert_eq!(r.checks, vec!["c"]);
    }
}
