//! SIGINT and SIGTERM as a stop request: the handler only sets a flag (an ipopt
//! [`StopToken`]); long commands check it between and inside trials, keep what finished, and
//! exit 130 with a note of how far they got.
//!
//! ipopt's `StopToken::ctrl_c` covers SIGINT only; a batch system (Slurm's `scancel`, a time
//! limit) sends SIGTERM, so both go to one token here.

use std::sync::OnceLock;

use ipopt::StopToken;

static TOKEN: OnceLock<StopToken> = OnceLock::new();

extern "C" fn on_signal(_: i32) {
    if let Some(token) = TOKEN.get() {
        token.stop();
    }
}

extern "C" {
    fn signal(signum: i32, handler: extern "C" fn(i32)) -> usize;
}

const SIGINT: i32 = 2;
const SIGTERM: i32 = 15;

/// The process-wide token; the first call installs the handlers.
pub fn token() -> StopToken {
    static INSTALL: std::sync::Once = std::sync::Once::new();
    let token = TOKEN.get_or_init(StopToken::new).clone();
    // The token is in place before a signal can look for it.
    INSTALL.call_once(|| {
        for signum in [SIGINT, SIGTERM] {
            // SAFETY: installs an async-signal-safe handler (one atomic store).
            unsafe { signal(signum, on_signal) };
        }
    });
    token
}
