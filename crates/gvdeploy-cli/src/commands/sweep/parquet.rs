//! `sweep.parquet`: `sweep.csv`'s columns with their types (`seed` an unsigned integer, the
//! counts integers, the figures doubles, an empty cell or a refused run's `NaN` null), for
//! pyarrow, polars and DuckDB without re-parsing text. The numbers are the CSV's (six decimals),
//! so that both read as the same table.

use super::row::{fixed, Row, Status};
use anyhow::{Context, Result};
use parquet::basic::Compression;
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::{SerializedColumnWriter, SerializedFileWriter};
use parquet::schema::parser::parse_message_type;
use std::path::Path;
use std::sync::Arc;

const SCHEMA: &str = "message sweep {
  REQUIRED INT64 seed (INTEGER(64, false));
  REQUIRED BYTE_ARRAY status (STRING);
  OPTIONAL DOUBLE min_cell_margin;
  REQUIRED INT64 fallback_steps;
  REQUIRED INT64 clamped_steps;
  OPTIONAL DOUBLE time_to_converge_s;
  OPTIONAL DOUBLE max_altitude_error;
  OPTIONAL DOUBLE max_model_deviation;
  OPTIONAL DOUBLE covering_radius;
  OPTIONAL BYTE_ARRAY draws (STRING);
  OPTIONAL BYTE_ARRAY reason (STRING);
}";

/// Rows per row group: a million-run sweep in a few dozen groups that a reader can skip.
const GROUP: usize = 65_536;

/// A figure as the CSV has it: rounded to six decimals; `None` for no value or `NaN`.
fn as_csv(v: Option<f64>) -> Option<f64> {
    v.filter(|v| v.is_finite())
        .and_then(|v| fixed(v).parse().ok())
}

fn status(s: Status) -> &'static str {
    match s {
        Status::Safe => "safe",
        Status::Unsafe => "unsafe",
        Status::Refused => "refused",
    }
}

/// Writes `rows` (in seed order) as a Parquet file at `path`.
pub(super) fn write(path: &Path, rows: &[Row]) -> Result<()> {
    let cannot = || format!("cannot write {}", path.display());
    let schema = Arc::new(parse_message_type(SCHEMA).context("the Parquet schema")?);
    let props = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_created_by(format!("gvdeploy {}", env!("CARGO_PKG_VERSION")))
        .build();
    let file = std::fs::File::create(path).with_context(cannot)?;
    let mut writer =
        SerializedFileWriter::new(file, schema, Arc::new(props)).with_context(cannot)?;
    for group in rows.chunks(GROUP) {
        let mut g = writer.next_row_group().with_context(cannot)?;
        let mut column = 0;
        while let Some(mut col) = g.next_column().with_context(cannot)? {
            write_column(&mut col, column, group).with_context(cannot)?;
            col.close().with_context(cannot)?;
            column += 1;
        }
        g.close().with_context(cannot)?;
    }
    writer.close().with_context(cannot)?;
    Ok(())
}

/// Column `k` of `SCHEMA` for `rows`.
fn write_column(
    col: &mut SerializedColumnWriter<'_>,
    k: usize,
    rows: &[Row],
) -> parquet::errors::Result<()> {
    let ints = |f: fn(&Row) -> i64| rows.iter().map(f).collect::<Vec<i64>>();
    let count = |n: usize| i64::try_from(n).unwrap_or(i64::MAX);
    match k {
        0 => required_i64(col, &ints(|r| r.seed as i64)),
        1 => {
            let v: Vec<ByteArray> = rows.iter().map(|r| status(r.status).into()).collect();
            col.typed::<ByteArrayType>()
                .write_batch(&v, None, None)
                .map(|_| ())
        }
        2 => optional_f64(col, rows.iter().map(|r| as_csv(r.min_cell_margin))),
        3 => required_i64(
            col,
            &rows
                .iter()
                .map(|r| count(r.fallback_steps))
                .collect::<Vec<_>>(),
        ),
        4 => required_i64(
            col,
            &rows
                .iter()
                .map(|r| count(r.clamped_steps))
                .collect::<Vec<_>>(),
        ),
        5 => optional_f64(col, rows.iter().map(|r| as_csv(r.time_to_converge))),
        6 => optional_f64(col, rows.iter().map(|r| as_csv(r.max_altitude_error))),
        7 => optional_f64(col, rows.iter().map(|r| as_csv(r.max_model_deviation))),
        8 => optional_f64(col, rows.iter().map(|r| as_csv(r.covering_radius))),
        9 => optional_text(col, rows.iter().map(|r| Some(r.draws.clone()))),
        _ => optional_text(
            col,
            rows.iter()
                .map(|r| r.reason.as_ref().map(|r| r.replace('"', "'"))),
        ),
    }
}

fn required_i64(col: &mut SerializedColumnWriter<'_>, v: &[i64]) -> parquet::errors::Result<()> {
    col.typed::<Int64Type>()
        .write_batch(v, None, None)
        .map(|_| ())
}

/// Definition levels (1: a value, 0: null) and the values present.
fn levels<T>(cells: impl Iterator<Item = Option<T>>) -> (Vec<i16>, Vec<T>) {
    let mut defined = Vec::new();
    let mut values = Vec::new();
    for c in cells {
        defined.push(i16::from(c.is_some()));
        values.extend(c);
    }
    (defined, values)
}

fn optional_f64(
    col: &mut SerializedColumnWriter<'_>,
    cells: impl Iterator<Item = Option<f64>>,
) -> parquet::errors::Result<()> {
    let (defined, values) = levels(cells);
    col.typed::<DoubleType>()
        .write_batch(&values, Some(&defined), None)
        .map(|_| ())
}

/// Text, an empty string as null (as a CSV reader reads an empty cell).
fn optional_text(
    col: &mut SerializedColumnWriter<'_>,
    cells: impl Iterator<Item = Option<String>>,
) -> parquet::errors::Result<()> {
    let (defined, values) = levels(cells.map(|c| {
        c.filter(|s| !s.is_empty())
            .map(|s| ByteArray::from(s.as_str()))
    }));
    col.typed::<ByteArrayType>()
        .write_batch(&values, Some(&defined), None)
        .map(|_| ())
}
