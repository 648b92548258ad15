//! Rows from the guarded child to its parent, through shared memory.
//!
//! `mgfmu run` steps the FMUs in a child process (see [`crate::guard`]).
//! Before it starts the child, the parent creates a ring of 4 MiB in a
//! file both map (`MAP_SHARED`; an unlinked file in /dev/shm, else in the
//! guard's folder) and passes its descriptor. The child formats each
//! completed row itself (the CSV's text, or the raw f64 values for
//! Parquet), copies it into the ring and then publishes it: one Release
//! store of the ring's head, no system call. The pages belong to the file,
//! not to the child, so whatever ends the child (an abort, a segfault,
//! SIGKILL, a heap an FMU corrupted) every published row is still there;
//! a row half copied is not published. The parent takes what was
//! published every 2 ms (and once more after the child ended), writes the
//! CSV's bytes to the file as they are, or hands the values to the Parquet
//! writer, and finishes the file whatever way the child ended.
//!
//! Why not the pipe of before (the child wrote each row, raw, with one
//! write(2); the parent formatted it): each row was handled twice, and the
//! whole output path cost 5-9 us per 151-column row against the writer's
//! 2.3-3.5 us. Why not map the result file itself (the child formatting
//! straight into the page cache, the parent truncating it to the committed
//! length): the ring's pages are touched once and then reused, where a
//! mapping of a growing file on ext4 takes a page fault (and a block
//! allocation) for every 4 KiB of the result, and a Parquet file, columnar
//! and written at the end, needs a separate log of the rows anyway. See
//! docs/performance.md (table 5) for the figures.
//!
//! Frames in the ring: a tag byte, a little-endian u32 payload length, the
//! payload; a frame is published only whole. `S` start (format, path, the
//! columns' kinds and names), `R` a row (its time as f64 LE, then the CSV
//! line or the values as f64 LE), `P` a piece of a start or a row too
//! large for one frame (the `S` or `R` that completes it follows), `E` the end of a run that
//! finished its file. One child may write several files in turn (`mgfmu
//! demo` runs its cases in one guarded child): each starts with its own
//! `S`, and the ring goes back to the child's slot when a file's writer is
//! dropped.
//!
//! Back pressure: a child that finds the ring full waits (0.1 ms sleeps)
//! for the parent; a parent that cannot write the file marks the ring
//! closed, and the child's next row fails with the reason.

use crate::observer::{Observer, ObserverError};
use crate::output::{self, csv, ColumnKind, Format, ResultWriter};
use std::ffi::{c_int, c_void};
use std::os::fd::{AsRawFd, FromRawFd};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

/// The environment variable that gives the child the ring's descriptor.
pub(crate) const ROWS_FD_ENV: &str = "MGFMU_GUARD_ROWS_FD";

const START: u8 = b'S';
const ROW: u8 = b'R';
const PIECE: u8 = b'P';
const END: u8 = b'E';
const HEADER: usize = 5;

/// The ring's size: about 2,400 rows of the reference system's CSV, 20 ms
/// of a full-speed run, against the parent's 2 ms between takes.
pub(crate) const RING_BYTES: usize = 4 << 20;
/// The control words, in a page before the ring.
const CONTROL_BYTES: usize = 4096;
const MAGIC: u64 = u64::from_le_bytes(*b"mgfmuRNG");
/// How long the parent lets rows gather before it takes them: the result
/// file follows the run this closely. Idle, it waits up to `GATHER_IDLE`.
const GATHER: Duration = Duration::from_millis(2);
const GATHER_IDLE: Duration = Duration::from_millis(16);
/// A child that finds the ring full sleeps this long before it looks again.
const FULL_WAIT: Duration = Duration::from_micros(100);

const F_GETFD: c_int = 1;
const F_SETFD: c_int = 2;
const FD_CLOEXEC: c_int = 1;
const PROT_READ: c_int = 1;
const PROT_WRITE: c_int = 2;
const MAP_SHARED: c_int = 1;

