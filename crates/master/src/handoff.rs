//! Rows from the guarded child to its parent, through shared memory.
//!
//! `mgfmu run` steps the FMUs in a child process (see [`crate::guard`]).
//! Before it starts the child, the parent creates a file both map
//! (`MAP_SHARED`; an unlinked file in /dev/shm, else in the guard's folder)
//! and passes its descriptor: a page of control words, a ring of 4 MiB for
//! frames, and 4 MiB for a CSV's unwritten rows. The pages belong to the
//! file, not to the child, so whatever ends the child (an abort, a
//! segfault, SIGKILL, a heap an FMU corrupted) what it committed there is
//! still there; what it had half written is not committed.
//!
//! * **CSV.** The child formats each row (the same [`csv::push_row`] as an
//!   unguarded run) into the shared region and commits it: the committed
//!   end of the file and the row's time in one of two slots, then the row
//!   count (a Release store), no system call. It writes the region to the
//!   file itself, one write(2) per 256 KiB, and then says how far it wrote
//!   (`flushed`). The parent writes what is committed and not written: once
//!   the child is gone (and cuts the file to the committed end), and while
//!   the child has not written for 50 ms (a slow run, an FMU that does not
//!   return), so the file follows the run. Its copy from the region counts
//!   only if `flushed` did not move meanwhile; both write the same bytes at
//!   the same offsets, so either may come first.
//! * **Parquet** (columnar, written at the end): the child publishes each
//!   row's raw values as a frame in the ring (its head, a Release store);
//!   the parent takes the frames every 2 ms and runs the Parquet writer, so
//!   it has every published row, and the footer, however the child ended.
//!
//! Why not the pipe of before (one write(2) per row of raw f64, formatted
//! by the parent): each row was handled twice, and the whole output path
//! cost 5-9 us per 151-column row against the writer's 2.3-3.5 us. Why not
//! the CSV through the ring, written by the parent: measured (a C program,
//! 10,001 rows of 1766 bytes on this machine's ext4), it cost 1.4-1.7 us
//! of CPU per row, against 0.5-0.7 us for the writes in the producing
//! thread: every byte crosses to the other core and is copied once more.
//! Why not the result file itself mapped (the child formatting into the
//! page cache, the parent cutting it to the committed length): 1.7-1.8 us
//! per row in the same program, a page fault and a block allocation for
//! every 4 KiB, and the file shows zeros past the rows while it grows.
//! See docs/performance.md (table 5).
//!
//! Frames in the ring: a tag byte, a little-endian u32 payload length, the
//! payload; a frame is published only whole. `S` start (the CSV's
//! generation, format, path, the columns' kinds and names), `R` a Parquet
//! row (its time as f64 LE, then the values as f64 LE), `P` a piece of a
//! start or a row too large for one frame (the `S` or `R` that completes it
//! follows), `E` the end of a file the child finished (for a CSV, its row
//! count and last time). One child may write several files in turn (`mgfmu
//! demo` runs its cases in one guarded child): each starts with its own
//! `S` (a CSV with the next generation, so that the parent never takes the
//! control words of one file for another's), and the shared file goes back
//! to the child's slot when a file's writer is dropped.
//!
//! Back pressure: a child that finds the ring full waits (0.1 ms sleeps)
//! for the parent; a parent that cannot write the file marks the ring
//! closed, and the child's next frame fails with the reason.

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
    // A CSV the child writes itself ([`TextOut`]): the file it writes now
    // (counted up by the child at each start), how far it has written the
    // file out, and its rows: `rows`, then the committed end of the file
    // and the last row's time in slot `rows % 2`.
    generation: AtomicU64,
    flushed: AtomicU64,
    rows: AtomicU64,
    slots: [[AtomicU64; 2]; 2],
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
        // The ring, then as much for a CSV's unwritten rows.
        file.set_len((CONTROL_BYTES + 2 * capacity) as u64)?;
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
        Ok(Ring { base: p.cast(), len, capacity: ((len - CONTROL_BYTES) / 2) as u64, file })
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
        // SAFETY: the mapping is CONTROL_BYTES + 2 capacity long.
        unsafe { self.base.add(CONTROL_BYTES) }
    }

    /// The region after the ring: the unwritten rows of a CSV the child
    /// writes itself.
    fn text(&self) -> *mut u8 {
        // SAFETY: as in data.
        unsafe { self.data().add(self.capacity as usize) }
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
    /// A CSV: written here, its unwritten rows in the shared region.
    text: Option<TextOut>,
}

