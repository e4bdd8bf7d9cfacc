//! Ctrl-C / SIGTERM handling. The first signal asks the run to stop: solving
//! stops at the next chunk of cases and no report is moved into place, so the
//! previous report stays exactly as it was. A second signal exits at once
//! (the temporary folder it leaves is removed by the next run).

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Exit status after an interruption (128 + SIGINT, as shells report it).
pub const EXIT_INTERRUPTED: u8 = crate::exit::INTERRUPTED;

/// Install the handler (once, from the CLI).
pub fn install() {
    let result = ctrlc::set_handler(|| {
        if INTERRUPTED.swap(true, Ordering::SeqCst) {
            eprintln!("\ninterrupted again: stopping now");
            // No user solver's worker outlives casebook.
            crate::solvers::user::kill_all();
            std::process::exit(i32::from(EXIT_INTERRUPTED));
        }
        eprintln!("\ninterrupting: finishing the current cases; the previous report is kept");
    });
    if let Err(e) = result {
        eprintln!("warning: cannot install the Ctrl-C handler: {e}");
    }
}

/// Whether a stop was requested.
pub fn requested() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}
