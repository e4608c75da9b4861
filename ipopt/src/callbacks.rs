//! `extern "C"` trampolines from Ipopt into an [`Nlp`].
//!
//! Every callback runs the Rust code under `catch_unwind` (a panic through
//! `extern "C"` aborts the process). A caught panic is stored, every later
//! callback returns failure, the intermediate callback stops Ipopt, and the
//! solver resumes the panic once Ipopt has returned.

use std::any::Any;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::time::{Duration, Instant};

use ipopt_sys as sys;
use sys::{Bool, Index, Number, UserDataPtr};

use crate::error::{EvalError, StopReason};
use crate::nlp::Nlp;
use crate::observer::{Control, Iteration, StopToken};

pub(crate) type Observer<'a> = &'a mut dyn FnMut(&Iteration<'_>) -> Control;

pub(crate) struct Context<'n, 'o, P: ?Sized> {
    pub nlp: &'n mut P,
    pub observer: Option<Observer<'o>>,
    pub app: *mut sys::TmIpoptApp,
    pub n: usize,
    pub start: Instant,
    pub deadline: Option<Instant>,
    pub stop: Option<StopToken>,
    pub panic: Option<Box<dyn Any + Send>>,
    pub eval_error: Option<EvalError>,
    pub stop_reason: Option<StopReason>,
    pub callback_time: Duration,
}

impl<P: Nlp + ?Sized> Context<'_, '_, P> {
    /// Runs one evaluation; returns Ipopt's TRUE/FALSE.
    fn guard(&mut self, f: impl FnOnce(&mut P) -> Result<(), EvalError>) -> Bool {
        if self.panic.is_some() {
            return 0;
        }
        let t0 = Instant::now();
        let nlp = &mut *self.nlp;
        let outcome = catch_unwind(AssertUnwindSafe(|| f(nlp)));
        self.callback_time += t0.elapsed();
        match outcome {
            Ok(Ok(())) => 1,
            Ok(Err(e)) => {
                self.eval_error = Some(e);
                0
            }
            Err(payload) => {
                self.panic = Some(payload);
                self.stop_reason = Some(StopReason::CallbackPanicked);
                0
            }
        }
    }

    fn should_stop(&mut self) -> Option<StopReason> {
        if self.panic.is_some() {
            return Some(StopReason::CallbackPanicked);
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            return Some(StopReason::Deadline);
        }
        if self.stop.as_ref().is_some_and(StopToken::is_stopped) {
            return Some(StopReason::StopToken);
        }
        None
    }
}

/// # Safety
/// `ud` must be the `Context<P>` passed to `tm_app_solve`, alive for the solve.
unsafe fn context<'a, P: ?Sized>(ud: UserDataPtr) -> &'a mut Context<'a, 'a, P> {
    &mut *(ud as *mut Context<'a, 'a, P>)
}

/// Non-finite callback output becomes an evaluation error: NaN entries in
/// the KKT matrix crash MUMPS's analysis (dmumps_mtransw) in 3.11.
fn finite(what: &'static str, values: &[f64]) -> Result<(), EvalError> {
    // An or-reduction vectorises; a search for the first bad entry does not
    // (it was 1.4 % of a warm MPC step on the Jacobian values alone).
    if !values.iter().fold(false, |bad, v| bad | !v.is_finite()) {
        return Ok(());
    }
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(k) => Err(EvalError(format!(
            "{what}[{k}] = {} is not finite",
            values[k]
        ))),
    }
}

unsafe fn slice<'a>(p: *const Number, len: usize) -> &'a [f64] {
    if p.is_null() || len == 0 {
        &[]
    } else {
        std::slice::from_raw_parts(p, len)
    }
}

unsafe fn slice_mut<'a>(p: *mut Number, len: usize) -> &'a mut [f64] {
    if p.is_null() || len == 0 {
        &mut []
    } else {
        std::slice::from_raw_parts_mut(p, len)
    }
}

