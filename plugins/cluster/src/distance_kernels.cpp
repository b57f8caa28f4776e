#include "distance_kernels.h"

#if defined(__x86_64__) && defined(__GNUC__)
#define PIPE_CLUSTER_HAVE_AVX2_KERNEL 1
#include <immintrin.h>
#endif

namespace pipeline::cluster {
namespace {

using Kernel = double (*)(const double*, const double*, std::ptrdiff_t);

// Four independent sums keep the adder busy without relying on the compiler reassociating.
double squared_distance_portable(const double* a, const double* b, std::ptrdiff_t dimension) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  std::ptrdiff_t j = 0;
  for (; j + 4 <= dimension; j += 4) {
    const double e0 = a[j] - b[j], e1 = a[j + 1] - b[j + 1], e2 = a[j + 2] - b[j + 2], e3 = a[j + 3] - b[j + 3];
    s0 += e0 * e0;
    s1 += e1 * e1;
    s2 += e2 * e2;
    s3 += e3 * e3;
  }
  for (; j < dimension; ++j) {
    const double e = a[j] - b[j];
    s0 += e * e;
  }
  return (s0 + s1) + (s2 + s3);
}

#ifdef PIPE_CLUSTER_HAVE_AVX2_KERNEL
__attribute__((target("avx2,fma"))) double squared_distance_avx2(const double* a, const double* b,
                                                                  std::ptrdiff_t dimension) {
  __m256d s0 = _mm256_setzero_pd(), s1 = _mm256_setzero_pd(), s2 = _mm256_setzero_pd(), s3 = _mm256_setzero_pd();
  std::ptrdiff_t j = 0;
  for (; j + 16 <= dimension; j += 16) {
    const __m256d e0 = _mm256_sub_pd(_mm256_loadu_pd(a + j), _mm256_loadu_pd(b + j));
    const __m256d e1 = _mm256_sub_pd(_mm256_loadu_pd(a + j + 4), _mm256_loadu_pd(b + j + 4));
    const __m256d e2 = _mm256_sub_pd(_mm256_loadu_pd(a + j + 8), _mm256_loadu_pd(b + j + 8));
    const __m256d e3 = _mm256_sub_pd(_mm256_loadu_pd(a + j + 12), _mm256_loadu_pd(b + j + 12));
    s0 = _mm256_fmadd_pd(e0, e0, s0);
    s1 = _mm256_fmadd_pd(e1, e1, s1);
    s2 = _mm256_fmadd_pd(e2, e2, s2);
    s3 = _mm256_fmadd_pd(e3, e3, s3);
  }
  for (; j + 4 <= dimension; j += 4) {
    const __m256d e = _mm256_sub_pd(_mm256_loadu_pd(a + j), _mm256_loadu_pd(b + j));
    s0 = _mm256_fmadd_pd(e, e, s0);
  }
  const __m256d s = _mm256_add_pd(_mm256_add_pd(s0, s1), _mm256_add_pd(s2, s3));
  const __m128d pair = _mm_add_pd(_mm256_castpd256_pd128(s), _mm256_extractf128_pd(s, 1));
  double sum = _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)));
  for (; j < dimension; ++j) {
    const double e = a[j] - b[j];
    sum += e * e;
  }
  return sum;
}
#endif

Kernel choose_kernel() {
#ifdef PIPE_CLUSTER_HAVE_AVX2_KERNEL
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) return squared_distance_avx2;
#endif
  return squared_distance_portable;
}

}  // namespace

double squared_distance_wide(const double* a, const double* b, std::ptrdiff_t dimension) {
  static const Kernel kernel = choose_kernel();
  return kernel(a, b, dimension);
}

}  // namespace pipeline::cluster
