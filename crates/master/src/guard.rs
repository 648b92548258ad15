//! The process guard of `mgfmu run`: FMUs the master did not build may
//! abort or crash the process inside any fmi2 call, and a user may press
//! Ctrl-C. Neither may lose what was computed or leave files behind.
//!
//! * **Child process.** `mgfmu run` (the parent) re-executes itself with
//!   the same arguments in a child that does the run (`MGFMU_GUARD_CHILD`),
//!   with `TMPDIR` pointing into a folder the parent owns. Whatever kills
//!   the child, the parent removes that folder (the unpacked FMUs) and
//!   reports. `MGFMU_NO_GUARD=1` runs in one process.
//! * **Rows.** The child commits each completed row to memory it shares
//!   with the parent (`crate::handoff`; no system call per row): a CSV's
//!   formatted line, which the child also writes out in large writes, or a
//!   Parquet row's values, which the parent writes. Whatever way the child
//!   ended, the parent writes what it committed, finishes the file and
//!   reports how many rows it holds.
//! * **Flight recorder.** Each execution has its own
//!   [`CallRecorder`](mgfmu_import::CallRecorder), noted before every fmi2
//!   call; [`watch`] makes it the current thread's. In the child, a handler
//!   for SIGABRT, SIGSEGV, SIGBUS, SIGFPE and SIGILL writes the faulting
//!   thread's record (numbers only, with `write(2)`: async-signal-safe) to
//!   a record file the parent reads, then re-raises the signal. Instance
//!   names go into the record when instances are made. Executions on other
//!   threads (a sweep) keep their own records, so a report names the
//!   instance, call and time of the thread that crashed.
//! * **Ctrl-C / SIGTERM.** The first one marks where the current thread's
//!   execution was and sets a flag; every execution stops after the step in
//!   progress ([`interrupted`]), the rows up to it are on disk (each row is
//!   committed to the shared memory as it completes), the temporary folders are removed by the
//!   normal drops, and the exit code is 130. A second one (an FMU that never
//!   returns) writes the record and exits at once; the parent then reports
//!   and cleans. The parent forwards SIGINT/SIGTERM to the child, so
//!   `kill -INT` on either works; a terminal's Ctrl-C reaches both, so
//!   signals less than 0.3 s apart count once.
//!
//! What stays process-wide is what a signal is: the interrupt flag, the
//! record file's descriptor and the child's pid. The few libc functions are
//! declared here rather than adding a crate.

use crate::execution::Interruption;
use crate::handoff;
use mgfmu_fmi2::Call;
use mgfmu_import::CallRecorder;
use std::cell::Cell;
use std::ffi::c_int;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicI32, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

const CHILD_ENV: &str = "MGFMU_GUARD_CHILD";
const RECORD_ENV: &str = "MGFMU_GUARD_RECORD";
const NO_GUARD_ENV: &str = "MGFMU_NO_GUARD";
/// Exit code of an interrupted run (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: i32 = 130;

const SIGINT: c_int = 2;
const SIGILL: c_int = 4;
const SIGABRT: c_int = 6;
const SIGBUS: c_int = 7;
const SIGFPE: c_int = 8;
const SIGSEGV: c_int = 11;
const SIGTERM: c_int = 15;
const SIG_DFL: usize = 0;

extern "C" {
    fn signal(signum: c_int, handler: usize) -> usize;
    fn raise(sig: c_int) -> c_int;
    fn write(fd: c_int, buf: *const u8, count: usize) -> isize;
    fn kill(pid: i32, sig: c_int) -> c_int;
    fn _exit(status: c_int) -> !;
    fn clock_gettime(clock: c_int, ts: *mut Timespec) -> c_int;
}

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

const CLOCK_MONOTONIC: c_int = 1;

/// Milliseconds on the monotonic clock (async-signal-safe).
fn now_ms() -> u64 {
    let mut ts = Timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime(2) fills the struct; it is async-signal-safe.
    unsafe {
        clock_gettime(CLOCK_MONOTONIC, &mut ts);
    }
    ts.tv_sec as u64 * 1000 + ts.tv_nsec as u64 / 1_000_000
}

/// A terminal's Ctrl-C reaches the parent and the child, and the parent
/// forwards its copy: signals closer together than this count once.
const SAME_INTERRUPT_MS: u64 = 300;
static FIRST_INTERRUPT_MS: AtomicU64 = AtomicU64::new(0);
static INTERRUPTS: AtomicUsize = AtomicUsize::new(0);
static INTERRUPT_SIGNAL: AtomicI32 = AtomicI32::new(0);
static RECORD_FD: AtomicI32 = AtomicI32::new(-1);
static CHILD_PID: AtomicI32 = AtomicI32::new(0);
static HANDLERS_ON: AtomicBool = AtomicBool::new(false);
/// The record file, kept open for the handler's fd.
static RECORD_FILE: Mutex<Option<std::fs::File>> = Mutex::new(None);

