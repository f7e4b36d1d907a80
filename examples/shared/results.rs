//! The results file a long example appends to, one line per finished run, so that an
//! interruption loses nothing and a rerun can skip what is there.

use std::fs::File;
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;

/// Opens `path` for appending, writing `header` first if the file is new.
pub fn open_appending(path: &Path, header: &str) -> std::io::Result<Mutex<File>> {
    let new_file = !path.exists();
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)?;
    if new_file {
        writeln!(file, "{header}")?;
    }
    Ok(Mutex::new(file))
}
