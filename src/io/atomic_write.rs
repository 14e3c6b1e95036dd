//! Output files are written whole or not at all: each goes to a temporary file in its target
//! folder, is flushed and synced, and only then renamed over the target.
//!
//! A symbolic link is followed: its target is replaced, never the link. A device, a FIFO or
//! a pipe (`/dev/null`, a named pipe, `/dev/stdout` on a pipe) is written in place once
//! every regular output's temporary file is ready and before any is renamed, so that a
//! failure there (`/dev/full`) commits none of them: a rename would put a regular file
//! where the device was. A folder is refused.

use std::io::Write;
use std::path::{Path, PathBuf};

/// Why an output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    #[error("{path}: already exists (use --force to replace it)")]
    Exists { path: PathBuf },
    #[error("{path}: is a folder; name a file in it")]
    Folder { path: PathBuf },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// Where an output goes.
enum Target {
    /// A regular file (or none yet): replaced by a rename.
    Replace(PathBuf),
    /// A device, FIFO or socket: written in place.
    InPlace(PathBuf),
}

/// `path` with its symbolic links followed (at most 40, as the kernel does), dangling ones
/// too: the file a write through them would create.
pub fn follow_links(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => match std::fs::read_link(&p) {
                Ok(t) if t.is_absolute() => p = t,
                Ok(t) => p = p.parent().unwrap_or(Path::new(".")).join(t),
                Err(_) => break,
            },
            _ => break,
        }
    }
    p
}

/// Where `path` goes: what it is is asked of the kernel through the path itself (which
/// follows `/proc/self/fd` links to a pipe that no path names), what a rename replaces is
/// the file its links lead to.
fn target(path: &Path) -> Result<Target, WriteError> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => Err(WriteError::Folder {
            path: path.to_path_buf(),
        }),
        Ok(m) if m.is_file() => Ok(Target::Replace(follow_links(path))),
        Ok(_) => Ok(Target::InPlace(path.to_path_buf())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Ok(Target::Replace(follow_links(path)))
        }
        Err(source) => Err(WriteError::Io {
            path: path.to_path_buf(),
            source,
        }),
    }
}

/// Refuses `path` if it names a folder, or an existing regular file unless `overwrite`;
/// devices and FIFOs are never "existing" (writing them replaces nothing).
pub fn check(path: &Path, overwrite: bool) -> Result<(), WriteError> {
    match target(path)? {
        Target::Replace(p) if !overwrite && p.exists() => Err(WriteError::Exists {
            path: path.to_path_buf(),
        }),
        _ => Ok(()),
    }
}

