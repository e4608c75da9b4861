// Persistent Ipopt 3.11 application behind a C interface (see tm_ipopt_shim.h).
#include "tm_ipopt_shim.h"

#include <dlfcn.h>
#include <stdint.h>
#include <sys/resource.h>

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <exception>
#include <limits>
#include <string>
#include <vector>

#include "dmumps_c.h"

#include "IpIpoptApplication.hpp"
#include "IpIpoptCalculatedQuantities.hpp"
#include "IpIpoptData.hpp"
#include "IpJournalist.hpp"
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
using Ipopt::Journal;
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

// Keeps Ipopt's error messages (J_ERROR and above) so that the Rust layer can
// return them instead of Ipopt printing them.
class CaptureJournal : public Journal {
 public:
  std::string text;
  CaptureJournal() : Journal("tm_capture", Ipopt::J_ERROR) {}

 protected:
  void PrintImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* str) {
    text += str;
  }
  void PrintfImpl(Ipopt::EJournalCategory, Ipopt::EJournalLevel, const char* format,
                  va_list ap) {
    char buffer[1024];
    vsnprintf(buffer, sizeof buffer, format, ap);
    text += buffer;
  }
  void FlushBufferImpl() {}
};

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

// Ipopt creates its SolveStatistics only when the algorithm returns normally;
// after an exception (invalid number, evaluation error) the counts come from
// the iterate data and the NLP instead, and the infeasibilities are unknown.
void read_fallback_statistics(IpoptApplication& app, TmSolveOutput* out) {
  const Number unknown = std::numeric_limits<Number>::quiet_NaN();
  out->dual_inf = out->constr_viol = out->complementarity = out->kkt_error = unknown;
  SmartPtr<IpoptData> data = app.IpoptDataObject();
  if (IsValid(data)) out->iterations = data->iter_count();
  SmartPtr<IpoptNLP> nlp = app.IpoptNLPObject();
  OrigIpoptNLP* orig = dynamic_cast<OrigIpoptNLP*>(GetRawPtr(nlp));
  if (orig == NULL) return;
  out->n_obj_evals = orig->f_evals();
  out->n_grad_evals = orig->grad_f_evals();
  out->n_con_evals = orig->c_evals() + orig->d_evals();
  out->n_jac_evals = orig->jac_c_evals() + orig->jac_d_evals();
  out->n_hess_evals = orig->h_evals();
}

// Statuses returned before the algorithm starts: Ipopt's data then holds no count of
// this solve (3.11 leaves IpoptData's iteration counter uninitialised, or stale).
bool algorithm_ran(Ipopt::ApplicationReturnStatus status) {
  return status != Ipopt::Invalid_Option && status != Ipopt::Invalid_Problem_Definition &&
         status != Ipopt::Not_Enough_Degrees_Of_Freedom;
}

