//! The C5G moni log replayed by `MOVE FROM p1 REPLAY` (thesis 4.2).
//!
//! No official description is public. The layout is the one of the thesis author's published
//! MATLAB tooling, little-endian, packed:
//!
//! | bytes | field |
//! |---|---|
//! | 8 | preamble: i8 period ms (2), i16 axis mask (63), i16 mode (32), i16 decimation (1), i8 version (25) |
//! | 488 | header: i16 size (488); 6 x i8 versions (1,1,3,1,1,0); i8 x 4 date, start, stop; BASE, UFRAME, TOOL, POS_INI, POS_FIN as 6 f32 + i32 config; f32 start, max, end speed (m/s); i32 record count; i32 checksum; i32 256; i32 name length; name in 260 bytes; 10 x i32 zero |
//! | 40 each | record: 6 f32 (x, y, z mm; ZYZ angles), i32 config, 4 u8 digital inputs, f32 override, f32 speed (m/s) |
//!
//! Unknowns, handled in the open:
//! - the checksum function is not published; pathtune writes its own, [`checksum`]: the
//!   wrapping 32-bit sum of the record bytes read as little-endian u32 words. A controller
//!   that checks a different function will refuse the file; `moni-info` says whether a file's
//!   checksum is pathtune's.
//! - the published tooling wrote the header's BASE, UFRAME and TOOL angles in degrees and,
//!   apparently, the records' angles in radians: [`AngleUnit`] makes the record unit explicit,
//!   radians by default. POS_INI and POS_FIN are written like the header's other positions,
//!   in degrees.
//! - date and times: i8 day, month, year - 2000, 0; and hour, minute, second, hundredths.

use crate::frames::Pos;

pub const PREAMBLE_LEN: usize = 8;
pub const HEADER_LEN: usize = 488;
pub const RECORD_LEN: usize = 40;
pub const NAME_LEN: usize = 260;
/// Default robot file name (the NJ130 of the thesis).
pub const DEFAULT_ROBOT_NAME: &str = "NJ1_06016";

/// Unit of the Euler angles in the records.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum AngleUnit {
    /// Radians: the published tooling's reading.
    #[default]
    Rad,
    Deg,
}

/// Calendar stamp of a log: (day, month, year) and (hour, minute, second, hundredths).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Stamp {
    pub date: [u8; 3],
    pub time: [u8; 4],
}

impl Stamp {
    /// `date` from days since 1970-01-01 and a time of day in hundredths of a second.
    ///
    /// Written by hand (Howard Hinnant's civil-from-days) rather than pulling a calendar
    /// crate for four bytes of a header.
    pub fn from_unix(secs: f64) -> Self {
        let secs = secs.max(0.0);
        let days = (secs / 86400.0).floor() as i64;
        let in_day = secs - days as f64 * 86400.0;
        let z = days + 719_468;
        let era = z.div_euclid(146_097);
        let doe = z - era * 146_097;
        let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146_096) / 365;
        let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
        let mp = (5 * doy + 2) / 153;
        let day = doy - (153 * mp + 2) / 5 + 1;
        let month = if mp < 10 { mp + 3 } else { mp - 9 };
        let year = yoe + era * 400 + i64::from(month <= 2);
        let hs = (in_day * 100.0).floor() as i64;
        Stamp {
            date: [day as u8, month as u8, (year - 2000).clamp(0, 127) as u8],
            time: [
                (hs / 360_000) as u8,
                (hs / 6000 % 60) as u8,
                (hs / 100 % 60) as u8,
                (hs % 100) as u8,
            ],
        }
    }
}

/// One record of the log.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Record {
    pub xyz_mm: [f32; 3],
    pub angles: [f32; 3],
    pub config: i32,
    pub digital_inputs: [u8; 4],
    pub general_override: f32,
    pub speed_m_s: f32,
}

/// Everything in a log.
#[derive(Clone, Debug, PartialEq)]
pub struct MoniLog {
    pub period_ms: i8,
    pub axis_mask: i16,
    pub mode: i16,
    pub decimation: i16,
    pub version: i8,
    pub versions: [i8; 6],
    pub date: [u8; 4],
    pub start_time: [u8; 4],
    pub stop_time: [u8; 4],
    /// BASE, UFRAME, TOOL, POS_INI, POS_FIN with their configuration words.
    pub positions: [(Pos, i32); 5],
    pub start_speed_m_s: f32,
    pub max_speed_m_s: f32,
    pub end_speed_m_s: f32,
    pub checksum: i32,
    pub robot_name: String,
    pub records: Vec<Record>,
}

