// The transmittance polynomial T against an independently computed Fresnel product on the exact
// ray: angles from the ray directions before and after each event (not the surface normal the
// optics core reports), s/p reflectances in the textbook sine/tangent form, and the coating by the
// thin-film characteristic matrix in complex arithmetic.
#include "compiler/optics/transfer.h"
#include "compiler/paths/expand.h"
#include "frontend/coatings.h"
#include "frontend/load.h"
#include "tests/paths/sample_rays.h"
#include "tests/paths/test_lenses.h"

#include <catch2/catch.hpp>

#include <algorithm>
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

// A stack of films (air side first, traversed in `order`) by the characteristic matrix in
// complex arithmetic.
double stack_reflectance(double ti, double n0, double n2, const std::vector<optics::ThinFilm>& films, double lambda) {
  using C = std::complex<double>;
  const double s0 = n0 * std::sin(ti);
  auto cos_in = [&](double n) { return std::sqrt(C(1 - s0 * s0 / (n * n))); };
  double r = 0;
  for (int pol = 0; pol < 2; ++pol) {
    auto eta = [&](double n) { return pol == 0 ? n * cos_in(n) : n / cos_in(n); };
    const C i(0, 1);
    C m11 = 1, m12 = 0, m21 = 0, m22 = 1;
    for (const optics::ThinFilm& f : films) {
      const C delta = 2 * std::numbers::pi / lambda * f.index * f.thickness_nm * cos_in(f.index);
      const C a = std::cos(delta), b = i * std::sin(delta) / eta(f.index), c = i * eta(f.index) * std::sin(delta);
      const C n11 = m11 * a + m12 * c, n12 = m11 * b + m12 * a, n21 = m21 * a + m22 * c, n22 = m21 * b + m22 * a;
      m11 = n11, m12 = n12, m21 = n21, m22 = n22;
    }
    const C B = m11 + m12 * eta(n2), Cc = m21 + m22 * eta(n2);
    r += 0.5 * std::norm((eta(n0) * B - Cc) / (eta(n0) * B + Cc));
  }
  return r;
}

// Single layer (index nc, optical thickness design/4).
double coated_reflectance(double ti, double n0, double n2, double nc, double design, double lambda) {
  return stack_reflectance(ti, n0, n2, {{nc, design / (4 * nc)}}, lambda);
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
      std::vector<optics::ThinFilm> films = e.coating_layers;
      if (n1 > n2) std::reverse(films.begin(), films.end()); // listed from the air side
      const double R = !e.coated       ? bare_reflectance(ti, n1, n2)
                       : films.empty() ? coated_reflectance(ti, n1, n2, e.coating_index, e.coating_design_nm, lambda)
                                       : stack_reflectance(ti, n1, n2, films, lambda);
      product *= reflect ? R : 1 - R;
    }
    before = after;
  };
  const optics::TraceStatus st = optics::transfer(path.path, ray, lambda, 0.0, observer);
  ok = st.ok();
  return product;
}

// T of `path`'s polynomial at degrees 2, 4, 6 against the independent product on exact rays.
void check_transmittance(const LensSystem& lens, const std::vector<std::pair<int, int>>& paths) {
  Scene scene;
  scene.lambda_nm = 520;
  for (auto [i, j] : paths) {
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
      // Converging (until within 1e-4 of T, where the tails of the series may alternate).
      if (worst > 1e-4 * t0) CHECK(worst < previous);
      previous = worst;
      if (degree >= 4) CHECK(worst < 1e-3 * t0);
    }
  }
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
  check_transmittance(lens, {{-1, -1}, {1, 5}, {0, 7}, {4, 5}});
}

