//! Rows from the guarded child to its parent, over a pipe.
//!
//! `mgfmu run` steps the FMUs in a child process (see [`crate::guard`]);
//! the result file is written by the parent. The child hands every
//! completed row to the pipe with one write(2), as raw f64 (8 bytes a
//! value, no formatting); once that call returns the row is in the kernel,
//! so nothing that happens to the child afterwards (an abort, a segfault,
//! SIGKILL, a heap an FMU corrupted) can lose it. The parent reads the pipe
//! in large reads, drives the same CSV or Parquet writer an unguarded run
//! uses ([`crate::output`]), writes out whenever the pipe runs dry (so the
//! file follows the run live) and, whatever way the child ended, finishes
//! the file: the last CSV rows, the Parquet footer.
//!
//! Why a pipe and not a shared ring or the file itself mapped: the pipe
//! costs the child about 0.3 us per 151-column row (measured; a write(2) to
//! the file was 1.2 us), it needs no synchronisation of our own, back
//! pressure is the kernel's (a full pipe blocks the child), and the bytes
//! live outside the child's memory. CSV formatting moves to the parent, on
//! the machine's other core.
//!
//! Frames: a tag byte, a little-endian u32 payload length, the payload.
//! `S` start (format, path, the columns' kinds and names), `R` a row
//! (time and values, f64 LE), `E` the end of a run that finished its file.
//! One child may write several files in turn (`mgfmu demo` runs its cases
//! in one guarded child): each starts with its own `S`, and the pipe goes
//! back to the child's slot when a file's writer is dropped.

use crate::observer::{Observer, ObserverError};
use crate::output::{self, ColumnKind, Format, ResultWriter};
use std::ffi::{c_int, c_short, c_ulong};
use std::io::{Read, Write};
use std::os::fd::{AsRawFd, FromRawFd};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// The environment variable that gives the child the pipe's descriptor.
pub(crate) const ROWS_FD_ENV: &str = "MGFMU_GUARD_ROWS_FD";

const START: u8 = b'S';
const ROW: u8 = b'R';
const END: u8 = b'E';
const HEADER: usize = 5;

#[repr(C)]
struct PollFd {
    fd: c_int,
    events: c_short,
    revents: c_short,
}

const POLLIN: c_short = 1;
const F_GETFD: c_int = 1;
const F_SETFD: c_int = 2;
const FD_CLOEXEC: c_int = 1;
const F_SETPIPE_SZ: c_int = 1031;
/// The largest pipe an unprivileged process may ask for by default.
const PIPE_BYTES: c_int = 1 << 20;
/// How long the parent lets rows gather after it emptied the pipe: the
/// result file follows the run this closely.
const GATHER: std::time::Duration = std::time::Duration::from_millis(2);

extern "C" {
    fn fcntl(fd: c_int, cmd: c_int, ...) -> c_int;
    fn poll(fds: *mut PollFd, nfds: c_ulong, timeout: c_int) -> c_int;
}

fn frame_start(frame: &mut Vec<u8>, tag: u8) {
    frame.clear();
    frame.push(tag);
    frame.extend_from_slice(&[0; 4]);
}

fn frame_close(frame: &mut [u8]) {
    let len = (frame.len() - HEADER) as u32;
    frame[1..HEADER].copy_from_slice(&len.to_le_bytes());
}

fn push_str(frame: &mut Vec<u8>, s: &str) {
    frame.extend_from_slice(&(s.len() as u32).to_le_bytes());
    frame.extend_from_slice(s.as_bytes());
}

// ---------------------------------------------------------------- child

/// The pipe, lent to one result file at a time (files written one after
/// another all go to the parent; one opened while another is still being
/// written is written in the child).
static PIPE: Mutex<Option<Option<std::fs::File>>> = Mutex::new(None);

/// The pipe to the guarding parent, if this is its child and no other
/// result file holds it now.
pub(crate) fn take_pipe() -> Option<std::fs::File> {
    let mut slot = PIPE.lock().unwrap_or_else(|p| p.into_inner());
    slot.get_or_insert_with(|| {
        let fd: c_int = std::env::var(ROWS_FD_ENV).ok()?.parse().ok()?;
        // SAFETY: F_GETFD only reads the descriptor's flags; -1 means it is
        // not open (and then it is not ours to wrap).
        if fd < 0 || unsafe { fcntl(fd, F_GETFD) } < 0 {
            return None;
        }
        // Programs the FMUs start must not hold the pipe open.
        // SAFETY: setting FD_CLOEXEC on an open descriptor.
        unsafe { fcntl(fd, F_SETFD, FD_CLOEXEC) };
        // SAFETY: the parent opened this descriptor for this process alone
        // (the variable names it) and nothing else here wraps it.
        Some(unsafe { std::fs::File::from_raw_fd(fd) })
    })
    .take()
}

/// The child's side: an observer whose rows go to the parent.
pub(crate) struct HandoffWriter {
    /// Always Some until dropped, when it goes back to [`PIPE`].
    pipe: Option<std::fs::File>,
    path: PathBuf,
    format: Format,
    kinds: Vec<ColumnKind>,
    frame: Vec<u8>,
}

