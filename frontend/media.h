// Constructors for media, shared by the DSL and every importer so that the same prescription
// read two ways yields identical LensSystems (the round-trip tests compare with ==).
#pragma once

#include "frontend/glass_catalog.h"
#include "frontend/lens_system.h"

#include <array>
#include <string>

namespace polyc::frontend {

Medium make_air();
// A model glass fitted to nd/Vd (Dispersion::Model::Abbe); `label` is kept for display only.
Medium make_abbe(double nd, double vd, std::string label = "");
// A non-dispersive medium of fixed index.
Medium make_constant(double n, std::string label = "");
// Explicit Sellmeier coefficients (λ in µm, C in µm²).
Medium make_sellmeier(std::array<double, 3> B, std::array<double, 3> C, std::string label = "");
// A catalog glass (nullopt-like: returns false when `name` is in no catalog); `name` may carry
// its maker ("OHARA:S-BAH11").
bool make_catalog(std::string_view name, Medium& out);
Medium make_catalog(const Glass& g);

// Valid-range defaults for models without a measured range (nm).
inline constexpr double kModelLambdaMin = 360, kModelLambdaMax = 1000;

} // namespace polyc::frontend