void read_statistics(IpoptApplication& app, Ipopt::ApplicationReturnStatus status,
                     TmSolveOutput* out) {
  if (!algorithm_ran(status)) {
    const Number unknown = std::numeric_limits<Number>::quiet_NaN();
    out->dual_inf = out->constr_viol = out->complementarity = out->kkt_error = unknown;
    return;
  }
  SmartPtr<SolveStatistics> stats = app.Statistics();
  if (!IsValid(stats)) {
    read_fallback_statistics(app, out);
  } else {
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


// ---------------------------------------------------------------------------
// MUMPS analysis reuse.
//
// Ipopt 3.11.9's MumpsSolverInterface::InitializeImpl forgets its symbolic
// factorisation on every Optimize/ReOptimize, so even ReOptimizeTNLP with
// warm_start_same_structure repeats MUMPS's analysis (15 ms with SCOTCH at
// N = 160). This definition of dmumps_c interposes Ipopt's calls (the
// executable's symbol wins over libdmumps's) and skips an analysis (job 1)
// when the same MUMPS instance already analysed an identical structure with
// identical controls. It only does so with ICNTL(6) = 0 (no MC64 permutation,
// i.e. mumps_permuting_scaling 0): otherwise the analysis depends on values.
namespace {

typedef void (*DmumpsFn)(DMUMPS_STRUC_C*);

struct AnalysisRecord {
  DMUMPS_STRUC_C* id;
  uint64_t key;
};

std::vector<AnalysisRecord> g_analysed;
bool g_reuse_enabled = true;
long g_analyses = 0;
long g_reused = 0;
long g_factorizations = 0;
long g_solves = 0;
double g_analysis_s = 0.0;
double g_factorization_s = 0.0;
double g_solve_s = 0.0;

double monotonic_s() {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Counts and times one MUMPS call by phase (jobs 4-6 combine phases; Ipopt
// 3.11 uses 1, 2 and 3 only, so a combined job is timed as its first phase).
void account(MUMPS_INT job, double seconds) {
  if (job == 1 || job == 4 || job == 6) {
    ++g_analyses;
    g_analysis_s += seconds;
  } else if (job == 2 || job == 5) {
    ++g_factorizations;
    g_factorization_s += seconds;
  } else if (job == 3) {
    ++g_solves;
    g_solve_s += seconds;
  }
}

DmumpsFn real_dmumps() {
  static DmumpsFn fn = reinterpret_cast<DmumpsFn>(dlsym(RTLD_NEXT, "dmumps_c"));
  return fn;
}

uint64_t fnv1a(uint64_t h, const void* data, size_t bytes) {
  const unsigned char* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) {
    h ^= p[i];
    h *= 1099511628211ULL;
  }
  return h;
}

uint64_t analysis_key(const DMUMPS_STRUC_C* id) {
  uint64_t h = 1469598103934665603ULL;
  h = fnv1a(h, &id->sym, sizeof id->sym);
  h = fnv1a(h, &id->n, sizeof id->n);
  h = fnv1a(h, &id->nz, sizeof id->nz);
  h = fnv1a(h, &id->nnz, sizeof id->nnz);
  h = fnv1a(h, id->icntl, sizeof id->icntl);
  size_t count = id->nnz > 0 ? static_cast<size_t>(id->nnz) : static_cast<size_t>(id->nz);
  h = fnv1a(h, id->irn, count * sizeof(MUMPS_INT));
  h = fnv1a(h, id->jcn, count * sizeof(MUMPS_INT));
  return h;
}

AnalysisRecord* find_record(DMUMPS_STRUC_C* id) {
  for (size_t i = 0; i < g_analysed.size(); ++i)
    if (g_analysed[i].id == id) return &g_analysed[i];
  return NULL;
}

void forget(DMUMPS_STRUC_C* id) {
  for (size_t i = 0; i < g_analysed.size(); ++i) {
    if (g_analysed[i].id == id) {
      g_analysed[i] = g_analysed.back();
      g_analysed.pop_back();
      return;
    }
  }
}

// Reproducible orderings. Debian's SCOTCH 7 orders with a pool of threads, so
// the same KKT matrix got a different ordering (and different round-off) in
// every process; and its random generator carries state from one analysis to
// the next, so a solve's bits depended on the solves before it. Hence one
// SCOTCH thread (set before main, while the process has no other thread, and
// only if the user has not chosen a number) and a re-seed before each
// analysis. Looked up at run time: SCOTCH is MUMPS's dependency, not ours.
__attribute__((constructor)) void single_threaded_ordering() {
  setenv("SCOTCH_PTHREAD_NUMBER", "1", 0);
}

typedef void (*ScotchSeedFn)(long);
typedef void (*ScotchResetFn)(void);

void reset_ordering_seed() {
  static ScotchSeedFn seed =
      reinterpret_cast<ScotchSeedFn>(dlsym(RTLD_DEFAULT, "SCOTCH_randomSeed"));
  static ScotchResetFn reset =
      reinterpret_cast<ScotchResetFn>(dlsym(RTLD_DEFAULT, "SCOTCH_randomReset"));
  if (seed != NULL) seed(1);
  if (reset != NULL) reset();
}

// KKT dump (TM_KKT_DUMP=DIR): each numeric factorisation MUMPS receives is
// written to DIR/kkt-NNNN.txt with MUMPS's verdict and the first right-hand
// side solved with it, for the fixtures of the native KKT solver; so is the
// matrix of each native analysis (its verdict fields are then 0 0). Format:
//   n nz info1 negevals
//   nz lines "row col value" (1-based, as Ipopt passes them, duplicates kept)
//   "rhs" then n values, "sol" then n values (absent if no solve followed)
FILE* g_dump_pending = NULL;  // factorisation written, waiting for its rhs
long g_dump_count = 0;

const char* dump_dir() {
  static const char* dir = getenv("TM_KKT_DUMP");
  return (dir != NULL && dir[0] != '\0') ? dir : NULL;
}

void dump_factorization(const DMUMPS_STRUC_C* id, int info1, int negevals) {
  const char* dir = dump_dir();
  if (dir == NULL) return;
  if (g_dump_pending != NULL) fclose(g_dump_pending);
  char path[4096];
  snprintf(path, sizeof path, "%s/kkt-%04ld.txt", dir, g_dump_count++);
  FILE* f = fopen(path, "w");
  g_dump_pending = f;
  if (f == NULL) return;
  fprintf(f, "%d %d %d %d\n", id->n, id->nz, info1, negevals);
  for (MUMPS_INT k = 0; k < id->nz; ++k)
    fprintf(f, "%d %d %.17g\n", id->irn[k], id->jcn[k], id->a[k]);
}

void dump_vector(const char* label, const double* v, MUMPS_INT n) {
  if (g_dump_pending == NULL) return;
  fprintf(g_dump_pending, "%s\n", label);
  for (MUMPS_INT i = 0; i < n; ++i) fprintf(g_dump_pending, "%.17g\n", v[i]);
}

void dump_finish() {
  if (g_dump_pending == NULL) return;
  fclose(g_dump_pending);
  g_dump_pending = NULL;
}

bool reusable(const DMUMPS_STRUC_C* id) {
  return g_reuse_enabled && id->job == 1 && id->icntl[5] == 0 && id->irn != NULL &&
         id->jcn != NULL && (id->nz > 0 || id->nnz > 0);
}

// MUMPS itself, with the analysis reuse, seeding, timing and dump.
void mumps_call(DMUMPS_STRUC_C* id) {
  DmumpsFn real = real_dmumps();
  if (real == NULL) return;  // cannot happen: libipopt links libdmumps
  uint64_t key = 0;
  if (reusable(id)) {
    key = analysis_key(id);
    AnalysisRecord* rec = find_record(id);
    if (rec != NULL && rec->key == key) {
      id->info[0] = 0;
      id->infog[0] = 0;
      ++g_reused;
      return;
    }
  }
  const MUMPS_INT job = id->job;
  if (job != 2 && job != 3) forget(id);  // init, end, or an analysis about to run
  if (job == 1 || job == 4 || job == 6) reset_ordering_seed();
  const bool dumping = dump_dir() != NULL;
  if (dumping && job == 3) dump_vector("rhs", id->rhs, id->n);
  const double started = monotonic_s();
  real(id);
  account(job, monotonic_s() - started);
  if (dumping && job == 2) dump_factorization(id, id->info[0], id->infog[11]);
  if (dumping && job == 3) {
    dump_vector("sol", id->rhs, id->n);
    dump_finish();
  }
  if (job == 1) {
    if (key != 0 && id->info[0] >= 0) {
      AnalysisRecord rec = {id, key};
      g_analysed.push_back(rec);
    }
  }
}


// ---------------------------------------------------------------------------
// Native KKT solver (tm_kkt_use). Per MUMPS instance: the native analysis of
// the current structure, whether MUMPS's own analysis is current (it is run
// lazily, only when a factorisation falls back), and who owns the current
// factors. Ipopt 3.11's MUMPS interface reads INFO(1), INFOG(1) and INFOG(12)
// (negative pivots) after job 2, INFO(1) after jobs 1 and 3; those are set.
struct NativeState {
  DMUMPS_STRUC_C* id;
  void* handle;
  // The analysed structure (compared whole at every job 1: a memcmp of
  // 2 × nz ints is exact and about 20× cheaper than hashing them bytewise).
  MUMPS_INT n, nz;
  std::vector<MUMPS_INT> irn, jcn;
  bool mumps_current;
  bool native_factors;
  int negevals;
  double pivtol;
  std::vector<double> rhs;
  void (*release_fn)(void*);
};

bool g_have_backend = false;
TmKktBackend g_backend;
std::vector<NativeState*> g_native;
long g_kkt_analyses = 0, g_kkt_reused = 0, g_kkt_factorizations = 0, g_kkt_solves = 0;
long g_kkt_fb_pivot = 0, g_kkt_fb_refinement = 0, g_kkt_fb_quality = 0, g_kkt_mismatch = 0;
double g_kkt_analysis_s = 0.0, g_kkt_factorization_s = 0.0, g_kkt_solve_s = 0.0;

NativeState* find_native(DMUMPS_STRUC_C* id) {
  for (size_t i = 0; i < g_native.size(); ++i)
    if (g_native[i]->id == id) return g_native[i];
  return NULL;
}

NativeState* native_for(DMUMPS_STRUC_C* id) {
  NativeState* st = find_native(id);
  if (st != NULL) return st;
  st = new NativeState();
  st->id = id;
  st->handle = NULL;
  st->n = 0;
  st->nz = 0;
  st->mumps_current = false;
  st->native_factors = false;
  st->negevals = 0;
  st->pivtol = 0.0;
  st->release_fn = NULL;
  g_native.push_back(st);
  return st;
}

// Frees the native analysis; its release function is the one that made it.
void drop_native_analysis(NativeState* st) {
  if (st->handle != NULL && st->release_fn != NULL) st->release_fn(st->handle);
  st->handle = NULL;
  st->native_factors = false;
}

void erase_native(DMUMPS_STRUC_C* id) {
  for (size_t i = 0; i < g_native.size(); ++i) {
    if (g_native[i]->id == id) {
      drop_native_analysis(g_native[i]);
      delete g_native[i];
      g_native[i] = g_native.back();
      g_native.pop_back();
      return;
    }
  }
}

bool native_eligible(const DMUMPS_STRUC_C* id) {
  return g_have_backend && id->sym == 2 && id->icntl[23] == 0 && id->n > 0 && id->nz > 0 &&
         id->irn != NULL && id->jcn != NULL && id->a != NULL;
}

void report_ok(DMUMPS_STRUC_C* id) {
  id->info[0] = 0;
  id->infog[0] = 0;
}

// Runs one MUMPS job on id, leaving id->job as it was.
void mumps_job(DMUMPS_STRUC_C* id, MUMPS_INT job) {
  const MUMPS_INT saved = id->job;
  id->job = job;
  mumps_call(id);
  id->job = saved;
}

// MUMPS's analysis of the current structure, if it has not run yet; false
// (INFO(1) set by MUMPS) if it failed.
bool ensure_mumps_analysis(NativeState* st) {
  if (st->mumps_current) return true;
  mumps_job(st->id, 1);
  st->mumps_current = st->id->info[0] >= 0;
  return st->mumps_current;
}

// Whether st's native analysis is of id's current structure.
bool same_structure(const NativeState* st, const DMUMPS_STRUC_C* id) {
  if (st->handle == NULL || st->n != id->n || st->nz != id->nz) return false;
  const size_t bytes = static_cast<size_t>(id->nz) * sizeof(MUMPS_INT);
  return std::memcmp(&st->irn[0], id->irn, bytes) == 0 &&
         std::memcmp(&st->jcn[0], id->jcn, bytes) == 0;
}

bool native_analyse(DMUMPS_STRUC_C* id) {
  NativeState* st = native_for(id);
  st->native_factors = false;
  if (same_structure(st, id)) {
    ++g_kkt_reused;
    report_ok(id);
    return true;
  }
  drop_native_analysis(st);
  st->mumps_current = false;
  if (dump_dir() != NULL) {
    dump_factorization(id, 0, 0);  // the values the native analysis orders by
    dump_finish();
  }
  const double started = monotonic_s();
  st->handle = g_backend.analyse(id->n, id->nz, id->irn, id->jcn, id->a);
  g_kkt_analysis_s += monotonic_s() - started;
  if (st->handle == NULL) return false;
  ++g_kkt_analyses;
  st->release_fn = g_backend.release;
  st->n = id->n;
  st->nz = id->nz;
  st->irn.assign(id->irn, id->irn + id->nz);
  st->jcn.assign(id->jcn, id->jcn + id->nz);
  st->pivtol = id->cntl[0];
  st->rhs.assign(static_cast<size_t>(id->n), 0.0);
  report_ok(id);
  return true;
}

void native_factor(NativeState* st) {
  DMUMPS_STRUC_C* id = st->id;
  st->native_factors = false;
  if (id->cntl[0] > st->pivtol) {
    ++g_kkt_fb_quality;  // Ipopt asked for more accuracy: MUMPS's pivoting
  } else {
    int neg = 0;
    const double started = monotonic_s();
    const int code = g_backend.factor(st->handle, id->nz, id->a, &neg);
    g_kkt_factorization_s += monotonic_s() - started;
    if (code == 0) {
      ++g_kkt_factorizations;
      st->native_factors = true;
      st->negevals = neg;
      report_ok(id);
      id->infog[11] = neg;
      return;
    }
    ++g_kkt_fb_pivot;
  }
  if (!ensure_mumps_analysis(st)) return;
  mumps_call(id);
}

void native_solve(NativeState* st) {
  DMUMPS_STRUC_C* id = st->id;
  const size_t n = static_cast<size_t>(id->n);
  std::memcpy(&st->rhs[0], id->rhs, n * sizeof(double));
  const double started = monotonic_s();
  const int code = g_backend.solve(st->handle, id->rhs);
  g_kkt_solve_s += monotonic_s() - started;
  ++g_kkt_solves;
  if (code == 0) {
    report_ok(id);
    return;
  }
  // Refinement did not converge: MUMPS factorises this matrix and solves the
  // original right-hand side; so does every later solve with these factors.
  ++g_kkt_fb_refinement;
  std::memcpy(id->rhs, &st->rhs[0], n * sizeof(double));
  st->native_factors = false;
  if (!ensure_mumps_analysis(st)) return;
  mumps_job(id, 2);
  if (id->info[0] < 0) return;
  if (id->infog[11] != st->negevals) ++g_kkt_mismatch;
  mumps_call(id);
}

}  // namespace

extern "C" void dmumps_c(DMUMPS_STRUC_C* id) {
  NativeState* st = find_native(id);
  switch (id->job) {
    case 1:
      if (native_eligible(id) && native_analyse(id)) return;
      if (st != NULL) drop_native_analysis(st);
      mumps_call(id);
      if (st != NULL) st->mumps_current = id->info[0] >= 0;
      return;
    case 2:
      if (st != NULL && st->handle != NULL) {
        if (native_eligible(id)) {
          native_factor(st);
        } else if (ensure_mumps_analysis(st)) {
          st->native_factors = false;
          mumps_call(id);
        }
        return;
      }
      break;
    case 3:
      if (st != NULL && st->native_factors) {
        native_solve(st);
        return;
      }
      break;
    case -2:
      erase_native(id);
      break;
    default:
      break;
  }
  mumps_call(id);
}

// ---------------------------------------------------------------------------
// Ipopt's CPU clocks. Ipopt 3.11.9's CpuTime() and SysTime() are each one
// getrusage(RUSAGE_SELF), and every TimedTask reads both at its start and
// end: about 150 calls per iteration, 1.5-2.5 µs each on the machines
// measured (docs/kkt-solver.md), i.e. a tenth of an MPC warm step. These
// definitions interpose libipopt's (its 311 call sites go through the PLT):
// one getrusage serves both clocks until 0.1 ms of monotonic time has
// passed, so a reading is the process's user (system) CPU time at most
// 0.1 ms of wall time old. Ipopt uses them for its timing statistics,
// SolveStats::cpu_time and max_cpu_time, never for the iterates.
// TM_IPOPT_CPU_CLOCK=exact restores a getrusage per call (for A/B timing).
namespace {

const double kCpuClockRefreshS = 1e-4;

bool exact_cpu_clock() {
  static const bool exact = [] {
    const char* v = std::getenv("TM_IPOPT_CPU_CLOCK");
    return v != NULL && std::strcmp(v, "exact") == 0;
  }();
  return exact;
}

struct CpuClockSample {
  double at_s = -1.0;
  double user_s = 0.0;
  double sys_s = 0.0;
};

const CpuClockSample& cpu_clock_sample() {
  static thread_local CpuClockSample sample;
  const double now = monotonic_s();
  if (exact_cpu_clock() || sample.at_s < 0.0 || now - sample.at_s >= kCpuClockRefreshS) {
    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    sample.user_s = static_cast<double>(usage.ru_utime.tv_sec) +
                    1e-6 * static_cast<double>(usage.ru_utime.tv_usec);
    sample.sys_s = static_cast<double>(usage.ru_stime.tv_sec) +
                   1e-6 * static_cast<double>(usage.ru_stime.tv_usec);
    sample.at_s = now;
  }
  return sample;
}

}  // namespace

// tm_blas.cpp's kernels are only reached through libipopt's undefined
// symbols; whether the linker pulls an archive member for those depends on
// the link order (GNU ld here does), so this reference keeps that object, and
// its interposing definitions, in every binary with the shim regardless.
extern "C" const void* const tm_blas_link_anchor = reinterpret_cast<const void*>(&tm_blas_kernels);

namespace Ipopt {
Number CpuTime() { return cpu_clock_sample().user_s; }
Number SysTime() { return cpu_clock_sample().sys_s; }
}  // namespace Ipopt

extern "C" void tm_kkt_use(const TmKktBackend* backend) {
  g_have_backend = backend != NULL && backend->analyse != NULL && backend->factor != NULL &&
                   backend->solve != NULL && backend->release != NULL;
  if (g_have_backend) g_backend = *backend;
}

extern "C" void tm_mumps_analysis_reuse(Bool enable) { g_reuse_enabled = enable != 0; }

extern "C" void tm_mumps_analysis_counts(long* performed, long* reused) {
  *performed = g_analyses;
  *reused = g_reused;
}

struct TmIpoptApp {
  SmartPtr<IpoptApplication> app;
  SmartPtr<ShimTnlp> tnlp;
  SmartPtr<CaptureJournal> capture;
  bool initialized = false;
};

namespace {

// Starts capturing Ipopt's messages for one call. The console journal is
// silenced: Ipopt resets it from print_level at the start of every solve.
void begin_capture(TmIpoptApp* app, bool silence_console) {
  app->capture->text.clear();
  if (!silence_console) return;
  SmartPtr<Journal> console = app->app->Jnlst()->GetJournal("console");
  if (IsValid(console)) console->SetAllPrintLevels(Ipopt::J_NONE);
}

}  // namespace

extern "C" {

TmIpoptApp* tm_app_create(void) {
  try {
    TmIpoptApp* handle = new TmIpoptApp();
    handle->app = new IpoptApplication();
    handle->tnlp = new ShimTnlp();
    handle->capture = new CaptureJournal();
    handle->app->Jnlst()->AddJournal(GetRawPtr(handle->capture));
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
    begin_capture(app, true);
    return app->app->Options()->SetStringValue(name, value) ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

Bool tm_app_set_num(TmIpoptApp* app, const char* name, Number value) {
  try {
    app->initialized = false;
    begin_capture(app, true);
    return app->app->Options()->SetNumericValue(name, value) ? 1 : 0;
  } catch (...) {
    return 0;
  }
}

Bool tm_app_set_int(TmIpoptApp* app, const char* name, Int value) {
  try {
    app->initialized = false;
    begin_capture(app, true);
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
    begin_capture(app, false);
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
    const long analyses_before = g_analyses, reused_before = g_reused;
    const long factorizations_before = g_factorizations, solves_before = g_solves;
    const double analysis_before = g_analysis_s, factorization_before = g_factorization_s,
                 solve_before = g_solve_s;
    const long kkt_before[8] = {g_kkt_analyses, g_kkt_reused, g_kkt_factorizations,
                                g_kkt_solves, g_kkt_fb_pivot, g_kkt_fb_refinement,
                                g_kkt_fb_quality, g_kkt_mismatch};
    const double kkt_time_before[3] = {g_kkt_analysis_s, g_kkt_factorization_s,
                                       g_kkt_solve_s};
    SmartPtr<TNLP> tnlp = GetRawPtr(app->tnlp);
    if (reoptimize) {
      app->app->Options()->SetStringValue("warm_start_same_structure", "yes");
      status = app->app->ReOptimizeTNLP(tnlp);
      out->reoptimized = 1;
    } else {
      app->app->Options()->SetStringValue("warm_start_same_structure", "no");
      status = app->app->OptimizeTNLP(tnlp);
    }
    read_statistics(*app->app, status, out);
    out->mumps_analyses = static_cast<Int>(g_analyses - analyses_before);
    out->mumps_analyses_reused = static_cast<Int>(g_reused - reused_before);
    out->mumps_factorizations = static_cast<Int>(g_factorizations - factorizations_before);
    out->mumps_solves = static_cast<Int>(g_solves - solves_before);
    out->t_mumps_analysis_s = g_analysis_s - analysis_before;
    out->t_mumps_factorization_s = g_factorization_s - factorization_before;
    out->t_mumps_solve_s = g_solve_s - solve_before;
    out->kkt_analyses = static_cast<Int>(g_kkt_analyses - kkt_before[0]);
    out->kkt_analyses_reused = static_cast<Int>(g_kkt_reused - kkt_before[1]);
    out->kkt_factorizations = static_cast<Int>(g_kkt_factorizations - kkt_before[2]);
    out->kkt_solves = static_cast<Int>(g_kkt_solves - kkt_before[3]);
    out->kkt_fallback_pivot = static_cast<Int>(g_kkt_fb_pivot - kkt_before[4]);
    out->kkt_fallback_refinement = static_cast<Int>(g_kkt_fb_refinement - kkt_before[5]);
    out->kkt_fallback_quality = static_cast<Int>(g_kkt_fb_quality - kkt_before[6]);
    out->kkt_inertia_mismatch = static_cast<Int>(g_kkt_mismatch - kkt_before[7]);
    out->t_kkt_analysis_s = g_kkt_analysis_s - kkt_time_before[0];
    out->t_kkt_factorization_s = g_kkt_factorization_s - kkt_time_before[1];
    out->t_kkt_solve_s = g_kkt_solve_s - kkt_time_before[2];
    out->status = static_cast<Int>(status);
    app->tnlp->problem = NULL;
    app->tnlp->out = NULL;
    return out->status;
  } catch (...) {
    out->status = static_cast<Int>(Ipopt::NonIpopt_Exception_Thrown);
    return out->status;
  }
}

const char* tm_app_message(const TmIpoptApp* app) { return app->capture->text.c_str(); }

Int tm_app_option_type(TmIpoptApp* app, const char* name) {
  try {
    SmartPtr<const Ipopt::RegisteredOption> option = app->app->RegOptions()->GetOption(name);
    if (!IsValid(option)) return 0;
    switch (option->Type()) {
      case Ipopt::OT_Number:
        return 1;
      case Ipopt::OT_Integer:
        return 2;
      case Ipopt::OT_String:
        return 3;
      default:
        return 0;
    }
  } catch (...) {
    return 0;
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
