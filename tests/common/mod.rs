//! Shared helpers for the cross-crate tests: locating and reading liquidfun reference traces.
#![allow(dead_code)]

use std::path::PathBuf;

/// The folder of liquidfun's reference traces: `tests/data/liquidfun` of the repository, or
/// `$SHOAL_SHARED/reference/liquidfun` if that is set (to test against another copy).
pub fn liquidfun_dir() -> PathBuf {
    if let Ok(dir) = std::env::var("SHOAL_SHARED") {
        return PathBuf::from(dir).join("reference/liquidfun");
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/liquidfun")
}

/// A numeric CSV table: column names and rows of numbers.
pub struct Table {
    pub columns: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Index of a column by name; panics with the known names if absent.
    pub fn col(&self, name: &str) -> usize {
        self.columns
            .iter()
            .position(|c| c == name)
            .unwrap_or_else(|| panic!("no column {name:?} in {:?}", self.columns))
    }

    /// All values of one column.
    pub fn column(&self, name: &str) -> Vec<f64> {
        let i = self.col(name);
        self.rows.iter().map(|r| r[i]).collect()
    }
}

/// Reads a reference CSV. Lines before the header that contain `=` (metadata such as
/// `side=20 walls=1 particles=22898`) are skipped.
pub fn read_trace(name: &str) -> Table {
    let path = liquidfun_dir().join(name);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let header = loop {
        let line = lines.next().expect("trace has no header");
        if !line.contains('=') {
            break line;
        }
    };
    let columns = header.split(',').map(|s| s.trim().to_string()).collect();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| {
                    v.trim()
                        .parse::<f64>()
                        .unwrap_or_else(|e| panic!("bad number {v:?} in {name}: {e}"))
                })
                .collect()
        })
        .collect();
    Table { columns, rows }
}
