// The FMA peak of this core, measured with independent vfmadd chains (target attributes, so the
// rest of the benchmark is built for the baseline ISA).
#include "bench_codegen_support.h"

// GCC 12's own avx512fintrin.h trips -Wuninitialized (_mm512_undefined_ps), not our code.
#pragma GCC diagnostic ignored "-Wuninitialized"
#include <immintrin.h>

namespace polyc::bench {

namespace {
__attribute__((target("avx2,fma"))) float ymm_loop(long n, float seed) {
  __m256 a[12];
  for (int i = 0; i < 12; ++i) a[i] = _mm256_set1_ps(seed + i);
  const __m256 b = _mm256_set1_ps(0.999999f), c = _mm256_set1_ps(1e-7f);
  for (long k = 0; k < n; ++k)
    for (int i = 0; i < 12; ++i) a[i] = _mm256_fmadd_ps(a[i], b, c);
  __m256 s = a[0];
  for (int i = 1; i < 12; ++i) s = _mm256_add_ps(s, a[i]);
  float out[8];
  _mm256_storeu_ps(out, s);
  return out[0];
}

__attribute__((target("avx512f"))) float zmm_loop(long n, float seed) {
  __m512 a[12];
  for (int i = 0; i < 12; ++i) a[i] = _mm512_set1_ps(seed + i);
  const __m512 b = _mm512_set1_ps(0.999999f), c = _mm512_set1_ps(1e-7f);
  for (long k = 0; k < n; ++k)
    for (int i = 0; i < 12; ++i) a[i] = _mm512_fmadd_ps(a[i], b, c);
  __m512 s = a[0];
  for (int i = 1; i < 12; ++i) s = _mm512_add_ps(s, a[i]);
  return _mm512_reduce_add_ps(s);
}

volatile float sink;
} // namespace

double fma_per_ns_ymm(long iterations, int reps) {
  if (!__builtin_cpu_supports("fma")) return 0;
  double t = best_cpu(reps, [&] { sink = ymm_loop(iterations, sink); });
  return 12.0 * static_cast<double>(iterations) / (t * 1e9);
}

double fma_per_ns_zmm(long iterations, int reps) {
  if (!__builtin_cpu_supports("avx512f")) return 0;
  double t = best_cpu(reps, [&] { sink = zmm_loop(iterations, sink); });
  return 12.0 * static_cast<double>(iterations) / (t * 1e9);
}

} // namespace polyc::bench
