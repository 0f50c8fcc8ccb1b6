// Medium constructors (see media.h).
#include "frontend/media.h"

#include "frontend/glass_catalog.h"

namespace polyc::frontend {

Medium make_air() { return make_constant(1.0); }

Medium make_abbe(double nd, double vd, std::string label) {
  Medium m;
  m.name = std::move(label);
  m.dispersion.model = Dispersion::Model::Abbe;
  m.dispersion.nd = nd;
  m.dispersion.vd = vd;
  m.dispersion.lambda_min_nm = kModelLambdaMin;
  m.dispersion.lambda_max_nm = kModelLambdaMax;
  return m;
}

Medium make_constant(double n, std::string label) {
  Medium m;
  m.name = n == 1.0 && label.empty() ? "air" : std::move(label);
  m.dispersion.model = Dispersion::Model::Constant;
  m.dispersion.n_const = n;
  m.dispersion.nd = n;
  m.dispersion.vd = 0; // the wavelength range keeps its defaults: any λ is fine
  return m;
}

Medium make_sellmeier(std::array<double, 3> B, std::array<double, 3> C, std::string label) {
  Medium m;
  m.name = std::move(label);
  m.dispersion.model = Dispersion::Model::Sellmeier;
  m.dispersion.B = B;
  m.dispersion.C = C;
  m.dispersion.lambda_min_nm = kModelLambdaMin;
  m.dispersion.lambda_max_nm = kModelLambdaMax;
  // Derived numbers, so messages and dumps can show them like a catalog's.
  const double nd = index_at(m.dispersion, kLambdaD_nm);
  const double nf = index_at(m.dispersion, kLambdaF_nm), nc = index_at(m.dispersion, kLambdaC_nm);
  m.dispersion.nd = nd;
  m.dispersion.vd = nf != nc ? (nd - 1) / (nf - nc) : 0;
  return m;
}

bool make_catalog(std::string_view name, Medium& out) {
  auto g = find_glass(name);
  if (!g) return false;
  out = make_catalog(*g);
  return true;
}

Medium make_catalog(const Glass& g) {
  Medium m;
  m.name = g.name;
  m.catalog = true;
  m.maker = g.maker;
  m.dispersion = g.dispersion;
  return m;
}

} // namespace polyc::frontend