extern "C" {
    fn fcntl(fd: c_int, cmd: c_int, ...) -> c_int;
    fn mmap(addr: *mut c_void, len: usize, prot: c_int, flags: c_int, fd: c_int, offset: i64) -> *mut c_void;
    fn munmap(addr: *mut c_void, len: usize) -> c_int;
    fn getppid() -> c_int;
}

/// The first words of the shared file. Positions are byte counts since the
/// ring was created (they never wrap; the ring offset is the position
/// modulo the capacity).
#[repr(C)]
struct Control {
    magic: AtomicU64,
    capacity: AtomicU64,
    /// Written by the child: the end of the last published frame.
    head: AtomicU64,
    /// Written by the parent: how far it has taken the frames.
    tail: AtomicU64,
    /// Set by the parent when it stopped taking rows (it could not write).
    closed: AtomicU64,
}

/// The shared file, mapped: the control page, then the ring.
pub(crate) struct Ring {
    base: *mut u8,
    len: usize,
    capacity: u64,
    file: std::fs::File,
}

// SAFETY: the mapping belongs to the Ring and moves with it; each side uses
// its Ring from one thread at a time (the child's is lent through a Mutex).
unsafe impl Send for Ring {}

impl Ring {
    /// The parent's ring of `capacity` bytes: an unlinked file in /dev/shm
    /// (memory), or in `dir` where there is none.
    pub(crate) fn create(dir: &Path, capacity: usize) -> std::io::Result<Ring> {
        let file = tempfile::tempfile_in("/dev/shm").or_else(|_| tempfile::tempfile_in(dir))?;
        file.set_len((CONTROL_BYTES + capacity) as u64)?;
        let ring = Ring::map(file)?;
        ring.control().capacity.store(capacity as u64, Ordering::SeqCst);
        ring.control().magic.store(MAGIC, Ordering::SeqCst);
        Ok(ring)
    }

    fn map(file: std::fs::File) -> std::io::Result<Ring> {
        let len = usize::try_from(file.metadata()?.len()).unwrap_or(0);
        if len <= CONTROL_BYTES {
            return Err(std::io::Error::other("the shared rows file is too small"));
        }
        // SAFETY: a shared read-write mapping of a file we hold open, of its
        // length; unmapped in Drop.
        let p = unsafe { mmap(std::ptr::null_mut(), len, PROT_READ | PROT_WRITE, MAP_SHARED, file.as_raw_fd(), 0) };
        if p as isize == -1 {
            return Err(std::io::Error::last_os_error());
        }
        Ok(Ring { base: p.cast(), len, capacity: (len - CONTROL_BYTES) as u64, file })
    }

    /// The child's view of the parent's ring.
    fn open(file: std::fs::File) -> std::io::Result<Ring> {
        let mut ring = Ring::map(file)?;
        let c = ring.control();
        let capacity = c.capacity.load(Ordering::Acquire);
        if c.magic.load(Ordering::Acquire) != MAGIC || capacity == 0 || capacity > ring.capacity {
            return Err(std::io::Error::other("the shared rows file is not the guard's ring"));
        }
        ring.capacity = capacity;
        Ok(ring)
    }

    /// Let the child inherit the descriptor; returns its number.
    pub(crate) fn inheritable_fd(&self) -> std::io::Result<c_int> {
        let fd = self.file.as_raw_fd();
        // SAFETY: clearing FD_CLOEXEC on a descriptor we own.
        if unsafe { fcntl(fd, F_SETFD, 0) } < 0 {
            return Err(std::io::Error::last_os_error());
        }
        Ok(fd)
    }

    fn control(&self) -> &Control {
        // SAFETY: the mapping is page-aligned and longer than a page, and
        // Control is atomics only (the other process writes them too).
        unsafe { &*(self.base as *const Control) }
    }

