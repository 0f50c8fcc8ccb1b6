/* A C host that knows polyc.h only: dlopens the tessar .so built by the installed `polyc compile`,
 * evaluates its image path on jit_host's rays and checks the sensor positions against jit_host's
 * (the same degree-5 polynomial in double: float rounding apart, equal) and the exact tracer's.
 * Usage: dlopen_host MODULE.so RAYS EXACT */
#include <polyc/polyc.h>

#include <dlfcn.h>
#include <math.h>
#include <stdio.h>

#define MAX_RAYS 1024

int main(int argc, char** argv) {
  if (argc != 4) {
    fprintf(stderr, "usage: %s MODULE.so RAYS EXACT\n", argv[0]);
    return 2;
  }
  void* handle = dlopen(argv[1], RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    fprintf(stderr, "%s\n", dlerror());
    return 1;
  }
  polyc_module_fn entry = (polyc_module_fn)dlsym(handle, POLYC_MODULE_SYMBOL);
  const polyc_module* m = entry ? entry() : NULL;
  if (!m || m->abi_version != POLYC_ABI_VERSION || m->scalar != POLYC_FLOAT32) {
    fprintf(stderr, "%s: not a float polyc module of ABI version %d\n", argv[1], POLYC_ABI_VERSION);
    return 1;
  }
  const int index = polyc_find_path(m, POLYC_PATH_IMAGE);
  if (index < 0) return 1;
  const polyc_path* p = &m->paths[index];
  if (!polyc_path_measured(p) || p->num_inputs != 4) {
    fprintf(stderr, "image path: expected 4 inputs and a measured accuracy\n");
    return 1;
  }
  static float in[4][MAX_RAYS], out[16][MAX_RAYS];
  static double exact[2][MAX_RAYS], jit[2][MAX_RAYS];
  FILE* rays = fopen(argv[2], "r");
  FILE* ex = fopen(argv[3], "r");
  if (!rays || !ex) return 1;
  size_t n = 0;
  double v[4];
  while (n < MAX_RAYS && fscanf(rays, "%lf %lf %lf %lf", &v[0], &v[1], &v[2], &v[3]) == 4 &&
         fscanf(ex, "%lf %lf %lf %lf", &exact[0][n], &exact[1][n], &jit[0][n], &jit[1][n]) == 4) {
    for (int i = 0; i < 4; ++i) in[i][n] = (float)v[i];
    ++n;
  }
  const void* inputs[4] = {in[0], in[1], in[2], in[3]};
  void* outputs[16];
  for (uint32_t o = 0; o < p->num_outputs && o < 16; ++o) outputs[o] = out[o];
  polyc_eval(p, inputs, outputs, n);
  const int ox = polyc_find_output(p, POLYC_OUTPUT_X), oy = polyc_find_output(p, POLYC_OUTPUT_Y);
  double worst = 0, worst_jit = 0;
  for (size_t k = 0; k < n; ++k) {
    worst = fmax(worst, hypot(out[ox][k] - exact[0][k], out[oy][k] - exact[1][k]));
    worst_jit = fmax(worst_jit, hypot(out[ox][k] - jit[0][k], out[oy][k] - jit[1][k]));
  }
  /* float rounding of positions up to ~50 mm; the polynomial vs exact as jit_host measured */
  const double rounding = 1e-4, tolerance = 0.05;
  printf("dlopen_host: %zu rays through %s's image path (degree %u, %s), largest |so - JIT| %.3g mm (tolerance "
         "%g), |so - exact| %.3g mm (tolerance %g)\n",
         n, m->name, p->degree, p->method, worst_jit, rounding, worst, tolerance);
  return n > 0 && worst <= tolerance && worst_jit <= rounding ? 0 : 1;
}
