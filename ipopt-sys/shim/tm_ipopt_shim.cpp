// Persistent Ipopt 3.11 application behind a C interface (see tm_ipopt_shim.h).
#include "tm_ipopt_shim.h"

#include <cstring>
#include <exception>

#include "IpIpoptApplication.hpp"
#include "IpIpoptCalculatedQuantities.hpp"
#include "IpIpoptData.hpp"
#include "IpOrigIpoptNLP.hpp"
#include "IpSolveStatistics.hpp"
#include "IpTNLP.hpp"
#include "IpTNLPAdapter.hpp"

// Class names only: the status enums exist both globally (C header) and in
// namespace Ipopt, so enum values are always written qualified.
using Ipopt::GetRawPtr;
using Ipopt::IpoptApplication;
using Ipopt::IpoptCalculatedQuantities;
using Ipopt::IpoptData;
using Ipopt::IpoptNLP;
using Ipopt::IsValid;
using Ipopt::OrigIpoptNLP;
using Ipopt::SmartPtr;
using Ipopt::SolverReturn;
using Ipopt::SolveStatistics;
using Ipopt::TimedTask;
using Ipopt::TimingStatistics;
using Ipopt::TNLP;
using Ipopt::TNLPAdapter;

namespace {

void copy_or_zero(Number* dst, const Number* src, Index len) {
  if (dst == NULL || len <= 0) return;
  if (src != NULL) {
    std::memcpy(dst, src, sizeof(Number) * static_cast<size_t>(len));
  } else {
    std::memset(dst, 0, sizeof(Number) * static_cast<size_t>(len));
  }
}

// Forwards every TNLP call to the C callbacks of the current TmProblem.
class ShimTnlp : public TNLP {
 public:
  const TmProblem* problem = NULL;
  TmSolveOutput* out = NULL;
  IpoptData* iter_data = NULL;
  IpoptCalculatedQuantities* iter_cq = NULL;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) {
    n = problem->n;
    m = problem->m;
    nnz_jac_g = problem->nnz_jac;
    nnz_h_lag = problem->nnz_hess;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m,
                       Number* g_l, Number* g_u) {
    copy_or_zero(x_l, problem->x_l, n);
    copy_or_zero(x_u, problem->x_u, n);
    copy_or_zero(g_l, problem->g_l, m);
    copy_or_zero(g_u, problem->g_u, m);
    return true;
  }

  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling,
                              Index n, Number* x_scaling, bool& use_g_scaling,
                              Index m, Number* g_scaling) {
    obj_scaling = problem->obj_scaling;
    use_x_scaling = problem->x_scaling != NULL;
    use_g_scaling = problem->g_scaling != NULL;
    if (use_x_scaling) copy_or_zero(x_scaling, problem->x_scaling, n);
    if (use_g_scaling) copy_or_zero(g_scaling, problem->g_scaling, m);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z,
                          Number* z_l, Number* z_u, Index m, bool init_lambda,
                          Number* lambda) {
    if (init_x) copy_or_zero(x, problem->x0, n);
    if (init_z) {
      if (problem->z_l0 == NULL || problem->z_u0 == NULL) return false;
      copy_or_zero(z_l, problem->z_l0, n);
      copy_or_zero(z_u, problem->z_u0, n);
    }
    if (init_lambda) {
      if (problem->lambda0 == NULL) return false;
      copy_or_zero(lambda, problem->lambda0, m);
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& obj_value) {
    return problem->eval_f(n, const_cast<Number*>(x), new_x, &obj_value,
                           problem->user_data) != 0;
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) {
    return problem->eval_grad_f(n, const_cast<Number*>(x), new_x, grad_f,
                                problem->user_data) != 0;
  }

  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) {
    return problem->eval_g(n, const_cast<Number*>(x), new_x, m, g,
                           problem->user_data) != 0;
  }

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m,
                  Index nele_jac, Index* i_row, Index* j_col, Number* values) {
    if (values == NULL) {
      copy_index(i_row, problem->jac_rows, nele_jac);
      copy_index(j_col, problem->jac_cols, nele_jac);
      return true;
    }
    return problem->eval_jac_g(n, const_cast<Number*>(x), new_x, m, nele_jac,
                               NULL, NULL, values, problem->user_data) != 0;
  }

  bool eval_h(Index n, const Number* x, bool new_x, Number obj_factor,
              Index m, const Number* lambda, bool new_lambda, Index nele_hess,
              Index* i_row, Index* j_col, Number* values) {
    if (problem->eval_h == NULL) return false;
    if (values == NULL) {
      copy_index(i_row, problem->hess_rows, nele_hess);
      copy_index(j_col, problem->hess_cols, nele_hess);
      return true;
    }
    return problem->eval_h(n, const_cast<Number*>(x), new_x, obj_factor, m,
                           const_cast<Number*>(lambda), new_lambda, nele_hess,
                           NULL, NULL, values, problem->user_data) != 0;
  }

  void finalize_solution(SolverReturn, Index n, const Number* x,
                         const Number* z_l, const Number* z_u, Index m,
                         const Number* g, const Number* lambda,
                         Number obj_value, const IpoptData*,
                         IpoptCalculatedQuantities*) {
    copy_or_zero(out->x, x, n);
    copy_or_zero(out->z_l, z_l, n);
    copy_or_zero(out->z_u, z_u, n);
    copy_or_zero(out->g, g, m);
    copy_or_zero(out->lambda, lambda, m);
    out->objective = obj_value;
    out->finalized = 1;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj_value,
                             Number inf_pr, Number inf_du, Number mu,
                             Number d_norm, Number regularization_size,
                             Number alpha_du, Number alpha_pr, Index ls_trials,
                             const IpoptData* ip_data,
                             IpoptCalculatedQuantities* ip_cq) {
    if (problem->intermediate == NULL) return true;
    iter_data = const_cast<IpoptData*>(ip_data);
    iter_cq = ip_cq;
    Bool keep_going = problem->intermediate(
        static_cast<Index>(mode), iter, obj_value, inf_pr, inf_du, mu, d_norm,
        regularization_size, alpha_du, alpha_pr, ls_trials,
        problem->user_data);
    iter_data = NULL;
    iter_cq = NULL;
    return keep_going != 0;
  }

 private:
  static void copy_index(Index* dst, const Index* src, Index len) {
    if (dst != NULL && src != NULL && len > 0)
      std::memcpy(dst, src, sizeof(Index) * static_cast<size_t>(len));
  }
};