/// Writes every `(path, bytes)` atomically ([`write_streams`]).
pub fn write_all(files: &[(PathBuf, Vec<u8>)], overwrite: bool) -> Result<(), WriteError> {
    let streams: Vec<(PathBuf, Writer<'_>)> = files
        .iter()
        .map(|(p, b)| {
            (
                p.clone(),
                Box::new(move |w: &mut dyn Write| w.write_all(b)) as Writer,
            )
        })
        .collect();
    write_streams(&streams, overwrite).map(|_| ())
}

/// What writes one output's bytes into the writer it is given, in order (a large output
/// goes out row by row, never whole in memory: a long seam's trajectory and joint CSVs
/// and its moni log were 700 MB held at once).
pub type Writer<'a> = Box<dyn Fn(&mut dyn Write) -> std::io::Result<()> + 'a>;

/// Writes every `(path, writer)` atomically, and returns the bytes each wrote. All
/// temporary files are written, then the devices and pipes, then the temporary files
/// renamed; existing targets are refused up front unless `overwrite`, and the rename
/// without it never replaces a file made since (a no-replace link). A failure before the
/// renames leaves every target untouched and no temporary file behind.
pub fn write_streams(
    files: &[(PathBuf, Writer<'_>)],
    overwrite: bool,
) -> Result<Vec<u64>, WriteError> {
    prepare(files, overwrite)?.commit()
}

/// Counts the bytes that pass through it.
struct Counting<W> {
    inner: W,
    bytes: u64,
}

impl<W: Write> Write for Counting<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// Runs `write` into `file` through a buffer; the bytes written.
fn stream_into(file: &mut std::fs::File, write: &Writer<'_>) -> std::io::Result<u64> {
    let mut out = Counting {
        inner: std::io::BufWriter::with_capacity(1 << 16, file),
        bytes: 0,
    };
    write(&mut out)?;
    out.flush()?;
    Ok(out.bytes)
}

/// A run's outputs made ready: their temporary files written, the devices and pipes still
/// to write, nothing committed ([`write_streams`] in two steps). `sizes` in the order given.
struct Prepared<'a> {
    temps: Vec<(tempfile::NamedTempFile, PathBuf, &'a PathBuf)>,
    in_place: Vec<(usize, PathBuf, &'a PathBuf, &'a Writer<'a>)>,
    sizes: Vec<u64>,
    overwrite: bool,
}

/// Checks every target and writes the temporary files of the regular ones.
fn prepare<'a>(
    files: &'a [(PathBuf, Writer<'a>)],
    overwrite: bool,
) -> Result<Prepared<'a>, WriteError> {
    let mut targets = Vec::with_capacity(files.len());
    for (path, _) in files {
        check(path, overwrite)?;
        targets.push(target(path)?);
    }
    let mut temps = Vec::with_capacity(files.len());
    let mut in_place = Vec::new();
    let mut sizes = vec![0; files.len()];
    for (i, ((path, write), target)) in files.iter().zip(targets).enumerate() {
        let io = |source| WriteError::Io {
            path: path.clone(),
            source,
        };
        let real = match target {
            Target::InPlace(p) => {
                in_place.push((i, p, path, write));
                continue;
            }
            Target::Replace(p) => p,
        };
        let dir = match real.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => Path::new(".").to_path_buf(),
        };
        remove_stale_temporaries(&dir);
        let mut tmp = tempfile::Builder::new()
            .prefix(".pathtune-")
            .suffix(".tmp")
            .tempfile_in(&dir)
            .map_err(io)?;
        sizes[i] = stream_into(tmp.as_file_mut(), write).map_err(io)?;
        // Temporary files are private (0600); outputs are ordinary files.
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            tmp.as_file()
                .set_permissions(std::fs::Permissions::from_mode(0o644))
                .map_err(io)?;
        }
        tmp.as_file().sync_all().map_err(io)?;
        temps.push((tmp, real, path));
    }
    Ok(Prepared {
        temps,
        in_place,
        sizes,
        overwrite,
    })
}

impl Prepared<'_> {
    /// Writes the devices and pipes, then renames the temporary files over their targets:
    /// without `overwrite` by a no-replace link, so that a file made since the check is
    /// never replaced.
    fn commit(mut self) -> Result<Vec<u64>, WriteError> {
        for (i, real, path, write) in self.in_place {
            self.sizes[i] = std::fs::OpenOptions::new()
                .write(true)
                .open(&real)
                .and_then(|mut f| stream_into(&mut f, write))
                .map_err(|source| WriteError::Io {
                    path: path.clone(),
                    source,
                })?;
        }
        for (tmp, real, path) in self.temps {
            let result = if self.overwrite {
                tmp.persist(&real)
            } else {
                tmp.persist_noclobber(&real)
            };
            result.map_err(|e| WriteError::Io {
                path: path.clone(),
                source: e.error,
            })?;
        }
        Ok(self.sizes)
    }
}

/// A temporary file of pathtune's own naming older than this is a killed run's (a write
/// lasts seconds), s.
pub const STALE_TEMPORARY_S: u64 = 600;

