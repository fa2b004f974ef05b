//! Progress bars on stderr. indicatif draws them only when stderr is a terminal; `--quiet`
//! hides them everywhere, and a command run in process by `camp reproduce` draws none.

use std::sync::atomic::{AtomicBool, Ordering};

use indicatif::{ProgressBar, ProgressStyle};

static QUIET: AtomicBool = AtomicBool::new(false);

/// Hides every bar from now on (`--quiet`).
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// A bar of `len` steps, or a spinner without `len`, drawn by the indicatif `template`.
pub fn bar(len: Option<u64>, template: &str) -> ProgressBar {
    let bar = match len {
        _ if QUIET.load(Ordering::Relaxed) || crate::capturing() => ProgressBar::hidden(),
        Some(len) => ProgressBar::new(len),
        None => ProgressBar::new_spinner(),
    };
    bar.with_style(ProgressStyle::with_template(template).unwrap_or_else(|_| {
        if len.is_some() {
            ProgressStyle::default_bar()
        } else {
            ProgressStyle::default_spinner()
        }
    }))
}