Number wall(const TimedTask& task) { return task.TotalWallclockTime(); }

void read_statistics(IpoptApplication& app, TmSolveOutput* out) {
  SmartPtr<SolveStatistics> stats = app.Statistics();
  if (IsValid(stats)) {
    out->iterations = stats->IterationCount();
    out->cpu_time_s = stats->TotalCpuTime();
    out->wall_time_s = stats->TotalWallclockTime();
    stats->Infeasibilities(out->dual_inf, out->constr_viol,
                           out->complementarity, out->kkt_error);
    stats->NumberOfEvaluations(out->n_obj_evals, out->n_con_evals,
                               out->n_grad_evals, out->n_jac_evals,
                               out->n_hess_evals);
  }
  SmartPtr<IpoptData> data = app.IpoptDataObject();
  if (IsValid(data)) {
    TimingStatistics& t = data->TimingStats();
    out->t_overall_s = wall(t.OverallAlgorithm());
    out->t_symbolic_s = wall(t.LinearSystemSymbolicFactorization());
    out->t_factorization_s = wall(t.LinearSystemFactorization());
    out->t_backsolve_s = wall(t.LinearSystemBackSolve());
    out->t_pd_system_s = wall(t.PDSystemSolverTotal());
  }
  SmartPtr<IpoptNLP> nlp = app.IpoptNLPObject();
  OrigIpoptNLP* orig = dynamic_cast<OrigIpoptNLP*>(GetRawPtr(nlp));
  if (orig != NULL) out->t_func_evals_s = orig->TotalFunctionEvaluationWallclockTime();
}

}  // namespace

struct TmIpoptApp {
  SmartPtr<IpoptApplication> app;
  SmartPtr<ShimTnlp> tnlp;
  bool initialized = false;
};

extern "C" {

TmIpoptApp* tm_app_create(void) {
  try {
    TmIpoptApp* handle = new TmIpoptApp();
    handle->app = new IpoptApplication();
    handle->tnlp = new ShimTnlp();
    return handle;
  } catch (...) {
    return NULL;
  }
}

void tm_app_free(TmIpoptApp* app) {
  try {
    delete app;
  } catch (...) {
  }
}

Bool tm_app_set_str(TmIpoptApp* app, const char* name, const char* value) {
  try {
    app->initialized = false;
    return app->app->Options()->SetStringValue(name, value) ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

Bool tm_app_set_num(TmIpoptApp* app, const char* name, Number value) {
  try {
    app->initialized = false;
    return app->app->Options()->SetNumericValue(name, value) ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

Bool tm_app_set_int(TmIpoptApp* app, const char* name, Int value) {
  try {
    app->initialized = false;
    return app->app->Options()->SetIntegerValue(name, value) ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

Int tm_app_solve(TmIpoptApp* app, const TmProblem* problem, Bool reoptimize,
                 TmSolveOutput* out) {
  try {
    out->finalized = 0;
    out->reoptimized = 0;
    app->tnlp->problem = problem;
    app->tnlp->out = out;
    // Initialize re-reads print level and output file; an empty file name
    // means a stray ipopt.opt in the working directory is never read.
    if (!app->initialized) {
      Ipopt::ApplicationReturnStatus init = app->app->Initialize("");
      if (init != Ipopt::Solve_Succeeded) return static_cast<Int>(init);
      app->initialized = true;
    }
    Ipopt::ApplicationReturnStatus status;
    SmartPtr<TNLP> tnlp = GetRawPtr(app->tnlp);
    if (reoptimize) {
      app->app->Options()->SetStringValue("warm_start_same_structure", "yes");
      status = app->app->ReOptimizeTNLP(tnlp);
      out->reoptimized = 1;
    } else {
      app->app->Options()->SetStringValue("warm_start_same_structure", "no");
      status = app->app->OptimizeTNLP(tnlp);
    }
    read_statistics(*app->app, out);
    out->status = static_cast<Int>(status);
    app->tnlp->problem = NULL;
    app->tnlp->out = NULL;
    return out->status;
  } catch (...) {
    out->status = static_cast<Int>(Ipopt::NonIpopt_Exception_Thrown);
    return out->status;
  }
}

Bool tm_app_current_x(TmIpoptApp* app, Number* x) {
  try {
    ShimTnlp& tnlp = *app->tnlp;
    if (tnlp.iter_data == NULL || tnlp.iter_cq == NULL) return 0;
    OrigIpoptNLP* orig =
        dynamic_cast<OrigIpoptNLP*>(GetRawPtr(tnlp.iter_cq->GetIpoptNLP()));
    if (orig == NULL) return 0;  // restoration phase: iterate is compound
    TNLPAdapter* adapter = dynamic_cast<TNLPAdapter*>(GetRawPtr(orig->nlp()));
    if (adapter == NULL) return 0;
    adapter->ResortX(*tnlp.iter_data->curr()->x(), x);
    return 1;
  } catch (...) {
    return 0;
  }
}

}  // extern "C"