/// Removes the temporary files a killed run left in `dir` (`.pathtune-*.tmp`, older than
/// [`STALE_TEMPORARY_S`]): a kill -9 mid-write left up to 450 MB behind. Quietly: a file
/// it cannot remove is left as it is.
fn remove_stale_temporaries(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let now = std::time::SystemTime::now();
    for e in entries.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        if !(name.starts_with(".pathtune-") && name.ends_with(".tmp")) {
            continue;
        }
        let old = e
            .metadata()
            .ok()
            .filter(std::fs::Metadata::is_file)
            .and_then(|m| m.modified().ok())
            .and_then(|t| now.duration_since(t).ok())
            .is_some_and(|age| age.as_secs() > STALE_TEMPORARY_S);
        if old {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// One file, atomically.
pub fn write(path: &Path, bytes: &[u8], overwrite: bool) -> Result<(), WriteError> {
    write_all(&[(path.to_path_buf(), bytes.to_vec())], overwrite)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_whole_and_refuses_to_clobber() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write(&p, b"one", false).unwrap();
        assert!(matches!(
            write(&p, b"two", false),
            Err(WriteError::Exists { .. })
        ));
        assert_eq!(std::fs::read(&p).unwrap(), b"one");
        write(&p, b"two", true).unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[cfg(unix)]
    #[test]
    fn links_are_followed_devices_written_in_place_and_folders_refused() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.txt");
        std::fs::write(&real, b"old").unwrap();
        let link = dir.path().join("link.txt");
        std::os::unix::fs::symlink("real.txt", &link).unwrap();
        write(&link, b"new", true).unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&real).unwrap(), b"new");
        // A device stays a device.
        write(Path::new("/dev/null"), b"gone", false).unwrap();
        assert!(!std::fs::metadata("/dev/null").unwrap().is_file());
        assert!(matches!(
            write(dir.path(), b"x", true),
            Err(WriteError::Folder { .. })
        ));
    }

    #[test]
    fn a_file_made_after_the_check_is_not_replaced_without_force() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("out.csv");
        let ours = |w: &mut dyn Write| w.write_all(b"ours");
        let files = [(p.clone(), Box::new(ours) as Writer)];
        let ready = prepare(&files, false).unwrap();
        // Another program writes the file between the check and the rename.
        std::fs::write(&p, b"theirs").unwrap();
        match ready.commit() {
            Err(WriteError::Io { source, .. }) => {
                assert_eq!(source.kind(), std::io::ErrorKind::AlreadyExists)
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(std::fs::read(&p).unwrap(), b"theirs");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "no temporary left"
        );
        // With --force it is replaced, as asked.
        let ready = prepare(&files, true).unwrap();
        ready.commit().unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"ours");
    }

    #[test]
    fn a_writer_that_fails_half_way_leaves_every_target_as_it_was() {
        let dir = tempfile::tempdir().unwrap();
        let (good, bad) = (dir.path().join("good.csv"), dir.path().join("bad.csv"));
        std::fs::write(&bad, b"before").unwrap();
        let whole = |w: &mut dyn Write| w.write_all(&[b'x'; 100_000]);
        let broken = |w: &mut dyn Write| {
            w.write_all(&[b'y'; 70_000])?;
            Err(std::io::Error::other("the encoder gave up"))
        };
        let files = [
            (good.clone(), Box::new(whole) as Writer),
            (bad.clone(), Box::new(broken) as Writer),
        ];
        assert!(write_streams(&files, true).is_err());
        assert!(!good.exists());
        assert_eq!(std::fs::read(&bad).unwrap(), b"before");
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "a temporary left"
        );
        // Whole, each file's size comes back in order.
        let files = [(good.clone(), Box::new(whole) as Writer)];
        assert_eq!(write_streams(&files, true).unwrap(), vec![100_000]);
        assert_eq!(std::fs::read(&good).unwrap().len(), 100_000);
    }

    #[test]
    fn a_missing_folder_fails_without_touching_the_others() {
        let dir = tempfile::tempdir().unwrap();
        let good = dir.path().join("good.txt");
        let bad = dir.path().join("no/such/dir/bad.txt");
        let r = write_all(&[(good.clone(), b"x".to_vec()), (bad, b"y".to_vec())], true);
        assert!(r.is_err());
        assert!(!good.exists());
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