/// A moni file that cannot be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MoniError {
    #[error("truncated: {len} bytes, a moni log has at least {min} (preamble and header)")]
    Truncated { len: usize, min: usize },
    #[error("wrong header size: the header says {found} bytes, a moni log has {HEADER_LEN}")]
    HeaderSize { found: u16 },
    #[error("cannot be replayed: {0}")]
    Unreplayable(String),
    #[error(
        "record count {} disagrees with the length: {len} bytes hold {} whole records \
         of {RECORD_LEN} bytes{}",
        *count as u32,
        (len - PREAMBLE_LEN - HEADER_LEN) / RECORD_LEN,
        if !(len - PREAMBLE_LEN - HEADER_LEN).is_multiple_of(RECORD_LEN) { " and a partial one" } else { "" }
    )]
    RecordCount { count: i32, len: usize },
    #[error("robot name length {0} is outside 0..{NAME_LEN}")]
    NameLength(i32),
}

/// pathtune's checksum of the record bytes (see the module doc).
pub fn checksum(records: &[u8]) -> i32 {
    let mut sum: u32 = 0;
    for chunk in records.chunks(4) {
        let mut w = [0u8; 4];
        w[..chunk.len()].copy_from_slice(chunk);
        sum = sum.wrapping_add(u32::from_le_bytes(w));
    }
    sum as i32
}

fn put_pos(out: &mut Vec<u8>, p: &Pos, config: i32) {
    for v in p.values() {
        out.extend_from_slice(&(v as f32).to_le_bytes());
    }
    out.extend_from_slice(&config.to_le_bytes());
}

/// Encodes a log; the record count and checksum are computed from `log.records`.
pub fn encode(log: &MoniLog) -> Vec<u8> {
    let mut out = Vec::with_capacity(PREAMBLE_LEN + HEADER_LEN + log.records.len() * RECORD_LEN);
    // Writing into a Vec cannot fail.
    let _ = encode_to(log, &mut out);
    out
}

/// One record's bytes.
fn record_bytes(r: &Record) -> [u8; RECORD_LEN] {
    let mut b = [0u8; RECORD_LEN];
    let words = r
        .xyz_mm
        .iter()
        .chain(&r.angles)
        .map(|v| v.to_le_bytes())
        .chain([
            r.config.to_le_bytes(),
            r.digital_inputs,
            r.general_override.to_le_bytes(),
            r.speed_m_s.to_le_bytes(),
        ]);
    for (chunk, w) in b.chunks_exact_mut(4).zip(words) {
        chunk.copy_from_slice(&w);
    }
    b
}

/// [`encode`] into `w`, a record at a time: the checksum first from the records (a sum of
/// 4-byte words, so record by record), then the preamble and the header, then the records.
/// A log of 3 million records is 120 MB: it goes out without a copy of it in memory.
pub fn encode_to(log: &MoniLog, w: &mut dyn std::io::Write) -> std::io::Result<()> {
    let records = || Box::new(log.records.iter().copied()) as Records<'_>;
    encode_streamed(log, log.records.len(), &records, w)
}

/// A log's records as they are made.
pub type Records<'a> = Box<dyn Iterator<Item = Record> + 'a>;

/// [`encode_to`] with the `count` records that `records` makes in place of `log`'s (which
/// it ignores): made twice, once for the header's checksum and once to write, and never
/// held (a log of 3 million records held whole with its angles cost 250 MB).
pub fn encode_streamed<'a>(
    log: &MoniLog,
    count: usize,
    records: &dyn Fn() -> Records<'a>,
    w: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    let sum = records().fold(0u32, |s, r| {
        s.wrapping_add(checksum(&record_bytes(&r)) as u32)
    }) as i32;
    let mut out = Vec::with_capacity(PREAMBLE_LEN + HEADER_LEN);
    out.push(log.period_ms as u8);
    out.extend_from_slice(&log.axis_mask.to_le_bytes());
    out.extend_from_slice(&log.mode.to_le_bytes());
    out.extend_from_slice(&log.decimation.to_le_bytes());
    out.push(log.version as u8);
    let header_start = out.len();
    out.extend_from_slice(&(HEADER_LEN as i16).to_le_bytes());
    out.extend(log.versions.iter().map(|v| *v as u8));
    out.extend_from_slice(&log.date);
    out.extend_from_slice(&log.start_time);
    out.extend_from_slice(&log.stop_time);
    for (p, c) in &log.positions {
        put_pos(&mut out, p, *c);
    }
    for v in [log.start_speed_m_s, log.max_speed_m_s, log.end_speed_m_s] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&(count as i32).to_le_bytes());
    out.extend_from_slice(&sum.to_le_bytes());
    out.extend_from_slice(&256i32.to_le_bytes());
    let name = log.robot_name.as_bytes();
    let name = &name[..name.len().min(NAME_LEN)];
    out.extend_from_slice(&(name.len() as i32).to_le_bytes());
    out.extend_from_slice(name);
    out.extend(std::iter::repeat_n(0u8, NAME_LEN - name.len()));
    out.extend(std::iter::repeat_n(0u8, 40));
    debug_assert_eq!(out.len() - header_start, HEADER_LEN);
    w.write_all(&out)?;
    let mut written = 0;
    for r in records() {
        w.write_all(&record_bytes(&r))?;
        written += 1;
    }
    if written != count {
        return Err(std::io::Error::other(format!(
            "the log's header counts {count} records, {written} were made"
        )));
    }
    Ok(())
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut a = [0u8; N];
        a.copy_from_slice(&self.b[self.at..self.at + N]);
        self.at += N;
        a
    }
    fn i8(&mut self) -> i8 {
        self.take::<1>()[0] as i8
    }
    fn i16(&mut self) -> i16 {
        i16::from_le_bytes(self.take())
    }
    fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.take())
    }
    fn f32(&mut self) -> f32 {
        f32::from_le_bytes(self.take())
    }
    fn pos(&mut self) -> (Pos, i32) {
        let v: [f32; 6] = std::array::from_fn(|_| self.f32());
        let p = Pos {
            xyz_mm: [v[0] as f64, v[1] as f64, v[2] as f64],
            zyz_deg: [v[3] as f64, v[4] as f64, v[5] as f64],
        };
        (p, self.i32())
    }
}

