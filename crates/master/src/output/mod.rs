//! Result files: the rows of a run as CSV or Parquet.
//!
//! * [`Format::Csv`]: `results.csv`, `time` and then `instance.variable`
//!   columns, numbers in shortest round-trip form ([`number`]), so the file
//!   holds the FMUs' values exactly. Rows are collected and written in
//!   writes of 256 KiB (and when the run ends), not one write per row.
//! * [`Format::Parquet`]: `results.parquet`, the same columns typed as the
//!   FMU declares them (Real as DOUBLE, Integer as INT32, Boolean as
//!   BOOLEAN), Snappy-compressed, in row groups of at most 8 MiB of values;
//!   pandas, polars and Arrow read it directly.
//!
//! Under `mgfmu run`'s guard the child writes the CSV itself (the same
//! [`csv::push_row`]), its unwritten rows in memory it shares with the
//! parent; for Parquet it shares each row's values and the parent runs the
//! writer (`crate::handoff`). A crash of the child, whatever kills it,
//! loses no completed row, and the Parquet file still gets its footer.

pub(crate) mod csv;
pub(crate) mod number;
mod parquet;

use crate::observer::{Observer, ObserverError};
use std::path::Path;

/// The result file formats (`--format`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Format {
    #[default]
    Csv,
    Parquet,
}

impl Format {
    pub fn from_name(name: &str) -> Option<Format> {
        match name {
            "csv" => Some(Format::Csv),
            "parquet" => Some(Format::Parquet),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Csv => "csv",
            Format::Parquet => "parquet",
        }
    }

    /// `results.csv` or `results.parquet`.
    pub fn file_name(self) -> &'static str {
        match self {
            Format::Csv => "results.csv",
            Format::Parquet => "results.parquet",
        }
    }

    pub(crate) fn code(self) -> u8 {
        match self {
            Format::Csv => 0,
            Format::Parquet => 1,
        }
    }

    pub(crate) fn from_code(code: u8) -> Option<Format> {
        [Format::Csv, Format::Parquet].into_iter().find(|f| f.code() == code)
    }
}

/// How a column's values are stored (they travel as f64 everywhere else).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ColumnKind {
    Real,
    Integer,
    Boolean,
}

impl ColumnKind {
    pub(crate) fn of(t: Option<mgfmu_fmi2::BaseType>) -> ColumnKind {
        use mgfmu_fmi2::BaseType;
        match t {
            Some(BaseType::Integer | BaseType::Enumeration) => ColumnKind::Integer,
            Some(BaseType::Boolean) => ColumnKind::Boolean,
            _ => ColumnKind::Real,
        }
    }

    pub(crate) fn code(self) -> u8 {
        match self {
            ColumnKind::Real => 0,
            ColumnKind::Integer => 1,
            ColumnKind::Boolean => 2,
        }
    }

    pub(crate) fn from_code(code: u8) -> Option<ColumnKind> {
        [ColumnKind::Real, ColumnKind::Integer, ColumnKind::Boolean].into_iter().find(|k| k.code() == code)
    }
}

/// A result file being written: an observer that can also be told to push
/// what it holds to the file.
pub(crate) trait ResultWriter: Observer + Send {
    /// Write out what is buffered (CSV); Parquet writes whole row groups only.
    fn flush(&mut self) -> Result<(), ObserverError>;
}

/// The writer of `format` for `path`, in this process.
pub(crate) fn writer(path: &Path, format: Format, kinds: Vec<ColumnKind>) -> Box<dyn ResultWriter> {
    match format {
        Format::Csv => Box::new(csv::CsvWriter::new(path)),
        Format::Parquet => Box::new(parquet::ParquetWriter::new(path, kinds)),
    }
}

pub(crate) fn io_error(path: &Path) -> impl Fn(std::io::Error) -> ObserverError + '_ {
    move |source| ObserverError::Io { path: path.display().to_string(), source }
}

/// Create `path` (and its folder), empty: the run fails now, with the
/// path, if it cannot be written.
///
/// A result file of an earlier run is replaced by a new file, not
/// truncated: truncating waits for its pages still being written out (a
/// disk's time, in the run's wall clock), and on ext4 a file truncated to
/// nothing is written out when closed (its blocks allocated in the run's
/// time), where a new one is left to the kernel's own write-back.
pub(crate) fn create(path: &Path) -> Result<std::fs::File, ObserverError> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io_error(path))?;
    }
    if std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_file()) {
        std::fs::remove_file(path).map_err(io_error(path))?;
    }
    std::fs::File::create(path).map_err(io_error(path))
}

/// Write recorded rows (`rows[k]` = time and then one value per name) to
/// `path` in `format` through the writer a run uses, in this process, and
/// return the time it took from the header to the finished file: the
/// output's own cost per row, for `mgfmu bench`.
pub fn time_writer(
    path: &Path,
    format: Format,
    names: &[String],
    types: &[Option<mgfmu_fmi2::BaseType>],
    rows: &[Vec<f64>],
) -> Result<std::time::Duration, ObserverError> {
    let kinds = types.iter().map(|&t| ColumnKind::of(t)).collect();
    let start = std::time::Instant::now();
    let mut w = writer(path, format, kinds);
    w.start(names)?;
    for row in rows {
        if let Some((&t, values)) = row.split_first() {
            w.row(t, values)?;
        }
    }
    w.finish()?;
    Ok(start.elapsed())
}
