/* C interface to a persistent Ipopt 3.11 application.
 *
 * The 3.11 C interface (IpStdCInterface.h) creates a fresh IpoptApplication
 * per solve, so it cannot re-optimise (keeping MUMPS's symbolic analysis),
 * report iteration counts or expose the current iterate. This shim keeps one
 * application and one TNLP alive between solves and reuses the callback types
 * of IpStdCInterface.h. All indices are 0-based. Nothing here validates
 * input: the Rust layer does that before calling. */
#ifndef TM_IPOPT_SHIM_H
#define TM_IPOPT_SHIM_H

#include "IpStdCInterface.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct TmIpoptApp TmIpoptApp;

/* Problem data for one solve; arrays are read during tm_app_solve only. */
typedef struct TmProblem {
  Index n;
  Index m;
  Index nnz_jac;
  Index nnz_hess; /* 0 with eval_h == NULL means limited-memory Hessian */
  const Number* x_l;
  const Number* x_u;
  const Number* g_l;
  const Number* g_u;
  const Index* jac_rows;
  const Index* jac_cols;
  const Index* hess_rows;
  const Index* hess_cols;
  /* Starting point; z_l, z_u, lambda may be NULL (cold start). */
  const Number* x0;
  const Number* z_l0;
  const Number* z_u0;
  const Number* lambda0;
  /* User scaling (used with nlp_scaling_method=user-scaling); NULL = none. */
  const Number* x_scaling;
  const Number* g_scaling;
  Number obj_scaling;
  Eval_F_CB eval_f;
  Eval_Grad_F_CB eval_grad_f;
  Eval_G_CB eval_g;
  /* Called with iRow = jCol = NULL: values only, structure is above. */
  Eval_Jac_G_CB eval_jac_g;
  Eval_H_CB eval_h; /* may be NULL */
  Intermediate_CB intermediate; /* may be NULL */
  UserDataPtr user_data;
} TmProblem;

/* Output buffers (caller-owned, sized n, m) and statistics of one solve. */
typedef struct TmSolveOutput {
  Number* x;
  Number* g;
  Number* lambda;
  Number* z_l;
  Number* z_u;
  Number objective;
  Int status;          /* ApplicationReturnStatus */
  Int finalized;       /* 1 if finalize_solution filled the buffers */
  Index iterations;
  Number cpu_time_s;
  Number wall_time_s;
  Number dual_inf;
  Number constr_viol;
  Number complementarity;
  Number kkt_error;   /* NaN (with the three above) when Ipopt kept no statistics */
  Index n_obj_evals, n_grad_evals, n_con_evals, n_jac_evals, n_hess_evals;
  /* Ipopt's timers (wall clock, seconds). */
  Number t_overall_s;
  Number t_symbolic_s;
  Number t_factorization_s;
  Number t_backsolve_s;
  Number t_pd_system_s;
  Number t_func_evals_s;
  Int reoptimized;     /* 1 if ReOptimizeTNLP was used */
  Int mumps_analyses;        /* MUMPS analyses (job 1) run in this solve */
  Int mumps_analyses_reused; /* ... and skipped because unchanged */
  Int mumps_factorizations;  /* numeric factorisations (job 2) */
  Int mumps_solves;          /* solves with the factors (job 3) */
  /* Wall time inside MUMPS per phase (Ipopt's own factorisation timer reads
   * zero for MUMPS in 3.11). */
  Number t_mumps_analysis_s;
  Number t_mumps_factorization_s;
  Number t_mumps_solve_s;
  /* Native KKT solver (tm_kkt_use): calls answered by it, reused analyses,
   * and the factorisations handed to MUMPS instead, by reason. */
  Int kkt_analyses;
  Int kkt_analyses_reused;
  Int kkt_factorizations;
  Int kkt_solves;
  Int kkt_fallback_pivot;      /* a pivot lost to cancellation (or not finite) */
  Int kkt_fallback_refinement; /* a solve's refinement did not converge */
  Int kkt_fallback_quality;    /* Ipopt raised the pivot tolerance */
  Int kkt_inertia_mismatch;    /* refinement fallbacks where MUMPS's inertia
                                  differed from the one already reported */
  Number t_kkt_analysis_s;
  Number t_kkt_factorization_s;
  Number t_kkt_solve_s;
} TmSolveOutput;

TmIpoptApp* tm_app_create(void);
void tm_app_free(TmIpoptApp* app);

/* Each returns 1 if Ipopt accepted the option (name, type and range). Ipopt's
 * reason for a rejection is kept for tm_app_message, not printed. */
Bool tm_app_set_str(TmIpoptApp* app, const char* name, const char* value);
Bool tm_app_set_num(TmIpoptApp* app, const char* name, Number value);
Bool tm_app_set_int(TmIpoptApp* app, const char* name, Int value);

/* Ipopt's error messages (J_ERROR) from the last set or solve call; valid
 * until the next call on this app. Empty when there were none. */
const char* tm_app_message(const TmIpoptApp* app);

/* Registered type of an option: 1 number, 2 integer, 3 string, 0 unknown name. */
Int tm_app_option_type(TmIpoptApp* app, const char* name);

/* Solve. With reoptimize = 1 the previous structure (n, m, patterns) must be
 * identical; the shim then calls ReOptimizeTNLP with
 * warm_start_same_structure=yes. Returns the ApplicationReturnStatus. */
Int tm_app_solve(TmIpoptApp* app, const TmProblem* problem, Bool reoptimize,
                 TmSolveOutput* out);

/* Inside the intermediate callback only: copies the current primal iterate
 * (length n, user ordering, fixed variables included) into x. Returns 0 when
 * it is unavailable (restoration phase, or outside a callback). */
Bool tm_app_current_x(TmIpoptApp* app, Number* x);

/* MUMPS analysis reuse (see the shim): on by default; counts are totals
 * since the process started. Call under the Ipopt lock. */
void tm_mumps_analysis_reuse(Bool enable);
void tm_mumps_analysis_counts(long* performed, long* reused);

/* A KKT solver that answers Ipopt's MUMPS calls (analysis, factorisation,
 * solve) in place of MUMPS. Matrices are MUMPS's: n, nz 1-based triangle
 * triplets with duplicates to be summed.
 *   analyse: a handle, or NULL if it cannot (MUMPS is used instead);
 *            a holds the values at analysis time.
 *   factor:  0 and *negevals = number of negative eigenvalues, or nonzero
 *            when it does not trust the factorisation (MUMPS factorises);
 *   solve:   solves in place; 0, or nonzero when refinement did not converge
 *            (MUMPS factorises and solves the original rhs);
 *   release: frees the handle. */
typedef struct TmKktBackend {
  void* (*analyse)(int n, int nz, const int* irn, const int* jcn, const double* a);
  int (*factor)(void* handle, int nz, const double* a, int* negevals);
  int (*solve)(void* handle, double* rhs);
  void (*release)(void* handle);
} TmKktBackend;

/* Selects the KKT solver of the following solves (the table is copied);
 * NULL selects MUMPS, the default. Call under the Ipopt lock. */
void tm_kkt_use(const TmKktBackend* backend);

/* Which level-1 BLAS kernels serve Ipopt and MUMPS (tm_blas.cpp): the shim's
 * idamax_/dcopy_/dscal_, or libblas's own under TM_BLAS=reference. */
const char* tm_blas_kernels(void);

#ifdef __cplusplus
}
#endif

#endif
