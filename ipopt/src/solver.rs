//! The solver: one persistent Ipopt application, options, and solves that
//! re-use the previous structure (`ReOptimizeTNLP`) when the re-solve rule
//! (`structure.rs`) proves Ipopt would see the same problem.

use std::ffi::{CStr, CString};
use std::panic::resume_unwind;
use std::time::{Duration, Instant};

use ipopt_sys as sys;

use crate::availability;
use crate::callbacks::{self, Context, Observer};
use crate::error::{FailedSolve, ProblemError, SolveError};
use crate::kkt::{KktSolver, KktStats, KKT_SOLVER_OPTION};
use crate::lock::lock_ipopt;
use crate::nlp::Nlp;
use crate::observer::{Control, Iteration, StopToken};
use crate::options::{OptionError, OptionType, OptionValue};
use crate::solution::{
    seconds, EvalCounts, Iterate, OptionOverride, Solution, SolveStats, Timings, WarmStart,
};
use crate::status::Status;
use crate::structure::{FreshReason, Settings, Structure};
use crate::validate::{self, ProblemData};

/// Per-solve controls: warm start, deadline, stop token, observer.
#[derive(Default)]
pub struct SolveControl<'a> {
    warm_start: Option<&'a WarmStart>,
    deadline: Option<Duration>,
    stop: Option<StopToken>,
    observer: Option<Observer<'a>>,
    fresh_structure: bool,
}

impl<'a> SolveControl<'a> {
    pub fn new() -> Self {
        Self::default()
    }
    /// Start from a previous primal-dual point (sets `warm_start_init_point`).
    pub fn warm_start(mut self, w: &'a WarmStart) -> Self {
        self.warm_start = Some(w);
        self
    }
    /// Stop at the first iteration that ends after this wall time.
    pub fn deadline(mut self, d: Duration) -> Self {
        self.deadline = Some(d);
        self
    }
    pub fn stop_token(mut self, t: StopToken) -> Self {
        self.stop = Some(t);
        self
    }
    /// Called after every iteration; returning [`Control::Stop`] ends the solve.
    pub fn observer(mut self, f: &'a mut dyn FnMut(&Iteration<'_>) -> Control) -> Self {
        self.observer = Some(f);
        self
    }
    /// Never re-use the previous structure (forces a full `OptimizeTNLP`).
    /// Not needed for correctness: the re-solve rule (see [`Solver`]) already
    /// builds a fresh structure whenever re-use could change the answer.
    pub fn fresh_structure(mut self) -> Self {
        self.fresh_structure = true;
        self
    }
}

/// A persistent Ipopt application. Options persist across solves.
///
/// **Re-solve rule.** A solve re-optimises the previous structure
/// (`ReOptimizeTNLP`, keeping MUMPS's analysis) only when Ipopt would see the
/// same problem structure: same n, m and sparsity patterns; the same
/// finite/infinite side of every variable and row bound; the same fixed
/// variables (x_l = x_u) and equality rows (g_l = g_u); the same NLP scaling
/// (user values, or gradient-based factors at the start point); and no change
/// in any option outside a short list that Ipopt re-reads on every solve
/// (tolerances, `max_iter`, `mu_init`, warm-start pushes, refinement steps,
/// print level). Anything else gets a fresh structure (`OptimizeTNLP`),
/// automatically; [`SolveStats::reoptimized`] and
/// [`SolveStats::fresh_reason`] say which happened and why. Bound *values*,
/// the start point and the functions may change freely between re-solves.
///
/// Every call into Ipopt holds the process-wide Ipopt lock, so solvers may
/// live on different threads; their solves run one at a time.
pub struct Solver {
    app: *mut sys::TmIpoptApp,
    options: Vec<(String, OptionValue)>,
    /// Values of the options the solver sets per solve, to skip no-op sets
    /// (each set makes the next solve re-run Ipopt's Initialize).
    internal: Vec<(&'static str, &'static str)>,
    previous: Option<Structure>,
    kkt: KktSolver,
}

// SAFETY: the application is only touched under the global Ipopt lock, and
// nothing in it is tied to the creating thread.
unsafe impl Send for Solver {}

impl Solver {
    /// A solver with `sb=yes`, `print_level=0` and no options file.
    pub fn new() -> Result<Self, ProblemError> {
        let mut solver = Self::bare()?;
        solver
            .set_option("print_level", 0)
            .map_err(|_| ProblemError::CreateFailed)?;
        Ok(solver)
    }