thread_local! {
    /// The recorder of the execution this thread runs, for the handlers.
    static CURRENT: Cell<*const CallRecorder> = const { Cell::new(std::ptr::null()) };
}

fn record_line(line: &str) {
    if let Some(f) = RECORD_FILE.lock().unwrap_or_else(|p| p.into_inner()).as_mut() {
        let _ = writeln!(f, "{line}");
        let _ = f.flush();
    }
}

/// A recorder whose instance names go into the record file.
pub fn recorder() -> Arc<CallRecorder> {
    Arc::new(CallRecorder::new(Some(Box::new(|rec, idx, name| record_line(&format!("instance {rec} {idx} {name}"))))))
}

/// While the returned value lives, `recorder` is this thread's for the
/// crash and interrupt handlers.
pub fn watch(recorder: &Arc<CallRecorder>) -> Watch {
    let previous = CURRENT.with(|c| c.replace(Arc::as_ptr(recorder)));
    Watch { _recorder: Arc::clone(recorder), previous }
}

pub struct Watch {
    _recorder: Arc<CallRecorder>,
    previous: *const CallRecorder,
}

impl Drop for Watch {
    fn drop(&mut self) {
        CURRENT.with(|c| c.set(self.previous));
    }
}

/// The current thread's recorder (async-signal-safe: a thread-local read).
fn current() -> Option<&'static CallRecorder> {
    let p = CURRENT.with(|c| c.get());
    // SAFETY: the pointer is set by `watch`, whose `Watch` holds an Arc to
    // the recorder until it resets the pointer.
    unsafe { p.as_ref() }
}

/// Some(..) once SIGINT or SIGTERM arrived (with the guard's handlers on):
/// where `recorder`'s execution was when it came (or now, if the signal
/// reached another thread).
pub fn interrupted(recorder: Option<&CallRecorder>) -> Option<Interruption> {
    if INTERRUPTS.load(Ordering::SeqCst) == 0 {
        return None;
    }
    let signal = if INTERRUPT_SIGNAL.load(Ordering::SeqCst) == SIGTERM { "SIGTERM" } else { "SIGINT (Ctrl-C)" };
    let at = match recorder {
        Some(r) => r.interrupt_snapshot().unwrap_or_else(|| r.snapshot()),
        None => mgfmu_import::Snapshot { instance: None, call: None, in_call: false, time: 0.0 },
    };
    Some(Interruption { signal, at })
}

/// Async-signal-safe line "<tag> <sig> <recorder> <instance> <call> <in call 0/1> <time bits hex>".
fn write_record(tag: &[u8], sig: c_int) {
    let fd = RECORD_FD.load(Ordering::SeqCst);
    if fd < 0 {
        return;
    }
    let (rec, raw) = match current() {
        Some(r) => (r.id(), r.raw()),
        None => (
            0,
            mgfmu_import::recorder::RawRecord { instance: usize::MAX, call: usize::MAX, in_call: false, time_bits: 0 },
        ),
    };
    let mut buf = [0u8; 160];
    let mut n = 0;
    let mut put = |bytes: &[u8], n: &mut usize| {
        for &b in bytes {
            if *n < buf.len() {
                buf[*n] = b;
                *n += 1;
            }
        }
    };
    fn digits(mut v: u64, radix: u64, out: &mut [u8; 24]) -> usize {
        let mut tmp = [0u8; 24];
        let mut k = 0;
        loop {
            let d = (v % radix) as u8;
            tmp[k] = if d < 10 { b'0' + d } else { b'a' + d - 10 };
            k += 1;
            v /= radix;
            if v == 0 {
                break;
            }
        }
        for i in 0..k {
            out[i] = tmp[k - 1 - i];
        }
        k
    }
    let mut d = [0u8; 24];
    put(tag, &mut n);
    for (v, radix) in [
        (sig as u64, 10),
        (rec, 10),
        (raw.instance as u64, 10),
        (raw.call as u64, 10),
        (u64::from(raw.in_call), 10),
        (raw.time_bits, 16),
    ] {
        put(b" ", &mut n);
        let k = digits(v, radix, &mut d);
        put(&d[..k], &mut n);
    }
    put(b"\n", &mut n);
    // SAFETY: write(2) on an fd we opened, from a stack buffer.
    unsafe {
        write(fd, buf.as_ptr(), n);
    }
}

