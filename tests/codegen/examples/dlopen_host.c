/* Example host in plain C: dlopen a polyc-built shared object knowing nothing but polyc/polyc.h,
 * list its paths with their measured accuracy, evaluate each on a few rays, and check the results
 * against the polynomial the module itself describes (kernel exponents + path table). Run by ctest
 * on a .so made by `polyc compile --from-poly`.
 * Usage: dlopen_host MODULE.so [PATH METHOD MAX_MM RMS_MM RAYS]  (the accuracy PATH must carry) */
#include <polyc/polyc.h>

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define RAYS 37

static double table_entry(const polyc_module* m, const polyc_path* p, uint32_t i) {
  return m->scalar == POLYC_FLOAT64 ? ((const double*)p->table)[i] : ((const float*)p->table)[i];
}

/* The polynomial of output o at one ray, from the descriptor alone. */
static double describe_eval(const polyc_module* m, const polyc_path* p, uint32_t o, const double* phys,
                            double* magnitude) {
  const polyc_kernel* k = &m->kernels[p->kernel];
  double u[8], sum = 0;
  *magnitude = 0;
  for (uint32_t i = 0; i < k->num_inputs; ++i) u[i] = phys[i] * table_entry(m, p, 2 * i) + table_entry(m, p, 2 * i + 1);
  for (uint32_t t = k->output_begin[o]; t < k->output_begin[o + 1]; ++t) {
    double v = table_entry(m, p, 2 * k->num_inputs + t);
    for (uint32_t i = 0; i < k->num_inputs; ++i)
      for (uint8_t e = 0; e < k->exponents[t * k->num_inputs + i]; ++e) v *= u[i];
    sum += v;
    *magnitude += fabs(v);
  }
  return sum;
}

/* The accuracy fields are consistent: a known method; measured: finite, 0 <= rms <= max. */
static int accuracy_ok(const polyc_path* p) {
  if (!p->method || (strcmp(p->method, "taylor") && strcmp(p->method, "lsq") && strcmp(p->method, "minimax"))) return 0;
  if (!polyc_path_measured(p)) return p->max_error < 0 && p->rms_error < 0 && p->error_rays == 0;
  return isfinite(p->max_error) && p->rms_error >= 0 && p->rms_error <= p->max_error;
}

int main(int argc, char** argv) {
  if (argc != 2 && argc != 7) {
    fprintf(stderr, "usage: %s MODULE.so [PATH METHOD MAX_MM RMS_MM RAYS]\n", argv[0]);
    return 2;
  }
  void* handle = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    fprintf(stderr, "%s: %s\n", argv[1], dlerror());
    return 1;
  }
  polyc_module_fn entry = (polyc_module_fn)dlsym(handle, POLYC_MODULE_SYMBOL);
  if (!entry) {
    fprintf(stderr, "%s: not a polyc module\n", argv[1]);
    return 1;
  }
  const polyc_module* m = entry();
  if (m->abi_version != POLYC_ABI_VERSION) {
    fprintf(stderr, "%s: ABI version %u, expected %u\n", argv[1], m->abi_version, POLYC_ABI_VERSION);
    return 1;
  }
  printf("%s: module '%s' by %s, %u paths, %u kernels, %s x%u\n", argv[1], m->name, m->producer, m->num_paths,
         m->num_kernels, m->scalar == POLYC_FLOAT64 ? "double" : "float", m->vector_width);
  const size_t es = m->scalar == POLYC_FLOAT64 ? 8 : 4;
  double worst = 0;
  int failures = 0, expected_found = 0;
  for (uint32_t pi = 0; pi < m->num_paths; ++pi) {
    const polyc_path* p = &m->paths[pi];
    void* in[8];
    void* out[64];
    if (p->num_inputs > 8 || p->num_outputs > 64) return 1;
    for (uint32_t i = 0; i < p->num_inputs; ++i) {
      in[i] = malloc(RAYS * es);
      for (int r = 0; r < RAYS; ++r) {
        /* Spread the rays over the normalized domain u in [-1, 1]. */
        double u = -1.0 + 2.0 * ((r * 7 + i * 3) % RAYS) / (RAYS - 1);
        double phys = p->inputs[i].offset + p->inputs[i].scale * u;
        if (es == 8) ((double*)in[i])[r] = phys;
        else ((float*)in[i])[r] = (float)phys;
      }
    }
    for (uint32_t o = 0; o < p->num_outputs; ++o) out[o] = malloc(RAYS * es);
    polyc_eval(p, (const void* const*)in, out, RAYS);
    double path_worst = 0;
    for (int r = 0; r < RAYS && p->table; ++r) {
      double phys[8];
      for (uint32_t i = 0; i < p->num_inputs; ++i) phys[i] = es == 8 ? ((double*)in[i])[r] : ((float*)in[i])[r];
      for (uint32_t o = 0; o < p->num_outputs; ++o) {
        double mag, ref = describe_eval(m, p, o, phys, &mag);
        double got = es == 8 ? ((double*)out[o])[r] : ((float*)out[o])[r];
        double err = fabs(got - ref) / (mag > 0 ? mag : 1);
        if (err > path_worst) path_worst = err;
      }
    }
    printf("  %-12s %u inputs -> %u outputs (%s = %g at ray 0), relative error %.2g\n", p->name, p->num_inputs,
           p->num_outputs, p->output_names[0], es == 8 ? ((double*)out[0])[0] : ((float*)out[0])[0], path_worst);
    if (polyc_path_measured(p))
      printf("  %-12s %s: max %.4g um, rms %.4g um over %llu test rays\n", "", p->method, 1e3 * p->max_error,
             1e3 * p->rms_error, (unsigned long long)p->error_rays);
    else printf("  %-12s %s, not measured\n", "", p->method ? p->method : "(null)");
    if (!accuracy_ok(p)) {
      fprintf(stderr, "%s: inconsistent accuracy fields\n", p->name);
      ++failures;
    }
    if (argc == 7 && strcmp(p->name, argv[2]) == 0) {
      /* The .so stores the doubles exactly; the expectation is read from text. */
      const double max = atof(argv[4]), rms = atof(argv[5]);
      if (strcmp(p->method, argv[3]) || fabs(p->max_error - max) > 1e-12 * max ||
          fabs(p->rms_error - rms) > 1e-12 * rms || p->error_rays != strtoull(argv[6], NULL, 10)) {
        fprintf(stderr, "%s: accuracy differs from the expected %s %s %s %s\n", p->name, argv[3], argv[4], argv[5],
                argv[6]);
        ++failures;
      }
      expected_found = 1;
    }
    if (path_worst > worst) worst = path_worst;
    for (uint32_t i = 0; i < p->num_inputs; ++i) free(in[i]);
    for (uint32_t o = 0; o < p->num_outputs; ++o) free(out[o]);
  }
  if (argc == 7 && !expected_found) {
    fprintf(stderr, "no path '%s' in the module\n", argv[2]);
    ++failures;
  }
  dlclose(handle);
  /* Double modules agree to rounding; float ones to a few float ulps of the term magnitudes. */
  double limit = es == 8 ? 1e-12 : 1e-5;
  printf("worst relative error %.3g (limit %.0g)\n", worst, limit);
  return worst <= limit && failures == 0 ? 0 : 1;
}