impl HandoffWriter {
    pub(crate) fn new(pipe: std::fs::File, path: &Path, format: Format, kinds: Vec<ColumnKind>) -> HandoffWriter {
        HandoffWriter { pipe: Some(pipe), path: path.to_path_buf(), format, kinds, frame: Vec::new() }
    }

    fn send(&mut self) -> Result<(), ObserverError> {
        frame_close(&mut self.frame);
        let Some(pipe) = self.pipe.as_mut() else { return Ok(()) };
        pipe.write_all(&self.frame).map_err(|e| ObserverError::Io {
            path: self.path.display().to_string(),
            source: std::io::Error::new(e.kind(), format!("the guarding process stopped taking rows ({e})")),
        })
    }
}

impl Observer for HandoffWriter {
    fn start(&mut self, names: &[String]) -> Result<(), ObserverError> {
        // Created here, so a path that cannot be written fails the run now
        // and in the child, with the usual message; the parent opens it again.
        drop(output::create(&self.path)?);
        frame_start(&mut self.frame, START);
        self.frame.push(self.format.code());
        push_str(&mut self.frame, &self.path.to_string_lossy());
        self.frame.extend_from_slice(&(names.len() as u32).to_le_bytes());
        for (k, name) in names.iter().enumerate() {
            self.frame.push(self.kinds.get(k).copied().unwrap_or(ColumnKind::Real).code());
            push_str(&mut self.frame, name);
        }
        self.send()
    }

    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError> {
        frame_start(&mut self.frame, ROW);
        self.frame.extend_from_slice(&t.to_le_bytes());
        for v in values {
            self.frame.extend_from_slice(&v.to_le_bytes());
        }
        self.send()
    }

    fn finish(&mut self) -> Result<(), ObserverError> {
        frame_start(&mut self.frame, END);
        self.send()
    }
}

impl Drop for HandoffWriter {
    fn drop(&mut self) {
        if let Some(pipe) = self.pipe.take() {
            *PIPE.lock().unwrap_or_else(|p| p.into_inner()) = Some(Some(pipe));
        }
    }
}

// ---------------------------------------------------------------- parent

/// A pipe whose write end the child inherits: (read end, write end).
pub(crate) fn pipe() -> std::io::Result<(std::io::PipeReader, std::io::PipeWriter)> {
    let (reader, writer) = std::io::pipe()?;
    // SAFETY: fcntl on descriptors we just opened. A larger pipe lets the
    // child run ahead of the parent's writes; the default 64 KiB works too.
    unsafe {
        fcntl(writer.as_raw_fd(), F_SETPIPE_SZ, PIPE_BYTES);
        if fcntl(writer.as_raw_fd(), F_SETFD, 0) < 0 {
            return Err(std::io::Error::last_os_error());
        }
    }
    Ok((reader, writer))
}

/// What the parent wrote (of the last file the child started).
#[derive(Debug, Default)]
pub(crate) struct Received {
    pub(crate) path: Option<PathBuf>,
    pub(crate) rows: usize,
    pub(crate) last_time: Option<f64>,
    /// The child ended its file itself (`E`); otherwise it died first.
    pub(crate) ended: bool,
    /// The parent could not write the file (the child is stopped).
    pub(crate) error: Option<String>,
}

/// The parent's side: a thread that writes what the child hands over.
pub(crate) struct Receiver {
    child_gone: Arc<AtomicBool>,
    thread: std::thread::JoinHandle<Received>,
}

impl Receiver {
    pub(crate) fn spawn(reader: std::io::PipeReader) -> std::io::Result<Receiver> {
        let child_gone = Arc::new(AtomicBool::new(false));
        let gone = Arc::clone(&child_gone);
        let thread = std::thread::Builder::new().name("rows".into()).spawn(move || receive(reader, &gone))?;
        Ok(Receiver { child_gone, thread })
    }

    /// After the child exited: take the rest of the pipe, finish the file.
    pub(crate) fn finish(self) -> Received {
        self.child_gone.store(true, Ordering::SeqCst);
        self.thread
            .join()
            .unwrap_or_else(|_| Received { error: Some("the writer thread panicked".into()), ..Default::default() })
    }
}

struct Parent {
    writer: Option<Box<dyn ResultWriter>>,
    received: Received,
}

impl Parent {
    fn fail(&mut self, e: impl std::fmt::Display) {
        if self.received.error.is_none() {
            self.received.error = Some(e.to_string());
        }
    }