    /// The application with `sb` and no options file, nothing else.
    pub(crate) fn bare() -> Result<Self, ProblemError> {
        let app = {
            let _lock = lock_ipopt();
            // SAFETY: plain constructor call.
            unsafe { sys::tm_app_create() }
        };
        if app.is_null() {
            return Err(ProblemError::CreateFailed);
        }
        let mut solver = Self {
            app,
            options: Vec::new(),
            internal: Vec::new(),
            kkt: KktSolver::process_default(),
            previous: None,
        };
        for (name, value) in [("sb", "yes"), ("option_file_name", "")] {
            solver
                .apply_option(name, &value.into())
                .map_err(|_| ProblemError::CreateFailed)?;
            solver.options.push((name.to_owned(), value.into()));
        }
        Ok(solver)
    }

    /// Sets an option now. Ipopt checks its name, type and range; an integer
    /// for a number option (or a whole float for an integer one) is converted.
    /// Options the solver manages per solve, options 3.11 lacks and linear
    /// solvers this build cannot load are refused with the reason.
    pub fn set_option(
        &mut self,
        name: &str,
        value: impl Into<OptionValue>,
    ) -> Result<(), OptionError> {
        let value = value.into();
        if name == KKT_SOLVER_OPTION {
            return self.set_kkt_solver(value);
        }
        let ty = self.option_type(name);
        if let Some(e) = OptionError::precheck(name, &value, ty) {
            return Err(e);
        }
        let value = value.coerced(ty);
        if let Some(reason) = availability::refusal(name, &value) {
            return Err(OptionError::new(name, &value, reason));
        }
        self.apply_option(name, &value)
            .map_err(|message| OptionError::rejected(name, &value, ty, &message))?;
        self.internal.retain(|&(n, _)| n != name);
        self.options.retain(|(n, _)| n != name);
        self.options.push((name.to_owned(), value));
        Ok(())
    }

    /// `kkt_solver`: handled here, not by Ipopt (see [`KktSolver`]).
    fn set_kkt_solver(&mut self, value: OptionValue) -> Result<(), OptionError> {
        let parsed = match &value {
            OptionValue::Str(s) => s.parse::<KktSolver>().map_err(|e| e.to_string()),
            _ => Err("a string option: mumps or native".to_owned()),
        };
        let solver =
            parsed.map_err(|reason| OptionError::new(KKT_SOLVER_OPTION, &value, reason))?;
        self.kkt = solver;
        self.options.retain(|(n, _)| n != KKT_SOLVER_OPTION);
        self.options.push((KKT_SOLVER_OPTION.to_owned(), value));
        Ok(())
    }

    /// The KKT solver the next solve uses.
    pub fn kkt_solver(&self) -> KktSolver {
        self.kkt
    }

    /// The options set so far, in order, as Ipopt received them (after
    /// conversion). A solve that could not use one as set reports it in
    /// [`SolveStats::overridden_options`].
    pub fn options(&self) -> &[(String, OptionValue)] {
        &self.options
    }

    fn option_type(&self, name: &str) -> OptionType {
        let Ok(c_name) = CString::new(name) else {
            return OptionType::Unknown;
        };
        let _lock = lock_ipopt();
        // SAFETY: app is valid; the name is NUL-terminated and lives for the call.
        OptionType::from_code(unsafe { sys::tm_app_option_type(self.app, c_name.as_ptr()) })
    }

    /// Passes one option to Ipopt; on rejection returns Ipopt's message.
    pub(crate) fn apply_option(&mut self, name: &str, value: &OptionValue) -> Result<(), String> {
        let c_name = CString::new(name).map_err(|_| String::new())?;
        let _lock = lock_ipopt();
        // SAFETY: app is valid; strings are NUL-terminated and live for the call.
        let ok = unsafe {
            match value {
                OptionValue::Str(s) => {
                    let c_val = CString::new(s.as_str()).map_err(|_| String::new())?;
                    sys::tm_app_set_str(self.app, c_name.as_ptr(), c_val.as_ptr())
                }
                OptionValue::Num(x) => sys::tm_app_set_num(self.app, c_name.as_ptr(), *x),
                OptionValue::Int(i) => sys::tm_app_set_int(self.app, c_name.as_ptr(), *i),
            }
        };
        if ok != 0 {
            Ok(())
        } else {
            Err(self.message())
        }
    }

