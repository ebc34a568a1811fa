//! Writing a dataset with polars: a `DataFrame` of typed, nullable columns, serialised as CSV
//! (header, comma-separated, empty fields for missing values) or Parquet, written atomically.

use super::{ColumnType, Dataset, DatasetError};
use crate::io::write_atomic;
use polars::prelude::*;
use std::path::Path;

/// The dataset as a polars `DataFrame`.
pub fn frame(dataset: &Dataset) -> PolarsResult<DataFrame> {
    let columns = dataset
        .columns
        .iter()
        .map(|(name, kind, values)| {
            let name = PlSmallStr::from(name.as_str());
            match kind {
                ColumnType::Text => {
                    let text: Vec<Option<String>> = values
                        .iter()
                        .map(|v| match v {
                            serde_json::Value::Null => None,
                            serde_json::Value::String(s) => Some(s.clone()),
                            other => Some(other.to_string()),
                        })
                        .collect();
                    Column::new(name, text)
                }
                ColumnType::Number => {
                    let numbers: Vec<Option<f64>> = values.iter().map(|v| v.as_f64()).collect();
                    Column::new(name, numbers)
                }
                ColumnType::Integer => {
                    let numbers: Vec<Option<i64>> = values.iter().map(|v| v.as_i64()).collect();
                    Column::new(name, numbers)
                }
            }
        })
        .collect();
    DataFrame::new(dataset.rows(), columns)
}

fn write_error(path: &Path) -> impl Fn(String) -> DatasetError + '_ {
    move |reason| DatasetError::Write {
        path: path.to_path_buf(),
        reason,
    }
}

/// Writes the dataset as CSV to `path`.
pub fn write_csv(dataset: &Dataset, path: &Path) -> Result<(), DatasetError> {
    let fail = write_error(path);
    let mut df = frame(dataset).map_err(|e| fail(e.to_string()))?;
    let mut bytes = Vec::new();
    CsvWriter::new(&mut bytes)
        .include_header(true)
        .finish(&mut df)
        .map_err(|e| fail(e.to_string()))?;
    write_atomic(path, &bytes).map_err(|e| fail(e.to_string()))
}

/// Writes the dataset as Parquet to `path`.
pub fn write_parquet(dataset: &Dataset, path: &Path) -> Result<(), DatasetError> {
    let fail = write_error(path);
    let mut df = frame(dataset).map_err(|e| fail(e.to_string()))?;
    let mut bytes = Vec::new();
    ParquetWriter::new(&mut bytes)
        .finish(&mut df)
        .map_err(|e| fail(e.to_string()))?;
    write_atomic(path, &bytes).map_err(|e| fail(e.to_string()))
}
