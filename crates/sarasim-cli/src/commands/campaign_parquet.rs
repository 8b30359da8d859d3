//! `DIR/runs.parquet` (cargo feature `parquet`): the campaign table of `runs.csv` as an Apache
//! Parquet file, for readers that want typed columns without parsing text (pandas, polars,
//! DuckDB, Spark).
//!
//! Same columns, same names (they carry units), same order and the same rows as `runs.csv`:
//! - `index`: INT64, required (the run index; campaigns are capped far below 2⁶³);
//! - every input and output column: DOUBLE, optional. A value is stored bit for bit (−0.0 and
//!   ±∞ included); NULL where the CSV has an empty cell (a NaN in the table: a failed draw, a
//!   run that failed, a column another run has and this one has not);
//! - `status` and `error`: BYTE_ARRAY annotated as UTF-8 strings, required (`error` is the
//!   empty string for an ok run, as in the CSV).
//!
//! Uncompressed (the columns are mostly full-precision doubles, which general-purpose codecs
//! barely shrink, and no codec crate is then needed), dictionary encoding as the writer
//! chooses, row groups of at most [`ROW_GROUP_ROWS`] rows. The file depends on the table alone:
//! the writer embeds its own name and version (`created_by`) but no time stamp, so merged
//! shards give the same bytes as one run, as for `runs.csv`.
//!
//! Written with the low-level column writers of the `parquet` crate (no arrow).

use std::io::Write;
use std::sync::Arc;

use parquet::basic::{LogicalType, Repetition, Type as PhysicalType};
use parquet::data_type::{ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::{
    SerializedColumnWriter, SerializedFileWriter, SerializedRowGroupWriter,
};
use parquet::schema::types::Type;
use sarasim::campaign::ResultTable;
use sarasim::campaign::results::TableRow;

/// The Parquet results file.
pub const RUNS_PARQUET: &str = "runs.parquet";

/// Most rows per row group (a campaign of up to this many runs is one row group).
pub const ROW_GROUP_ROWS: usize = 65_536;

/// The schema: `index`, one optional DOUBLE per input and output column, `status`, `error`.
fn schema(table: &ResultTable) -> Result<Type, ParquetError> {
    let mut fields = Vec::with_capacity(table.inputs.len() + table.outputs.len() + 3);
    fields.push(Arc::new(
        Type::primitive_type_builder("index", PhysicalType::INT64)
            .with_repetition(Repetition::REQUIRED)
            .build()?,
    ));
    for name in table.inputs.iter().chain(&table.outputs) {
        fields.push(Arc::new(
            Type::primitive_type_builder(name, PhysicalType::DOUBLE)
                .with_repetition(Repetition::OPTIONAL)
                .build()?,
        ));
    }
    for name in ["status", "error"] {
        fields.push(Arc::new(
            Type::primitive_type_builder(name, PhysicalType::BYTE_ARRAY)
                .with_repetition(Repetition::REQUIRED)
                .with_logical_type(Some(LogicalType::String))
                .build()?,
        ));
    }
    Type::group_type_builder("runs").with_fields(fields).build()
}

/// Column `j` of the value columns (inputs, then outputs) of one row.
fn value(row: &TableRow, n_inputs: usize, j: usize) -> f64 {
    if j < n_inputs {
        row.inputs.get(j).copied().unwrap_or(f64::NAN)
    } else {
        row.outputs.get(j - n_inputs).copied().unwrap_or(f64::NAN)
    }
}

/// The next column writer of a row group (the schema has one per table column).
fn next_column<'a, W: Write + Send>(
    group: &'a mut SerializedRowGroupWriter<'_, W>,
) -> Result<SerializedColumnWriter<'a>, ParquetError> {
    group
        .next_column()?
        .ok_or_else(|| ParquetError::General("fewer schema columns than table columns".to_owned()))
}

