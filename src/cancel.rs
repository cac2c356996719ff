//! Stopping a run from outside, without losing what is done.
//!
//! A [`Cancel`] is a shared flag: whoever wants the run to stop (the CLI's
//! signal handler, a test, a host application) calls [`Cancel::request`];
//! the runner checks it before every cell and returns [`Interrupted`]. Files
//! are renamed into place under [`Cancel::commit`], so a process that exits
//! on a signal never does so halfway through recording a cell.

use std::sync::atomic::{AtomicBool, AtomicI32, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

/// SIGINT's number (Ctrl-C).
pub const SIGINT: i32 = 2;
/// SIGTERM's number (`kill`, `scancel`, a batch system's time limit).
pub const SIGTERM: i32 = 15;

/// A stop request shared by the runner and whoever may ask it to stop.
#[derive(Debug, Clone, Default)]
pub struct Cancel {
    inner: Arc<Inner>,
}

#[derive(Debug, Default)]
struct Inner {
    /// The signal that asked for the stop, 0 while none did.
    signal: AtomicI32,
    /// Held while files are renamed into place.
    commit: Mutex<()>,
    /// Set by the first caller of [`Cancel::exit`].
    exiting: AtomicBool,
}

impl Cancel {
    /// A flag nobody has raised.
    pub fn new() -> Self {
        Self::default()
    }
    /// Asks the run to stop, naming the signal (or any positive reason code).
    pub fn request(&self, signal: i32) {
        let _ = self.inner.signal.compare_exchange(
            0,
            signal.max(1),
            Ordering::SeqCst,
            Ordering::SeqCst,
        );
    }
    /// The signal that asked for a stop, if one did.
    pub fn requested(&self) -> Option<i32> {
        match self.inner.signal.load(Ordering::SeqCst) {
            0 => None,
            s => Some(s),
        }
    }
    /// Fails with [`Interrupted`] if a stop was asked for.
    pub fn check(&self) -> Result<(), Interrupted> {
        match self.requested() {
            Some(signal) => Err(Interrupted { signal }),
            None => Ok(()),
        }
    }
    /// Held while a cell's files are renamed into place: [`Cancel::exit`]
    /// waits for it, so a stop never splits a commit.
    pub fn commit(&self) -> MutexGuard<'_, ()> {
        self.inner
            .commit
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    }
    /// Ends the process with `128 + signal` once no commit is under way,
    /// printing `message` (only the first caller prints).
    pub fn exit(&self, signal: i32, message: &str) -> ! {
        let _guard = self.commit();
        if !self.inner.exiting.swap(true, Ordering::SeqCst) {
            eprintln!("{message}");
        }
        std::process::exit(exit_code(signal))
    }
}

/// The shell's exit code for a process stopped by `signal`: 130 for SIGINT, 143 for SIGTERM.
pub fn exit_code(signal: i32) -> i32 {
    128 + signal
}

/// The run stopped because a stop was asked for ([`Cancel::request`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Interrupted {
    /// The signal (or reason code) that asked for it.
    pub signal: i32,
}

impl Interrupted {
    /// The signal's name (`SIGINT`, `SIGTERM`, or `signal N`).
    pub fn signal_name(&self) -> String {
        match self.signal {
            SIGINT => "SIGINT".into(),
            SIGTERM => "SIGTERM".into(),
            n => format!("signal {n}"),
        }
    }
}

impl std::fmt::Display for Interrupted {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "interrupted by {}", self.signal_name())
    }
}

impl std::error::Error for Interrupted {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_request_wins_and_clones_share_it() {
        let c = Cancel::new();
        assert_eq!(c.requested(), None);
        assert!(c.check().is_ok());
        let d = c.clone();
        d.request(SIGTERM);
        c.request(SIGINT);
        assert_eq!(c.requested(), Some(SIGTERM));
        assert_eq!(c.check().unwrap_err().to_string(), "interrupted by SIGTERM");
        assert_eq!((exit_code(SIGINT), exit_code(SIGTERM)), (130, 143));
    }
}