TEST_CASE("transmittance polynomial vs an independent Fresnel product: multi-layer stacks", "[paths][fresnel]") {
  LensSystem lens = frontend::parse_lens_string(test::kTessarFx, "brendel-tessar.fx", "fx").lens;
  // Every air-glass surface gets the three-layer stack (the reflections at 4 and 5 meet it from
  // both sides); one keeps a 4-layer stack of its own.
  CHECK(coat_air_glass_surfaces(lens, multi_layer_coating(550)) == 6);
  lens.surfaces[0].coating = Coating{true, 1.38, 550, {{1.38, 90}, {2.3, 20}, {1.46, 30}, {2.1, 60}}};
  check_transmittance(lens, {{1, 5}, {0, 7}, {4, 5}});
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

TEST_CASE("coating stacks: one layer is the quarter wave, empty layers are bare, R + T = 1", "[paths][fresnel]") {
  const std::vector<optics::ThinFilm> qw = {{1.38, 550.0 / (4 * 1.38)}};
  const std::vector<optics::ThinFilm> empty_films = {{1.38, 0.0}, {2.05, 0.0}};
  const std::vector<optics::ThinFilm> three = {{1.38, 99.6}, {2.05, 134.1}, {1.63, 84.4}};
  for (double n2 : {1.52, 1.9})
    for (double ti : {0.0, 0.3, 0.7, 1.2})
      for (double lambda : {400.0, 550.0, 700.0}) {
        INFO("n2 " << n2 << " incidence " << ti << " rad, " << lambda << " nm");
        const double c = std::cos(ti);
        const CoatingLayer single{true, 1.0, 550.0, &qw}, none{true, 1.0, 550.0, &empty_films};
        // From air and (below the critical angle) from the glass.
        CHECK(reflectance<double>(c, 1.0, n2, single, lambda) ==
              Approx(reflectance<double>(c, 1.0, n2, CoatingLayer{true, 1.38, 550.0}, lambda))
                  .epsilon(1e-12)
                  .margin(1e-15));
        CHECK(reflectance<double>(c, 1.0, n2, none, lambda) ==
              Approx(reflectance<double>(c, 1.0, n2, CoatingLayer{}, lambda)).epsilon(1e-12));
        const double inside = std::cos(std::asin(std::sin(ti) / n2));
        CHECK(reflectance<double>(inside, n2, 1.0, single, lambda) ==
              Approx(reflectance<double>(inside, n2, 1.0, CoatingLayer{true, 1.38, 550.0}, lambda))
                  .epsilon(1e-12)
                  .margin(1e-15));
        // The three-layer stack against the complex characteristic matrix, both directions.
        const CoatingLayer stack{true, 1.0, 550.0, &three};
        CHECK(reflectance<double>(c, 1.0, n2, stack, lambda) ==
              Approx(stack_reflectance(ti, 1.0, n2, three, lambda)).epsilon(1e-10));
        std::vector<optics::ThinFilm> back(three.rbegin(), three.rend());
        CHECK(reflectance<double>(inside, n2, 1.0, stack, lambda) ==
              Approx(stack_reflectance(std::acos(inside), n2, 1.0, back, lambda)).epsilon(1e-10));
        // Lossless films: R + T = 1 per polarization, T from the transmitted amplitude.
        double ct = 0;
        REQUIRE(cos_transmitted(c, 1.0, n2, ct));
        for (bool p : {false, true}) {
          const StackResponse<double> r = stack_response(c, 1.0, n2, ct, three, false, p, lambda);
          CHECK(r.reflectance + r.transmittance == Approx(1.0).epsilon(1e-12));
          CHECK(r.reflectance >= 0);
        }
      }
  // The broadband stack reflects less than the single layer over the visible band, on average.
  double single = 0, multi = 0;
  for (double lambda = 420; lambda <= 680; lambda += 10) {
    single += reflectance<double>(1.0, 1.0, 1.52, CoatingLayer{true, 1.38, 550.0}, lambda);
    multi += reflectance<double>(1.0, 1.0, 1.52, CoatingLayer{true, 1.0, 550.0, &three}, lambda);
  }
  CHECK(multi < 0.5 * single);
}
