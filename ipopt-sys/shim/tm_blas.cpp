/* Faster level-1 BLAS kernels for Ipopt, with the reference BLAS's exact
 * results. Debian links libipopt against the reference BLAS, whose idamax_,
 * dcopy_ and dscal_ are scalar Fortran loops: together about 9 % of a warm
 * MPC step's samples (docs/kkt-solver.md). Defined in the executable, these
 * interpose libblas's for every library of the process (Ipopt, MUMPS,
 * LAPACK), so each must return bit for bit what the reference returns, for
 * every n, increment, NaN and signed zero: ipopt-sys/tests/blas_kernels.rs compares
 * them with Debian's reference BLAS. TM_BLAS=reference hands every call to
 * the next definition (libblas) instead, for A/B timing. */
#include <dlfcn.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace {

typedef int (*IdamaxFn)(const int*, const double*, const int*);
typedef void (*DcopyFn)(const int*, const double*, const int*, double*, const int*);
typedef void (*DscalFn)(const int*, const double*, double*, const int*);

/* True when TM_BLAS=reference asks for libblas's own kernels. */
bool use_reference() {
  static const bool reference = [] {
    const char* v = getenv("TM_BLAS");
    return v != NULL && strcmp(v, "reference") == 0;
  }();
  return reference;
}

void* next_symbol(const char* name) {
  void* f = dlsym(RTLD_NEXT, name);
  if (f == NULL) abort(); /* libblas is a dependency of libipopt: always there */
  return f;
}

/* The reference loop (LAPACK 3.11): the first index whose |x| exceeds every
 * earlier one; a NaN is never "greater", so it is skipped unless first. */
int idamax_strided(int n, const double* x, int incx) {
  int best = 1;
  double best_abs = __builtin_fabs(x[0]);
  for (int i = 1; i < n; ++i) {
    const double a = __builtin_fabs(x[(ptrdiff_t)i * incx]);
    if (a > best_abs) {
      best = i + 1;
      best_abs = a;
    }
  }
  return best;
}

#ifdef __SSE2__
/* max |x_i| over 4 accumulators of 2 lanes; *any_nan set if some x_i is NaN. */
double max_abs_sse2(int n, const double* x, int* any_nan) {
  const __m128d mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  __m128d m0 = _mm_setzero_pd(), m1 = m0, m2 = m0, m3 = m0, nan = m0;
  int i = 0;
  for (; i <= n - 8; i += 8) {
    const __m128d a0 = _mm_and_pd(_mm_loadu_pd(x + i), mask);
    const __m128d a1 = _mm_and_pd(_mm_loadu_pd(x + i + 2), mask);
    const __m128d a2 = _mm_and_pd(_mm_loadu_pd(x + i + 4), mask);
    const __m128d a3 = _mm_and_pd(_mm_loadu_pd(x + i + 6), mask);
    nan = _mm_or_pd(nan, _mm_or_pd(_mm_cmpunord_pd(a0, a1), _mm_cmpunord_pd(a2, a3)));
    m0 = _mm_max_pd(m0, a0);
    m1 = _mm_max_pd(m1, a1);
    m2 = _mm_max_pd(m2, a2);
    m3 = _mm_max_pd(m3, a3);
  }
  m0 = _mm_max_pd(_mm_max_pd(m0, m1), _mm_max_pd(m2, m3));
  double lanes[2];
  _mm_storeu_pd(lanes, m0);
  double best = lanes[0] > lanes[1] ? lanes[0] : lanes[1];
  *any_nan = _mm_movemask_pd(nan) != 0;
  for (; i < n; ++i) {
    const double a = __builtin_fabs(x[i]);
    if (a != a) *any_nan = 1;
    if (a > best) best = a;
  }
  return best;
}

