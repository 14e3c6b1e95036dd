//! Input files are read with a size cap: a stream or a device (`/dev/zero`) is read up to
//! the cap and no further, and a regular file larger than the cap is refused by its length
//! before any of it is read. A moni log is refused by its header: only the length the
//! header declares is read.

use std::io::Read;
use std::path::Path;

/// Via-point CSV: 64 MiB (a 100 000-point part is about 8 MiB).
pub const POINTS_CAP: u64 = 64 << 20;
/// Robot description: 1 MiB (the NJ130-2.6's is 3 KiB).
pub const ROBOT_CAP: u64 = 1 << 20;
/// Moni log: 256 MiB, 3.7 hours of records at 2 ms (a plan at the largest sample count the
/// planner makes is about 115 MiB). At 512 MiB, reading one held the bytes and their
/// decoded records at once: 1.17 GB.
pub const MONI_CAP: u64 = 256 << 20;
/// A part's surface mesh (STL or OBJ): 512 MiB, an ASCII STL of about two million
/// triangles (a binary STL of 200 000 triangles is 10 MB).
pub const MESH_CAP: u64 = 512 << 20;

/// The whole of text file `path`, or why not, in words (the caller adds the file name).
/// It is read in chunks, so a NUL byte, which no text file has, refuses a binary file or a
/// device such as `/dev/zero` at the chunk it is in rather than at the cap.
pub fn read_capped(path: &Path, cap: u64) -> Result<Vec<u8>, String> {
    let file = open_capped(path, cap)?;
    let mut reader = file.take(cap + 1);
    let mut bytes = Vec::new();
    let mut chunk = vec![0u8; CHUNK];
    loop {
        let got = match reader.read(&mut chunk) {
            Ok(0) => break,
            Ok(got) => got,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(format!("cannot read: {e}")),
        };
        if let Some(at) = chunk[..got].iter().position(|&b| b == 0) {
            let before = [&bytes[..], &chunk[..at]];
            let line = 1 + before
                .iter()
                .flat_map(|b| b.iter())
                .filter(|&&b| b == b'\n')
                .count();
            return Err(format!(
                "line {line}: a NUL byte (byte {}): binary data, not a text file",
                bytes.len() + at
            ));
        }
        bytes.extend_from_slice(&chunk[..got]);
    }
    if bytes.len() as u64 > cap {
        return Err(too_big(cap));
    }
    Ok(bytes)
}

/// Why a file over `cap` bytes is refused.
fn too_big(cap: u64) -> String {
    format!(
        "larger than the {} MiB this kind of file may have",
        cap >> 20
    )
}

/// How long a named pipe given as an input may wait for its writer, s.
pub const PIPE_WAIT_S: u64 = 10;

/// `path` opened for reading. A named pipe (FIFO) waits at most [`PIPE_WAIT_S`] for a
/// writer: opened as the default does, one that nobody writes to would block forever.
#[cfg(target_os = "linux")]
fn open(path: &Path) -> Result<std::fs::File, String> {
    use std::os::fd::AsRawFd;
    use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
    let cannot = |e: std::io::Error| format!("cannot read: {e}");
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(cannot)?;
    let fd = file.as_raw_fd();
    if file.metadata().map_err(cannot)?.file_type().is_fifo() {
        let mut poll = libc::pollfd {
            fd,
            events: libc::POLLIN,
            revents: 0,
        };
        let ms = (PIPE_WAIT_S * 1000) as libc::c_int;
        // SAFETY: one valid pollfd for an open descriptor, for the length given.
        let ready = unsafe { libc::poll(&mut poll, 1, ms) };
        if ready == 0 {
            return Err(format!(
                "a named pipe that nothing wrote to in {PIPE_WAIT_S} s: give a file, or \
                 start its writer first"
            ));
        }
    }
    // Blocking reads from here on.
    // SAFETY: fcntl on an open descriptor with flags read from it.
    let cleared = unsafe {
        let flags = libc::fcntl(fd, libc::F_GETFL);
        flags >= 0 && libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK) == 0
    };
    if !cleared {
        return Err(cannot(std::io::Error::last_os_error()));
    }
    Ok(file)
}