    fn data(&self) -> *mut u8 {
        // SAFETY: the mapping is CONTROL_BYTES + capacity long.
        unsafe { self.base.add(CONTROL_BYTES) }
    }

    /// Copy `bytes` into the ring from position `at` on (wrapping). The
    /// caller owns that span: it is past the head and within a capacity of
    /// the tail.
    fn put(&self, at: u64, bytes: &[u8]) {
        let cap = self.capacity as usize;
        let start = (at % self.capacity) as usize;
        let first = bytes.len().min(cap - start);
        // SAFETY: both spans lie inside the ring (bytes.len() <= cap).
        unsafe {
            std::ptr::copy_nonoverlapping(bytes.as_ptr(), self.data().add(start), first);
            std::ptr::copy_nonoverlapping(bytes.as_ptr().add(first), self.data(), bytes.len() - first);
        }
    }

    /// The `n` bytes from position `at` on, if they do not wrap. Only for
    /// a published span the parent has not released: the child writes
    /// nothing there meanwhile.
    fn span(&self, at: u64, n: usize) -> Option<&[u8]> {
        let start = (at % self.capacity) as usize;
        // SAFETY: inside the ring; see above for why nobody writes it.
        (start + n <= self.capacity as usize)
            .then(|| unsafe { std::slice::from_raw_parts(self.data().add(start).cast_const(), n) })
    }

    /// Copy `out.len()` bytes out of the ring from position `at` on.
    fn get(&self, at: u64, out: &mut [u8]) {
        let cap = self.capacity as usize;
        let start = (at % self.capacity) as usize;
        let first = out.len().min(cap - start);
        // SAFETY: as in put; the span was published by the child.
        unsafe {
            std::ptr::copy_nonoverlapping(self.data().add(start), out.as_mut_ptr(), first);
            std::ptr::copy_nonoverlapping(self.data(), out.as_mut_ptr().add(first), out.len() - first);
        }
    }
}

impl Drop for Ring {
    fn drop(&mut self) {
        // SAFETY: the mapping made in `map`, not used after this.
        unsafe {
            munmap(self.base.cast(), self.len);
        }
    }
}

fn push_str(frame: &mut Vec<u8>, s: &str) {
    frame.extend_from_slice(&(s.len() as u32).to_le_bytes());
    frame.extend_from_slice(s.as_bytes());
}

// ---------------------------------------------------------------- child

/// The ring, lent to one result file at a time (files written one after
/// another all go to the parent; one opened while another is still being
/// written is written in the child).
static RING: Mutex<Option<Option<Ring>>> = Mutex::new(None);

/// The ring of the guarding parent, if this is its child and no other
/// result file holds it now.
pub(crate) fn take_ring() -> Option<Ring> {
    let mut slot = RING.lock().unwrap_or_else(|p| p.into_inner());
    slot.get_or_insert_with(|| {
        let fd: c_int = std::env::var(ROWS_FD_ENV).ok()?.parse().ok()?;
        // SAFETY: F_GETFD only reads the descriptor's flags; -1 means it is
        // not open (and then it is not ours to wrap).
        if fd < 0 || unsafe { fcntl(fd, F_GETFD) } < 0 {
            return None;
        }
        // Programs the FMUs start must not hold the ring.
        // SAFETY: setting FD_CLOEXEC on an open descriptor.
        unsafe { fcntl(fd, F_SETFD, FD_CLOEXEC) };
        // SAFETY: the parent opened this descriptor for this process alone
        // (the variable names it) and nothing else here wraps it.
        let file = unsafe { std::fs::File::from_raw_fd(fd) };
        match Ring::open(file) {
            Ok(ring) => Some(ring),
            Err(e) => {
                eprintln!("warning: {e}; the guarded child writes the result file itself");
                None
            }
        }
    })
    .take()
}