/// A CSV the child writes itself: rows are formatted into the shared
/// region after the ring (and committed there, as the ring's frames are
/// published), written out from it with one write(2) per 256 KiB. What was
/// committed but not yet written, the parent writes: after the child died,
/// and while the child has not written for `FOLLOW` (a slow run, an FMU
/// that does not return), so that the file follows the run.
struct TextOut {
    file: std::fs::File,
    /// Bytes of the file written out.
    flushed: u64,
    /// Bytes committed in the region after those.
    held: usize,
    rows: u64,
    last: f64,
    finished: bool,
}

/// Bytes held before the child writes them out.
const TEXT_WRITE_AT: usize = 256 * 1024;

impl HandoffWriter {
    pub(crate) fn new(ring: Ring, path: &Path, format: Format, kinds: Vec<ColumnKind>) -> HandoffWriter {
        // SAFETY: getppid(2) cannot fail.
        let parent = unsafe { getppid() };
        HandoffWriter {
            ring: Some(ring),
            parent,
            path: path.to_path_buf(),
            format,
            kinds,
            line: Vec::new(),
            text: None,
        }
    }

    /// Write out the held bytes of the CSV.
    fn write_out(&mut self) -> Result<(), ObserverError> {
        use std::os::unix::fs::FileExt;
        let (Some(ring), Some(out)) = (self.ring.as_ref(), self.text.as_mut()) else { return Ok(()) };
        if out.held == 0 {
            return Ok(());
        }
        // SAFETY: the region is `capacity` long and `held` <= capacity; only
        // this process writes it.
        let held = unsafe { std::slice::from_raw_parts(ring.text().cast_const(), out.held) };
        let written = out.file.write_all_at(held, out.flushed);
        if written.is_ok() {
            out.flushed += out.held as u64;
            out.held = 0;
            // Before the region is reused: the parent checks this word
            // after it copied from the region.
            ring.control().flushed.store(out.flushed, Ordering::SeqCst);
        }
        written.map_err(output::io_error(&self.path))
    }

    /// Append `self.line` to the CSV and commit it (with the row's time, or
    /// None for the header).
    fn append_text(&mut self, t: Option<f64>) -> Result<(), ObserverError> {
        use std::os::unix::fs::FileExt;
        let capacity = self.ring.as_ref().map_or(0, |r| r.capacity as usize);
        let n = self.line.len();
        if self.text.as_ref().is_some_and(|o| o.held + n > capacity) {
            self.write_out()?;
        }
        let (Some(ring), Some(out)) = (self.ring.as_ref(), self.text.as_mut()) else { return Ok(()) };
        let c = ring.control();
        if n > capacity {
            // A row larger than the region: written at once (a crash in the
            // write leaves less than the row past the committed end, which
            // the parent cuts off).
            out.file.write_all_at(&self.line, out.flushed).map_err(output::io_error(&self.path))?;
            out.flushed += n as u64;
            c.flushed.store(out.flushed, Ordering::SeqCst);
        } else {
            // SAFETY: held + n <= capacity; only this process writes the region.
            unsafe { std::ptr::copy_nonoverlapping(self.line.as_ptr(), ring.text().add(out.held), n) };
            out.held += n;
        }
        let rows = out.rows + u64::from(t.is_some());
        let slot = &c.slots[(rows % 2) as usize];
        slot[0].store(out.flushed + out.held as u64, Ordering::Relaxed);
        slot[1].store(t.unwrap_or(f64::NAN).to_bits(), Ordering::Relaxed);
        // The row's bytes and its slot before the count that commits them.
        c.rows.store(rows, Ordering::Release);
        out.rows = rows;
        if let Some(t) = t {
            out.last = t;
        }
        if out.held >= TEXT_WRITE_AT {
            self.write_out()?;
        }
        Ok(())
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
        // and in the child, with the usual message.
        let file = output::create(&self.path)?;
        let generation = match (self.format, self.ring.as_ref()) {
            (Format::Csv, Some(ring)) => {
                let c = ring.control();
                let generation = c.generation.load(Ordering::SeqCst) + 1;
                // A new file: the parent follows only the generation its
                // start frame names, so the old words are not mistaken.
                c.generation.store(generation, Ordering::SeqCst);
                c.flushed.store(0, Ordering::SeqCst);
                c.rows.store(0, Ordering::SeqCst);
                self.text = Some(TextOut { file, flushed: 0, held: 0, rows: 0, last: f64::NAN, finished: false });
                self.line.clear();
                csv::push_header(&mut self.line, names);
                self.append_text(None)?;
                generation
            }
            _ => 0,
        };
        let mut frame = generation.to_le_bytes().to_vec();
        frame.extend_from_slice(&self.start_frame(names));
        self.send(START, &[], &frame)
    }

    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError> {
        self.line.clear();
        match self.format {
            Format::Csv => {
                csv::push_row(&mut self.line, t, values);
                return self.append_text(Some(t));
            }
            Format::Parquet => {
                for v in values {
                    self.line.extend_from_slice(&v.to_le_bytes());
                }
            }
        }
        self.send(ROW, &t.to_le_bytes(), &self.line)
    }

