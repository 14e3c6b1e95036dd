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
/// Moni log: 512 MiB (a plan at the largest sample count the planner makes is about 200 MiB).
pub const MONI_CAP: u64 = 512 << 20;

/// The whole of `path`, or why not, in words (the caller adds the file name).
pub fn read_capped(path: &Path, cap: u64) -> Result<Vec<u8>, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
    let meta = file.metadata().map_err(|e| format!("cannot read: {e}"))?;
    if meta.is_dir() {
        return Err("is a folder, not a file".into());
    }
    let too_big = || {
        format!(
            "larger than the {} MiB this kind of file may have",
            cap >> 20
        )
    };
    if meta.is_file() && meta.len() > cap {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| format!("cannot read: {e}"))?;
    if bytes.len() as u64 > cap {
        return Err(too_big());
    }
    Ok(bytes)
}

/// A moni log: its header first, then only as many bytes as the header declares (and one
/// more, so that a longer file is still seen as such), refused by the header when that is
/// over `cap`.
pub fn read_moni(path: &Path, cap: u64) -> Result<Vec<u8>, String> {
    use crate::export::moni;
    let file = std::fs::File::open(path).map_err(|e| format!("cannot read: {e}"))?;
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
            assert!(e.contains("larger than"), "{e}");
        }
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("big");
        let f = std::fs::File::create(&p).unwrap();
        f.set_len(10 << 20).unwrap(); // sparse: nothing to read if refused by length
        assert!(read_capped(&p, 1 << 20).unwrap_err().contains("1 MiB"));
        std::fs::write(&p, b"ok").unwrap();
        assert_eq!(read_capped(&p, 1 << 20).unwrap(), b"ok");
        assert!(
            read_capped(dir.path(), 1 << 20)
                .unwrap_err()
                .contains("folder")
        );
    }
}
