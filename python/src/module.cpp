// The extension module polyc._polyc: the classes and functions of lens.cpp, trace.cpp, jit.cpp,
// flare.cpp and camera.cpp, and polyc's errors as Python exceptions (python/polyc/__init__.py wraps them).
#include "polyc/module.h"
#include "compiler/codegen/codegen.h"
#include "compiler/optics/expansion.h"
#include "frontend/diagnostics.h"

#include <nanobind/nanobind.h>

namespace polyc::python {
namespace nb = nanobind;
void bind_lens(nb::module_& m);
void bind_trace(nb::module_& m);
void bind_jit(nb::module_& m);
void bind_flare(nb::module_& m);
void bind_camera(nb::module_& m);
} // namespace polyc::python

NB_MODULE(_polyc, m) {
  namespace nb = nanobind;
  m.doc() = "polyc: polynomial optics compiled with LLVM (the extension; use the polyc package)";
  // A lens file that does not load: the message is the frontend's FILE:LINE:COL diagnostic.
  static nb::exception<polyc::DiagnosticError> lens_error(m, "LensError", PyExc_ValueError);
  // The pipeline or the code generator refuses (a scene that cannot be modelled, a system too big).
  static nb::exception<polyc::codegen::CodegenError> compile_error(m, "CompileError", PyExc_RuntimeError);
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const polyc::optics::ExpansionError& e) {
      PyErr_SetString(compile_error.ptr(), e.what());
    } catch (const polyc::runtime::ModuleError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.attr("abi_version") = POLYC_ABI_VERSION;
  polyc::python::bind_lens(m);
  polyc::python::bind_trace(m);
  polyc::python::bind_jit(m);
  polyc::python::bind_flare(m);
  polyc::python::bind_camera(m);
}
