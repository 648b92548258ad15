//! `results.csv`, written in large writes.
//!
//! A row is formatted into the pending buffer ([`super::number`]: the
//! shortest round-trip text, without `core::fmt`) and the buffer goes to
//! the file in one write(2) once it holds 256 KiB, on [`flush`] and at the
//! end. Before, every row was its own write(2) and flush: about 1.2 us of
//! system time per 151-column row, a third of the whole budget.
//!
//! [`flush`]: super::ResultWriter::flush

use super::{io_error, number, ResultWriter};
use crate::observer::{Observer, ObserverError};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Pending bytes that trigger a write.
const WRITE_AT: usize = 256 * 1024;

pub(crate) struct CsvWriter {
    path: PathBuf,
    file: Option<std::fs::File>,
    pending: Vec<u8>,
    finished: bool,
}

impl CsvWriter {
    /// The file is created (with its folder) when the execution starts.
    pub(crate) fn new(path: &Path) -> CsvWriter {
        CsvWriter {
            path: path.to_path_buf(),
            file: None,
            pending: Vec::with_capacity(WRITE_AT + 64 * 1024),
            finished: false,
        }
    }

    fn write_pending(&mut self) -> Result<(), ObserverError> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let Some(file) = self.file.as_mut() else {
            return Err(io_error(&self.path)(std::io::Error::other("the CSV was not started")));
        };
        let r = file.write_all(&self.pending);
        self.pending.clear();
        r.map_err(io_error(&self.path))
    }
}

/// The header line: `time` and the names, each field quoted if it needs it.
pub(crate) fn push_header(out: &mut Vec<u8>, names: &[String]) {
    out.extend_from_slice(b"time");
    for n in names {
        out.push(b',');
        push_field(out, n);
    }
    out.push(b'\n');
}

/// One row's line: the time and the values, as the CSV has always written
/// them ([`number`]).
pub(crate) fn push_row(out: &mut Vec<u8>, t: f64, values: &[f64]) {
    number::push_debug(out, t);
    for &v in values {
        out.push(b',');
        number::push_value(out, v);
    }
    out.push(b'\n');
}

/// A header field: FMI names may contain commas (`rx[1,4].omega`), so they
/// are quoted (RFC 4180).
fn push_field(out: &mut Vec<u8>, s: &str) {
    if s.contains([',', '"', '\n']) {
        out.push(b'"');
        out.extend_from_slice(s.replace('"', "\"\"").as_bytes());
        out.push(b'"');
    } else {
        out.extend_from_slice(s.as_bytes());
    }
}

impl Observer for CsvWriter {
    /// Creates the file and writes the header at once: a run that fails
    /// before its first row still leaves the columns.
    fn start(&mut self, names: &[String]) -> Result<(), ObserverError> {
        self.file = Some(super::create(&self.path)?);
        push_header(&mut self.pending, names);
        self.write_pending()
    }

    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError> {
        push_row(&mut self.pending, t, values);
        if self.pending.len() >= WRITE_AT {
            self.write_pending()?;
        }
        Ok(())
    }

    fn finish(&mut self) -> Result<(), ObserverError> {
        self.finished = true;
        self.write_pending()
    }
}

impl ResultWriter for CsvWriter {
    fn flush(&mut self) -> Result<(), ObserverError> {
        self.write_pending()
    }
}

impl Drop for CsvWriter {
    /// A writer dropped without `finish` (a panic, an early return) still
    /// writes the rows it holds.
    fn drop(&mut self) {
        if !self.finished && self.file.is_some() {
            let _ = self.write_pending();
        }
    }
}