    /// What Ipopt reported (at error level) during the last set or solve.
    fn message(&self) -> String {
        // SAFETY: the shim returns a NUL-terminated string owned by the app,
        // valid until the next call on it; it is copied at once.
        unsafe { CStr::from_ptr(sys::tm_app_message(self.app)) }
            .to_string_lossy()
            .trim()
            .to_owned()
    }

    /// Sets an option the solver itself manages; these names are known good.
    fn set_internal(&mut self, name: &'static str, value: &'static str) {
        if self.internal.contains(&(name, value)) {
            return;
        }
        let v = OptionValue::from(value);
        self.apply_option(name, &v)
            .unwrap_or_else(|e| panic!("internal option {name}: {e}"));
        self.internal.retain(|&(n, _)| n != name);
        self.internal.push((name, value));
    }

    fn user_option(&self, name: &str) -> Option<&OptionValue> {
        self.options.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    pub fn solve<P: Nlp + ?Sized>(&mut self, nlp: &mut P) -> Result<Solution, SolveError> {
        self.solve_with(nlp, SolveControl::new())
    }

    /// Validates the problem, then solves it under the Ipopt lock, re-using
    /// the previous structure when the re-solve rule allows (see [`Solver`]).
    /// A panic in a callback is resumed here, after Ipopt has returned.
    pub fn solve_with<P: Nlp + ?Sized>(
        &mut self,
        nlp: &mut P,
        control: SolveControl<'_>,
    ) -> Result<Solution, SolveError> {
        let data = validate::collect(nlp)?;
        if let Some(w) = control.warm_start {
            validate::check_warm_start(w, data.n, data.m)?;
        }
        let _lock = lock_ipopt();
        let (hessian, overridden) = self.hessian_mode(&data);
        let x0 = control.warm_start.map_or(&data.x0, |w| &w.x);
        let settings = Settings {
            options: &self.options,
            hessian,
        };
        let structure = Structure::of(nlp, &data, x0, &settings);
        let fresh_reason = match (&self.previous, control.fresh_structure) {
            (_, true) => Some(FreshReason::Requested),
            (None, false) => Some(FreshReason::NoPrevious),
            (Some(previous), false) => structure.differs_from(&data, previous),
        };
        self.set_internal("hessian_approximation", hessian);
        let warm = if control.warm_start.is_some() {
            "yes"
        } else {
            "no"
        };
        self.set_internal("warm_start_init_point", warm);
        let (mut outcome, panic) = self.run(nlp, &data, control, fresh_reason.is_none());
        outcome.stats.overridden_options = overridden;
        self.previous = match (&panic, outcome.status.algorithm_ran(), &fresh_reason) {
            (Some(_), _, _) | (None, false, _) => None,
            (None, true, Some(_)) => Some(structure.keep(data)).filter(Structure::reusable),
            (None, true, None) => self.previous.take(),
        };
        outcome.stats.fresh_reason = fresh_reason;
        drop(_lock);
        if let Some(payload) = panic {
            resume_unwind(payload);
        }
        outcome.into_result()
    }

    /// The Hessian mode of this solve, and the user's setting if it could not
    /// be honoured (an exact Hessian asked for a problem without one).
    fn hessian_mode(&self, data: &ProblemData) -> (&'static str, Vec<OptionOverride>) {
        let user = self.user_option("hessian_approximation");
        if user == Some(&OptionValue::from("limited-memory")) {
            return ("limited-memory", Vec::new());
        }
        if data.hess.is_some() {
            return ("exact", Vec::new());
        }
        let overridden = user.map(|requested| OptionOverride {
            name: "hessian_approximation".into(),
            requested: requested.clone(),
            used: "limited-memory".into(),
            reason: "the problem has no Hessian (hessian_sparsity is None)",
        });
        ("limited-memory", overridden.into_iter().collect())
    }

    fn run<P: Nlp + ?Sized>(
        &mut self,
        nlp: &mut P,
        data: &ProblemData,
        control: SolveControl<'_>,
        reoptimize: bool,
    ) -> (Outcome, Option<Box<dyn std::any::Any + Send>>) {
        let start = Instant::now();
        let mut ctx = Context {
            nlp,
            observer: control.observer,
            app: self.app,
            n: data.n,
            start,
            deadline: control.deadline.map(|d| start + d),
            stop: control.stop,
            panic: None,
            eval_error: None,
            stop_reason: None,
            callback_time: Duration::ZERO,
        };
        let mut buffers = Buffers::new(data.n, data.m);
        let problem = problem_def::<P>(data, control.warm_start, &mut ctx);
        let mut out = buffers.output();
        self.kkt.select();
        // SAFETY: every pointer in `problem` and `out` refers to data that
        // outlives the call; lengths were validated against n, m and nnz.
        let code = unsafe { sys::tm_app_solve(self.app, &problem, reoptimize as i32, &mut out) };
        let status = Status::from_code(code);
        let message = self.message();
        let outcome = Outcome {
            status,
            stop_reason: ctx.stop_reason,
            eval_error: ctx.eval_error.take(),
            message: (!status.is_success() && !message.is_empty()).then_some(message),
            stats: stats(&out, ctx.callback_time, self.kkt),
            iterate: (out.finalized != 0).then(|| buffers.into_iterate(out.objective)),
        };
        (outcome, ctx.panic.take())
    }
}

/// Turns the shim's MUMPS analysis reuse on or off for the whole process (on
/// by default). Ipopt 3.11.9 repeats MUMPS's analysis on every
/// (re-)optimisation; with reuse on, an analysis of a structure that the same
/// MUMPS instance already analysed is skipped. Applies only with
/// `mumps_permuting_scaling 0`, where the analysis does not read values.
pub fn set_mumps_analysis_reuse(enable: bool) {
    let _lock = lock_ipopt();
    // SAFETY: sets a flag in the shim, under the Ipopt lock.
    unsafe { sys::tm_mumps_analysis_reuse(enable as i32) };
}

impl Drop for Solver {
    fn drop(&mut self) {
        let _lock = lock_ipopt();
        // SAFETY: app came from tm_app_create and is freed once.
        unsafe { sys::tm_app_free(self.app) };
    }
}

fn problem_def<P: Nlp + ?Sized>(
    data: &ProblemData,
    warm: Option<&WarmStart>,
    ctx: &mut Context<'_, '_, P>,
) -> sys::TmProblem {
    let (x_scaling, g_scaling, obj_scaling) = match &data.scaling {
        Some(s) => (opt_ptr(&s.variables), opt_ptr(&s.constraints), s.objective),
        None => (std::ptr::null(), std::ptr::null(), 1.0),
    };
    let hess = data.hess.as_ref();
    sys::TmProblem {
        n: data.n as i32,
        m: data.m as i32,
        nnz_jac: data.jac.nnz() as i32,
        nnz_hess: hess.map_or(0, |h| h.nnz() as i32),
        x_l: data.x_l.as_ptr(),
        x_u: data.x_u.as_ptr(),
        g_l: data.g_l.as_ptr(),
        g_u: data.g_u.as_ptr(),
        jac_rows: data.jac.row_ptr(),
        jac_cols: data.jac.col_ptr(),
        hess_rows: hess.map_or(std::ptr::null(), |h| h.row_ptr()),
        hess_cols: hess.map_or(std::ptr::null(), |h| h.col_ptr()),
        x0: warm.map_or(data.x0.as_ptr(), |w| w.x.as_ptr()),
        z_l0: warm.map_or(std::ptr::null(), |w| w.z_l.as_ptr()),
        z_u0: warm.map_or(std::ptr::null(), |w| w.z_u.as_ptr()),
        lambda0: warm.map_or(std::ptr::null(), |w| w.lambda.as_ptr()),
        x_scaling,
        g_scaling,
        obj_scaling,
        eval_f: Some(callbacks::eval_f::<P>),
        eval_grad_f: Some(callbacks::eval_grad_f::<P>),
        eval_g: Some(callbacks::eval_g::<P>),
        eval_jac_g: Some(callbacks::eval_jac_g::<P>),
        eval_h: hess.map(|_| callbacks::eval_h::<P> as _),
        intermediate: Some(callbacks::intermediate::<P>),
        user_data: ctx as *mut Context<'_, '_, P> as *mut std::ffi::c_void,
    }
}

fn opt_ptr(v: &Option<Vec<f64>>) -> *const f64 {
    v.as_ref().map_or(std::ptr::null(), |v| v.as_ptr())
}

struct Buffers {
    x: Vec<f64>,
    g: Vec<f64>,
    lambda: Vec<f64>,
    z_l: Vec<f64>,
    z_u: Vec<f64>,
}

impl Buffers {
    fn new(n: usize, m: usize) -> Self {
        Self {
            x: vec![0.0; n],
            g: vec![0.0; m],
            lambda: vec![0.0; m],
            z_l: vec![0.0; n],
            z_u: vec![0.0; n],
        }
    }

