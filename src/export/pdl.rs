//! The PDL2 program that replays a moni log, after the thesis's listing 4.1.

use super::ExportOptions;
use crate::frames::Pos;

/// Formats a POS: `POS(0)` for the all-zero pose, as listing 4.1 writes it, else
/// `POS(x, y, z, a, e, r, '')`.
fn pos(p: &Pos) -> String {
    if p.is_zero() {
        return "POS(0)".into();
    }
    let v = p.values();
    format!(
        "POS({}, {}, {}, {}, {}, {}, '')",
        num(v[0]),
        num(v[1]),
        num(v[2]),
        num(v[3]),
        num(v[4]),
        num(v[5])
    )
}

fn num(v: f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The program: replay directory, speed override, frames, the first pose `p1`, a safe joint
/// pose, then `MOVE TO p1` and `MOVE FROM p1 REPLAY 'log_name'` in a cycle.
pub fn program(opts: &ExportOptions, first: &Pos, log_name: &str) -> String {
    let j = opts.safe_pose.0;
    let name = &opts.program;
    format!(
        "PROGRAM {name}\n\
         VAR p1 : POSITION\n\
         BEGIN\n\
         \x20 $RPL_DIR_PATH := '{dir}'\n\
         \x20 $RPL_SPD_OVR := {ovr}\n\
         \x20 $BASE := {base}\n\
         \x20 $TOOL := {tool}\n\
         \x20 $UFRAME := {uframe}\n\
         \x20 p1 := {p1}\n\
         \x20 MOVE TO {{{j0}, {j1}, {j2}, {j3}, {j4}, {j5}}}\n\
         \x20 DELAY 1000\n\
         \x20 CYCLE\n\
         \x20   MOVE TO p1\n\
         \x20   DELAY 1000\n\
         \x20   MOVE FROM p1 REPLAY '{log_name}'\n\
         \x20   DELAY 1000\n\
         END {name}\n",
        dir = opts.rpl_dir,
        ovr = opts.speed_override,
        base = pos(&opts.base),
        tool = pos(&opts.tool),
        uframe = pos(&opts.uframe),
        p1 = pos(first),
        j0 = num(j[0]),
        j1 = num(j[1]),
        j2 = num(j[2]),
        j3 = num(j[3]),
        j4 = num(j[4]),
        j5 = num(j[5]),
    )
}
