//! The memory a run takes, asserted: the largest part the planner's bounds let through, a
//! moni log at the reader's cap and a plan of 3 million samples writing its trajectory
//! and joint CSVs and its moni log, to files and to standard output, and a sweep of two such plans each
//! stay under 1 GB (the peak resident size of the `pathtune` process,
//! from the kernel's account of this test's children).

mod common;

use pathtune::export::{self, ExportOptions};
use pathtune::io::moni;

/// The largest peak resident size of this process's waited-for children so far, bytes.
fn children_peak_bytes() -> u64 {
    // SAFETY: getrusage only writes the struct it is given.
    let usage = unsafe {
        let mut u: libc::rusage = std::mem::zeroed();
        assert_eq!(libc::getrusage(libc::RUSAGE_CHILDREN, &mut u), 0);
        u
    };
    usage.ru_maxrss as u64 * 1024
}

/// The bound asserted, bytes.
const GIGABYTE: u64 = 1 << 30;

#[test]
fn the_largest_legal_part_and_a_log_at_the_cap_stay_under_a_gigabyte() {
    let dir = tempfile::tempdir().unwrap();
    // A seam of normals whose one gap of 1.1 um sets n_samp (A.3): 2.65 million samples,
    // the most the bounds let through at the thesis's Velocity (a longer seam is refused).
    let mut text = String::from("x,y,z,nx,ny,nz\n");
    let mut x = 0.0_f64;
    for i in 0..80 {
        text += &format!("{x},{},0,0,0,1\n", 10.0 * (x / 100.0).sin());
        x += if i == 40 { 0.0011 } else { 9.0 };
    }
    let seam = dir.path().join("gap.csv");
    std::fs::write(&seam, text).unwrap();
    let o = common::pathtune(&[
        "plan",
        "--points",
        seam.to_str().unwrap(),
        "--velocity",
        "1.2",
        "--json",
        "-",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let m: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(
        m["samples"].as_u64().unwrap() > 2_000_000,
        "{}",
        m["samples"]
    );
    // A moni log at the reader's cap: the hood's records repeated.
    let hood = common::hood_plan(&Default::default());
    let stamp = export::Stamp {
        date: [20, 12, 26],
        time: [9, 0, 0, 0],
    };
    let mut log = export::moni_log(&hood, &ExportOptions::default(), stamp);
    let cap = pathtune::io::input_file::MONI_CAP as usize;
    let records = (cap - 496) / 40;
    let one = log.records.clone();
    log.records = one.iter().cycle().take(records).copied().collect();
    let bytes = moni::encode(&log);
    assert!(
        bytes.len() <= cap && bytes.len() > cap - 40,
        "{}",
        bytes.len()
    );
    let big = dir.path().join("big.log");
    std::fs::write(&big, &bytes).unwrap();
    drop((bytes, log, one));
    let o = common::pathtune(&["moni-info", big.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stdout).contains(&format!("records: {records}")));
    // The hood at 0.66 mm/s, 3 million samples, with its trajectory and joint CSVs
    // (350 and 225 MB): written row by row into their files, not held whole (the run took
    // 1.4 GB when they were).
    let (csv, joints) = (dir.path().join("t.csv"), dir.path().join("j.csv"));
    // With the moni log and its program too: the log streamed from its records (1.11 GB
    // when they were held whole with their angles).
    let (moni_file, pdl_file) = (dir.path().join("m.log"), dir.path().join("p.pdl"));
    let o = common::pathtune(&[
        "plan",
        "--speed",
        "0.66",
        "--csv",
        csv.to_str().unwrap(),
        "--joints",
        joints.to_str().unwrap(),
        "--moni",
        moni_file.to_str().unwrap(),
        "--pdl",
        pdl_file.to_str().unwrap(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let rows = |p: &std::path::Path| {
        std::io::BufRead::lines(std::io::BufReader::new(std::fs::File::open(p).unwrap())).count()
    };
    let samples = rows(&csv) - 1;
    assert!(samples > 1_000_000, "{samples} samples");
    assert_eq!(rows(&joints) - 1, samples);
    let log_bytes = std::fs::metadata(&moni_file).unwrap().len() as usize;
    assert_eq!(
        log_bytes,
        moni::PREAMBLE_LEN + moni::HEADER_LEN + moni::RECORD_LEN * samples
    );
    // The same trajectory to standard output, read as it comes: streamed too (held whole
    // first, the run took 1.42 GB).
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_pathtune"))
        .args(["plan", "--speed", "0.66", "--csv", "-"])
        .stdin(std::process::Stdio::null())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut out = std::io::BufReader::new(child.stdout.take().unwrap());
    let piped = std::io::BufRead::lines(&mut out).count();
    assert!(child.wait().unwrap().success());
    assert_eq!(piped - 1, samples);
    // A sweep of two such plans: one at a time (both at once took 1.14 GB).
    let rows = dir.path().join("sweep.csv");
    let o = common::pathtune(&[
        "sweep",
        "--speed",
        "0.66..1:2",
        "--quiet",
        "--csv",
        rows.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let peak = children_peak_bytes();
    eprintln!("peak resident size of a run: {:.0} MB", peak as f64 / 1e6);
    assert!(
        peak < GIGABYTE,
        "a run took {:.0} MB at its peak",
        peak as f64 / 1e6
    );
}