/// Decodes and checks a log: its length, header size and record count must agree.
/// The whole length a log declares in its header (preamble, header and `count` records),
/// from its first [`PREAMBLE_LEN`] + [`HEADER_LEN`] bytes: a reader can refuse a log by its
/// header before reading the body. None if `head` is shorter or the count is negative.
pub fn declared_len(head: &[u8]) -> Option<u64> {
    if head.len() < PREAMBLE_LEN + HEADER_LEN {
        return None;
    }
    let mut r = Reader { b: head, at: 0 };
    // The same fields, in the same order, as `decode` reads up to the record count.
    let _preamble = (r.i8(), r.i16(), r.i16(), r.i16(), r.i8());
    let _size = r.i16();
    let _versions = r.take::<6>();
    let _times = (r.take::<4>(), r.take::<4>(), r.take::<4>());
    let _positions: [(Pos, i32); 5] = std::array::from_fn(|_| r.pos());
    let _speeds = (r.f32(), r.f32(), r.f32());
    let count = u64::try_from(r.i32()).ok()?;
    Some((PREAMBLE_LEN + HEADER_LEN) as u64 + count * RECORD_LEN as u64)
}

pub fn decode(bytes: &[u8]) -> Result<MoniLog, MoniError> {
    let min = PREAMBLE_LEN + HEADER_LEN;
    if bytes.len() < min {
        return Err(MoniError::Truncated {
            len: bytes.len(),
            min,
        });
    }
    let mut r = Reader { b: bytes, at: 0 };
    let period_ms = r.i8();
    let axis_mask = r.i16();
    let mode = r.i16();
    let decimation = r.i16();
    let version = r.i8();
    let size = r.i16() as u16;
    if size as usize != HEADER_LEN {
        return Err(MoniError::HeaderSize { found: size });
    }
    let versions: [i8; 6] = std::array::from_fn(|_| r.i8());
    let date = r.take::<4>();
    let start_time = r.take::<4>();
    let stop_time = r.take::<4>();
    let positions: [(Pos, i32); 5] = std::array::from_fn(|_| r.pos());
    let (start_speed_m_s, max_speed_m_s, end_speed_m_s) = (r.f32(), r.f32(), r.f32());
    let count = r.i32();
    let checksum = r.i32();
    let _two_fifty_six = r.i32();
    let name_len = r.i32();
    if !(0..=NAME_LEN as i32).contains(&name_len) {
        return Err(MoniError::NameLength(name_len));
    }
    let name = r.take::<NAME_LEN>();
    let robot_name = String::from_utf8_lossy(&name[..name_len as usize]).into_owned();
    r.at = min;
    let body = bytes.len() - min;
    if count < 0 || !body.is_multiple_of(RECORD_LEN) || body / RECORD_LEN != count as usize {
        return Err(MoniError::RecordCount {
            count,
            len: bytes.len(),
        });
    }
    let records = (0..count)
        .map(|_| {
            let v: [f32; 6] = std::array::from_fn(|_| r.f32());
            let config = r.i32();
            let digital_inputs = r.take::<4>();
            Record {
                xyz_mm: [v[0], v[1], v[2]],
                angles: [v[3], v[4], v[5]],
                config,
                digital_inputs,
                general_override: r.f32(),
                speed_m_s: r.f32(),
            }
        })
        .collect();
    let log = MoniLog {
        period_ms,
        axis_mask,
        mode,
        decimation,
        version,
        versions,
        date,
        start_time,
        stop_time,
        positions,
        start_speed_m_s,
        max_speed_m_s,
        end_speed_m_s,
        checksum,
        robot_name,
        records,
    };
    replayable(&log)?;
    Ok(log)
}

