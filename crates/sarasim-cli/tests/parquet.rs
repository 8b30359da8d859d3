//! `DIR/runs.parquet` (cargo feature `parquet`) end to end: `sarasim montecarlo` writes it
//! beside `runs.csv` with the same table, and `sarasim merge` of three shards writes the same
//! bytes as one run over all indices. Compiled only with `--features parquet`.
#![cfg(feature = "parquet")]

mod common;
use common::{SARA_MC, ok, sarasim, scratch};

use std::path::Path;
use std::process::Output;

use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;
use sarasim::campaign::ResultTable;

fn read_bytes(p: &Path) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// A 14-run campaign of the separation phase (quick in a debug build), whole or one shard.
fn mc(out: &Path, extra: &[&str]) -> Output {
    let out = out.display().to_string();
    let mut args = vec![
        "montecarlo",
        SARA_MC,
        "--runs",
        "14",
        "--seed",
        "11",
        "--phase",
        "separation",
        "--out",
        &out,
    ];
    args.extend_from_slice(extra);
    sarasim(&args)
}

#[test]
fn runs_parquet_is_the_csv_table_and_merged_shards_give_the_same_bytes() {
    let dir = scratch("pq-shards");
    let whole = dir.join("whole");
    let o = mc(&whole, &[]);
    ok(&o);
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("runs.parquet"),
        "the written files are named: {}",
        String::from_utf8_lossy(&o.stderr)
    );

    // The Parquet file holds the CSV's table: names, row count, values bit for bit, statuses.
    let csv = std::fs::read_to_string(whole.join("runs.csv")).unwrap();
    let table = ResultTable::from_csv(&csv, 0).unwrap();
    let file = std::fs::File::open(whole.join("runs.parquet")).unwrap();
    let reader = SerializedFileReader::new(file).unwrap();
    let schema = reader.metadata().file_metadata().schema_descr();
    let names: Vec<&str> = schema.columns().iter().map(|c| c.name()).collect();
    assert_eq!(names.join(","), csv.lines().next().unwrap());
    assert_eq!(reader.metadata().file_metadata().num_rows(), 14);
    let rows: Vec<Vec<Field>> = reader
        .get_row_iter(None)
        .unwrap()
        .map(|r| {
            r.unwrap()
                .get_column_iter()
                .map(|(_, f)| f.clone())
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), table.rows.len());
    let n = names.len();
    let mut values = 0;
    for (r, fields) in table.rows.iter().zip(&rows) {
        assert_eq!(fields[0], Field::Long(r.index as i64));
        assert_eq!(r.outputs.len(), n - 3);
        for (v, f) in r.outputs.iter().zip(&fields[1..n - 2]) {
            match f {
                Field::Double(x) => {
                    assert_eq!(x.to_bits(), v.to_bits());
                    values += 1;
                }
                Field::Null => assert!(v.is_nan(), "NULL where runs.csv has {v}"),
                other => panic!("unexpected field {other:?}"),
            }
        }
        assert_eq!(fields[n - 2], Field::Str(r.status.as_str().to_owned()));
        assert_eq!(fields[n - 1], Field::Str(r.status.message().to_owned()));
    }
    assert!(
        values > 14 * 5,
        "the separation runs fill their columns ({values})"
    );

    // Three shards merged: the same bytes.
    let mut shard_dirs = Vec::new();
    for k in 1..=3 {
        let d = dir.join(format!("shard{k}"));
        ok(&mc(&d, &["--shard", &format!("{k}/3")]));
        assert!(d.join("runs.parquet").exists());
        shard_dirs.push(d.display().to_string());
    }
    let merged = dir.join("merged");
    let m = merged.display().to_string();
    ok(&sarasim(&[
        "merge",
        &shard_dirs[1],
        &shard_dirs[2],
        &shard_dirs[0],
        "--out",
        &m,
    ]));
    assert_eq!(
        read_bytes(&merged.join("runs.csv")),
        read_bytes(&whole.join("runs.csv"))
    );
    assert!(
        read_bytes(&merged.join("runs.parquet")) == read_bytes(&whole.join("runs.parquet")),
        "merged runs.parquet differs from the single run's"
    );
    // No temporary file is left beside it.
    let names: Vec<String> = std::fs::read_dir(&merged)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(names.is_empty(), "{names:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn help_says_this_build_writes_runs_parquet() {
    for cmd in ["montecarlo", "merge"] {
        let o = sarasim(&[cmd, "--help"]);
        ok(&o);
        let text = String::from_utf8_lossy(&o.stdout);
        assert!(
            text.contains("DIR/runs.parquet") && text.contains("This build has the cargo feature"),
            "{cmd} --help:\n{text}"
        );
    }
}
