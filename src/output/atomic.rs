//! Write-to-temporary-then-rename file output: one file ([`write_atomic`]) or several that
//! appear together ([`Batch`]), and the temporaries removed on a signal
//! ([`remove_temporaries`]).

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Mutex, MutexGuard};

use super::OutputError;

/// Distinguishes temporaries of concurrent writes from one process.
static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Every temporary this process has created and not yet renamed or removed.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    // A panic while the list was held leaves it whole (pushes and removals only).
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Removes every temporary file of this process's unfinished writes, and returns how many
/// it removed. For a signal handler (the `waterlight` program calls it on SIGINT, SIGTERM
/// and SIGHUP): the list stays locked afterwards, so no write started on another thread can
/// create or rename a temporary until the process ends.
pub fn remove_temporaries() -> usize {
    let mut list = pending();
    let n = list.len();
    for p in list.drain(..) {
        let _ = std::fs::remove_file(p);
    }
    std::mem::forget(list);
    n
}

fn io_err(path: &Path, source: std::io::Error) -> OutputError {
    OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// A temporary written whole and synced, waiting to be renamed onto its destination.
/// Dropped unrenamed (an error, a panic), it is removed.
struct Staged {
    tmp: PathBuf,
    dest: PathBuf,
}

impl Drop for Staged {
    fn drop(&mut self) {
        let mut list = pending();
        if let Some(i) = list.iter().position(|p| *p == self.tmp) {
            let _ = std::fs::remove_file(&self.tmp);
            list.swap_remove(i);
        }
    }
}

impl Staged {
    /// Writes the temporary `.<name>.tmp-<pid>-<n>` beside `path` with `f`, flushed and synced.
    fn write(
        path: &Path,
        f: impl FnOnce(&mut BufWriter<File>) -> Result<(), OutputError>,
    ) -> Result<Staged, OutputError> {
        let name = path.file_name().ok_or_else(|| {
            io_err(
                path,
                std::io::Error::new(std::io::ErrorKind::InvalidInput, "output path has no file name"),
            )
        })?;
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(
            ".tmp-{}-{}",
            std::process::id(),
            COUNTER.fetch_add(1, Ordering::Relaxed)
        ));
        let tmp = path.with_file_name(tmp_name);
        let file = {
            // Created and listed under the lock: a signal's clean-up sees every temporary.
            let mut list = pending();
            let file = File::options()
                .write(true)
                .create_new(true)
                .open(&tmp)
                .map_err(|e| io_err(path, e))?;
            list.push(tmp.clone());
            file
        };
        let staged = Staged {
            tmp,
            dest: path.to_path_buf(),
        };
        let mut writer = BufWriter::new(file);
        f(&mut writer)?;
        writer.flush().map_err(|e| io_err(path, e))?;
        let file = writer.into_inner().map_err(|e| io_err(path, e.into_error()))?;
        file.sync_all().map_err(|e| io_err(path, e))?;
        Ok(staged)
    }

    /// Renames the temporary onto its destination (replacing an existing file).
    fn rename(self) -> Result<(), OutputError> {
        let mut list = pending();
        std::fs::rename(&self.tmp, &self.dest).map_err(|e| io_err(&self.dest, e))?;
        if let Some(i) = list.iter().position(|p| *p == self.tmp) {
            list.swap_remove(i);
        }
        Ok(())
    }
}

/// Writes `path` atomically.
///
/// `f` writes the content into a buffered temporary file
/// `.<name>.tmp-<pid>-<n>` in the same directory as `path`; the buffer is
/// flushed, the file synced to disk and then renamed onto `path` (replacing
/// an existing file). If `f`, the flush, the sync or the rename fails — or `f`
/// panics — the temporary is removed and `path` is left untouched: an existing
/// file keeps its old content, a missing one stays missing.
///
/// Errors from the file system name `path` (not the temporary). The
/// destination directory must exist; it is not created.
pub fn write_atomic(
    path: &Path,
    f: impl FnOnce(&mut BufWriter<File>) -> Result<(), OutputError>,
) -> Result<(), OutputError> {
    Staged::write(path, f)?.rename()
}

/// Outputs that appear together or not at all: each is written whole to its temporary as
/// [`write_atomic`] does, and [`Batch::commit`] renames them all once every one is written.
/// A batch dropped without a commit (an error in a later write or in the work between, a
/// panic) removes its temporaries, so no destination changes: never a new `out.png` beside
/// an old `out.exr`.
///
/// The renames run one after the other; each can fail only as a rename within a directory
/// the batch has already written in, and on such a failure the destinations renamed before
/// it keep their new content.
#[derive(Default)]
pub struct Batch {
    staged: Vec<Staged>,
}

