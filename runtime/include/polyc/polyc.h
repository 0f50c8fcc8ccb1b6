/* polyc.h: the stable C ABI of polyc-built modules (shared objects and in-memory JIT modules).
 * Header-only and dependency-free, so a host can dlopen a polyc .so without linking polyc;
 * the layout of every struct here is frozen for a given POLYC_ABI_VERSION (docs/abi.md). */
#ifndef POLYC_POLYC_H
#define POLYC_POLYC_H

#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The names of paths, inputs and outputs: the one place they are spelled (the compiler that
 * makes modules and every host that reads them use these). Inputs are in physical units. */
#define POLYC_INPUT_X "x" /* ray position at the entrance plane, mm */
#define POLYC_INPUT_Y "y"
#define POLYC_INPUT_DX "dx" /* direction cosines of the ray */
#define POLYC_INPUT_DY "dy"
/* Field-angle coordinates in place of (dx, dy) (--field-map; docs/fitting.md, "Field maps"): the
 * incoming direction at angle theta off the axis and azimuth phi as g(theta) (cos phi, sin phi),
 * theta in radians; polyc_field_coordinates below converts direction cosines to them. */
#define POLYC_INPUT_THETA_X "theta_x" /* equidistant: g = theta */
#define POLYC_INPUT_THETA_Y "theta_y"
#define POLYC_INPUT_STEREO_X "stereo_x" /* stereographic: g = 2 tan(theta/2) */
#define POLYC_INPUT_STEREO_Y "stereo_y"
#define POLYC_INPUT_EQUISOLID_X "equisolid_x" /* equisolid: g = 2 sin(theta/2) */
#define POLYC_INPUT_EQUISOLID_Y "equisolid_y"
/* Fits at the stop plane (polyc fit --fit-plane stop): the ray's position on the aperture stop, mm,
 * in place of x, y at the entrance plane. */
#define POLYC_INPUT_STOP_X "stop_x"
#define POLYC_INPUT_STOP_Y "stop_y"
#define POLYC_INPUT_LAMBDA "lambda" /* wavelength, nm (when the wavelength varies) */
#define POLYC_INPUT_ZOOM "zoom"     /* zoom parameter t in [0, 1] (when the zoom varies) */
#define POLYC_OUTPUT_X "x"          /* sensor position, mm */
#define POLYC_OUTPUT_Y "y"
#define POLYC_OUTPUT_DX "dx" /* direction at the sensor (--sensor-direction) */
#define POLYC_OUTPUT_DY "dy"
#define POLYC_OUTPUT_T "T" /* Fresnel transmittance of the path, 0..1 */
/* Ghosts built with their reflections apart (polyflare, for coatings a polynomial does not follow):
 * T without the two reflectances, and the cosines of incidence at the first (surface J) and
 * second (surface I) reflection, from which the host computes them. */
#define POLYC_OUTPUT_T_REFRACT "T_refract"
#define POLYC_OUTPUT_COS_REFLECT1 "cos_r1"
#define POLYC_OUTPUT_COS_REFLECT2 "cos_r2"
#define POLYC_STOP_OUTPUT_FORMAT "stop%d_%c"     /* position at the K-th stop pass (K = 1..), x or y */
#define POLYC_JACOBIAN_OUTPUT_FORMAT "jac_%s_%s" /* d output / d input, per physical unit */
#define POLYC_PATH_IMAGE "image"                 /* the image path */
#define POLYC_PATH_CAMERA "camera"               /* the camera path: sensor point and aperture point -> scene ray */
#define POLYC_INPUT_X_SENSOR "x_sensor"          /* camera path: position on the sensor, mm */
#define POLYC_INPUT_Y_SENSOR "y_sensor"
#define POLYC_INPUT_U "u" /* camera path: aperture point as a fraction of the stop radius, u^2 + v^2 <= 1 */
#define POLYC_INPUT_V "v"
#define POLYC_INPUT_FOCUS \
  "focus" /* camera path: sensor shift from the lens's sensor plane, mm (> 0: away from the lens) */
#define POLYC_OUTPUT_WEIGHT \
  "weight"                   /* camera path: T x projected solid angle per unit aperture area (sr), see abi.md */
#define POLYC_OUTPUT_SX "sx" /* camera path, surface front: stereographic direction (dx, dy) / (1 - dz) */
#define POLYC_OUTPUT_SY "sy"
#define POLYC_OUTPUT_Z "z"           /* camera path, surface front: the hit's sag on the first surface, mm */
#define POLYC_OUTPUT_CIRCLE "circle" /* camera path with an image circle: > 1, no ray from this sensor point */
#define POLYC_APERTURE_OUTPUT_FORMAT "aperture%d" /* camera path: (x^2+y^2)/r^2 at the hit of surface K (1-based) */
#define POLYC_GHOST_PATH_FORMAT "ghost_%d_%d"     /* reflects at surface J, then at I < J (1-based) */