/// The child's side: an observer whose rows go to the parent.
pub(crate) struct HandoffWriter {
    /// Always Some until dropped, when it goes back to [`RING`].
    ring: Option<Ring>,
    /// The parent's pid: a child whose parent is gone stops waiting for it.
    parent: c_int,
    path: PathBuf,
    format: Format,
    kinds: Vec<ColumnKind>,
    /// The row being formatted (a CSV line, or the values' bytes).
    line: Vec<u8>,
}

impl HandoffWriter {
    pub(crate) fn new(ring: Ring, path: &Path, format: Format, kinds: Vec<ColumnKind>) -> HandoffWriter {
        // SAFETY: getppid(2) cannot fail.
        let parent = unsafe { getppid() };
        HandoffWriter { ring: Some(ring), parent, path: path.to_path_buf(), format, kinds, line: Vec::new() }
    }

    fn stopped(&self, why: &str) -> ObserverError {
        ObserverError::Io {
            path: self.path.display().to_string(),
            source: std::io::Error::other(format!("the guarding process stopped taking rows ({why})")),
        }
    }

    /// Publish one frame of `parts` (at most half the ring).
    fn publish(&self, tag: u8, parts: &[&[u8]]) -> Result<(), ObserverError> {
        let Some(ring) = self.ring.as_ref() else { return Ok(()) };
        let c = ring.control();
        let len: usize = parts.iter().map(|p| p.len()).sum();
        let n = (HEADER + len) as u64;
        let head = c.head.load(Ordering::Relaxed);
        if n > ring.capacity {
            return Err(self.stopped("a frame larger than the ring"));
        }
        loop {
            if c.closed.load(Ordering::Relaxed) != 0 {
                return Err(self.stopped("it could not write them"));
            }
            if head + n - c.tail.load(Ordering::Acquire) <= ring.capacity {
                break;
            }
            // SAFETY: getppid(2) cannot fail.
            if unsafe { getppid() } != self.parent {
                return Err(self.stopped("it has exited"));
            }
            std::thread::sleep(FULL_WAIT);
        }
        let mut header = [tag, 0, 0, 0, 0];
        header[1..].copy_from_slice(&(len as u32).to_le_bytes());
        ring.put(head, &header);
        let mut at = head + HEADER as u64;
        for part in parts {
            ring.put(at, part);
            at += part.len() as u64;
        }
        // The frame's bytes before the head that makes them the parent's.
        c.head.store(head + n, Ordering::Release);
        Ok(())
    }

    fn start_frame(&self, names: &[String]) -> Vec<u8> {
        let mut frame = vec![self.format.code()];
        push_str(&mut frame, &self.path.to_string_lossy());
        frame.extend_from_slice(&(names.len() as u32).to_le_bytes());
        for (k, name) in names.iter().enumerate() {
            frame.push(self.kinds.get(k).copied().unwrap_or(ColumnKind::Real).code());
            push_str(&mut frame, name);
        }
        frame
    }

    /// A frame `tag` of `prefix` and then `body`, in as many frames as it
    /// needs: pieces of `body` (`P`) and a last frame of at most half the
    /// ring, so that the child never waits for more than the parent can
    /// take.
    fn send(&self, tag: u8, prefix: &[u8], body: &[u8]) -> Result<(), ObserverError> {
        let capacity = self.ring.as_ref().map_or(0, |r| r.capacity as usize);
        let limit = (capacity / 2).saturating_sub(HEADER + prefix.len()).max(1);
        let mut rest = body;
        while rest.len() > limit {
            self.publish(PIECE, &[&rest[..limit]])?;
            rest = &rest[limit..];
        }
        self.publish(tag, &[prefix, rest])
    }
}

impl Observer for HandoffWriter {
    fn start(&mut self, names: &[String]) -> Result<(), ObserverError> {
        // Created here, so a path that cannot be written fails the run now
        // and in the child, with the usual message; the parent opens it again.
        drop(output::create(&self.path)?);
        self.send(START, &[], &self.start_frame(names))
    }

    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError> {
        self.line.clear();
        match self.format {
            Format::Csv => csv::push_row(&mut self.line, t, values),
            Format::Parquet => {
                for v in values {
                    self.line.extend_from_slice(&v.to_le_bytes());
                }
            }
        }
        self.send(ROW, &t.to_le_bytes(), &self.line)
    }