#[cfg(not(target_os = "linux"))]
fn open(path: &Path) -> Result<std::fs::File, String> {
    std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))
}

/// `path` opened for reading: not a folder, and a regular file not over `cap` by its
/// length (a stream's length is not known: its reader stops at the cap).
fn open_capped(path: &Path, cap: u64) -> Result<std::fs::File, String> {
    let file = open(path)?;
    let meta = file.metadata().map_err(|e| format!("cannot read: {e}"))?;
    if meta.is_dir() {
        return Err("is a folder, not a file".into());
    }
    if meta.is_file() && meta.len() > cap {
        return Err(too_big(cap));
    }
    Ok(file)
}

/// The whole of file `path` as bytes, binary allowed (a binary STL), or why not, in words;
/// a regular file over `cap` is refused by its length, a stream read up to the cap.
pub fn read_binary_capped(path: &Path, cap: u64) -> Result<Vec<u8>, String> {
    let mut bytes = Vec::new();
    open_capped(path, cap)?
        .take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read: {e}"))?;
    if bytes.len() as u64 > cap {
        return Err(too_big(cap));
    }
    Ok(bytes)
}

/// Bytes read at a time by [`read_capped`].
const CHUNK: usize = 64 << 10;

/// A moni log: its header first, then only as many bytes as the header declares (and one
/// more, so that a longer file is still seen as such), refused by the header when that is
/// over `cap`.
pub fn read_moni(path: &Path, cap: u64) -> Result<Vec<u8>, String> {
    use crate::io::moni;
    let file = open(path)?;
    if file.metadata().is_ok_and(|m| m.is_dir()) {
        return Err("is a folder, not a file".into());
    }
    let head_len = (moni::PREAMBLE_LEN + moni::HEADER_LEN) as u64;
    let mut reader = file.take(cap + 1);
    let mut bytes = Vec::new();
    (&mut reader)
        .take(head_len)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read: {e}"))?;
    if let Some(declared) = moni::declared_len(&bytes) {
        if declared > cap {
            return Err(format!(
                "its header declares {declared} bytes, more than the {} MiB a moni log may have",
                cap >> 20
            ));
        }
        (&mut reader)
            .take(declared + 1 - head_len)
            .read_to_end(&mut bytes)
            .map_err(|e| format!("cannot read: {e}"))?;
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stream_is_read_up_to_the_cap_and_a_big_file_is_refused_by_its_length() {
        #[cfg(unix)]
        {
            let e = read_capped(Path::new("/dev/zero"), 1 << 10).unwrap_err();
            assert!(e.contains("line 1: a NUL byte (byte 0)"), "{e}");
        }
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("big");
        let f = std::fs::File::create(&p).unwrap();
        f.set_len(10 << 20).unwrap(); // sparse: nothing to read if refused by length
        assert!(read_capped(&p, 1 << 20).unwrap_err().contains("1 MiB"));
        std::fs::write(&p, b"ok").unwrap();
        assert_eq!(read_capped(&p, 1 << 20).unwrap(), b"ok");
        // Text past the first chunk is kept whole; a NUL after it names its line.
        let text: Vec<u8> = (0..3 * CHUNK)
            .map(|i| if i % 10 == 9 { b'\n' } else { b'1' })
            .collect();
        std::fs::write(&p, &text).unwrap();
        assert_eq!(read_capped(&p, 1 << 20).unwrap(), text);
        let mut binary = text.clone();
        binary[2 * CHUNK + 5] = 0;
        std::fs::write(&p, &binary).unwrap();
        let e = read_capped(&p, 1 << 20).unwrap_err();
        let line = 1 + (2 * CHUNK + 5) / 10;
        assert!(
            e.starts_with(&format!("line {line}: a NUL byte (byte {})", 2 * CHUNK + 5)),
            "{e}"
        );

        assert!(
            read_capped(dir.path(), 1 << 20)
                .unwrap_err()
                .contains("folder")
        );
    }
}
