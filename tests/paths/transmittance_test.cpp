// The transmittance polynomial T against an independently computed Fresnel product on the exact
// ray: angles from the ray directions before and after each event (not the surface normal the
// optics core reports), s/p reflectances in the textbook sine/tangent form, and the coating by the
// thin-film characteristic matrix in complex arithmetic.
#include "compiler/optics/transfer.h"
#include "compiler/paths/expand.h"
#include "frontend/load.h"
#include "tests/paths/sample_rays.h"
#include "tests/paths/test_lenses.h"

#include <catch2/catch.hpp>

#include <complex>
#include <numbers>

using namespace polyc;
using namespace polyc::paths;

namespace {

struct Vec3 {
  double x, y, z;
};
double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 direction(const optics::Ray<double>& r) {
  return {r.dx, r.dy, r.direction * std::sqrt(1 - r.dx * r.dx - r.dy * r.dy)};
}

// Bare interface, textbook form: Rs = sin²(θi-θt)/sin²(θi+θt), Rp = tan²(θi-θt)/tan²(θi+θt).
double bare_reflectance(double ti, double n1, double n2) {
  const double st = n1 / n2 * std::sin(ti);
  if (st >= 1) return 1.0;
  const double tt = std::asin(st);
  if (ti < 1e-9) return std::pow((n1 - n2) / (n1 + n2), 2);
  const double rs = std::sin(ti - tt) / std::sin(ti + tt), rp = std::tan(ti - tt) / std::tan(ti + tt);
  return 0.5 * (rs * rs + rp * rp);
}

// Single layer (index nc, optical thickness design/4) by the characteristic matrix.
double coated_reflectance(double ti, double n0, double n2, double nc, double design, double lambda) {
  using C = std::complex<double>;
  const double s0 = n0 * std::sin(ti);
  const C cos0 = std::sqrt(C(1 - s0 * s0 / (n0 * n0))), cosc = std::sqrt(C(1 - s0 * s0 / (nc * nc))),
          cos2 = std::sqrt(C(1 - s0 * s0 / (n2 * n2)));
  const C delta = 2 * std::numbers::pi / lambda * nc * (design / (4 * nc)) * cosc;
  double r = 0;
  for (int pol = 0; pol < 2; ++pol) {
    const C eta0 = pol == 0 ? n0 * cos0 : n0 / cos0, etac = pol == 0 ? nc * cosc : nc / cosc,
            eta2 = pol == 0 ? n2 * cos2 : n2 / cos2;
    const C i(0, 1);
    const C B = std::cos(delta) + i * std::sin(delta) / etac * eta2;
    const C Cc = i * etac * std::sin(delta) + std::cos(delta) * eta2;
    const C amp = (eta0 * B - Cc) / (eta0 * B + Cc);
    r += 0.5 * std::norm(amp);
  }
  return r;
}

// The Fresnel product along `path` for the physical input ray, independently of paths/fresnel.h.
double independent_product(const LightPath& path, const ExpansionSetup& s, const double* p, bool& ok) {
  optics::Ray<double> ray;
  ray.x = p[0];
  ray.y = p[1];
  ray.dx = p[2];
  ray.dy = p[3];
  const double lambda = s.scene.lambda_nm;
  double product = 1;
  optics::Ray<double> before = ray;
  auto observer =
      [&](const optics::Event& e, size_t k, const optics::Ray<double>& after, const optics::InterfaceHit<double>*) {
    if (e.kind == optics::EventKind::Refract || e.kind == optics::EventKind::Reflect) {
      const Vec3 di = direction(before), dt = direction(after);
      const double n1 = optics::index_of(e.before, lambda);
      const bool reflect = e.kind == optics::EventKind::Reflect;
      const double n2 = optics::index_of(reflect ? path.beyond[k] : e.after, lambda);
      double cos_i;
      if (reflect) {
        const Vec3 w{dt.x - di.x, dt.y - di.y, dt.z - di.z};
        cos_i = 0.5 * std::sqrt(dot(w, w));
      } else {
        // n2 d_t - n1 d_i is along the normal (vector Snell).
        const double n1r = optics::index_of(e.before, lambda), n2r = optics::index_of(e.after, lambda);
        const Vec3 w{n2r * dt.x - n1r * di.x, n2r * dt.y - n1r * di.y, n2r * dt.z - n1r * di.z};
        cos_i = std::abs(dot(di, w)) / std::sqrt(dot(w, w));
      }
      const double ti = std::acos(std::min(1.0, cos_i));
      const double R = e.coated ? coated_reflectance(ti, n1, n2, e.coating_index, e.coating_design_nm, lambda)
                                : bare_reflectance(ti, n1, n2);
      product *= reflect ? R : 1 - R;
    }
    before = after;
  };
  const optics::TraceStatus st = optics::transfer(path.path, ray, lambda, 0.0, observer);
  ok = st.ok();
  return product;
}

} // namespace

