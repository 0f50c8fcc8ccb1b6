// Single optical elements as stand-alone expansions (paper Table 1): the event kinds that
// `polyc stats --element KIND` and the Table 1 test expand, with their parameters.
#pragma once
#include "compiler/optics/expansion.h"

#include <optional>
#include <string>
#include <vector>

namespace polyc::optics {

enum class ElementKind {
  RefractSphere,
  ReflectSphere,
  RefractCylinderX, // cylinder AXIS along x: straight in x, curved in y (paper Table 1 (c))
  ReflectCylinderX, // (d)
  RefractCylinderY, // axis along y: curved in x
  ReflectCylinderY,
  Propagate, // (e)
};

// "refract-sphere", "reflect-sphere", "refract-cylinder-x", ..., "propagate".
std::string element_name(ElementKind kind);
std::optional<ElementKind> parse_element_kind(const std::string& name);
const std::vector<ElementKind>& all_element_kinds();

struct ElementParameters {
  double radius = 1.0;   // mm; O(1) so that coefficients of all degrees are comparable
  double n1 = 1.0;       // index before (and of the mirror's medium)
  double n2 = 1.5;       // index after (refraction)
  double distance = 1.0; // mm (propagate)
};

// The element's expansion over (x, y, dx, dy) at the axis, degree `degree`, outputs x, y, dx, dy.
poly::TpsSystem expand_element(ElementKind kind, const ElementParameters& p, int degree);

// A coefficient counts as nonzero when |c| > rel_tolerance · max |c| over the output's
// coefficients (exact zeros never count). Table 1 needs a tolerance because a few coefficients
// that vanish in exact arithmetic come out as rounding residue after cancellation.
inline constexpr double kTermCountTolerance = 1e-12;

// counts[k][d]: nonzero terms of total degree d (0..N) in output k.
std::vector<std::vector<int>> term_counts(const poly::TpsSystem& system, double rel_tolerance = kTermCountTolerance);

// The `polyc stats` table: one line per output, "NAME c1 c2 … cN" (terms of degree 1..N; the
// constant term is not listed). Shared by the element mode and the lens mode of the command.
std::string format_term_counts(const std::vector<std::string>& names, const std::vector<std::vector<int>>& counts,
                               int degree);

} // namespace polyc::optics
