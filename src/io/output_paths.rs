//! The command line's output paths, checked before any work is written: `-` is standard
//! output (for one output at most), and no output may name an input or another output.

use std::path::{Path, PathBuf};

/// Whether `path` means standard output.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// `path` made absolute with its links resolved, as far as it exists (a file not yet
/// written, or behind a dangling link, resolves through its folder: the file a write
/// would create).
fn canonical(path: &Path) -> PathBuf {
    if let Ok(p) = std::fs::canonicalize(path) {
        return p;
    }
    let path = &crate::io::atomic_write::follow_links(path);
    let parent = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match (std::fs::canonicalize(parent), path.file_name()) {
        (Ok(d), Some(name)) => d.join(name),
        _ => path.to_path_buf(),
    }
}

/// Refuses two outputs on standard output, `-` for a binary output in `binary`, and any
/// output that names the same file as another output or an input, naming both flags.
pub fn check(
    outputs: &[(&str, &Path)],
    inputs: &[(&str, &Path)],
    binary: &[&str],
) -> Result<(), String> {
    let to_stdout: Vec<&str> = outputs
        .iter()
        .filter(|(_, p)| is_stdout(p))
        .map(|(f, _)| *f)
        .collect();
    if to_stdout.len() > 1 {
        return Err(format!(
            "{} all ask for standard output (-): give all but one a file",
            to_stdout.join(", ")
        ));
    }
    if let Some(f) = to_stdout.iter().find(|f| binary.contains(f)) {
        return Err(format!("{f} needs a file name, not -"));
    }
    let files: Vec<(&str, PathBuf)> = outputs
        .iter()
        .filter(|(_, p)| !is_stdout(p))
        .map(|(f, p)| (*f, canonical(p)))
        .collect();
    for (i, (flag, path)) in files.iter().enumerate() {
        if let Some((other, _)) = files[..i].iter().find(|(_, q)| q == path) {
            return Err(format!(
                "{other} and {flag} name the same file {}: one would overwrite the other",
                path.display()
            ));
        }
        if let Some((input, _)) = inputs.iter().find(|(_, q)| canonical(q) == *path) {
            return Err(format!(
                "{flag} would overwrite the input {input} ({})",
                path.display()
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_may_not_name_inputs_each_other_or_share_stdout() {
        let dir = tempfile::tempdir().unwrap();
        let input = dir.path().join("p.csv");
        std::fs::write(&input, "x").unwrap();
        let same_via_dot = dir.path().join(".").join("p.csv");
        let out = dir.path().join("s.out");
        let e = check(&[("--json", &same_via_dot)], &[("--points", &input)], &[]).unwrap_err();
        assert!(
            e.contains("--json would overwrite the input --points"),
            "{e}"
        );
        let e = check(&[("--moni", &out), ("--csv", &out)], &[], &[]).unwrap_err();
        assert!(e.contains("--moni and --csv name the same file"), "{e}");
        let dash = Path::new("-");
        let e = check(&[("--json", dash), ("--csv", dash)], &[], &[]).unwrap_err();
        assert!(e.contains("--json, --csv"), "{e}");
        assert!(check(&[("--moni", dash)], &[], &["--moni"]).is_err());
        assert!(
            check(
                &[("--csv", dash), ("--moni", &out)],
                &[("--points", &input)],
                &["--moni"]
            )
            .is_ok()
        );
    }
}
