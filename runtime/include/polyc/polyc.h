/* polyc.h: the stable C ABI of polyc-built modules (shared objects and in-memory JIT modules).
 * Header-only and dependency-free, so a host can dlopen a polyc .so without linking polyc;
 * the layout of every struct here is frozen for a given POLYC_ABI_VERSION (docs/abi.md). */
#ifndef POLYC_POLYC_H
#define POLYC_POLYC_H

#include <stddef.h>
#include <stdint.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Bumped whenever a struct below changes layout or meaning. */
#define POLYC_ABI_VERSION 2

/* Every module exports this function (C linkage, default visibility). */
#define POLYC_MODULE_SYMBOL "polyc_module_v2"

/* Element type of inputs, outputs and coefficient tables of a module. */
enum polyc_scalar { POLYC_FLOAT32 = 1, POLYC_FLOAT64 = 2 };

/* A kernel evaluates all outputs of one path for `count` rays, structure of arrays:
 * inputs[i][r] is input i (physical units) of ray r, outputs[o][r] receives output o.
 * Every pointer in both arrays must be valid for `count` elements of the module's scalar type
 * (no alignment needed). `table` is the path's coefficient table (polyc_path.table).
 * Kernels keep no state: calls from several threads at once are safe. */
typedef void (*polyc_kernel_fn)(const void* const* inputs, void* const* outputs, uint64_t count,
                                const void* table);

/* Many paths of one kernel on the same rays: outputs holds num_paths * num_outputs pointers, path
 * by path (outputs[p * num_outputs + o]), tables one table per path. The monomials are computed
 * once per ray for all paths, so this is a product of the paths' coefficient tables with the
 * monomial vector. All tables must share the normalization header (the first 2 * num_inputs
 * entries: the same input scaling); the kernel normalizes with tables[0]'s. */
typedef void (*polyc_paths_fn)(const void* const* inputs, void* const* outputs, uint64_t count,
                               const void* const* tables, uint64_t num_paths);

/* An input variable: the polynomial is in u = (p - offset) / scale of the physical value p. */
typedef struct polyc_input {
  const char* name;
  double offset;
  double scale;
} polyc_input;

/* One light path ("image", "ghost_3_7", ...). Call path->eval(in, out, n, path->table).
 * 96 bytes on 64-bit targets, no padding. The accuracy (since version 2) is the error of this
 * path's polynomial against the exact tracer, measured when it was compiled on `error_rays` test
 * rays over the path's plausible domain: the sensor position |(dx, dy)| in mm. */
typedef struct polyc_path {
  const char* name;
  const polyc_input* inputs;       /* num_inputs */
  const char* const* output_names; /* num_outputs */
  polyc_kernel_fn eval;
  const void* table; /* coefficient table; NULL when the coefficients are folded into eval */
  uint32_t num_inputs;
  uint32_t num_outputs;
  uint32_t kernel;        /* index into polyc_module.kernels */
  uint32_t degree;        /* truncation degree */
  uint32_t num_terms;     /* nonzero terms of this path's own system */
  uint32_t flops_per_ray; /* floating-point operations the kernel spends per ray */
  const char* method;     /* how the coefficients were made: "taylor", "lsq", "minimax" */
  double max_error;       /* mm, largest over the test rays; < 0: not measured */
  double rms_error;       /* mm, root mean square; < 0: not measured */
  uint64_t error_rays;    /* test rays measured; 0: not measured */
} polyc_path;

/* One compiled structure (sparsity pattern), shared by every path whose terms it covers.
 * Table layout (scalars of the module's type): first 2 per input, {1/scale, -offset/scale};
 * then one coefficient per pattern term, output by output: terms output_begin[o] ..
 * output_begin[o+1]-1 belong to output o, term t has exponents[t*num_inputs + i] of input i.
 * A host may build its own table for the same pattern (a refit) and pass it to eval. */
typedef struct polyc_kernel {
  const char* name;
  polyc_kernel_fn eval;
  polyc_paths_fn eval_paths; /* NULL when not compiled (folded constants, very large kernels) */
  const uint8_t* exponents;     /* num_terms * num_inputs */
  const uint32_t* output_begin; /* num_outputs + 1 */
  uint32_t num_inputs;
  uint32_t num_outputs;
  uint32_t num_terms;     /* terms of the pattern (0 for constant-folded kernels) */
  uint32_t num_monomials; /* distinct monomial products computed per ray */
  uint32_t flops_per_ray;
  uint32_t table_length; /* scalars: 2 * num_inputs + num_terms (0 when folded) */
} polyc_kernel;

typedef struct polyc_module {
  uint32_t abi_version; /* POLYC_ABI_VERSION of the producer */
  uint32_t scalar;      /* enum polyc_scalar */
  uint32_t vector_width;
  uint32_t num_paths;
  uint32_t num_kernels;
  uint32_t flags; /* POLYC_MODULE_* */
  const char* name;
  const char* producer; /* "polyc 0.1.0" */
  const char* target;   /* CPU and features the code was generated for */
  const polyc_path* paths;
  const polyc_kernel* kernels;
} polyc_module;

#define POLYC_MODULE_FOLDED_CONSTANTS 1u /* paths carry no tables; eval has them built in */

typedef const polyc_module* (*polyc_module_fn)(void);

/* Index of the path called `name`, or -1. */
static inline int polyc_find_path(const polyc_module* m, const char* name) {
  for (uint32_t i = 0; i < m->num_paths; ++i)
    if (strcmp(m->paths[i].name, name) == 0) return (int)i;
  return -1;
}

/* Index of output `name` of a path, or -1. */
static inline int polyc_find_output(const polyc_path* p, const char* name) {
  for (uint32_t i = 0; i < p->num_outputs; ++i)
    if (strcmp(p->output_names[i], name) == 0) return (int)i;
  return -1;
}

/* Whether the path's accuracy was measured (max_error and rms_error are meaningful). */
static inline int polyc_path_measured(const polyc_path* p) {
  return p->error_rays > 0 && p->max_error >= 0.0;
}

/* Evaluate one path on `count` rays. */
static inline void polyc_eval(const polyc_path* p, const void* const* inputs, void* const* outputs,
                              uint64_t count) {
  p->eval(inputs, outputs, count, p->table);
}

#ifdef __cplusplus
}
#endif
#endif /* POLYC_POLYC_H */