    fn output(&mut self) -> sys::TmSolveOutput {
        // SAFETY: TmSolveOutput is plain data; all-zero is a valid value.
        let mut out: sys::TmSolveOutput = unsafe { std::mem::zeroed() };
        out.x = self.x.as_mut_ptr();
        out.g = self.g.as_mut_ptr();
        out.lambda = self.lambda.as_mut_ptr();
        out.z_l = self.z_l.as_mut_ptr();
        out.z_u = self.z_u.as_mut_ptr();
        out
    }

    fn into_iterate(self, objective: f64) -> Iterate {
        Iterate {
            x: self.x,
            g: self.g,
            lambda: self.lambda,
            z_l: self.z_l,
            z_u: self.z_u,
            objective,
        }
    }
}

fn count(i: i32) -> usize {
    i.max(0) as usize
}

fn stats(out: &sys::TmSolveOutput, callback_time: Duration, kkt: KktSolver) -> SolveStats {
    SolveStats {
        iterations: count(out.iterations),
        cpu_time: seconds(out.cpu_time_s),
        wall_time: seconds(out.wall_time_s),
        dual_infeasibility: out.dual_inf,
        constraint_violation: out.constr_viol,
        complementarity: out.complementarity,
        kkt_error: out.kkt_error,
        evaluations: EvalCounts {
            objective: count(out.n_obj_evals),
            gradient: count(out.n_grad_evals),
            constraints: count(out.n_con_evals),
            jacobian: count(out.n_jac_evals),
            hessian: count(out.n_hess_evals),
        },
        timings: Timings {
            total: seconds(out.t_overall_s),
            symbolic_factorization: seconds(out.t_symbolic_s),
            numeric_factorization: seconds(out.t_factorization_s),
            back_solve: seconds(out.t_backsolve_s),
            pd_system: seconds(out.t_pd_system_s),
            function_evaluations: seconds(out.t_func_evals_s),
            callbacks: callback_time,
            mumps_analysis: seconds(out.t_mumps_analysis_s),
            mumps_factorization: seconds(out.t_mumps_factorization_s),
            mumps_solve: seconds(out.t_mumps_solve_s),
        },
        reoptimized: out.reoptimized != 0,
        fresh_reason: None,
        overridden_options: Vec::new(),
        mumps_analyses: count(out.mumps_analyses),
        mumps_analyses_reused: count(out.mumps_analyses_reused),
        mumps_factorizations: count(out.mumps_factorizations),
        mumps_solves: count(out.mumps_solves),
        kkt: KktStats {
            solver: kkt,
            analyses: count(out.kkt_analyses),
            analyses_reused: count(out.kkt_analyses_reused),
            factorizations: count(out.kkt_factorizations),
            solves: count(out.kkt_solves),
            fallback_pivot: count(out.kkt_fallback_pivot),
            fallback_refinement: count(out.kkt_fallback_refinement),
            fallback_quality: count(out.kkt_fallback_quality),
            inertia_mismatches: count(out.kkt_inertia_mismatch),
            analysis_time: seconds(out.t_kkt_analysis_s),
            factorization_time: seconds(out.t_kkt_factorization_s),
            solve_time: seconds(out.t_kkt_solve_s),
        },
    }
}

struct Outcome {
    status: Status,
    stop_reason: Option<crate::error::StopReason>,
    eval_error: Option<crate::error::EvalError>,
    message: Option<String>,
    stats: SolveStats,
    iterate: Option<Iterate>,
}

impl Outcome {
    fn into_result(self) -> Result<Solution, SolveError> {
        match self.iterate {
            Some(iterate) if self.status.is_success() => Ok(Solution {
                status: self.status,
                iterate,
                stats: self.stats,
            }),
            last_iterate => Err(SolveError::Failed(Box::new(FailedSolve {
                status: self.status,
                stop_reason: self.stop_reason,
                eval_error: self.eval_error,
                message: self.message,
                last_iterate,
                stats: self.stats,
            }))),
        }
    }
}
