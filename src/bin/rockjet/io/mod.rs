//! Output files of the binary: atomic writes, CSV tables ([`write_csv`]), PNG plots ([`plot`])
//! and VTU snapshots ([`vtu`]).
//!
//! Every file is written to a hidden temporary name in its folder and then renamed, so a reader
//! (or a crash) never sees half a file.

pub mod plot;
pub mod progress;
pub mod vtu;

use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why an output file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("cannot write {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot write CSV {path}: {source}")]
    Csv {
        path: PathBuf,
        #[source]
        source: csv::Error,
    },
    #[error("cannot read back {path}: {message}")]
    Read { path: PathBuf, message: String },
    #[error("cannot draw {path}: {message}")]
    Plot { path: PathBuf, message: String },
}

/// The hidden temporary name beside `path`; it keeps the extension, which PNG encoders read.
pub fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    path.with_file_name(format!(".tmp-{}-{name}", std::process::id()))
}

/// Moves a finished temporary file into place.
pub fn commit(temporary: &Path, path: &Path) -> Result<(), OutputError> {
    std::fs::rename(temporary, path).map_err(|source| OutputError::Io {
        path: path.into(),
        source,
    })
}

/// Writes `bytes` to `path` atomically: on a failed write (a full disk) the old file stays
/// as it was and the temporary is removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), OutputError> {
    write_atomic_via(path, bytes, |p: &Path| std::fs::File::create(p))
}

/// [`write_atomic`] through the file that `create` opens at the temporary path.
fn write_atomic_via<W: Write>(
    path: &Path,
    bytes: &[u8],
    create: impl FnOnce(&Path) -> std::io::Result<W>,
) -> Result<(), OutputError> {
    let temporary = temporary_path(path);
    let written = create(&temporary).and_then(|mut file| {
        file.write_all(bytes)?;
        file.flush()
    });
    if let Err(source) = written {
        let _ = std::fs::remove_file(&temporary);
        return Err(OutputError::Io {
            path: path.into(),
            source,
        });
    }
    commit(&temporary, path)
}

/// Writes serialisable rows as CSV with a header from their field names.
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<(), OutputError> {
    write_csv_rows(path, None, rows)
}

/// [`write_csv`] under the column names `header` instead of the fields' (one per field, in
/// their order).
pub fn write_csv_with_header<T: Serialize>(
    path: &Path,
    header: &[&str],
    rows: &[T],
) -> Result<(), OutputError> {
    write_csv_rows(path, Some(header), rows)
}

fn write_csv_rows<T: Serialize>(
    path: &Path,
    header: Option<&[&str]>,
    rows: &[T],
) -> Result<(), OutputError> {
    let csv_error = |source| OutputError::Csv {
        path: path.into(),
        source,
    };
    let mut writer = csv::WriterBuilder::new()
        .has_headers(header.is_none())
        .from_writer(Vec::new());
    if let Some(names) = header {
        writer.write_record(names).map_err(csv_error)?;
    }
    for row in rows {
        writer.serialize(row).map_err(csv_error)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| csv_error(csv::Error::from(e.into_error())))?;
    write_atomic(path, &bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A file that takes `room` bytes and then reports a full disk.
    struct FullAfter {
        file: std::fs::File,
        room: usize,
    }

    impl Write for FullAfter {
        fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
            if self.room == 0 {
                return Err(std::io::ErrorKind::StorageFull.into());
            }
            let n = buf.len().min(self.room);
            self.room -= n;
            self.file.write(&buf[..n])
        }

        fn flush(&mut self) -> std::io::Result<()> {
            self.file.flush()
        }
    }

    #[test]
    fn a_full_disk_mid_write_is_an_error_naming_the_file_and_keeps_the_old_one() {
        let dir = std::env::temp_dir().join(format!("rockjet-io-full-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("checkpoint.bin");
        write_atomic(&path, b"the last good checkpoint").unwrap();
        let new = vec![7u8; 4096];
        for room in [0, 1, 8, 4095] {
            let full = |p: &Path| std::fs::File::create(p).map(|file| FullAfter { file, room });
            match write_atomic_via(&path, &new, full) {
                Err(OutputError::Io {
                    path: named,
                    source,
                }) => {
                    assert_eq!(named, path);
                    assert_eq!(source.kind(), std::io::ErrorKind::StorageFull);
                }
                other => panic!("room {room}: {other:?}"),
            }
            assert_eq!(std::fs::read(&path).unwrap(), b"the last good checkpoint");
            assert!(!temporary_path(&path).exists(), "the partial file is left");
        }
        write_atomic_via(&path, &new, |p: &Path| {
            std::fs::File::create(p).map(|file| FullAfter { file, room: 4096 })
        })
        .unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), new);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