    fn finish(&mut self) -> Result<(), ObserverError> {
        self.publish(END, &[])
    }
}

impl Drop for HandoffWriter {
    fn drop(&mut self) {
        if let Some(ring) = self.ring.take() {
            *RING.lock().unwrap_or_else(|p| p.into_inner()) = Some(Some(ring));
        }
    }
}

// ---------------------------------------------------------------- parent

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

/// The parent's side: a thread that writes what the child publishes.
pub(crate) struct Receiver {
    child_gone: Arc<AtomicBool>,
    thread: std::thread::JoinHandle<Received>,
}

impl Receiver {
    pub(crate) fn spawn(ring: Ring) -> std::io::Result<Receiver> {
        let child_gone = Arc::new(AtomicBool::new(false));
        let gone = Arc::clone(&child_gone);
        let thread = std::thread::Builder::new().name("rows".into()).spawn(move || receive(&ring, &gone))?;
        Ok(Receiver { child_gone, thread })
    }

    /// After the child exited: take the rest of the ring, finish the file.
    pub(crate) fn finish(self) -> Received {
        self.child_gone.store(true, Ordering::SeqCst);
        self.thread.thread().unpark();
        self.thread
            .join()
            .unwrap_or_else(|_| Received { error: Some("the writer thread panicked".into()), ..Default::default() })
    }
}

/// The file being written: CSV lines as the child formatted them, or
/// values for a writer that formats (Parquet).
enum Sink {
    Text(csv::CsvWriter),
    Values(Box<dyn ResultWriter>),
}

impl Sink {
    fn writer(&mut self) -> &mut dyn ResultWriter {
        match self {
            Sink::Text(w) => w,
            Sink::Values(w) => w.as_mut(),
        }
    }
}

#[derive(Default)]
struct Parent {
    sink: Option<Sink>,
    received: Received,
    /// The pieces of a start or a row larger than one frame, so far.
    pieces: Vec<u8>,
    values: Vec<f64>,
}

impl Parent {
    fn fail(&mut self, e: impl std::fmt::Display) {
        if self.received.error.is_none() {
            self.received.error = Some(e.to_string());
        }
    }

    fn finish_sink(&mut self) -> Result<(), String> {
        match self.sink.take() {
            Some(mut sink) => sink.writer().finish().map_err(|e| e.to_string()),
            None => Ok(()),
        }
    }

