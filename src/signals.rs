//! SIGINT and SIGTERM for the command line: raise the run's [`Cancel`] flag,
//! and make sure the process stops promptly.
//!
//! A finished cell is on disk the moment it is done, so stopping loses at
//! most the cells in flight. On the first signal the flag is raised (the
//! runner stops before its next cell); if the run has not ended by itself
//! within the grace period (a long training cell is in flight), the process
//! exits with `128 + signal` once no file is being renamed into place. A
//! second signal exits at once (after any commit in progress).

use crate::cancel::{Cancel, SIGINT, SIGTERM};
use std::time::{Duration, Instant};

/// Installs the handlers; `message(signal)` is what to print when the
/// process exits on a signal (how to resume).
pub fn install(
    cancel: Cancel,
    grace: Duration,
    message: impl Fn(i32) -> String + Send + 'static,
) -> anyhow::Result<()> {
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
    std::thread::Builder::new()
        .name("rmures-signals".into())
        .spawn(move || {
            let Some(first) = signals.forever().next() else {
                return;
            };
            cancel.request(first);
            let t0 = Instant::now();
            while t0.elapsed() < grace {
                if signals.pending().next().is_some() {
                    break;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
            cancel.exit(first, &message(first))
        })?;
    Ok(())
}