extern "C" fn on_crash(sig: c_int) {
    write_record(b"crash", sig);
    // SAFETY: restore the default action and re-raise, so the parent sees
    // the real signal (returning would re-run a faulting instruction).
    unsafe {
        signal(sig, SIG_DFL);
        raise(sig);
    }
}

extern "C" fn on_interrupt(sig: c_int) {
    let now = now_ms();
    if INTERRUPTS.load(Ordering::SeqCst) > 0
        && now.saturating_sub(FIRST_INTERRUPT_MS.load(Ordering::SeqCst)) < SAME_INTERRUPT_MS
    {
        return;
    }
    if INTERRUPTS.fetch_add(1, Ordering::SeqCst) == 0 {
        FIRST_INTERRUPT_MS.store(now, Ordering::SeqCst);
        INTERRUPT_SIGNAL.store(sig, Ordering::SeqCst);
        if let Some(r) = current() {
            r.mark_interrupt();
        }
        return;
    }
    // A second one: the FMU has not returned from its call; give up now.
    write_record(b"interrupt", sig);
    // SAFETY: _exit(2) is async-signal-safe.
    unsafe { _exit(EXIT_INTERRUPTED) }
}

/// In the guarded child, before any FMU is unpacked or loaded and while the
/// process is single-threaded: confine it ([`mgfmu_sandbox`]) to reading
/// `read` and the system's libraries and writing its `TMPDIR` (the
/// guard's folder, where the FMUs are unpacked) and `write` (the output
/// folder). Refused calls go to the record, which the parent reports.
/// `limits` `None` (`--no-sandbox`) or an unguarded run: nothing is done,
/// and the run says so on stderr.
pub fn confine_child(limits: Option<mgfmu_sandbox::Limits>, read: &[std::path::PathBuf], write: &[std::path::PathBuf]) {
    let Some(limits) = limits else {
        eprintln!("sandbox: off (--no-sandbox): the FMU binaries run with every right of this user");
        return;
    };
    if std::env::var_os(CHILD_ENV).is_none() {
        eprintln!("sandbox: off ({NO_GUARD_ENV}: the run is not in a guarded child, which is what is confined)");
        return;
    }
    crate::clock::choose_source();
    let mut policy = mgfmu_sandbox::Policy::new(limits).with_python_environment();
    policy.read.extend(read.iter().cloned());
    policy.write.push(std::env::temp_dir());
    policy.write.extend(write.iter().cloned());
    mgfmu_sandbox::log_denials_to(RECORD_FD.load(Ordering::SeqCst));
    let applied = mgfmu_sandbox::apply(&policy);
    for line in applied.missing_lines() {
        eprintln!("{line}");
    }
}

/// In the child (or an unguarded run): open the record, install the
/// handlers. Idempotent.
pub fn install_child_handlers() {
    if HANDLERS_ON.swap(true, Ordering::SeqCst) {
        return;
    }
    install_crash_handlers();
    // SAFETY: as in install_crash_handlers.
    unsafe {
        for sig in [SIGINT, SIGTERM] {
            signal(sig, on_interrupt as extern "C" fn(c_int) as usize);
        }
    }
}

/// Open the record named by `record_env` and install only the crash
/// handlers (a process that stops at the first Ctrl-C keeps the default
/// SIGINT action): `mgfmu sweep`'s confined child, whose worker threads
/// each [`watch`] their run's recorder.
pub fn install_crash_handlers_with_record(record: &Path) {
    if HANDLERS_ON.swap(true, Ordering::SeqCst) {
        return;
    }
    open_record(record.as_os_str());
    // SAFETY: as in install_crash_handlers.
    unsafe {
        for sig in [SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL] {
            signal(sig, on_crash as extern "C" fn(c_int) as usize);
        }
    }
}

fn open_record(path: &std::ffi::OsStr) {
    if let Ok(f) = std::fs::OpenOptions::new().create(true).append(true).open(path) {
        use std::os::fd::AsRawFd;
        RECORD_FD.store(f.as_raw_fd(), Ordering::SeqCst);
        *RECORD_FILE.lock().unwrap_or_else(|p| p.into_inner()) = Some(f);
    }
}

fn install_crash_handlers() {
    if let Some(path) = std::env::var_os(RECORD_ENV) {
        open_record(&path);
    }
    // SAFETY: installing handlers that only touch atomics and a
    // thread-local, and call async-signal-safe functions.
    unsafe {
        for sig in [SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL] {
            signal(sig, on_crash as extern "C" fn(c_int) as usize);
        }
    }
}