/* snprintf-style: writes "stopK_x" / "stopK_y"; returns the length it needs. */
static inline int polyc_stop_output_name(char* buf, size_t size, int pass, char axis) {
  return snprintf(buf, size, POLYC_STOP_OUTPUT_FORMAT, pass, axis);
}

/* 1 when `name` is "stopK_x" or "stopK_y" (K >= 1), with K and the axis; else 0. */
static inline int polyc_parse_stop_output(const char* name, int* pass, char* axis) {
  int k = 0, used = 0;
  char a = 0;
  if (sscanf(name, POLYC_STOP_OUTPUT_FORMAT "%n", &k, &a, &used) != 2 || name[used] != 0 || k < 1 ||
      (a != 'x' && a != 'y'))
    return 0;
  *pass = k;
  *axis = a;
  return 1;
}

/* snprintf-style: writes "ghost_I_J"; returns the length it needs. */
static inline int polyc_ghost_path_name(char* buf, size_t size, int i, int j) {
  return snprintf(buf, size, POLYC_GHOST_PATH_FORMAT, i, j);
}

/* 1 when `name` is "ghost_I_J" (I, J >= 1), with I and J; else 0. */
static inline int polyc_parse_ghost_path(const char* name, int* i, int* j) {
  int a = 0, b = 0, used = 0;
  if (sscanf(name, POLYC_GHOST_PATH_FORMAT "%n", &a, &b, &used) != 2 || name[used] != 0 || a < 1 || b < 1) return 0;
  *i = a;
  *j = b;
  return 1;
}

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
typedef void (*polyc_kernel_fn)(const void* const* inputs, void* const* outputs, uint64_t count, const void* table);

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
  polyc_paths_fn eval_paths;    /* NULL when not compiled (folded constants, very large kernels) */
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
/* The field coordinates a path with inputs named `input_x` (its third input: "dx", "theta_x",
 * "stereo_x" or "equisolid_x") takes for the forward direction cosines (dx, dy), dx^2 + dy^2 <= 1:
 * (a, b) = g(theta) / sin(theta) * (dx, dy). Returns 0 for an unknown name (a, b untouched). */
static inline int polyc_field_coordinates(const char* input_x, double dx, double dy, double* a, double* b) {
  const double s2 = dx * dx + dy * dy, s = sqrt(s2), c = sqrt(s2 < 1.0 ? 1.0 - s2 : 0.0);
  double k;
  if (strcmp(input_x, POLYC_INPUT_DX) == 0) k = 1.0;
  else if (strcmp(input_x, POLYC_INPUT_THETA_X) == 0) k = s < 1e-8 ? 1.0 + s2 / 6.0 : atan2(s, c) / s;
  else if (strcmp(input_x, POLYC_INPUT_STEREO_X) == 0) k = 2.0 / (1.0 + c);
  else if (strcmp(input_x, POLYC_INPUT_EQUISOLID_X) == 0) k = sqrt(2.0 / (1.0 + c));
  else return 0;
  *a = k * dx;
  *b = k * dy;
  return 1;
}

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
static inline int polyc_path_measured(const polyc_path* p) { return p->error_rays > 0 && p->max_error >= 0.0; }

/* Evaluate one path on `count` rays. */
static inline void polyc_eval(const polyc_path* p, const void* const* inputs, void* const* outputs, uint64_t count) {
  p->eval(inputs, outputs, count, p->table);
}

#ifdef __cplusplus
}
#endif
#ifdef __cplusplus
#include <string>
/* The same names as std::string, for C++ hosts and the compiler. */
namespace polyc::names {
inline std::string stop_output(int pass, char axis) {
  char name[32];
  polyc_stop_output_name(name, sizeof name, pass, axis);
  return name;
}
inline std::string ghost_path(int i, int j) {
  char name[32];
  polyc_ghost_path_name(name, sizeof name, i, j);
  return name;
}
inline std::string jacobian_output(const std::string& output, const std::string& input) {
  std::string name(output.size() + input.size() + 8, '\0');
  name.resize(size_t(snprintf(name.data(), name.size(), POLYC_JACOBIAN_OUTPUT_FORMAT, output.c_str(), input.c_str())));
  return name;
}
inline std::string aperture_output(int surface) {
  char name[32];
  snprintf(name, sizeof name, POLYC_APERTURE_OUTPUT_FORMAT, surface);
  return name;
}
inline bool is_ghost_path(const std::string& name) {
  int i = 0, j = 0;
  return polyc_parse_ghost_path(name.c_str(), &i, &j) != 0;
}
inline bool is_stop_output(const std::string& name) {
  int pass = 0;
  char axis = 0;
  return polyc_parse_stop_output(name.c_str(), &pass, &axis) != 0;
}
} // namespace polyc::names
#endif
#endif /* POLYC_POLYC_H */
