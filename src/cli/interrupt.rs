//! Ctrl-C for the commands that have no checkpoints to stop at (`plan`, `render`,
//! `import`): the process ends at once with status 130. Their outputs are only written
//! whole ([`crate::io::atomic_write`]), and while one is being written the end waits for it
//! behind [`GATE`], so nothing half-made is left, not even a temporary file.
//!
//! Installed explicitly rather than left to the default action: a process started in the
//! background by a non-interactive shell inherits SIGINT ignored, and such a `plan` ran on
//! for 34 s after Ctrl-C. (`sweep` has its own handler: it stops between plans and writes
//! the rows done.)

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};

/// Held while outputs are written; the handler takes it before ending the process.
static GATE: Mutex<()> = Mutex::new(());

/// Ends the process with 130 on Ctrl-C (SIGINT, SIGTERM), once no output is being written.
pub fn exit_on_interrupt() {
    // A handler already set (a second command in one process, the tests') stays.
    let _ = ctrlc::set_handler(|| {
        let _held = GATE.lock();
        let _ = std::io::Write::write_all(&mut std::io::stderr(), b"pathtune: interrupted\n");
        std::process::exit(130);
    });
}

/// Runs `write` with the end held back until it is done.
pub fn while_writing<T>(write: impl FnOnce() -> T) -> T {
    let _held = GATE.lock();
    write()
}

/// For `sweep`: Ctrl-C raises the flag returned, which the sweep reads between plans; a
/// second Ctrl-C while the first is handled ends the process as usual.
pub fn stop_flag_on_interrupt() -> Arc<AtomicBool> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = stop.clone();
    let _ = ctrlc::set_handler(move || {
        if flag.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    stop
}