impl Batch {
    /// An empty batch.
    pub fn new() -> Batch {
        Batch::default()
    }

    /// Writes `path`'s content with `f` into its temporary; `path` changes at the commit.
    pub fn file(
        &mut self,
        path: &Path,
        f: impl FnOnce(&mut BufWriter<File>) -> Result<(), OutputError>,
    ) -> Result<(), OutputError> {
        self.staged.push(Staged::write(path, f)?);
        Ok(())
    }

    /// Renames every output onto its destination, in the order they were written.
    pub fn commit(self) -> Result<(), OutputError> {
        for s in self.staged {
            s.rename()?;
        }
        Ok(())
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A fresh, empty directory under the system temp dir, unique per call.
    pub(crate) fn scratch_dir(tag: &str) -> PathBuf {
        static N: AtomicU64 = AtomicU64::new(0);
        let dir = std::env::temp_dir().join(format!(
            "waterlight-output-test-{}-{}-{}",
            tag,
            std::process::id(),
            N.fetch_add(1, Ordering::Relaxed)
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    fn failing(w: &mut BufWriter<File>) -> Result<(), OutputError> {
        w.write_all(b"partial").unwrap();
        Err(OutputError::SizeMismatch {
            expected: (1, 1),
            found: (2, 2),
        })
    }

    #[test]
    fn failure_leaves_no_file_and_no_temporary() {
        let dir = scratch_dir("atomic-fail");
        let path = dir.join("out.bin");
        assert!(write_atomic(&path, failing).is_err());
        assert!(!path.exists());
        assert!(entries(&dir).is_empty(), "left: {:?}", entries(&dir));
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn replaces_existing_only_on_success() {
        let dir = scratch_dir("atomic-replace");
        let path = dir.join("out.txt");
        std::fs::write(&path, b"old").unwrap();

        assert!(write_atomic(&path, failing).is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert_eq!(entries(&dir), vec!["out.txt".to_string()]);

        write_atomic(&path, |w| w.write_all(b"new content").map_err(|e| io_err(&path, e))).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new content");
        assert_eq!(entries(&dir), vec!["out.txt".to_string()]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn panic_in_closure_removes_temporary() {
        let dir = scratch_dir("atomic-panic");
        let path = dir.join("out.txt");
        let r = std::panic::catch_unwind(|| {
            let _ = write_atomic(&path, |w| {
                w.write_all(b"x").unwrap();
                panic!("boom");
            });
        });
        assert!(r.is_err());
        assert!(entries(&dir).is_empty());
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn batch_changes_nothing_until_its_commit() {
        let dir = scratch_dir("atomic-batch");
        let (a, b) = (dir.join("a.txt"), dir.join("b.txt"));
        std::fs::write(&b, b"old b").unwrap();
        let write = |p: &Path, text: &'static [u8]| {
            let p = p.to_path_buf();
            move |w: &mut BufWriter<File>| w.write_all(text).map_err(|e| io_err(&p, e))
        };
        // A later failure drops the batch: neither the new `a` nor the new `b` appears.
        let mut batch = Batch::new();
        batch.file(&a, write(&a, b"new a")).unwrap();
        batch.file(&b, write(&b, b"new b")).unwrap();
        assert_eq!(entries(&dir).len(), 3, "two temporaries beside the old b");
        assert!(batch.file(&dir.join("c.txt"), failing).is_err());
        drop(batch);
        assert_eq!(entries(&dir), vec!["b.txt".to_string()]);
        assert_eq!(std::fs::read(&b).unwrap(), b"old b");
        // Committed, both appear.
        let mut batch = Batch::new();
        batch.file(&a, write(&a, b"new a")).unwrap();
        batch.file(&b, write(&b, b"new b")).unwrap();
        assert!(!a.exists());
        batch.commit().unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"new a");
        assert_eq!(std::fs::read(&b).unwrap(), b"new b");
        assert_eq!(entries(&dir), vec!["a.txt".to_string(), "b.txt".to_string()]);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn missing_directory_error_names_path() {
        let dir = scratch_dir("atomic-nodir");
        let path = dir.join("no/such/dir/out.txt");
        let err = write_atomic(&path, |_| Ok(())).unwrap_err();
        assert!(err.to_string().contains("out.txt"), "{err}");
        assert!(matches!(err, OutputError::Io { .. }));
        std::fs::remove_dir_all(dir).unwrap();
    }
}