/* The first i with |x_i| == target; target is some |x_i|. */
int first_abs_equal_sse2(int n, const double* x, double target) {
  const __m128d mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d t = _mm_set1_pd(target);
  int i = 0;
  for (; i <= n - 4; i += 4) {
    const __m128d e0 = _mm_cmpeq_pd(_mm_and_pd(_mm_loadu_pd(x + i), mask), t);
    const __m128d e1 = _mm_cmpeq_pd(_mm_and_pd(_mm_loadu_pd(x + i + 2), mask), t);
    const int hits = _mm_movemask_pd(e0) | (_mm_movemask_pd(e1) << 2);
    if (hits != 0) return i + __builtin_ctz(static_cast<unsigned>(hits));
  }
  for (; i < n; ++i) {
    if (__builtin_fabs(x[i]) == target) return i;
  }
  return 0; /* unreachable: target is one of the |x_i| */
}
#endif

int idamax_unit(int n, const double* x) {
#ifdef __SSE2__
  /* Two passes: the largest |x|, then the first index that has it, which is
   * the index the reference returns when no x_i is NaN. */
  int any_nan = 0;
  const double best = max_abs_sse2(n, x, &any_nan);
  if (!any_nan) return first_abs_equal_sse2(n, x, best) + 1;
#endif
  return idamax_strided(n, x, 1);
}

/* Reference order: element 1 first; a negative increment starts at the far
 * end. BLAS forbids overlapping x and y (the reference's result then depends
 * on how gfortran vectorised it); they get this loop, not memcpy's UB. */
void dcopy_strided(int n, const double* x, int incx, double* y, int incy) {
  ptrdiff_t ix = incx < 0 ? (ptrdiff_t)(1 - n) * incx : 0;
  ptrdiff_t iy = incy < 0 ? (ptrdiff_t)(1 - n) * incy : 0;
  for (int i = 0; i < n; ++i, ix += incx, iy += incy) y[iy] = x[ix];
}

}  // namespace

extern "C" {

int idamax_(const int* n, const double* x, const int* incx) {
  if (use_reference()) {
    static const IdamaxFn next = reinterpret_cast<IdamaxFn>(next_symbol("idamax_"));
    return next(n, x, incx);
  }
  if (*n < 1 || *incx <= 0) return 0;
  if (*n == 1) return 1;
  return *incx == 1 ? idamax_unit(*n, x) : idamax_strided(*n, x, *incx);
}

void dcopy_(const int* n, const double* x, const int* incx, double* y, const int* incy) {
  if (use_reference()) {
    static const DcopyFn next = reinterpret_cast<DcopyFn>(next_symbol("dcopy_"));
    next(n, x, incx, y, incy);
    return;
  }
  if (*n <= 0) return;
  const size_t bytes = (size_t)*n * sizeof(double);
  const uintptr_t xs = (uintptr_t)x, ys = (uintptr_t)y;
  const bool disjoint = xs + bytes <= ys || ys + bytes <= xs;
  if (*incx == 1 && *incy == 1 && disjoint) {
    memcpy(y, x, bytes);
  } else {
    dcopy_strided(*n, x, *incx, y, *incy);
  }
}

void dscal_(const int* n, const double* alpha, double* x, const int* incx) {
  // A NaN alpha goes to the reference: where alpha and x_i are both NaN, x86
  // returns the first operand's, and C leaves the order of a * x[i] to the
  // compiler (gcc's -O3 vector body and scalar tail differ). With alpha not
  // NaN only x_i's NaN can reach the product, whatever the order.
  if (use_reference() || *alpha != *alpha) {
    static const DscalFn next = reinterpret_cast<DscalFn>(next_symbol("dscal_"));
    next(n, alpha, x, incx);
    return;
  }
  // The reference returns early for alpha = 1, leaving a signalling NaN
  // signalling (1 * x would quiet it).
  if (*n <= 0 || *incx <= 0 || *alpha == 1.0) return;
  const double a = *alpha;
  const int len = *n, inc = *incx;
  if (inc == 1) {
    for (int i = 0; i < len; ++i) x[i] = a * x[i];
  } else {
    for (ptrdiff_t i = 0; i < (ptrdiff_t)len * inc; i += inc) x[i] = a * x[i];
  }
}

const char* tm_blas_kernels() {
  return use_reference() ? "reference (TM_BLAS=reference)" : "tm_blas: idamax dcopy dscal";
}

}  // extern "C"
