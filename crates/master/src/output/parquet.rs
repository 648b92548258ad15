//! `results.parquet`: the columns in row groups, Snappy-compressed.
//!
//! The `parquet` crate without its Arrow layer (no arrow-array, -buffer,
//! -schema, -select, -ipc) and with Snappy only: the column writer API is
//! all a table of numbers needs, and Snappy is what pandas, polars and
//! pyarrow write by default. Rows are gathered as they come and written,
//! transposed into columns, as a row group once 8 MiB of values are held,
//! and at the end; the footer (which makes the file readable) is written
//! by `finish`.

use super::{io_error, ColumnKind, ResultWriter};
use crate::observer::{Observer, ObserverError};
use parquet::basic::{Compression, Repetition, Type as PhysicalType};
use parquet::data_type::{BoolType, DoubleType, Int32Type};
use parquet::file::properties::{EnabledStatistics, WriterProperties};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Values held before a row group is written (8 MiB of them): under the
/// guard the parent writes the groups while the child still runs, so only
/// the last one is left for after the last step.
const GROUP_VALUES: usize = 1024 * 1024;
/// Rows transposed at a time when a group is written (a block of them
/// stays in the cache while every column takes its values).
const TRANSPOSE_ROWS: usize = 256;

enum Values {
    Real(Vec<f64>),
    Integer(Vec<i32>),
    Boolean(Vec<bool>),
}

impl Values {
    fn new(kind: ColumnKind) -> Values {
        match kind {
            ColumnKind::Real => Values::Real(Vec::new()),
            ColumnKind::Integer => Values::Integer(Vec::new()),
            ColumnKind::Boolean => Values::Boolean(Vec::new()),
        }
    }

    fn physical(&self) -> PhysicalType {
        match self {
            Values::Real(_) => PhysicalType::DOUBLE,
            Values::Integer(_) => PhysicalType::INT32,
            Values::Boolean(_) => PhysicalType::BOOLEAN,
        }
    }
}

pub(crate) struct ParquetWriter {
    path: PathBuf,
    kinds: Vec<ColumnKind>,
    writer: Option<SerializedFileWriter<std::fs::File>>,
    /// `time`, then one per column: a group's values, filled when it is written.
    columns: Vec<Values>,
    /// The rows of the group being gathered, one after another (time, then
    /// the values): a row is one copy, where pushing to every column's
    /// vector was a store into a different stream per value.
    rows: Vec<f64>,
    group_rows: usize,
    in_group: usize,
    finished: bool,
}

fn parquet_error(path: &Path) -> impl Fn(parquet::errors::ParquetError) -> ObserverError + '_ {
    move |e| io_error(path)(std::io::Error::other(e.to_string()))
}

impl ParquetWriter {
    /// `kinds` are the columns' types, in column order (without `time`).
    pub(crate) fn new(path: &Path, kinds: Vec<ColumnKind>) -> ParquetWriter {
        ParquetWriter {
            path: path.to_path_buf(),
            kinds,
            writer: None,
            columns: Vec::new(),
            rows: Vec::new(),
            group_rows: 1,
            in_group: 0,
            finished: false,
        }
    }

    fn write_group(&mut self) -> Result<(), ObserverError> {
        let path = self.path.clone();
        let err = parquet_error(&path);
        let Some(writer) = self.writer.as_mut() else {
            return Err(io_error(&path)(std::io::Error::other("the Parquet file was not started")));
        };
        let width = self.columns.len();
        for block in self.rows.chunks(TRANSPOSE_ROWS * width) {
            for (j, column) in self.columns.iter_mut().enumerate() {
                let values = block.iter().skip(j).step_by(width).copied();
                match column {
                    Values::Real(c) => c.extend(values),
                    Values::Integer(c) => c.extend(values.map(|v| v as i32)),
                    Values::Boolean(c) => c.extend(values.map(|v| v != 0.0)),
                }
            }
        }
        self.rows.clear();
        let mut group = writer.next_row_group().map_err(&err)?;
        for values in &mut self.columns {
            let Some(mut column) = group.next_column().map_err(&err)? else {
                return Err(err(parquet::errors::ParquetError::General("fewer columns than the schema".into())));
            };
            match values {
                Values::Real(v) => {
                    column.typed::<DoubleType>().write_batch(v, None, None).map_err(&err)?;
                    v.clear();
                }
                Values::Integer(v) => {
                    column.typed::<Int32Type>().write_batch(v, None, None).map_err(&err)?;
                    v.clear();
                }
                Values::Boolean(v) => {
                    column.typed::<BoolType>().write_batch(v, None, None).map_err(&err)?;
                    v.clear();
                }
            }
            column.close().map_err(&err)?;
        }
        group.close().map_err(&err)?;
        self.in_group = 0;
        Ok(())
    }
}