    /// One complete frame.
    fn frame(&mut self, tag: u8, payload: &[u8], values: &mut Vec<f64>) -> Result<(), String> {
        match tag {
            START => {
                let start = parse_start(payload).ok_or("a malformed start frame")?;
                let (format, path, kinds, names) = start;
                if let Some(mut previous) = self.writer.take() {
                    // Only a child that skipped `E` gets here; its rows are kept.
                    previous.finish().map_err(|e| e.to_string())?;
                }
                let mut w = output::writer(&path, format, kinds);
                self.received = Received { path: Some(path), error: self.received.error.take(), ..Default::default() };
                w.start(&names).map_err(|e| e.to_string())?;
                self.writer = Some(w);
            }
            ROW => {
                let w = self.writer.as_mut().ok_or("a row before the start frame")?;
                values.clear();
                values.extend(payload.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8]))));
                let Some((&t, rest)) = values.split_first() else { return Err("an empty row".into()) };
                w.row(t, rest).map_err(|e| e.to_string())?;
                self.received.rows += 1;
                self.received.last_time = Some(t);
            }
            END => {
                self.received.ended = true;
                if let Some(mut w) = self.writer.take() {
                    w.finish().map_err(|e| e.to_string())?;
                }
            }
            other => return Err(format!("an unknown frame `{}`", other as char)),
        }
        Ok(())
    }
}

type Start = (Format, PathBuf, Vec<ColumnKind>, Vec<String>);

struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize) -> Option<&'a [u8]> {
        let s = self.bytes.get(self.at..self.at + n)?;
        self.at += n;
        Some(s)
    }

    fn byte(&mut self) -> Option<u8> {
        self.take(1).map(|b| b[0])
    }

    fn len(&mut self) -> Option<usize> {
        Some(u32::from_le_bytes(self.take(4)?.try_into().ok()?) as usize)
    }

    fn string(&mut self) -> Option<String> {
        let n = self.len()?;
        Some(String::from_utf8_lossy(self.take(n)?).into_owned())
    }
}

fn parse_start(bytes: &[u8]) -> Option<Start> {
    let mut c = Cursor { bytes, at: 0 };
    let format = Format::from_code(c.byte()?)?;
    let path = PathBuf::from(c.string()?);
    let n = c.len()?;
    let mut kinds = Vec::with_capacity(n.min(1 << 20));
    let mut names = Vec::with_capacity(n.min(1 << 20));
    for _ in 0..n {
        kinds.push(ColumnKind::from_code(c.byte()?)?);
        names.push(c.string()?);
    }
    Some((format, path, kinds, names))
}

/// Wait up to 50 ms for the pipe to be readable (or closed).
fn readable(fd: c_int) -> std::io::Result<bool> {
    let mut p = PollFd { fd, events: POLLIN, revents: 0 };
    // SAFETY: one pollfd on the stack, for a descriptor we own.
    let r = unsafe { poll(&mut p, 1, 50) };
    if r < 0 {
        let e = std::io::Error::last_os_error();
        return if e.kind() == std::io::ErrorKind::Interrupted { Ok(false) } else { Err(e) };
    }
    Ok(r > 0)
}

fn receive(mut reader: std::io::PipeReader, child_gone: &AtomicBool) -> Received {
    let mut parent = Parent { writer: None, received: Received::default() };
    let mut buf = vec![0u8; 1 << 20];
    let mut have = 0usize;
    let mut values = Vec::new();
    let fd = reader.as_raw_fd();
    'read: loop {
        match readable(fd) {
            Ok(true) => {}
            // Everything the child wrote before it exited is readable, so
            // a quiet pipe after its exit is the end (a program an FMU
            // forked may still hold the write end open).
            Ok(false) if child_gone.load(Ordering::SeqCst) => break,
            Ok(false) => continue,
            Err(e) => {
                parent.fail(format!("cannot wait for rows: {e}"));
                break;
            }
        }
        if have == buf.len() {
            buf.resize(buf.len() * 2, 0);
        }
        let n = match reader.read(&mut buf[have..]) {
            Ok(0) => break,
            Ok(n) => n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => {
                parent.fail(format!("cannot read rows: {e}"));
                break;
            }
        };
        let drained = have + n < buf.len();
        have += n;
        let mut at = 0;
        while have - at >= HEADER {
            let len = u32::from_le_bytes(buf[at + 1..at + HEADER].try_into().unwrap_or([0; 4])) as usize;
            if have - at - HEADER < len {
                if HEADER + len > buf.len() {
                    buf.resize(HEADER + len, 0);
                }
                break;
            }
            let tag = buf[at];
            if let Err(e) = parent.frame(tag, &buf[at + HEADER..at + HEADER + len], &mut values) {
                parent.fail(e);
                break 'read;
            }
            at += HEADER + len;
        }
        buf.copy_within(at..have, 0);
        have -= at;
        if drained {
            if let Some(Err(e)) = parent.writer.as_mut().map(|w| w.flush()) {
                parent.fail(e);
                break;
            }
            // Let rows gather in the pipe: a reader waiting in poll is woken
            // by every row the child writes (a context switch per row, which
            // cost the whole run more than the formatting); one asleep is
            // not, and then takes them in one read. The rows are in the
            // kernel meanwhile; a full pipe only makes the child wait.
            std::thread::sleep(GATHER);
        }
    }
    // Closing the read end now: a child still writing gets EPIPE and stops
    // (after a write error here) instead of blocking on a full pipe.
    drop(reader);
    if let Some(mut w) = parent.writer.take() {
        // The child died before it ended its file: finish what it handed over.
        if let Err(e) = w.finish() {
            parent.fail(e);
        }
    }
    parent.received
}