extern "C" fn forward(sig: c_int) {
    let pid = CHILD_PID.load(Ordering::SeqCst);
    if pid > 0 {
        // SAFETY: kill(2) is async-signal-safe; the pid is our child's.
        unsafe {
            kill(pid, sig);
        }
    }
}

/// Should this process supervise a child rather than run?
pub fn should_supervise() -> bool {
    std::env::var_os(CHILD_ENV).is_none() && std::env::var_os(NO_GUARD_ENV).is_none_or(|v| v.is_empty() || v == "0")
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        4 => "SIGILL",
        6 => "SIGABRT",
        7 => "SIGBUS",
        8 => "SIGFPE",
        9 => "SIGKILL",
        11 => "SIGSEGV",
        2 => "SIGINT",
        15 => "SIGTERM",
        _ => "a signal",
    }
}

/// What the child left in the record.
#[derive(Debug, Default)]
struct Record {
    /// (recorder, instance) -> name.
    names: std::collections::HashMap<(u64, usize), String>,
    last: Option<Last>,
}

#[derive(Debug, Clone, PartialEq)]
struct Last {
    tag: String,
    signal: i32,
    recorder: u64,
    instance: usize,
    call: usize,
    in_call: bool,
    time: f64,
}

fn read_record(path: &Path) -> Record {
    let mut r = Record::default();
    let text = std::fs::read_to_string(path).unwrap_or_default();
    for line in text.lines() {
        let mut it = line.splitn(2, ' ');
        match (it.next(), it.next()) {
            (Some("instance"), Some(rest)) => {
                let mut f = rest.splitn(3, ' ');
                if let (Some(rec), Some(idx), Some(name)) = (f.next(), f.next(), f.next()) {
                    if let (Ok(rec), Ok(idx)) = (rec.parse(), idx.parse()) {
                        r.names.insert((rec, idx), name.to_string());
                    }
                }
            }
            (Some(tag @ ("crash" | "interrupt")), Some(rest)) => {
                let f: Vec<&str> = rest.split(' ').collect();
                if f.len() == 6 {
                    r.last = Some(Last {
                        tag: tag.to_string(),
                        signal: f[0].parse().unwrap_or(0),
                        recorder: f[1].parse().unwrap_or(0),
                        instance: f[2].parse().unwrap_or(usize::MAX),
                        call: f[3].parse().unwrap_or(usize::MAX),
                        in_call: f[4] == "1",
                        time: u64::from_str_radix(f[5], 16).map(f64::from_bits).unwrap_or(f64::NAN),
                    });
                }
            }
            _ => {}
        }
    }
    r
}

/// The parent: run this program again with the same arguments as a
/// guarded child, forward SIGINT/SIGTERM, report a child killed by a
/// signal, remove its temporary files. Returns the exit code.
pub fn supervise() -> i32 {
    let guard = match tempfile::Builder::new().prefix("mgfmu-run-").tempdir() {
        Ok(d) => d,
        Err(e) => {
            eprintln!("error: cannot create the run's temporary folder: {e}");
            return 1;
        }
    };
    let tmp = guard.path().join("tmp");
    let record = guard.path().join("record");
    if let Err(e) = std::fs::create_dir(&tmp) {
        eprintln!("error: cannot create {}: {e}", tmp.display());
        return 1;
    }
    let exe = match std::env::current_exe() {
        Ok(e) => e,
        Err(e) => {
            eprintln!("error: cannot find this program to run the guarded child: {e}");
            return 1;
        }
    };
    let mut cmd = std::process::Command::new(exe);
    cmd.args(std::env::args_os().skip(1)).env(CHILD_ENV, "1").env(RECORD_ENV, &record).env("TMPDIR", &tmp);
    // The rows come back through a shared ring; without one the child
    // writes the file.
    let ring = match handoff::Ring::create(guard.path(), handoff::RING_BYTES).and_then(|r| {
        let fd = r.inheritable_fd()?;
        Ok((r, fd))
    }) {
        Ok((ring, fd)) => {
            cmd.env(handoff::ROWS_FD_ENV, fd.to_string());
            Some(ring)
        }
        Err(e) => {
            eprintln!("warning: no shared memory for the rows ({e}); the guarded child writes the result file itself");
            None
        }
    };
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: cannot start the guarded child: {e}");
            return 1;
        }
    };
    let receiver = ring.and_then(|ring| handoff::Receiver::spawn(ring).ok());
    CHILD_PID.store(child.id() as i32, Ordering::SeqCst);
    // SAFETY: the handler only reads an atomic and calls kill(2).
    unsafe {
        signal(SIGINT, forward as extern "C" fn(c_int) as usize);
        signal(SIGTERM, forward as extern "C" fn(c_int) as usize);
    }
    let status = loop {
        match child.wait() {
            Ok(s) => break s,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => {
                eprintln!("error: cannot wait for the guarded child: {e}");
                return 1;
            }
        }
    };
    CHILD_PID.store(0, Ordering::SeqCst);
    let received = receiver.map(handoff::Receiver::finish).unwrap_or_default();
    let code = report_child_exit_with_rows(status, &record, "run", Some(&received));
    let code = match &received.error {
        Some(e) => {
            let path = received.path.as_ref().map_or("the result file".to_string(), |p| p.display().to_string());
            eprintln!("error: cannot write {path}: {e}");
            code.max(1)
        }
        None => code,
    };
    drop(guard);
    code
}