/// The log's period for sampling time `ts_s`, whole milliseconds: the controller replays
/// one record a period, so a sampling time the period cannot say (1.4 ms) would replay
/// faster or slower than planned. The error names `--ts` and the values that work.
pub fn period_ms(ts_s: f64) -> Result<i8, String> {
    let ms = ts_s * 1000.0;
    let whole = ms.round();
    if ms.is_finite() && (1.0..=127.0).contains(&whole) && (ms - whole).abs() <= 1e-9 * whole {
        return Ok(whole as i8);
    }
    Err(format!(
        "--ts {ts_s} s cannot be written to a moni log: its period is a whole number of \
         milliseconds and the controller replays one record a period, so the robot would \
         run at another speed than planned; plan with --ts 0.001, 0.002, ... (whole \
         milliseconds, 0.001..0.02 s) to export"
    ))
}

/// Refuses a log the controller cannot replay: no sampling period, an impossible date or
/// time, positions or speeds that are not finite numbers.
fn replayable(log: &MoniLog) -> Result<(), MoniError> {
    let bad = |m: String| Err(MoniError::Unreplayable(m));
    if log.period_ms <= 0 {
        return bad(format!(
            "period {} ms (a log samples every 1..127 ms)",
            log.period_ms
        ));
    }
    if log.decimation <= 0 {
        return bad(format!(
            "decimation {} (a record every 1..32767 samples; 0 or less steps nowhere)",
            log.decimation
        ));
    }
    let [day, month, year, _] = log.date;
    if !(1..=31).contains(&day) || !(1..=12).contains(&month) || year > 99 {
        return bad(format!(
            "date {day}/{month}/{} is not a date",
            2000 + u32::from(year)
        ));
    }
    for (what, [h, m, sec, hs]) in [("start", log.start_time), ("stop", log.stop_time)] {
        if h > 23 || m > 59 || sec > 59 || hs > 99 {
            return bad(format!(
                "{what} time {h}:{m}:{sec}.{hs} is not a time of day"
            ));
        }
    }
    let speeds = [log.start_speed_m_s, log.max_speed_m_s, log.end_speed_m_s];
    if speeds.iter().any(|v| !(v.is_finite() && *v >= 0.0)) {
        return bad(format!(
            "header speeds {speeds:?} m/s must be finite and not negative"
        ));
    }
    if let Some(i) = log
        .positions
        .iter()
        .position(|(p, _)| p.values().iter().any(|v| !v.is_finite()))
    {
        return bad(format!("header position {} is not finite", i + 1));
    }
    for (k, r) in log.records.iter().enumerate() {
        let finite = r
            .xyz_mm
            .iter()
            .chain(&r.angles)
            .chain(&[r.general_override])
            .all(|v| v.is_finite());
        if !(finite && r.speed_m_s.is_finite() && r.speed_m_s >= 0.0) {
            return bad(format!(
                "record {} holds a value that is not a finite number",
                k + 1
            ));
        }
    }
    Ok(())
}

/// Whether `bytes` (a whole log) carries pathtune's checksum of its records.
pub fn has_pathtune_checksum(bytes: &[u8], log: &MoniLog) -> bool {
    bytes.len() >= PREAMBLE_LEN + HEADER_LEN
        && checksum(&bytes[PREAMBLE_LEN + HEADER_LEN..]) == log.checksum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stamp_from_unix() {
        // 2026-12-14 04:19:35.25 UTC
        let s = Stamp::from_unix(1_797_221_975.25);
        assert_eq!((s.date, s.time), ([14, 12, 26], [4, 19, 35, 25]));
        assert_eq!(Stamp::from_unix(0.0).date, [1, 1, 0]);
        assert_eq!(Stamp::from_unix(951_782_400.0).date, [29, 2, 0]); // 2000-02-29
        assert_eq!(Stamp::from_unix(3661.5).time, [1, 1, 1, 50]);
    }

    #[test]
    fn a_decimation_of_zero_or_less_is_refused() {
        let hood = crate::io::hood::hood().unwrap();
        let plan = crate::planner::plan(&hood.via, &Default::default()).unwrap();
        let stamp = Stamp::from_unix(1_797_221_975.0);
        let mut log = crate::export::moni_log(&plan, &Default::default(), stamp);
        for d in [0, -1, i16::MIN] {
            log.decimation = d;
            let e = decode(&encode(&log)).unwrap_err().to_string();
            assert!(e.contains(&format!("decimation {d}")), "{e}");
        }
        log.decimation = 1;
        assert!(decode(&encode(&log)).is_ok());
    }
}
