//! Pretty-printed JSON files (render metadata, statistics).

use std::io::Write;
use std::path::Path;

#[cfg(doc)]
use super::write_atomic;
use super::{Batch, OutputError};

/// Writes `value` as pretty-printed JSON followed by a newline. Atomic: see
/// [`write_atomic`]. Note that serde_json writes non-finite floats as `null`.
pub fn write_json<T: serde::Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), OutputError> {
    let mut batch = Batch::new();
    batch.json(path, value)?;
    batch.commit()
}

impl Batch {
    /// [`write_json`] into the batch.
    pub fn json<T: serde::Serialize + ?Sized>(&mut self, path: &Path, value: &T) -> Result<(), OutputError> {
        self.file(path, |w| {
            serde_json::to_writer_pretty(&mut *w, value).map_err(|source| OutputError::Json {
                path: path.to_path_buf(),
                source,
            })?;
            w.write_all(b"\n").map_err(|source| OutputError::Io {
                path: path.to_path_buf(),
                source,
            })
        })
    }

    /// `text` as a UTF-8 file, into the batch.
    pub fn text(&mut self, path: &Path, text: &str) -> Result<(), OutputError> {
        self.file(path, |w| {
            w.write_all(text.as_bytes()).map_err(|source| OutputError::Io {
                path: path.to_path_buf(),
                source,
            })
        })
    }
}

/// Prints `value` on stdout as pretty-printed JSON followed by a newline: serialised whole
/// first, so that a value that fails to serialise prints nothing. Non-finite floats are `null`,
/// as in [`write_json`].
pub fn print_json<T: serde::Serialize + ?Sized>(value: &T) -> Result<(), OutputError> {
    let stdout = Path::new("<stdout>");
    let mut text = serde_json::to_vec_pretty(value).map_err(|source| OutputError::Json {
        path: stdout.to_path_buf(),
        source,
    })?;
    text.push(b'\n');
    let mut out = std::io::stdout().lock();
    out.write_all(&text)
        .and_then(|()| out.flush())
        .map_err(|source| OutputError::Io {
            path: stdout.to_path_buf(),
            source,
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::atomic::tests::scratch_dir;

    #[derive(serde::Serialize, serde::Deserialize, PartialEq, Debug)]
    struct Meta {
        name: String,
        samples: u32,
        exposure: f32,
    }

    #[test]
    fn json_round_trip() {
        let dir = scratch_dir("json");
        let path = dir.join("meta.json");
        let m = Meta {
            name: "caustics".into(),
            samples: 16,
            exposure: 0.5,
        };
        write_json(&path, &m).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(text.contains("\n  \"samples\": 16"), "{text}");
        assert!(text.ends_with("}\n"));
        let back: Meta = serde_json::from_str(&text).unwrap();
        assert_eq!(back, m);
        std::fs::remove_dir_all(dir).unwrap();
    }

    struct Failing;
    impl serde::Serialize for Failing {
        fn serialize<S: serde::Serializer>(&self, _: S) -> Result<S::Ok, S::Error> {
            Err(serde::ser::Error::custom("refuse"))
        }
    }

    #[test]
    fn json_failure_keeps_old_file() {
        let dir = scratch_dir("json-fail");
        let path = dir.join("meta.json");
        std::fs::write(&path, "old").unwrap();
        let err = write_json(&path, &Failing).unwrap_err();
        assert!(matches!(err, OutputError::Json { .. }));
        assert!(err.to_string().contains("meta.json"));
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "old");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        std::fs::remove_dir_all(dir).unwrap();
    }
}
