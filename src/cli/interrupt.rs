//! Ctrl-C for every long command: one process-wide handler (SIGINT, or Ctrl-C/Ctrl-Break on
//! Windows) sets the flag of the command that runs. The first press asks it to stop cleanly —
//! the command says what it does then (a batch keeps the runs it finished, `tune` its best trial,
//! `navigate` tells the robot to stop) — and a second press exits at once with 130.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock};

use crate::error::ErrorKind;

/// What the handler knows: the running command's flag and what a first press means for it.
struct Watch {
    flag: Mutex<(Arc<AtomicBool>, String)>,
    presses: AtomicUsize,
}

static WATCH: OnceLock<Result<Watch, String>> = OnceLock::new();

/// A fresh cancel flag that the first Ctrl-C sets, after printing `first_press` on stderr
/// (e.g. "compare: Ctrl-C: stopping after the running runs"). The handler is installed once per
/// process; a later call (another command in the same process, as in tests) takes it over.
/// When no handler can be installed the flag is never set and the reason is printed once.
pub fn on_ctrl_c(first_press: &str) -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let watch = WATCH.get_or_init(|| {
        ctrlc::set_handler(|| {
            let Some(Ok(w)) = WATCH.get() else { return };
            if w.presses.fetch_add(1, Ordering::SeqCst) == 0 {
                let guard = w.flag.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
                eprintln!("{} (press again to quit at once)", guard.1);
                guard.0.store(true, Ordering::SeqCst);
            } else {
                std::process::exit(i32::from(super::exit_code(ErrorKind::Cancelled)));
            }
        })
        .map_err(|e| {
            eprintln!("Ctrl-C will stop the process at once, not cleanly: {e}");
            e.to_string()
        })
        .map(|()| Watch { flag: Mutex::new((Arc::new(AtomicBool::new(false)), String::new())), presses: 0.into() })
    });
    if let Ok(w) = watch {
        *w.flag.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = (flag.clone(), first_press.to_owned());
        w.presses.store(0, Ordering::SeqCst);
    }
    flag
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_command_gets_a_fresh_unset_flag() {
        let a = on_ctrl_c("first");
        let b = on_ctrl_c("second");
        assert!(!a.load(Ordering::SeqCst) && !b.load(Ordering::SeqCst));
        assert!(!Arc::ptr_eq(&a, &b));
    }
}
