//! `plan --recorded`: a log recorded on the controller, compared with the plan. The log here
//! is the plan's own, delayed and offset on purpose, with a checksum that is not pathtune's
//! (as a controller's is not): the lag and offset applied must come back.

mod common;

use common::pathtune;
use pathtune::io::moni;

#[test]
fn a_delayed_and_offset_log_gives_back_its_lag_and_offset() {
    let dir = tempfile::tempdir().unwrap();
    // 0.3 s late: the robot waits at the first record, then replays it 1.2 mm off in x,y,z.
    let (delay_records, offset) = (150, [0.7f32, -0.5, 0.8]);
    let plan = common::hood_plan(&Default::default());
    let bytes = common::recorded_log(&plan, delay_records, offset, 0.0);
    let recorded = dir.path().join("recorded.log");
    std::fs::write(&recorded, &bytes).unwrap();

    let o = pathtune(&[
        "plan",
        "--recorded",
        recorded.to_str().unwrap(),
        "--json",
        "-",
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let f = |k: &str| {
        json[k]
            .as_f64()
            .unwrap_or_else(|| panic!("no {k} in {json}"))
    };
    let norm = offset
        .iter()
        .map(|v| f64::from(*v).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!((f("recorded_time_lag_s") - 0.3).abs() < 1e-4, "{json}");
    assert!(
        (f("recorded_rms_deviation_mm") - norm).abs() < 1e-3,
        "{json}"
    );
    assert!(
        (f("recorded_max_deviation_mm") - norm).abs() < 1e-3,
        "{json}"
    );
    assert!(f("recorded_max_speed_error_m_s") < 0.005, "{json}");
    for (i, o) in offset.iter().enumerate() {
        let got = json["recorded_offset_mm"][i].as_f64().unwrap();
        assert!((got - f64::from(*o)).abs() < 1e-3, "{json}");
    }

    // The table says the checksum is foreign, and compares all the same.
    let o = pathtune(&["plan", "--recorded", recorded.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("checksum is not pathtune's"), "{text}");
    assert!(
        text.contains("Time lag behind the plan [s]        0.3000"),
        "{text}"
    );

    // A log that covers too little of the plan is refused with the file's name; so is a
    // file that is not a log.
    let mut log = moni::decode(&bytes).unwrap();
    log.records.truncate(log.records.len() / 3);
    let short = dir.path().join("short.log");
    std::fs::write(&short, moni::encode(&log)).unwrap();
    let o = pathtune(&["plan", "--recorded", short.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("short.log: the log covers"), "{err}");
    let bad = dir.path().join("bad.log");
    std::fs::write(&bad, b"not a log").unwrap();
    let o = pathtune(&["plan", "--recorded", bad.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("bad.log: truncated"));
}