/// The bytes of `runs.parquet` for `table`.
pub fn to_parquet(table: &ResultTable) -> Result<Vec<u8>, ParquetError> {
    let props = Arc::new(
        WriterProperties::builder()
            .set_max_row_group_row_count(Some(ROW_GROUP_ROWS))
            .build(),
    );
    let mut writer = SerializedFileWriter::new(Vec::new(), Arc::new(schema(table)?), props)?;
    let n_inputs = table.inputs.len();
    let n_values = n_inputs + table.outputs.len();
    for rows in table.rows.chunks(ROW_GROUP_ROWS) {
        let mut group = writer.next_row_group()?;
        let index = rows
            .iter()
            .map(|r| {
                i64::try_from(r.index).map_err(|_| {
                    ParquetError::General(format!("run index {} exceeds INT64", r.index))
                })
            })
            .collect::<Result<Vec<i64>, _>>()?;
        let mut col = next_column(&mut group)?;
        col.typed::<Int64Type>().write_batch(&index, None, None)?;
        col.close()?;

        let mut values: Vec<f64> = Vec::with_capacity(rows.len());
        let mut levels: Vec<i16> = Vec::with_capacity(rows.len());
        for j in 0..n_values {
            values.clear();
            levels.clear();
            for r in rows {
                let v = value(r, n_inputs, j);
                if v.is_nan() {
                    levels.push(0);
                } else {
                    levels.push(1);
                    values.push(v);
                }
            }
            let mut col = next_column(&mut group)?;
            col.typed::<DoubleType>()
                .write_batch(&values, Some(&levels), None)?;
            col.close()?;
        }

        for text in [
            (|r: &TableRow| r.status.as_str()) as fn(&TableRow) -> &str,
            |r: &TableRow| r.status.message(),
        ] {
            let cells: Vec<ByteArray> = rows.iter().map(|r| ByteArray::from(text(r))).collect();
            let mut col = next_column(&mut group)?;
            col.typed::<ByteArrayType>()
                .write_batch(&cells, None, None)?;
            col.close()?;
        }
        group.close()?;
    }
    writer.into_inner()
}

#[cfg(test)]
mod tests {
    use super::*;
    use parquet::basic::ConvertedType;
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    use sarasim::campaign::results::FailureKind;
    use sarasim::campaign::{RunOutputs, RunRow, RunStatus};

    /// Reads `bytes` back (through a file: the reader wants a `ChunkReader`): the column names
    /// and the rows' fields.
    fn read_back(
        bytes: &[u8],
        name: &str,
    ) -> (SerializedFileReader<std::fs::File>, Vec<Vec<Field>>) {
        let path = std::env::temp_dir().join(format!(
            "sarasim-parquet-{}-{name}.parquet",
            std::process::id()
        ));
        std::fs::write(&path, bytes).unwrap();
        let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
        std::fs::remove_file(&path).unwrap();
        let rows = reader
            .get_row_iter(None)
            .unwrap()
            .map(|r| {
                r.unwrap()
                    .get_column_iter()
                    .map(|(_, f)| f.clone())
                    .collect()
            })
            .collect();
        (reader, rows)
    }

    fn row(index: u64, input: f64, outputs: &[(&str, f64)]) -> RunRow {
        RunRow {
            index,
            inputs: vec![input],
            outputs: RunOutputs::from_pairs(outputs.iter().map(|(k, v)| ((*k).to_owned(), *v))),
            status: RunStatus::Ok,
        }
    }

    /// Rows with the awkward values: −0.0, ±∞, subnormals, 0.1 + 0.2, NaN (→ NULL), missing
    /// columns, a failed run whose message has commas, quotes and non-ASCII text.
    fn table() -> ResultTable {
        let rows = vec![
            row(
                0,
                -0.0,
                &[
                    ("coast.apogee_m", 1.0),
                    ("separation.pitch_rate_end_rad_s", 0.1 + 0.2),
                ],
            ),
            RunRow {
                index: 1,
                inputs: vec![f64::NAN],
                outputs: RunOutputs::default(),
                status: RunStatus::Failed {
                    kind: FailureKind::Load,
                    message: "`platform.mass_kg`: must be positive, \"got\" −1 kg".to_owned(),
                },
            },
            row(2, 5e-324, &[("req.g_m", 1.0), ("coast.apogee_m", f64::NAN)]),
            row(
                3,
                f64::INFINITY,
                &[
                    ("mission.end_time_s", f64::NEG_INFINITY),
                    ("coast.d", 1e300),
                ],
            ),
        ];
        ResultTable::from_rows(&["separation.springs[3].force_scale".to_owned()], rows)
    }

