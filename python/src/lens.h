// polyc.Lens: a loaded lens file (the pipeline's "lens" stage) shared by every call that
// compiles or traces it.
#pragma once
#include "frontend/lens_system.h"

#include <nanobind/nanobind.h>

#include <memory>
#include <string>

namespace polyc::python {

struct Lens {
  std::shared_ptr<const LensFile> file;
  std::string origin; // the path it was loaded from, or the name given to parse_lens
  const LensSystem& lens() const { return file->lens; }
};

void bind_lens(nanobind::module_& m);

} // namespace polyc::python
