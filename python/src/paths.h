// Light-path names as Python users write them: the module's "image" / "ghost_I_J" (polyc.h) or
// the command line's "ghost:I,J", turned into the driver's spelling.
#pragma once
#include <string>
#include <utility>

namespace polyc::python {

// "image" → "image"; "ghost_I_J" or "ghost:I,J" → "ghost:I,J"; anything else: ValueError.
std::string driver_path(const std::string& name);
// (I, J) of a ghost name in either spelling; ValueError otherwise.
std::pair<int, int> ghost_pair(const std::string& name);

} // namespace polyc::python