impl Observer for ParquetWriter {
    fn start(&mut self, names: &[String]) -> Result<(), ObserverError> {
        let err = parquet_error(&self.path);
        if self.kinds.len() != names.len() {
            self.kinds.resize(names.len(), ColumnKind::Real);
        }
        self.columns = std::iter::once(ColumnKind::Real).chain(self.kinds.iter().copied()).map(Values::new).collect();
        let mut fields = Vec::with_capacity(self.columns.len());
        for (name, values) in std::iter::once("time").chain(names.iter().map(String::as_str)).zip(&self.columns) {
            let field = Type::primitive_type_builder(name, values.physical())
                .with_repetition(Repetition::REQUIRED)
                .build()
                .map_err(&err)?;
            fields.push(Arc::new(field));
        }
        let schema = Type::group_type_builder("results").with_fields(fields).build().map_err(&err)?;
        let props = WriterProperties::builder()
            .set_compression(Compression::SNAPPY)
            // Time series rarely repeat a value; dictionaries would be
            // built and then dropped for almost every column.
            .set_dictionary_enabled(false)
            .set_statistics_enabled(EnabledStatistics::Chunk)
            .set_created_by(format!("mgfmu {}", env!("CARGO_PKG_VERSION")))
            .build();
        let file = super::create(&self.path)?;
        self.writer = Some(SerializedFileWriter::new(file, Arc::new(schema), Arc::new(props)).map_err(&err)?);
        self.group_rows = (GROUP_VALUES / self.columns.len()).max(1);
        Ok(())
    }

    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), ObserverError> {
        let width = self.columns.len();
        self.rows.push(t);
        if values.len() + 1 == width {
            self.rows.extend_from_slice(values);
        } else {
            self.rows.extend(values.iter().copied().chain(std::iter::repeat(0.0)).take(width - 1));
        }
        self.in_group += 1;
        if self.in_group >= self.group_rows {
            self.write_group()?;
        }
        Ok(())
    }

    /// The last row group and the footer.
    fn finish(&mut self) -> Result<(), ObserverError> {
        if self.finished || self.writer.is_none() {
            return Ok(());
        }
        self.finished = true;
        if self.in_group > 0 {
            self.write_group()?;
        }
        let path = self.path.clone();
        if let Some(w) = self.writer.take() {
            w.close().map_err(parquet_error(&path))?;
        }
        Ok(())
    }
}

impl ResultWriter for ParquetWriter {
    /// Parquet is written in whole row groups; nothing to push early.
    fn flush(&mut self) -> Result<(), ObserverError> {
        Ok(())
    }
}

impl Drop for ParquetWriter {
    /// Without `finish` (a panic, an early return) the rows held and the
    /// footer are still written: a Parquet file without its footer is
    /// unreadable.
    fn drop(&mut self) {
        let _ = self.finish();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::csv::CsvWriter;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::{Field, RowAccessor};

    /// The same rows through both writers: the Parquet file, read back with
    /// the crate's own reader, holds the CSV's values (bit for bit, as the
    /// CSV's shortest round-trip text parses back to them), typed.
    #[test]
    fn parquet_reads_back_the_csv_values_typed() {
        let dir = tempfile::tempdir().unwrap();
        let names =
            vec!["plant.rx[1,4].omega".to_string(), "plant.fidelity".to_string(), "controller.alarm".to_string()];
        let kinds = vec![ColumnKind::Real, ColumnKind::Integer, ColumnKind::Boolean];
        let mut pq = ParquetWriter::new(&dir.path().join("r.parquet"), kinds);
        let mut csv = CsvWriter::new(&dir.path().join("r.csv"));
        // More rows than one group holds with 4 columns would take too
        // long; a small group size is forced instead, so several row
        // groups are written and read back in order.
        pq.start(&names).unwrap();
        pq.group_rows = 7;
        csv.start(&names).unwrap();
        for k in 0..50 {
            let t = k as f64 * 1e-3;
            let row = [314.159 + (k as f64).sin() * 1e-7, (k % 3) as f64, (k % 2) as f64];
            pq.row(t, &row).unwrap();
            csv.row(t, &row).unwrap();
        }
        pq.finish().unwrap();
        csv.finish().unwrap();

        let back = crate::observer::read_csv(&dir.path().join("r.csv")).unwrap();
        let reader = SerializedFileReader::new(std::fs::File::open(dir.path().join("r.parquet")).unwrap()).unwrap();
        assert_eq!(reader.metadata().num_row_groups(), 8, "50 rows in groups of 7");
        let schema = reader.metadata().file_metadata().schema_descr();
        let columns: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
        assert_eq!(columns, ["time", "plant.rx[1,4].omega", "plant.fidelity", "controller.alarm"]);
        let mut rows = 0;
        for (k, row) in reader.get_row_iter(None).unwrap().enumerate() {
            let row = row.unwrap();
            assert_eq!(row.get_double(0).unwrap().to_bits(), back.time[k].to_bits());
            assert_eq!(row.get_double(1).unwrap().to_bits(), back.data[0][k].to_bits());
            assert!(matches!(row.get_column_iter().nth(2), Some((_, Field::Int(_)))));
            assert_eq!(f64::from(row.get_int(2).unwrap()), back.data[1][k]);
            assert_eq!(f64::from(u8::from(row.get_bool(3).unwrap())), back.data[2][k]);
            rows += 1;
        }
        assert_eq!(rows, 50);
    }

    #[test]
    fn a_writer_dropped_unfinished_still_leaves_a_readable_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("r.parquet");
        let mut pq = ParquetWriter::new(&path, vec![ColumnKind::Real]);
        pq.start(&["a.x".to_string()]).unwrap();
        pq.row(0.0, &[1.5]).unwrap();
        pq.row(0.5, &[2.5]).unwrap();
        drop(pq);
        let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
        let xs: Vec<f64> = reader.get_row_iter(None).unwrap().map(|r| r.unwrap().get_double(1).unwrap()).collect();
        assert_eq!(xs, [1.5, 2.5]);
    }
}
