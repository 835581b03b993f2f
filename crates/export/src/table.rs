//! CSV tables and JSON documents, and the all-or-nothing writing of a set of output files.

use std::io;
use std::path::{Path, PathBuf};

/// A CSV table: a header and rows of numbers, written with full precision (shortest text that
/// reads back as the same `f64`).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names (with units, e.g. `lift_mm`).
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// A table with these column names and no rows.
    pub fn new(header: &[&str]) -> Table {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
        }
    }

    /// Appends a row.
    pub fn push(&mut self, row: Vec<f64>) {
        debug_assert_eq!(row.len(), self.header.len());
        self.rows.push(row);
    }

    /// The CSV text.
    pub fn to_csv(&self) -> String {
        let mut w = csv::Writer::from_writer(Vec::new());
        // Writing to a Vec cannot fail; a failure would be a bug in csv.
        let _ = w.write_record(&self.header);
        for r in &self.rows {
            let _ = w.write_record(r.iter().map(|v| v.to_string()));
        }
        let bytes = w.into_inner().unwrap_or_default();
        String::from_utf8(bytes).unwrap_or_default()
    }
}

/// A JSON document from any serialisable value (pretty-printed).
///
/// # Errors
///
/// A value that cannot be represented in JSON (e.g. a map with non-string keys).
pub fn to_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<String, serde_json::Error> {
    serde_json::to_string_pretty(value)
}

/// A set of output files, written all together or not at all.
#[derive(Debug, Default)]
pub struct Outputs {
    files: Vec<(PathBuf, Vec<u8>)>,
}

impl Outputs {
    /// An empty set.
    pub fn new() -> Outputs {
        Outputs::default()
    }

    /// Adds a file.
    pub fn add(&mut self, path: impl Into<PathBuf>, contents: impl Into<Vec<u8>>) {
        self.files.push((path.into(), contents.into()));
    }

    /// The paths in the set.
    pub fn paths(&self) -> impl Iterator<Item = &Path> {
        self.files.iter().map(|(p, _)| p.as_path())
    }

    /// Writes every file: each first into a temporary file beside its target, and only when
    /// all of them are written are they renamed into place. On an error no target is touched
    /// (the temporaries are removed).
    ///
    /// # Errors
    ///
    /// The I/O error with the path it concerns.
    pub fn commit(self) -> Result<Vec<PathBuf>, (PathBuf, io::Error)> {
        use std::io::Write;
        let mut staged = Vec::with_capacity(self.files.len());
        for (path, data) in &self.files {
            let dir = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(Path::new("."));
            std::fs::create_dir_all(dir).map_err(|e| (dir.to_path_buf(), e))?;
            let mut tmp = tempfile::Builder::new()
                .prefix(".hvvt-")
                .tempfile_in(dir)
                .map_err(|e| (path.clone(), e))?;
            tmp.write_all(data)
                .and_then(|_| tmp.flush())
                .map_err(|e| (path.clone(), e))?;
            staged.push((tmp, path.clone()));
        }
        let mut done = Vec::with_capacity(staged.len());
        for (tmp, path) in staged {
            tmp.persist(&path).map_err(|e| (path.clone(), e.error))?;
            done.push(path);
        }
        Ok(done)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_numbers_exactly() {
        let mut t = Table::new(&["a", "b"]);
        t.push(vec![0.1 + 0.2, -1.0 / 3.0]);
        let s = t.to_csv();
        let mut r = csv::Reader::from_reader(s.as_bytes());
        let row = r.records().next().unwrap().unwrap();
        assert_eq!(row[0].parse::<f64>().unwrap(), 0.1 + 0.2);
        assert_eq!(row[1].parse::<f64>().unwrap(), -1.0 / 3.0);
    }

    #[test]
    fn outputs_are_all_or_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let mut o = Outputs::new();
        o.add(dir.path().join("a.csv"), "x\n");
        // A path whose parent is a file cannot be created: nothing may be written.
        std::fs::write(dir.path().join("blocker"), "").unwrap();
        o.add(dir.path().join("blocker").join("b.csv"), "y\n");
        assert!(o.commit().is_err());
        assert!(!dir.path().join("a.csv").exists());
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }
}
