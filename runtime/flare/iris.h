// The aperture stop's opening as the renderer tests it: a circle, or a regular n-blade polygon
// inscribed in that circle and rotated; applied to every recorded stop pass of a ray.
#pragma once
#include <string>
#include <vector>

namespace polyc::flare {

class Iris {
public:
  Iris() = default;
  // radius_mm: the stop's semi-aperture (polygon vertices lie on this circle).
  // blades: 0 for a circle, otherwise >= 3. rotation_deg: of the first vertex from +x.
  Iris(double radius_mm, int blades = 0, double rotation_deg = 0.0);

  // Point-in-iris at a stop plane, in mm. A convex polygon is the intersection of its edges'
  // half-planes, so the test is one dot product per blade.
  bool contains(double x, double y) const {
    if (x * x + y * y > radius2_) return false; // outside the circumcircle: out for any shape
    for (const Edge& e : edges_)
      if (e.nx * x + e.ny * y > apothem_) return false;
    return true;
  }

  double radius() const { return radius_; }
  int blades() const { return blades_; }
  double rotation_deg() const { return rotation_deg_; }
  // Open area in mm² (π r² or n/2 r² sin(2π/n)).
  double area() const;
  std::string describe() const;

  // The opening as the intersection of half-planes nx·x + ny·y <= offset: the blades, or for a
  // circle a regular polygon of `circle_sides` sides with the circle's area (edges within
  // 1e-4 r of the circle at 256 sides). Cells of the rasterizer are clipped against these.
  struct HalfPlane {
    double nx, ny, offset;
  };
  std::vector<HalfPlane> half_planes(int circle_sides = 256) const;

private:
  struct Edge {
    double nx, ny; // outward unit normal
  };
  double radius_ = 0.0, radius2_ = 0.0, apothem_ = 0.0;
  int blades_ = 0;
  double rotation_deg_ = 0.0;
  std::vector<Edge> edges_;
};

} // namespace polyc::flare