pub(crate) unsafe extern "C" fn eval_f<P: Nlp + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    obj: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let ctx = context::<P>(ud);
    let x = slice(x, n as usize);
    ctx.guard(|nlp| {
        let value = nlp.objective(x, new_x != 0)?;
        finite("objective", &[value])?;
        *obj = value;
        Ok(())
    })
}

pub(crate) unsafe extern "C" fn eval_grad_f<P: Nlp + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    grad: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let ctx = context::<P>(ud);
    let (x, grad) = (slice(x, n as usize), slice_mut(grad, n as usize));
    ctx.guard(|nlp| {
        nlp.gradient(x, new_x != 0, grad)?;
        finite("gradient", grad)
    })
}

pub(crate) unsafe extern "C" fn eval_g<P: Nlp + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    m: Index,
    g: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let ctx = context::<P>(ud);
    let (x, g) = (slice(x, n as usize), slice_mut(g, m as usize));
    ctx.guard(|nlp| {
        nlp.constraints(x, new_x != 0, g)?;
        finite("constraints", g)
    })
}

pub(crate) unsafe extern "C" fn eval_jac_g<P: Nlp + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    _m: Index,
    nele: Index,
    _rows: *mut Index,
    _cols: *mut Index,
    values: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let ctx = context::<P>(ud);
    let (x, values) = (slice(x, n as usize), slice_mut(values, nele as usize));
    ctx.guard(|nlp| {
        nlp.jacobian_values(x, new_x != 0, values)?;
        finite("jacobian", values)
    })
}

pub(crate) unsafe extern "C" fn eval_h<P: Nlp + ?Sized>(
    n: Index,
    x: *mut Number,
    new_x: Bool,
    obj_factor: Number,
    m: Index,
    lambda: *mut Number,
    _new_lambda: Bool,
    nele: Index,
    _rows: *mut Index,
    _cols: *mut Index,
    values: *mut Number,
    ud: UserDataPtr,
) -> Bool {
    let ctx = context::<P>(ud);
    let x = slice(x, n as usize);
    let lambda = slice(lambda, m as usize);
    let values = slice_mut(values, nele as usize);
    ctx.guard(|nlp| {
        nlp.hessian_values(x, new_x != 0, obj_factor, lambda, values)?;
        finite("hessian", values)
    })
}

#[allow(clippy::too_many_arguments)]
pub(crate) unsafe extern "C" fn intermediate<P: Nlp + ?Sized>(
    alg_mod: Index,
    iter_count: Index,
    obj_value: Number,
    inf_pr: Number,
    inf_du: Number,
    mu: Number,
    d_norm: Number,
    regularization_size: Number,
    alpha_du: Number,
    alpha_pr: Number,
    ls_trials: Index,
    ud: UserDataPtr,
) -> Bool {
    let ctx = context::<P>(ud);
    // An accepted iterate means Ipopt recovered from any earlier evaluation
    // error (it backtracked), so that error is not why the solve ends.
    ctx.eval_error = None;
    if let Some(reason) = ctx.should_stop() {
        ctx.stop_reason = Some(reason);
        return 0;
    }
    let Some(observer) = ctx.observer.as_mut() else {
        return 1;
    };
    let info = Iteration {
        restoration: alg_mod == 1,
        iteration: iter_count.max(0) as usize,
        objective: obj_value,
        primal_infeasibility: inf_pr,
        dual_infeasibility: inf_du,
        barrier_mu: mu,
        step_norm: d_norm,
        regularization: regularization_size,
        alpha_dual: alpha_du,
        alpha_primal: alpha_pr,
        line_search_trials: ls_trials.max(0) as usize,
        elapsed: ctx.start.elapsed(),
        app: ctx.app,
        n: ctx.n,
        _life: std::marker::PhantomData,
    };
    match catch_unwind(AssertUnwindSafe(|| observer(&info))) {
        Ok(Control::Continue) => 1,
        Ok(Control::Stop) => {
            ctx.stop_reason = Some(StopReason::Observer);
            0
        }
        Err(payload) => {
            ctx.panic = Some(payload);
            ctx.stop_reason = Some(StopReason::CallbackPanicked);
            0
        }
    }
}