TEST_CASE("transmittance polynomial vs an independent Fresnel product", "[paths][fresnel]") {
  LensSystem lens = frontend::parse_lens_string(test::kTessarFx, "brendel-tessar.fx", "fx").lens;
  // Coat the outer surfaces (MgF2 quarter wave at 550 nm); the cemented ones stay bare.
  for (int k : {0, 2, 4, 5, 7}) {
    lens.surfaces[size_t(k)].coating.present = true;
    lens.surfaces[size_t(k)].coating.index = 1.38;
    lens.surfaces[size_t(k)].coating.design_wavelength_nm = 550;
  }
  Scene scene;
  scene.lambda_nm = 520;
  for (auto [i, j] : {std::pair{-1, -1}, std::pair{1, 5}, std::pair{0, 7}, std::pair{4, 5}}) {
    double previous = 1e300;
    for (int degree : {2, 4, 6}) {
      const ExpansionSetup s = make_setup(lens, scene, degree);
      const LightPath path = i < 0 ? image_path(lens, s.path_options) : ghost_path(lens, i, j, s.path_options);
      INFO(path.path.name << " degree " << degree);
      const poly::PolySystem sys = expand_path(path, s);
      const size_t t_index = sys.outputs.size() - 1;
      REQUIRE(sys.outputs[t_index].name == "T");
      double worst = 0, t0 = 0;
      int rays = 0;
      std::vector<double> out(sys.outputs.size());
      // Ghost reflectances vary fast with the angle inside the glass: "near the axis" is smaller.
      const double scale = path.ghost ? 0.1 : 0.3;
      for (const auto& p : test::sample_inputs(s, 40, scale)) {
        bool ok = false;
        const double independent = independent_product(path, s, p.data(), ok);
        const ExactOutputs exact = exact_outputs(path, s, p.data());
        CHECK(ok == exact.status.ok());
        if (!ok) continue; // misses a surface (steep ghosts at the rim of the sample domain)
        ++rays;
        // The double instantiation of the same Fresnel code equals the independent product.
        CHECK(exact.values[t_index] == Approx(independent).epsilon(1e-10));
        poly::evaluate(sys, p.data(), out.data());
        worst = std::max(worst, std::abs(out[t_index] - independent));
        t0 = std::max(t0, independent);
      }
      INFO("max |T_poly - T_exact| = " << worst << " (T up to " << t0 << ") over " << rays << " rays");
      CHECK(rays >= 30);
      CHECK(worst < previous);
      previous = worst;
      if (degree >= 4) CHECK(worst < 1e-3 * t0);
    }
  }
}

TEST_CASE("coating lowers reflectance: quarter wave of index sqrt(n) at its design wavelength is ~0",
          "[paths][fresnel]") {
  const double n = 1.9, nc = std::sqrt(n);
  const double bare = reflectance<double>(1.0, 1.0, n, CoatingLayer{}, 550.0);
  const double coated = reflectance<double>(1.0, 1.0, n, CoatingLayer{true, nc, 550.0}, 550.0);
  CHECK(bare == Approx(std::pow((n - 1) / (n + 1), 2)).epsilon(1e-14));
  CHECK(coated < 1e-15);
  // MgF2 on crown glass at 45° and 450 nm, against the characteristic matrix.
  const double ti = std::numbers::pi / 4;
  CHECK(reflectance<double>(std::cos(ti), 1.0, 1.52, CoatingLayer{true, 1.38, 550.0}, 450.0) ==
        Approx(coated_reflectance(ti, 1.0, 1.52, 1.38, 550.0, 450.0)).epsilon(1e-12));
  // From inside the glass towards air beyond the critical angle: total reflection.
  CHECK(reflectance<double>(std::cos(0.8), 1.52, 1.0, CoatingLayer{}, 550.0) == 1.0);
}
