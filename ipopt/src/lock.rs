//! One process-wide re-entrant lock around every call into Ipopt.
//!
//! Debian's MUMPS keeps global state and is not thread-safe: two threads
//! solving at once crash. The lock is re-entrant so that a solve nested inside
//! a callback (same thread) does not deadlock.

use std::marker::PhantomData;
use std::sync::{Condvar, Mutex, MutexGuard};
use std::thread::{self, ThreadId};

struct State {
    owner: Option<ThreadId>,
    depth: usize,
}

static STATE: Mutex<State> = Mutex::new(State {
    owner: None,
    depth: 0,
});
static RELEASED: Condvar = Condvar::new();

fn state() -> MutexGuard<'static, State> {
    // Nothing panics while the inner mutex is held, but never propagate poison.
    STATE.lock().unwrap_or_else(|poison| poison.into_inner())
}

/// Holds the Ipopt lock until dropped. Not `Send`: it belongs to one thread.
pub(crate) struct IpoptLockGuard {
    _not_send: PhantomData<*const ()>,
}

/// Blocks until this thread owns the Ipopt lock (immediately if it already does).
pub(crate) fn lock_ipopt() -> IpoptLockGuard {
    let me = thread::current().id();
    let mut st = state();
    while st.owner.is_some_and(|owner| owner != me) {
        st = RELEASED
            .wait(st)
            .unwrap_or_else(|poison| poison.into_inner());
    }
    st.owner = Some(me);
    st.depth += 1;
    IpoptLockGuard {
        _not_send: PhantomData,
    }
}

impl Drop for IpoptLockGuard {
    fn drop(&mut self) {
        let mut st = state();
        st.depth -= 1;
        if st.depth == 0 {
            st.owner = None;
            RELEASED.notify_one();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Arc;

    #[test]
    fn reentrant_on_one_thread() {
        let _a = lock_ipopt();
        let _b = lock_ipopt();
    }

    #[test]
    fn exclusive_across_threads() {
        let inside = Arc::new(AtomicUsize::new(0));
        let handles: Vec<_> = (0..4)
            .map(|_| {
                let inside = Arc::clone(&inside);
                thread::spawn(move || {
                    for _ in 0..200 {
                        let _g = lock_ipopt();
                        assert_eq!(inside.fetch_add(1, Ordering::SeqCst), 0);
                        inside.fetch_sub(1, Ordering::SeqCst);
                    }
                })
            })
            .collect();
        for h in handles {
            h.join().unwrap();
        }
    }
}