    fn finish(&mut self) -> Result<(), ObserverError> {
        self.write_out()?;
        let (rows, last) = match self.text.as_mut() {
            Some(out) => {
                out.finished = true;
                (out.rows, out.last)
            }
            None => (0, f64::NAN),
        };
        self.publish(END, &[&rows.to_le_bytes(), &last.to_le_bytes()])
    }
}

impl Drop for HandoffWriter {
    fn drop(&mut self) {
        // Without finish (a panic, an early return): the rows held are
        // still written.
        if self.text.as_ref().is_some_and(|o| !o.finished) {
            let _ = self.write_out();
        }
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

/// The file being written: a CSV the child writes itself, followed, or
/// values for a writer that formats (Parquet).
enum Sink {
    Text(Followed),
    Values(Box<dyn ResultWriter>),
}

/// The parent's side of a [`TextOut`].
struct Followed {
    file: std::fs::File,
    generation: u64,
    /// The end of what the parent wrote itself.
    written: u64,
    /// The child's `flushed` when last seen, and since when.
    seen: u64,
    since: std::time::Instant,
}

/// How long the child may leave committed rows unwritten before the parent
/// writes them (a slow run, or an FMU that does not return).
const FOLLOW: Duration = Duration::from_millis(50);

impl Followed {
    /// Write what the child committed and has not written. `last`: the
    /// child is gone; the file is also cut to the committed end (a large
    /// row's write the child did not finish). Returns the rows and the last
    /// one's time, or None if the child has moved on to another file.
    fn catch_up(&mut self, ring: &Ring, last: bool) -> std::io::Result<Option<(u64, Option<f64>)>> {
        use std::os::unix::fs::FileExt;
        let c = ring.control();
        let same = || c.generation.load(Ordering::SeqCst) == self.generation;
        if !same() {
            return Ok(None);
        }
        let flushed = c.flushed.load(Ordering::SeqCst);
        let rows = c.rows.load(Ordering::Acquire);
        let slot = &c.slots[(rows % 2) as usize];
        let end = slot[0].load(Ordering::Relaxed);
        let t = f64::from_bits(slot[1].load(Ordering::Relaxed));
        let from = flushed.max(self.written);
        if end > from {
            let (skip, n) = ((from - flushed) as usize, (end - from) as usize);
            if skip + n > ring.capacity as usize {
                return Err(std::io::Error::other("the child's committed rows are past its region"));
            }
            // SAFETY: inside the region; the child may be writing past
            // `end` or, once it wrote the region out, over it: then
            // `flushed` has moved and the copy is not used.
            let held = unsafe { std::slice::from_raw_parts(ring.text().add(skip).cast_const(), n) }.to_vec();
            if !last && (c.flushed.load(Ordering::SeqCst) != flushed || !same()) {
                return Ok(None);
            }
            self.file.write_all_at(&held, from)?;
            self.written = end;
        }
        if last && self.file.metadata()?.len() > end {
            self.file.set_len(end)?;
        }
        Ok(Some((rows, (rows > 0).then_some(t))))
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

    /// The file is done: the child ended it (`E`), started another, or is
    /// gone (`ring` given: write what it committed).
    fn finish_sink(&mut self, gone: Option<&Ring>) -> Result<(), String> {
        match (self.sink.take(), gone) {
            (Some(Sink::Values(mut w)), _) => w.finish().map_err(|e| e.to_string()),
            (Some(Sink::Text(mut f)), Some(ring)) => {
                if let Some((rows, last)) = f.catch_up(ring, true).map_err(|e| e.to_string())? {
                    self.received.rows = rows as usize;
                    self.received.last_time = last;
                }
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// A CSV whose child has not written for FOLLOW: write what it committed.
    fn follow(&mut self, ring: &Ring) -> Result<(), String> {
        let Some(Sink::Text(f)) = self.sink.as_mut() else { return Ok(()) };
        let flushed = ring.control().flushed.load(Ordering::SeqCst);
        if flushed != f.seen {
            (f.seen, f.since) = (flushed, std::time::Instant::now());
        } else if f.since.elapsed() >= FOLLOW {
            f.since = std::time::Instant::now();
            if let Some((rows, last)) = f.catch_up(ring, false).map_err(|e| e.to_string())? {
                self.received.rows = rows as usize;
                self.received.last_time = last;
            }
        }
        Ok(())
    }

    /// One complete frame.
    fn frame(&mut self, tag: u8, payload: &[u8]) -> Result<(), String> {
        match tag {
            START => {
                let whole = if self.pieces.is_empty() {
                    payload
                } else {
                    self.pieces.extend_from_slice(payload);
                    self.pieces.as_slice()
                };
                let (generation, rest) = whole.split_first_chunk::<8>().ok_or("a malformed start frame")?;
                let generation = u64::from_le_bytes(*generation);
                let (format, path, kinds, names) = parse_start(rest).ok_or("a malformed start frame")?;
                // Only a child that skipped `E` gets here; its rows are kept.
                self.finish_sink(None)?;
                self.received =
                    Received { path: Some(path.clone()), error: self.received.error.take(), ..Default::default() };
                self.pieces.clear();
                let sink = match format {
                    Format::Csv => {
                        // The child created the file and writes it; this
                        // side only adds what it leaves unwritten.
                        let file = std::fs::OpenOptions::new().write(true).open(&path).map_err(|e| e.to_string())?;
                        let now = std::time::Instant::now();
                        Sink::Text(Followed { file, generation, written: 0, seen: 0, since: now })
                    }
                    Format::Parquet => {
                        let mut w = output::writer(&path, format, kinds);
                        w.start(&names).map_err(|e| e.to_string())?;
                        Sink::Values(w)
                    }
                };
                self.sink = Some(sink);
            }
            PIECE => self.pieces.extend_from_slice(payload),
            ROW => {
                let Some(Sink::Values(w)) = self.sink.as_mut() else {
                    return Err("a row before the start frame".into());
                };
                let (t, bytes) = payload.split_first_chunk::<8>().ok_or("a row without its time")?;
                let t = f64::from_le_bytes(*t);
                let row = if self.pieces.is_empty() {
                    bytes
                } else {
                    self.pieces.extend_from_slice(bytes);
                    self.pieces.as_slice()
                };
                self.values.clear();
                self.values.extend(row.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap_or([0; 8]))));
                w.row(t, &self.values).map_err(|e| e.to_string())?;
                self.pieces.clear();
                self.received.rows += 1;
                self.received.last_time = Some(t);
            }
            END => {
                self.received.ended = true;
                if let Some(Sink::Text(_)) = self.sink {
                    // The child's own count of the rows it wrote.
                    let rows = payload.get(..8).and_then(|b| b.try_into().ok()).map(u64::from_le_bytes);
                    let last = payload.get(8..16).and_then(|b| b.try_into().ok()).map(f64::from_le_bytes);
                    self.received.rows = rows.unwrap_or(0) as usize;
                    self.received.last_time = last.filter(|t| !t.is_nan());
                }
                self.finish_sink(None)?;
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
        if let Err(e) = parent.follow(ring) {
            parent.fail(e);
            break;
        }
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
            Some(Sink::Values(w)) => w.flush().map_err(|e| e.to_string()),
            _ => Ok(()),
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
    if let Err(e) = parent.finish_sink(Some(ring)) {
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

    /// A small ring: Parquet rows wrap around it many times, the writer
    /// waits for the parent, and starts and rows larger than half the ring
    /// go in pieces; a CSV's rows go through the region after the ring (or,
    /// larger than it, straight to the file). A child that stops without
    /// finishing (as if killed) leaves exactly the rows it committed, for
    /// the CSV byte for byte what the CSV writer writes.
    #[test]
    fn rows_wrap_the_ring_split_when_large_and_survive_an_unfinished_child() {
        let dir = tempfile::tempdir().unwrap();
        let names: Vec<String> = (0..80).map(|k| format!("c.x[{k},1]")).collect();
        let data = rows(300, names.len());
        // A CSV whose rows are larger than the shared region (each written
        // at once) and one whose region holds many; Parquet through the ring.
        for (format, capacity) in [(Format::Csv, 1024), (Format::Csv, 64 * 1024), (Format::Parquet, 1024)] {
            let ring = Ring::create(dir.path(), capacity).unwrap();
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
        let mut w = child(&ring, &path, Format::Parquet, vec![ColumnKind::Real]);
        let receiver = Receiver::spawn(ring).unwrap();
        let frame = [&0u64.to_le_bytes()[..], &w.start_frame(&["a.x".to_string()])].concat();
        w.publish(START, &[&frame]).unwrap();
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
