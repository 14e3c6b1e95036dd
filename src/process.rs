//! How the process sets itself up before any work: what the binary and the benches that
//! stand for it share, so a bench measures what a user runs.

/// Transparent huge pages off for this process (Linux's `PR_SET_THP_DISABLE`). With them the
/// kernel clears a whole 2 MB page at the allocator's first touch of it:
/// - a one-shot `pathtune plan` of the hood spent a large share of its plan time clearing
///   pages it barely used, and some runs waited tens of milliseconds for a huge page;
/// - the window's UI thread spent most of a moving slider's frames (the plan made on the
///   worker) clearing pages for each new plan's scene and plot lines.
///
/// The runs behind both are in `benches/HISTORY.md`.
///
/// Warm replans and a 415k-sample part timed the same either way. A kernel without the call
/// leaves them on; nothing else changes.
#[cfg(target_os = "linux")]
pub fn no_transparent_huge_pages() {
    // SAFETY: prctl(PR_SET_THP_DISABLE) takes integers, reads and writes no memory of ours.
    unsafe {
        libc::prctl(libc::PR_SET_THP_DISABLE, 1, 0, 0, 0);
    }
}

#[cfg(not(target_os = "linux"))]
pub fn no_transparent_huge_pages() {}
