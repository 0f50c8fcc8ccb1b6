// Paper Table 1 reproduced exactly: nonzero Taylor coefficients per output and degree for
// (a) spherical refraction, (b) spherical reflection, (c)/(d) cylindrical refraction/reflection
// with the cylinder axis along x (curved in y), (e) propagation. Radius 1 mm, n 1 → 1.5,
// distance 1 mm: variables of order one, counted above kTermCountTolerance (1e-12) relative.
#include "compiler/optics/elements.h"

#include <catch2/catch.hpp>

using namespace polyc::optics;

namespace {
// Counts at degrees 1, 3, 5, 7, 9 for outputs x, y, dx, dy.
using Row = std::array<int, 5>;
void check_counts(ElementKind kind, const ElementParameters& p, double tolerance, const std::array<Row, 4>& expected) {
  INFO("radius " << p.radius << ", n " << p.n1 << " -> " << p.n2 << ", tolerance " << tolerance);
  const auto counts = term_counts(expand_element(kind, p, 9), tolerance);
  REQUIRE(counts.size() == 4);
  for (int k = 0; k < 4; ++k) {
    INFO(element_name(kind) << " output " << kRayOutputNames[k]);
    for (int i = 0; i < 5; ++i) {
      INFO("degree " << 2 * i + 1);
      CHECK(counts[k][2 * i + 1] == expected[k][i]);
    }
    // Symmetric elements: only odd total degrees.
    for (int d = 0; d <= 8; d += 2) CHECK(counts[k][d] == 0);
  }
}

// The stated tolerance; exact zeros (tolerance 0: this formulation has no cancellation residue);
// and a second, non-unit parameter set, so the counts are not an accident of radius 1 or n1 = 1.
void check_table(ElementKind kind, const std::array<Row, 4>& expected) {
  check_counts(kind, ElementParameters{}, kTermCountTolerance, expected);
  check_counts(kind, ElementParameters{}, 0.0, expected);
  check_counts(kind, ElementParameters{-2.5, 1.2, 1.8, 3.0}, kTermCountTolerance, expected);
}
} // namespace

TEST_CASE("Table 1 (a): refraction at a sphere", "[table1]") {
  check_table(ElementKind::RefractSphere,
              {Row{1, 4, 18, 46, 92}, Row{1, 4, 18, 46, 92}, Row{2, 7, 23, 53, 101}, Row{2, 7, 23, 53, 101}});
}

TEST_CASE("Table 1 (b): reflection at a sphere", "[table1]") {
  check_table(ElementKind::ReflectSphere,
              {Row{1, 4, 16, 44, 90}, Row{1, 4, 16, 44, 90}, Row{2, 7, 15, 40, 83}, Row{2, 7, 15, 40, 83}});
}

TEST_CASE("Table 1 (c): refraction at a cylinder with its axis along x", "[table1]") {
  check_table(ElementKind::RefractCylinderX,
              {Row{1, 1, 4, 9, 16}, Row{1, 2, 6, 12, 20}, Row{1, 0, 0, 0, 0}, Row{2, 4, 9, 16, 25}});
}

TEST_CASE("Table 1 (d): reflection at a cylinder with its axis along x", "[table1]") {
  check_table(ElementKind::ReflectCylinderX,
              {Row{1, 1, 4, 9, 16}, Row{1, 2, 5, 10, 17}, Row{1, 0, 0, 0, 0}, Row{2, 4, 7, 12, 19}});
}

TEST_CASE("Table 1 (e): propagation", "[table1]") {
  check_table(ElementKind::Propagate, {Row{2, 2, 3, 4, 5}, Row{2, 2, 3, 4, 5}, Row{1, 0, 0, 0, 0}, Row{1, 0, 0, 0, 0}});
}

TEST_CASE("a cylinder with its axis along y is the x-axis cylinder with x and y swapped", "[table1]") {
  const auto cx = term_counts(expand_element(ElementKind::RefractCylinderX, {}, 9));
  const auto cy = term_counts(expand_element(ElementKind::RefractCylinderY, {}, 9));
  CHECK(cy[0] == cx[1]);
  CHECK(cy[1] == cx[0]);
  CHECK(cy[2] == cx[3]);
  CHECK(cy[3] == cx[2]);
}