    /// One complete frame.
    fn frame(&mut self, tag: u8, payload: &[u8]) -> Result<(), String> {
        match tag {
            START => {
                let start = if self.pieces.is_empty() {
                    parse_start(payload)
                } else {
                    self.pieces.extend_from_slice(payload);
                    parse_start(&self.pieces)
                };
                let (format, path, kinds, names) = start.ok_or("a malformed start frame")?;
                // Only a child that skipped `E` gets here; its rows are kept.
                self.finish_sink()?;
                let mut sink = match format {
                    Format::Csv => Sink::Text(csv::CsvWriter::new(&path)),
                    Format::Parquet => Sink::Values(output::writer(&path, format, kinds)),
                };
                self.received = Received { path: Some(path), error: self.received.error.take(), ..Default::default() };
                self.pieces.clear();
                sink.writer().start(&names).map_err(|e| e.to_string())?;
                self.sink = Some(sink);
            }
            PIECE => self.pieces.extend_from_slice(payload),
            ROW => {
                let sink = self.sink.as_mut().ok_or("a row before the start frame")?;
                let (t, bytes) = payload.split_first_chunk::<8>().ok_or("a row without its time")?;
                let t = f64::from_le_bytes(*t);
                let row = if self.pieces.is_empty() {
                    bytes
                } else {
                    self.pieces.extend_from_slice(bytes);
                    self.pieces.as_slice()
                };
                match sink {
                    Sink::Text(w) => w.row_text(row),
                    Sink::Values(w) => {
                        self.values.clear();
                        self.values
                            .extend(row.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8]))));
                        w.row(t, &self.values)
                    }
                }
                .map_err(|e| e.to_string())?;
                self.pieces.clear();
                self.received.rows += 1;
                self.received.last_time = Some(t);
            }
            END => {
                self.received.ended = true;
                self.finish_sink()?;
            }
            other => return Err(format!("an unknown frame `{}`", other as char)),
        }
        Ok(())
    }

    /// Every frame in `bytes` (whole frames: the child publishes no less).
    fn frames(&mut self, bytes: &[u8]) -> Result<(), String> {
        let mut at = 0;
        while at < bytes.len() {
            let header = bytes.get(at..at + HEADER).ok_or("a frame cut short")?;
            let len = u32::from_le_bytes([header[1], header[2], header[3], header[4]]) as usize;
            let payload = bytes.get(at + HEADER..at + HEADER + len).ok_or("a frame cut short")?;
            self.frame(header[0], payload)?;
            at += HEADER + len;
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

fn receive(ring: &Ring, child_gone: &AtomicBool) -> Received {
    let mut parent = Parent::default();
    let c = ring.control();
    let mut tail = c.tail.load(Ordering::Relaxed);
    let mut taken = Vec::new();
    let mut wait = GATHER;
    loop {
        // Read before the head: once the child is gone its head is final.
        let gone = child_gone.load(Ordering::SeqCst);
        let head = c.head.load(Ordering::Acquire);
        if head == tail {
            if gone {
                break;
            }
            std::thread::park_timeout(wait);
            wait = (wait * 2).min(GATHER_IDLE);
            continue;
        }
        let n = usize::try_from(head - tail).unwrap_or(usize::MAX);
        if n > ring.capacity as usize {
            parent.fail("the child's ring is corrupt (its head is past a full ring)");
            break;
        }
        // The frames are read where they lie, unless they wrap around the
        // end of the ring (once per 4 MiB).
        let frames = match ring.span(tail, n) {
            Some(span) => parent.frames(span),
            None => {
                taken.resize(n, 0);
                ring.get(tail, &mut taken);
                parent.frames(&taken)
            }
        };
        let written = frames.and_then(|()| match parent.sink.as_mut() {
            Some(sink) => sink.writer().flush().map_err(|e| e.to_string()),
            None => Ok(()),
        });
        tail = head;
        // Taken: the child may reuse the span.
        c.tail.store(tail, Ordering::Release);
        if let Err(e) = written {
            parent.fail(e);
            break;
        }
        // Let rows gather: one take, one write(2) for all of them.
        wait = GATHER;
        std::thread::park_timeout(wait);
    }
    // A child still writing stops at its next row instead of waiting on a
    // ring nobody empties.
    c.closed.store(1, Ordering::SeqCst);
    // The child died before it ended its file: finish what it published.
    if let Err(e) = parent.finish_sink() {
        parent.fail(e);
    }
    parent.received
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A child side over `ring`, as `take_ring` makes it in the child.
    fn child(ring: &Ring, path: &Path, format: Format, kinds: Vec<ColumnKind>) -> HandoffWriter {
        let file = ring.file.try_clone().unwrap();
        HandoffWriter::new(Ring::open(file).unwrap(), path, format, kinds)
    }

    fn rows(n: usize, width: usize) -> Vec<(f64, Vec<f64>)> {
        (0..n).map(|k| (k as f64 * 1e-3, (0..width).map(|j| (k * width + j) as f64 * 0.1 + 1e-9).collect())).collect()
    }

    /// A small ring: rows wrap around it many times, the writer waits for
    /// the parent, and rows larger than half the ring go in pieces; a child
    /// that stops without finishing (as if killed) leaves exactly the rows
    /// it published, byte for byte what the CSV writer writes.
    #[test]
    fn rows_wrap_the_ring_split_when_large_and_survive_an_unfinished_child() {
        let dir = tempfile::tempdir().unwrap();
        let names: Vec<String> = (0..80).map(|k| format!("c.x[{k},1]")).collect();
        let data = rows(300, names.len());
        for format in [Format::Csv, Format::Parquet] {
            let ring = Ring::create(dir.path(), 1024).unwrap();
            let path = dir.path().join(format.file_name());
            let mut w = child(&ring, &path, format, vec![ColumnKind::Real; names.len()]);
            let receiver = Receiver::spawn(ring).unwrap();
            w.start(&names).unwrap();
            for (t, values) in &data {
                w.row(*t, values).unwrap();
            }
            // No finish, no drop: the child is gone with its rows published.
            std::mem::forget(w);
            let got = receiver.finish();
            assert_eq!((got.rows, got.last_time, got.ended, got.error.as_deref()), (300, Some(0.299), false, None));
            let back = match format {
                Format::Csv => {
                    let expected = dir.path().join("expected.csv");
                    let mut e = csv::CsvWriter::new(&expected);
                    e.start(&names).unwrap();
                    for (t, values) in &data {
                        e.row(*t, values).unwrap();
                    }
                    e.finish().unwrap();
                    assert_eq!(std::fs::read(&path).unwrap(), std::fs::read(&expected).unwrap());
                    crate::observer::read_csv(&path).unwrap()
                }
                Format::Parquet => read_parquet(&path),
            };
            assert_eq!(back.rows(), 300);
            for (k, (t, values)) in data.iter().enumerate() {
                assert_eq!(back.time[k], *t);
                assert!(values.iter().zip(&back.data).all(|(v, col)| col[k].to_bits() == v.to_bits()), "row {k}");
            }
        }
    }

    pub(crate) fn read_parquet(path: &Path) -> crate::observer::Recorder {
        use parquet::file::reader::{FileReader, SerializedFileReader};
        use parquet::record::RowAccessor;
        let reader = SerializedFileReader::new(std::fs::File::open(path).unwrap()).unwrap();
        let width = reader.metadata().file_metadata().schema_descr().num_columns();
        let mut rec = crate::observer::Recorder::default();
        rec.start(&vec![String::new(); width - 1]).unwrap();
        for row in reader.get_row_iter(None).unwrap() {
            let row = row.unwrap();
            let values: Vec<f64> = (1..width).map(|j| row.get_double(j).unwrap()).collect();
            rec.row(row.get_double(0).unwrap(), &values).unwrap();
        }
        rec
    }

    /// A parent that cannot write makes the child's next row fail with the
    /// reason, instead of leaving it waiting on a full ring.
    #[test]
    fn a_parent_that_cannot_write_stops_the_child() {
        let dir = tempfile::tempdir().unwrap();
        let ring = Ring::create(dir.path(), 4096).unwrap();
        // A folder where the file should be: the parent cannot create it
        // (the child's own check in `start` is skipped).
        let path = dir.path().join("taken");
        std::fs::create_dir(&path).unwrap();
        let mut w = child(&ring, &path, Format::Csv, vec![ColumnKind::Real]);
        let receiver = Receiver::spawn(ring).unwrap();
        w.publish(START, &[&w.start_frame(&["a.x".to_string()])]).unwrap();
        let start = std::time::Instant::now();
        let failed = loop {
            if let Err(e) = w.row(0.0, &[1.0]) {
                break e;
            }
            assert!(start.elapsed() < Duration::from_secs(20), "the child was never told");
        };
        assert!(failed.to_string().contains("stopped taking rows"), "{failed}");
        std::mem::forget(w);
        assert!(receiver.finish().error.is_some());
    }
}
