//! Per-iteration information for observers, and cooperative stopping
//! (Ipopt 3.11 has no `max_wall_time`, so deadlines and Ctrl-C go through
//! the intermediate callback).

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use ipopt_sys as sys;

/// What an observer tells Ipopt after an iteration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Control {
    Continue,
    Stop,
}

/// One iteration as Ipopt reports it in its intermediate callback.
#[derive(Debug)]
pub struct Iteration<'a> {
    pub restoration: bool,
    pub iteration: usize,
    pub objective: f64,
    pub primal_infeasibility: f64,
    pub dual_infeasibility: f64,
    pub barrier_mu: f64,
    pub step_norm: f64,
    pub regularization: f64,
    pub alpha_dual: f64,
    pub alpha_primal: f64,
    pub line_search_trials: usize,
    /// Wall time since the solve started.
    pub elapsed: Duration,
    pub(crate) app: *mut sys::TmIpoptApp,
    pub(crate) n: usize,
    pub(crate) _life: std::marker::PhantomData<&'a ()>,
}

impl Iteration<'_> {
    /// The current primal iterate in the problem's own variable order, or
    /// `None` during the restoration phase (where Ipopt's iterate is a
    /// different, extended vector).
    pub fn current_x(&self) -> Option<Vec<f64>> {
        let mut x = vec![0.0; self.n];
        // SAFETY: called inside the intermediate callback, with the app that
        // is solving; x has length n.
        let ok = unsafe { sys::tm_app_current_x(self.app, x.as_mut_ptr()) };
        (ok != 0).then_some(x)
    }
}

/// A flag that stops a running solve at its next iteration, from any thread
/// (e.g. a Ctrl-C handler).
#[derive(Clone, Debug, Default)]
pub struct StopToken(Arc<AtomicBool>);

impl StopToken {
    pub fn new() -> Self {
        Self::default()
    }

    /// A process-wide token that Ctrl-C (SIGINT) stops. The first call
    /// installs the handler; the handler only stores into an atomic.
    #[cfg(unix)]
    pub fn ctrl_c() -> Self {
        static TOKEN: std::sync::OnceLock<StopToken> = std::sync::OnceLock::new();
        extern "C" fn on_sigint(_: i32) {
            if let Some(token) = TOKEN.get() {
                token.stop();
            }
        }
        extern "C" {
            fn signal(signum: i32, handler: extern "C" fn(i32)) -> usize;
        }
        const SIGINT: i32 = 2;
        TOKEN
            .get_or_init(|| {
                // SAFETY: installs an async-signal-safe handler (one atomic store).
                unsafe { signal(SIGINT, on_sigint) };
                StopToken::new()
            })
            .clone()
    }
    pub fn stop(&self) {
        self.0.store(true, Ordering::SeqCst);
    }
    pub fn reset(&self) {
        self.0.store(false, Ordering::SeqCst);
    }
    pub fn is_stopped(&self) -> bool {
        self.0.load(Ordering::SeqCst)
    }
}