    #[test]
    fn parquet_holds_the_csv_columns_and_every_value_bit_for_bit() {
        let t = table();
        let bytes = to_parquet(&t).unwrap();
        let (reader, rows) = read_back(&bytes, "values");

        // Column names and order exactly as in the CSV header.
        let header = t.to_csv().lines().next().unwrap().to_owned();
        let schema = reader.metadata().file_metadata().schema_descr();
        let names: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
        assert_eq!(names.join(","), header);
        let n = names.len();
        assert_eq!(schema.column(0).physical_type(), PhysicalType::INT64);
        for j in 1..n - 2 {
            assert_eq!(schema.column(j).physical_type(), PhysicalType::DOUBLE);
        }
        for j in [n - 2, n - 1] {
            assert_eq!(schema.column(j).physical_type(), PhysicalType::BYTE_ARRAY);
            assert_eq!(schema.column(j).converted_type(), ConvertedType::UTF8);
        }

        assert_eq!(reader.metadata().file_metadata().num_rows(), 4);
        assert_eq!(rows.len(), t.rows.len());
        let mut nulls = 0;
        for (r, fields) in t.rows.iter().zip(&rows) {
            assert_eq!(fields[0], Field::Long(r.index as i64));
            for (v, f) in r.inputs.iter().chain(&r.outputs).zip(&fields[1..n - 2]) {
                match f {
                    Field::Null => {
                        assert!(v.is_nan(), "NULL where the table has {v}");
                        nulls += 1;
                    }
                    Field::Double(x) => assert_eq!(x.to_bits(), v.to_bits()),
                    other => panic!("unexpected field {other:?}"),
                }
            }
            assert_eq!(fields[n - 2], Field::Str(r.status.as_str().to_owned()));
            assert_eq!(fields[n - 1], Field::Str(r.status.message().to_owned()));
        }
        // 5 outputs: run 0 lacks 3; run 1 (failed) has neither its input nor any output, 6;
        // run 2 lacks 3 and its apogee is NaN, 4; run 3 lacks 3.
        let expected_nulls = t
            .rows
            .iter()
            .flat_map(|r| r.inputs.iter().chain(&r.outputs))
            .filter(|v| v.is_nan())
            .count();
        assert_eq!(nulls, expected_nulls);
        assert_eq!(expected_nulls, 3 + 6 + 4 + 3);
    }

    #[test]
    fn parquet_bytes_depend_on_the_table_alone() {
        let t = table();
        let a = to_parquet(&t).unwrap();
        assert_eq!(a, to_parquet(&t.clone()).unwrap());
        assert_eq!(&a[..4], b"PAR1");
        assert_eq!(&a[a.len() - 4..], b"PAR1");
    }

    #[test]
    fn large_campaigns_are_split_into_row_groups() {
        let n = ROW_GROUP_ROWS as u64 + 3;
        let rows: Vec<RunRow> = (0..n)
            .map(|i| row(i, i as f64, &[("coast.apogee_m", -(i as f64))]))
            .collect();
        let t = ResultTable::from_rows(&["k".to_owned()], rows);
        let (reader, rows) = read_back(&to_parquet(&t).unwrap(), "groups");
        let meta = reader.metadata();
        assert_eq!(meta.num_row_groups(), 2);
        assert_eq!(meta.row_group(0).num_rows(), ROW_GROUP_ROWS as i64);
        assert_eq!(meta.row_group(1).num_rows(), 3);
        assert_eq!(rows.len() as u64, n);
        let last = &rows[rows.len() - 1];
        assert_eq!(last[0], Field::Long(n as i64 - 1));
        assert_eq!(last[2], Field::Double(-((n - 1) as f64)));
    }
}