/// The parent's report of a child that ran FMUs with the crash handlers
/// and left `record`: what the sandbox refused, and where a child killed by
/// a signal was (instance, call, time of the thread that crashed).
/// Returns the exit code to pass on. `what` names the work (`run`, `sweep`).
pub fn report_child_exit(status: std::process::ExitStatus, record: &Path, what: &str) -> i32 {
    report_child_exit_with_rows(status, record, what, None)
}

/// [`report_child_exit`], also naming the rows the parent received and wrote.
fn report_child_exit_with_rows(
    status: std::process::ExitStatus,
    record: &Path,
    what: &str,
    received: Option<&handoff::Received>,
) -> i32 {
    use std::os::unix::process::ExitStatusExt;
    let rec = read_record(record);
    let denials = mgfmu_sandbox::read_denials(&std::fs::read_to_string(record).unwrap_or_default());
    if !denials.is_empty() {
        eprintln!(
            "sandbox: an FMU attempted what a confined FMU may not; refused (the call failed with EPERM): {}",
            mgfmu_sandbox::describe(&denials)
        );
    }
    let code = match (status.code(), status.signal()) {
        (Some(c), _) if !(c == EXIT_INTERRUPTED && rec.last.as_ref().is_some_and(|l| l.tag == "interrupt")) => c,
        (code, sig) => {
            let sig = sig.or_else(|| rec.last.as_ref().map(|l| l.signal)).unwrap_or(0);
            let place = match &rec.last {
                Some(l) if rec.names.contains_key(&(l.recorder, l.instance)) => {
                    let call = Call::ALL.get(l.call).map_or("(unknown call)", |c| c.name());
                    let name = &rec.names[&(l.recorder, l.instance)];
                    let time = l.time;
                    if l.in_call {
                        format!("in {name}: {call} at t = {time} s")
                    } else {
                        format!("between fmi2 calls, after {name}: {call} at t = {time} s")
                    }
                }
                _ => "outside any fmi2 call".to_string(),
            };
            let how = if code.is_some() {
                format!("stopped by a second {} while an FMU did not return", signal_name(sig))
            } else {
                format!("died with signal {sig} ({}) {place}", signal_name(sig))
            };
            let how = if code.is_some() { format!("{how} ({place})") } else { how };
            eprintln!(
                "error: the {what} {how}; the master ran it in a child process, so this report and the clean-up survive"
            );
            if let Some((path, received)) = received.and_then(|r| r.path.as_ref().map(|p| (p, r))) {
                let rows = received.rows;
                let upto = received.last_time.map(|t| format!(", up to t = {t} s")).unwrap_or_default();
                eprintln!("the rows up to the last completed step are in {} ({rows} rows{upto})", path.display());
            }
            code.unwrap_or(128 + sig)
        }
    };
    code
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn records_are_read_back() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r");
        let t = 0.25f64;
        let call = Call::DoStep.index();
        std::fs::write(
            &p,
            format!("instance 3 0 plant\ninstance 3 1 crasher\ncrash 6 3 1 {call} 1 {:x}\n", t.to_bits()),
        )
        .unwrap();
        let r = read_record(&p);
        assert_eq!(r.names[&(3, 1)], "crasher");
        let last = r.last.unwrap();
        assert_eq!(
            (last.tag.as_str(), last.signal, last.recorder, last.instance, last.call, last.in_call, last.time),
            ("crash", 6, 3, 1, call, true, 0.25)
        );
    }

    #[test]
    fn each_thread_has_its_own_current_recorder() {
        let a = Arc::new(CallRecorder::default());
        let _w = watch(&a);
        let b = Arc::new(CallRecorder::default());
        let seen = std::thread::spawn(move || {
            let _w = watch(&b);
            current().map(|r| r.id())
        })
        .join()
        .unwrap();
        assert_ne!(seen, current().map(|r| r.id()));
        assert_eq!(current().map(|r| r.id()), Some(a.id()));
    }
}
