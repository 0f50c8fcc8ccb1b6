// The grid rasterizer (raster.h). Work items are (path, wavelength); each evaluates its vertex
// grid, clips its triangles and emits film polygons; a round of items is then drawn into the
// CoverageFilm by bands of rows, items in order, so every pixel sums in the same order.
#include "runtime/flare/raster.h"

#include "runtime/flare/coverage_film.h"
#include "runtime/flare/raster_budget.h"
#include "runtime/flare/spectral_weights.h"
#include "runtime/flare/worker_pool.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <numbers>

namespace polyc::flare {
namespace {

constexpr std::size_t kBatch = 4096; // rays per evaluator call

// One constraint region (entrance disc, or the iris at one stop pass) as half-planes in the
// plane of its positions, with the radius of a circle inside all of them for the quick test.
// The planes of an Iris are regular (normals at theta0 + k step, one offset): a point at
// distance d > r from the centre, at angle φ, is outside exactly the planes whose normal lies
// within acos(r / d) of φ, so a cell tests those few instead of all 256 of a circle.
struct Region {
  std::vector<Iris::HalfPlane> planes;
  double cx = 0, cy = 0, inner2 = 0;
  bool regular = false;
  double inner = 0, theta0 = 0, step = 0;
};

Region make_region(std::vector<Iris::HalfPlane> planes, double cx, double cy) {
  Region r;
  r.cx = cx, r.cy = cy;
  double inner = INFINITY;
  for (Iris::HalfPlane& h : planes) {
    h.offset += h.nx * cx + h.ny * cy; // planes about (cx, cy)
    inner = std::min(inner, h.offset - h.nx * cx - h.ny * cy);
  }
  r.inner2 = inner * inner * (1 - 1e-9);
  const std::size_t n = planes.size();
  if (n >= 3) {
    r.regular = true, r.inner = inner;
    r.theta0 = std::atan2(planes[0].ny, planes[0].nx), r.step = 2 * std::numbers::pi / double(n);
    for (std::size_t k = 0; k < n && r.regular; ++k) {
      const double a = r.theta0 + double(k) * r.step;
      const Iris::HalfPlane& h = planes[k];
      r.regular = std::abs(h.nx - std::cos(a)) < 1e-9 && std::abs(h.ny - std::sin(a)) < 1e-9 &&
                  std::abs(h.offset - h.nx * cx - h.ny * cy - inner) < 1e-9 * std::max(1.0, inner);
    }
  }
  r.planes = std::move(planes);
  return r;
}

// The planes that some of the points may lie outside, as a bit set (ascending order, so clipping
// applies them in the same order as a full pass); a superset: the tests themselves stay exact.
// `nearest` is, per point outside the inner circle, the plane it is furthest outside of.
struct PlaneSet {
  static constexpr int kMax = 256;
  std::uint64_t bits[kMax / 64] = {};
  int nearest[4] = {};
  int outside = 0;                 // points outside the inner circle
  bool all = false;                // every plane (not regular, or more than kMax)
  void set_range(int lo, int hi) { // lo..hi inclusive, 0 <= lo <= hi < kMax
    for (int w = lo / 64; w <= hi / 64; ++w) {
      const int a = std::max(lo - 64 * w, 0), b = std::min(hi - 64 * w, 63);
      const std::uint64_t hi_mask = b == 63 ? ~0ull : (1ull << (b + 1)) - 1;
      bits[w] |= hi_mask & ~((1ull << a) - 1);
    }
  }
  template <class F> void for_each(int n, F&& f) const {
    if (all) {
      for (int k = 0; k < n; ++k) f(k);
      return;
    }
    for (int w = 0; w * 64 < n; ++w)
      for (std::uint64_t m = bits[w]; m; m &= m - 1) f(64 * w + std::countr_zero(m));
  }
};

// A vertex against one Region, found once per vertex (a vertex serves up to six triangles): inside
// the inner circle (nothing to test), or the planes it may be outside of, lo..hi (unwrapped
// indices), and the plane nearest its angle.
struct VertexSide {
  bool inside = false;
  int lo = 0, hi = 0, nearest = 0;
};

VertexSide side_of(const Region& r, double x, double y) {
  VertexSide v;
  const double dx = x - r.cx, dy = y - r.cy, d2 = dx * dx + dy * dy;
  v.inside = d2 <= r.inner2;
  const int n = int(r.planes.size());
  if (v.inside || !r.regular || n > PlaneSet::kMax) return v;
  const double phi = std::atan2(dy, dx), alpha = std::acos(std::min(1.0, r.inner / std::sqrt(d2)));
  const double t = (phi - r.theta0) / r.step;
  v.nearest = ((int(std::lround(t)) % n) + n) % n;
  // Half a step of margin on each side against rounding; extra planes cost only a test.
  v.lo = int(std::ceil(t - alpha / r.step - 0.5)), v.hi = int(std::floor(t + alpha / r.step + 0.5));
  return v;
}

PlaneSet candidate_planes(const Region& r, const std::vector<VertexSide>& side, const int* v, int nv) {
  PlaneSet set;
  const int n = int(r.planes.size());
  if (!r.regular || n > PlaneSet::kMax) {
    set.all = true; // and no nearest planes (outside stays 0)
    return set;
  }
  for (int i = 0; i < nv; ++i) {
    const VertexSide& s = side[std::size_t(v[i])];
    if (s.inside) continue;
    set.nearest[set.outside++] = s.nearest;
    if (s.hi - s.lo + 1 >= n) {
      set.set_range(0, n - 1);
      continue;
    }
    const int l = ((s.lo % n) + n) % n, h = l + (s.hi - s.lo);
    if (h < n) set.set_range(l, h);
    else set.set_range(l, n - 1), set.set_range(0, h - n);
  }
  return set;
}

// The path's values at a grid of entrance points, stored per vertex.
struct VertexGrid {
  int nx = 0, ny = 0; // vertices a side
  std::vector<float> ex, ey, fx, fy, w, sx[kMaxStopPasses], sy[kMaxStopPasses];
  std::vector<float> margin[kMaxMargins]; // PathOutputs::margin: >= 0 the ray survives
  std::vector<std::uint8_t> valid;
  std::vector<VertexSide> disc, iris[kMaxStopPasses]; // against the entrance disc, the iris at each pass
  void resize(std::size_t n, int margins) {
    for (auto* v : {&ex, &ey, &fx, &fy, &w}) v->resize(n);
    disc.resize(n);
    for (int p = 0; p < kMaxStopPasses; ++p) sx[p].resize(n), sy[p].resize(n), iris[p].resize(n);
    for (int m = 0; m < margins; ++m) margin[m].resize(n);
    valid.resize(n);
  }
};

// Evaluator buffers of one worker.
struct Buffers {
  Buffers() {
    for (auto* v : {&x, &y, &dx, &dy, &lambda, &sx, &sy, &t, &s0x, &s0y, &s1x, &s1y, &s2x, &s2y, &irr})
      v->resize(kBatch);
    valid.resize(kBatch);
  }
  std::vector<float> x, y, dx, dy, lambda, sx, sy, t, s0x, s0y, s1x, s1y, s2x, s2y;
  std::vector<float> margin[kMaxMargins]; // sized on first use

  std::vector<std::uint8_t> valid;
  std::vector<double> poly;
  std::vector<float> irr;
};

struct Poly {
  std::uint32_t first; // vertex index into ItemResult::xy / 2
  std::uint32_t n;
  float y0, y1; // row span, for the band test
  std::array<double, 3> value;
};

// A directed edge of a grid's unclipped quads and triangles (ItemRasterizer::grid_edges): the
// boundary density (energy / signed film area, per pixel²) of the shape on its left minus that of
// the shape on its right.
struct Edge {
  float x0, y0, x1, y1;
  double density;
};

struct ItemResult {
  std::vector<float> xy;
  std::vector<Poly> polys;
  std::vector<Edge> edges;
  std::array<double, 3> rgb{}; // colour per unit of Edge::density
  std::uint64_t shapes = 0;    // polygons and shared-edge shapes drawn (for their mean area)
  std::uint64_t rays = 0, cells = 0, lit = 0, landed = 0;
  double flux = 0;      // lux · mm²
  double film_area = 0; // Σ |area| of the polygons drawn, pixels²
  double peak = 0;      // the largest illuminance one of its polygons puts on a pixel, lux
  int level = 0;        // coarse film level it is drawn into (pixels 2^level wide)
  bool culled = false;  // below RenderSettings::raster_cull: not drawn
  // Its shapes by drawing band, found while the items are rasterized (so that no band scans the
  // others' shapes): band b draws band_shapes[band_begin[b] .. band_begin[b + 1]), in shape order
  // (polygons, then edges), each as its index | kEdgeBit for an edge.
  std::vector<std::uint32_t> band_begin, band_shapes;
};

constexpr std::uint32_t kEdgeBit = 1u << 31;

// A polygon or edge of a round's item, binned into the sub-band that draws it.
struct DrawRef {
  std::uint32_t item, index;
  bool poly;
};

// Film per drawing sub-band (4 MB measured faster than 1 MB and 256 KB: each sub-band an edge
// spans costs its set-up once more) and work items per round (the more items a round draws, the
// more row steps each sub-band's rows serve while in cache). docs/BENCHMARKS.md, "Sub-banded
// drawing".
constexpr std::size_t kSubBandBytes = std::size_t(4) << 20, kRoundItems = 512;

struct Item {
  std::size_t plan; // index into the survey
  int lambda;       // wavelength index
};

// Cells a side of a path without a budget: --grid, or with --cell-px about that many pixels per
// cell on the pilot's image of the path (at least 8, at most --grid).
int full_grid(const RenderSettings& rs, const PathStats& st) {
  const int g = std::max(1, rs.raster_grid);
  if (!(rs.raster_cell_px > 0) || !(st.film_x1 >= st.film_x0)) return g;
  // The pilot's image (its 48² ray centres) underestimates the extent by about a cell.
  const double extent = 1.25 * std::max(st.film_x1 - st.film_x0, st.film_y1 - st.film_y0) / rs.film.pitch_mm();
  return std::clamp(static_cast<int>(std::ceil(extent / rs.raster_cell_px)), std::min(8, g), g);
}

class ItemRasterizer {
public:
  ItemRasterizer(const PathEvaluator& lens, const RenderSettings& rs, const Light& light, const PathStats& st,
                 const Region& disc, const Region& iris, int passes, int margins, double nm, std::array<double, 3> rgb,
                 double y, Buffers& buf, ItemResult& out)
      : lens_(lens), rs_(rs), light_(light), st_(st), disc_(disc), iris_(iris), passes_(passes), margins_(margins),
        nm_(float(nm)), rgb_(rgb), y_(y), buf_(buf), out_(out) {}

  void run() {
    const int g = std::max(1, st_.raster_grid);
    VertexGrid grid;
    evaluate(grid, st_.rect_x0, st_.rect_y0, st_.rect_x1, st_.rect_y1, g, g);
    struct Refine {
      int i, j, s;
    };
    std::vector<Refine> refine;
    out_.rgb = rgb_;
    const bool shared = rs_.raster_shared_edges;
    std::vector<double> rho(shared ? 2 * std::size_t(g) * g : 0, 0.0), sub_rho;
    // A path the budget made coarser refines only cells that would be large at its full grid
    // too: refinement must not undo the budget.
    const double coarse = double(full_grid(rs_, st_)) / g;
    const double limit = std::max(rs_.raster_refine_px, 1e-3) * coarse * coarse;
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i) {
        const int v00 = j * (g + 1) + i, v10 = v00 + 1, v01 = v00 + g + 1, v11 = v01 + 1;
        if (!(grid.valid[v00] && grid.valid[v10] && grid.valid[v01] && grid.valid[v11])) continue;
        ++out_.cells;
        // Every vertex outside one half-plane: the clipping of its triangles would leave nothing.
        if (!may_pass(grid, {v00, v10, v11, v01})) continue;
        if (rs_.raster_max_refine > 1) {
          const double a1 = signed_area(grid, v00, v10, v11), a2 = signed_area(grid, v00, v11, v01);
          const double area = std::abs(a1) + std::abs(a2);
          const bool fold = (a1 > 0) != (a2 > 0) && std::min(std::abs(a1), std::abs(a2)) > 1e-3;
          if ((area > limit || fold) && near_frame(grid, {v00, v10, v11, v01})) {
            const int s = std::clamp(static_cast<int>(std::ceil(std::sqrt(area / limit))), 2, rs_.raster_max_refine);
            refine.push_back({i, j, s});
            continue;
          }
        }
        cell(grid, v00, v10, v11, v01, shared ? &rho[2 * (std::size_t(j) * g + i)] : nullptr);
      }
    if (shared) grid_edges(grid, g, g, rho);
    const double cw = (st_.rect_x1 - st_.rect_x0) / g, ch = (st_.rect_y1 - st_.rect_y0) / g;
    VertexGrid sub; // reused: its buffers are allocated once per item
    for (const Refine& r : refine) {
      const double x0 = st_.rect_x0 + r.i * cw, y0 = st_.rect_y0 + r.j * ch;
      evaluate(sub, x0, y0, x0 + cw, y0 + ch, r.s, r.s);
      if (shared) sub_rho.assign(2 * std::size_t(r.s) * r.s, 0.0);
      for (int j = 0; j < r.s; ++j)
        for (int i = 0; i < r.s; ++i) {
          const int v00 = j * (r.s + 1) + i, v10 = v00 + 1, v01 = v00 + r.s + 1, v11 = v01 + 1;
          if (sub.valid[v00] && sub.valid[v10] && sub.valid[v01] && sub.valid[v11] &&
              may_pass(sub, {v00, v10, v11, v01}))
            cell(sub, v00, v10, v11, v01, shared ? &sub_rho[2 * (std::size_t(j) * r.s + i)] : nullptr);
        }
      if (shared) grid_edges(sub, r.s, r.s, sub_rho);
    }
  }

private:
  // Vertices (nx + 1) × (ny + 1) over [x0, x1] × [y0, y1].
  void evaluate(VertexGrid& grid, double x0, double y0, double x1, double y1, int cx, int cy) {
    grid.nx = cx + 1, grid.ny = cy + 1;
    const std::size_t total = std::size_t(grid.nx) * grid.ny;
    grid.resize(total, margins_);
    const FilmGeometry& film = rs_.film;
    PathOutputs o;
    o.sensor_x = buf_.sx.data(), o.sensor_y = buf_.sy.data(), o.transmittance = buf_.t.data();
    o.stop_x[0] = buf_.s0x.data(), o.stop_y[0] = buf_.s0y.data();
    o.stop_x[1] = buf_.s1x.data(), o.stop_y[1] = buf_.s1y.data();
    o.stop_x[2] = buf_.s2x.data(), o.stop_y[2] = buf_.s2y.data();
    o.valid = buf_.valid.data();
    for (int m = 0; m < margins_; ++m) {
      buf_.margin[m].resize(kBatch);
      o.margin[m] = buf_.margin[m].data();
    }
    for (std::size_t begin = 0; begin < total; begin += kBatch) {
      const std::size_t n = std::min(kBatch, total - begin);
      std::vector<float>& irr = buf_.irr;
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t v = begin + k;
        const double px = x0 + (x1 - x0) * double(v % grid.nx) / cx;
        const double py = y0 + (y1 - y0) * double(v / grid.nx) / cy;
        const Light::EntranceRay r = light_.ray_at(px, py);
        buf_.x[k] = float(px), buf_.y[k] = float(py), buf_.dx[k] = float(r.dx), buf_.dy[k] = float(r.dy);
        buf_.lambda[k] = nm_;
        irr[k] = float(r.irradiance_factor);
      }
      lens_.evaluate(st_.path, {n, buf_.x.data(), buf_.y.data(), buf_.dx.data(), buf_.dy.data(), buf_.lambda.data()},
                     o);
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t v = begin + k;
        grid.ex[v] = buf_.x[k], grid.ey[v] = buf_.y[k];
        grid.fx[v] = float(film.column(o.sensor_x[k])), grid.fy[v] = float(film.row(o.sensor_y[k]));
        grid.w[v] = std::max(0.0f, o.transmittance[k]) * irr[k];
        bool ok = o.valid[k] && std::isfinite(grid.fx[v]) && std::isfinite(grid.fy[v]) && std::isfinite(grid.w[v]);
        for (int p = 0; p < passes_; ++p) {
          grid.sx[p][v] = o.stop_x[p][k], grid.sy[p][v] = o.stop_y[p][k];
          ok = ok && std::isfinite(o.stop_x[p][k]) && std::isfinite(o.stop_y[p][k]);
        }
        for (int m = 0; m < margins_; ++m) grid.margin[m][v] = o.margin[m][k];
        grid.valid[v] = ok;
        if (!ok) continue;
        grid.disc[v] = side_of(disc_, grid.ex[v], grid.ey[v]);
        for (int p = 0; p < passes_; ++p) grid.iris[p][v] = side_of(iris_, grid.sx[p][v], grid.sy[p][v]);
      }
    }
    out_.rays += total;
  }

  // False when the cell's film quad, widened by its own extent on every side, misses the frame.
  // Such a cell is not refined (drawn as is: off the frame, nothing), on the assumption that the
  // map bends a cell's image by less than the cell's own extent, so its sub-cells would land off
  // the frame too. Not exact: a cell whose true image reaches that far would lose its part on
  // the frame (none did on the anamorphic, the tessar and the Canon zoom: docs/BENCHMARKS.md).
  bool near_frame(const VertexGrid& g, std::array<int, 4> v) const {
    float xlo = g.fx[v[0]], xhi = xlo, ylo = g.fy[v[0]], yhi = ylo;
    for (int k : v)
      xlo = std::min(xlo, g.fx[k]), xhi = std::max(xhi, g.fx[k]), ylo = std::min(ylo, g.fy[k]),
      yhi = std::max(yhi, g.fy[k]);
    const float w = xhi - xlo, h = yhi - ylo;
    return xhi + w >= 0 && xlo - w < rs_.film.width && yhi + h >= 0 && ylo - h < rs_.film.height;
  }

  static double signed_area(const VertexGrid& g, int a, int b, int c) {
    return 0.5 * ((double(g.fx[b]) - g.fx[a]) * (double(g.fy[c]) - g.fy[a]) -
                  (double(g.fx[c]) - g.fx[a]) * (double(g.fy[b]) - g.fy[a]));
  }

  // False when some region's half-plane has every vertex of the cell outside it.
  bool may_pass(const VertexGrid& g, std::array<int, 4> v) const {
    auto check = [&](const Region& r, const std::vector<float>& px, const std::vector<float>& py,
                     const std::vector<VertexSide>& side) {
      bool inside = true;
      for (int k : v) inside = inside && side[std::size_t(k)].inside;
      if (inside) return true;
      const PlaneSet set = candidate_planes(r, side, v.data(), int(v.size()));
      bool out = false;
      set.for_each(int(r.planes.size()), [&](int c) {
        const Iris::HalfPlane& h = r.planes[std::size_t(c)];
        bool all = true;
        for (int k : v) all = all && h.nx * px[k] + h.ny * py[k] > h.offset;
        out = out || all;
      });
      return !out;
    };
    if (!check(disc_, g.ex, g.ey, g.disc)) return false;
    for (int p = 0; p < passes_; ++p)
      if (!check(iris_, g.sx[p], g.sy[p], g.iris[p])) return false;
    for (int m = 0; m < margins_; ++m) {
      bool lost = true;
      for (int k : v) lost = lost && g.margin[m][k] < 0;
      if (lost) return false;
    }
    return true;
  }

  // True when every vertex lies inside every region's inner circle: nothing to clip.
  bool inside_all(const VertexGrid& g, std::array<int, 4> v) const {
    auto in = [&](const std::vector<VertexSide>& side) {
      for (int k : v)
        if (!side[std::size_t(k)].inside) return false;
      return true;
    };
    if (!in(g.disc)) return false;
    for (int p = 0; p < passes_; ++p)
      if (!in(g.iris[p])) return false;
    for (int m = 0; m < margins_; ++m)
      for (int k : v)
        if (g.margin[m][k] < 0) return false;
    return true;
  }

  // The edges of a grid of cx × cy cells, each edge once. Cell (i, j) has two triangles,
  // (v00, v10, v11) with boundary density rho[2 (j cx + i)] and (v00, v11, v01) with the next
  // (energy / signed film area in that vertex order; 0: drawn otherwise, or not at all; a quad
  // has both at its density, so its diagonal cancels). An edge carries the difference of the
  // densities on its two sides (equal ones cancel exactly), so an unclipped region costs its
  // grid lines: about half the edges of one polygon per cell, a third of two triangles.
  void grid_edges(const VertexGrid& g, int cx, int cy, const std::vector<double>& rho) {
    auto r = [&](int i, int j, int t) {
      return i < 0 || j < 0 || i >= cx || j >= cy ? 0.0 : rho[2 * (std::size_t(j) * cx + i) + t];
    };
    auto edge = [&](int a, int b, double d) {
      if (d != 0) out_.edges.push_back({g.fx[a], g.fy[a], g.fx[b], g.fy[b], d});
    };
    const int n = cx + 1;
    for (int j = 0; j <= cy; ++j) // along a row of vertices: (i, j)'s first triangle, (i, j - 1)'s second
      for (int i = 0; i < cx; ++i) edge(j * n + i, j * n + i + 1, r(i, j, 0) - r(i, j - 1, 1));
    for (int j = 0; j < cy; ++j) // along a column: (i - 1, j)'s first triangle, (i, j)'s second
      for (int i = 0; i <= cx; ++i) edge(j * n + i, (j + 1) * n + i, r(i - 1, j, 0) - r(i, j, 1));
    for (int j = 0; j < cy; ++j) // the diagonals v00 -> v11
      for (int i = 0; i < cx; ++i) edge(j * n + i, (j + 1) * n + i + 1, r(i, j, 1) - r(i, j, 0));
  }

  // A cell: one quad carrying both triangles' flux where nothing clips it and it does not
  // fold; otherwise its two triangles, each clipped exactly. With `rho` (two slots), such a quad
  // wider than a pixel, or a triangle nothing clips, leaves its boundary density there for
  // grid_edges instead of a polygon.
  void cell(const VertexGrid& g, int v00, int v10, int v11, int v01, double* rho) {
    const double a1 = signed_area(g, v00, v10, v11), a2 = signed_area(g, v00, v11, v01);
    if ((a1 > 0) == (a2 > 0) && inside_all(g, {v00, v10, v11, v01})) {
      auto ent = [&](int a, int b, int c) {
        return std::abs((double(g.ex[b]) - g.ex[a]) * (double(g.ey[c]) - g.ey[a]) -
                        (double(g.ex[c]) - g.ex[a]) * (double(g.ey[b]) - g.ey[a])) /
               2;
      };
      const double energy = ent(v00, v10, v11) * (double(g.w[v00]) + g.w[v10] + g.w[v11]) / 3 +
                            ent(v00, v11, v01) * (double(g.w[v00]) + g.w[v11] + g.w[v01]) / 3;
      if (!(energy > 0)) return;
      const float xy[8] = {g.fx[v00], g.fy[v00], g.fx[v10], g.fy[v10], g.fx[v11], g.fy[v11], g.fx[v01], g.fy[v01]};
      emit(xy, 4, energy, 0.25 * (double(xy[0]) + xy[2] + xy[4] + xy[6]),
           0.25 * (double(xy[1]) + xy[3] + xy[5] + xy[7]), rho);
      if (rho) rho[1] = rho[0];
      return;
    }
    triangle(g, v00, v10, v11, rho);
    triangle(g, v00, v11, v01, rho ? rho + 1 : nullptr);
  }

  // A film polygon carrying `energy` (mm² · T · irradiance); (cx, cy) decides whether it lands.
  // With `rho` (a grid quad or an unclipped triangle), one that spans more than a pixel sets
  // *rho to its boundary density instead (add_polygon deposits one within a pixel as a point).
  void emit(const float* xy, int n, double energy, double cx, double cy, double* rho = nullptr) {
    ++out_.lit;
    if (cx >= 0 && cx < rs_.film.width && cy >= 0 && cy < rs_.film.height) {
      ++out_.landed;
      out_.flux += energy * y_;
    }
    Poly poly;
    poly.first = std::uint32_t(out_.xy.size() / 2);
    poly.n = std::uint32_t(n);
    poly.y0 = INFINITY, poly.y1 = -INFINITY;
    float xlo = INFINITY, xhi = -INFINITY;
    for (int k = 0; k < n; ++k) {
      xlo = std::min(xlo, xy[2 * k]), xhi = std::max(xhi, xy[2 * k]);
      poly.y0 = std::min(poly.y0, xy[2 * k + 1]), poly.y1 = std::max(poly.y1, xy[2 * k + 1]);
    }
    if (xhi < 0 || xlo >= rs_.film.width || poly.y1 < 0 || poly.y0 >= rs_.film.height) return; // off the frame
    const double signed_area = polygon_area(xy, n), area = std::abs(signed_area);
    out_.film_area += area;
    out_.peak = std::max(out_.peak, energy * y_ / (std::max(area, 1.0) * rs_.film.pixel_area_mm2()));
    ++out_.shapes;
    if (rho && area > 1e-9 && (std::floor(xlo) != std::floor(xhi) || std::floor(poly.y0) != std::floor(poly.y1))) {
      *rho = energy / signed_area;
      return;
    }
    out_.xy.insert(out_.xy.end(), xy, xy + 2 * n);
    for (int k = 0; k < 3; ++k) poly.value[k] = energy * rgb_[k];
    out_.polys.push_back(poly);
  }

  // Clips the parameter triangle (0,0), (1,0), (0,1) by `r` for positions at vertices a, b, c.
  // False when nothing is left.
  bool clip(const Region& r, const std::vector<float>& px, const std::vector<float>& py,
            const std::vector<VertexSide>& side, int a, int b, int c) {
    if (side[std::size_t(a)].inside && side[std::size_t(b)].inside && side[std::size_t(c)].inside) return true;
    const int v[3] = {a, b, c};
    const PlaneSet set = candidate_planes(r, side, v, 3);
    auto f = [&](const Iris::HalfPlane& h, int k) { return h.nx * px[k] + h.ny * py[k] - h.offset; };
    // All three points outside one plane (try the ones each is furthest outside of first):
    // nothing passes, as the full pass below would find.
    for (int i = 0; i < set.outside; ++i) {
      const Iris::HalfPlane& h = r.planes[std::size_t(set.nearest[i])];
      if (f(h, a) > 0 && f(h, b) > 0 && f(h, c) > 0) return false;
    }
    bool alive = true;
    set.for_each(int(r.planes.size()), [&](int k) {
      if (!alive) return;
      const Iris::HalfPlane& h = r.planes[std::size_t(k)];
      const double fa = f(h, a), fb = f(h, b), fc = f(h, c);
      if (fa <= 0 && fb <= 0 && fc <= 0) return;
      if (fa > 0 && fb > 0 && fc > 0) {
        alive = false;
        return;
      }
      // Affine in the parameters (s, t): f = fa + s (fb - fa) + t (fc - fa).
      clip_half_plane(buf_.poly, fb - fa, fc - fa, fa);
      clipped_ = true;
      if (buf_.poly.size() < 6) alive = false;
    });
    return alive;
  }

  // With `rho`, a triangle nothing clips (drawn whole) leaves its boundary density there.
  void triangle(const VertexGrid& g, int a, int b, int c, double* rho) {
    buf_.poly.assign({0.0, 0.0, 1.0, 0.0, 0.0, 1.0});
    clipped_ = false;
    if (!clip(disc_, g.ex, g.ey, g.disc, a, b, c)) return;
    for (int p = 0; p < passes_; ++p)
      if (!clip(iris_, g.sx[p], g.sy[p], g.iris[p], a, b, c)) return;
    // Validity margins: linear across the triangle between its vertices' values, clipped at the
    // zero crossing (the margin itself is a polynomial of the entrance point; over a cell it is
    // taken as affine, like the film position).
    for (int m = 0; m < margins_; ++m) {
      const std::vector<float>& mg = g.margin[std::size_t(m)];
      const double fa = -double(mg[a]), fb = -double(mg[b]), fc = -double(mg[c]); // > 0: lost
      if (fa <= 0 && fb <= 0 && fc <= 0) continue;
      if (fa > 0 && fb > 0 && fc > 0) return;
      clip_half_plane(buf_.poly, fb - fa, fc - fa, fa);
      clipped_ = true;
      if (buf_.poly.size() < 6) return;
    }
    const std::vector<double>& q = buf_.poly;
    const int n = int(q.size() / 2);
    // Parameter-space area and centroid of what passes.
    double area = 0, cs = 0, ct = 0;
    for (int k = 0; k < n; ++k) {
      const int m = k + 1 == n ? 0 : k + 1;
      const double cr = q[2 * k] * q[2 * m + 1] - q[2 * m] * q[2 * k + 1];
      area += cr, cs += (q[2 * k] + q[2 * m]) * cr, ct += (q[2 * k + 1] + q[2 * m + 1]) * cr;
    }
    area *= 0.5;
    if (!(area > 1e-12)) return;
    cs /= 6 * area, ct /= 6 * area;
    // ∫ T·irradiance over the entrance area: the affine interpolant at the centroid times the area.
    const double w = g.w[a] + cs * (g.w[b] - g.w[a]) + ct * (g.w[c] - g.w[a]);
    const double ent = std::abs((double(g.ex[b]) - g.ex[a]) * (double(g.ey[c]) - g.ey[a]) -
                                (double(g.ex[c]) - g.ex[a]) * (double(g.ey[b]) - g.ey[a]));
    const double energy = w * ent * area; // mm² · T · irradiance factor
    if (!(energy > 0)) return;
    const double fx = g.fx[a], fy = g.fy[a], ux = g.fx[b] - fx, uy = g.fy[b] - fy, vx = g.fx[c] - fx, vy = g.fy[c] - fy;
    float xy[2 * 64];
    std::vector<float> big;
    float* out = n <= 64 ? xy : (big.resize(2 * std::size_t(n)), big.data());
    for (int k = 0; k < n; ++k) {
      out[2 * k] = float(fx + q[2 * k] * ux + q[2 * k + 1] * vx);
      out[2 * k + 1] = float(fy + q[2 * k] * uy + q[2 * k + 1] * vy);
    }
    emit(out, n, energy, fx + cs * ux + ct * vx, fy + cs * uy + ct * vy, clipped_ ? nullptr : rho);
  }

  const PathEvaluator& lens_;
  const RenderSettings& rs_;
  const Light& light_;
  const PathStats& st_;
  const Region &disc_, &iris_;
  int passes_, margins_;
  float nm_;
  std::array<double, 3> rgb_;
  double y_;
  Buffers& buf_;
  ItemResult& out_;
  bool clipped_ = false; // the current triangle lost a part
};

} // namespace

RenderResult render_raster(const PathEvaluator& lens, const RenderSettings& rs, WorkerPool& pool,
                           std::vector<PathStats> survey, const Light& light) {
  const auto start = std::chrono::steady_clock::now();
  RenderResult result;
  result.paths = std::move(survey);
  const FilmGeometry& film = rs.film;
  const SpectralWeights spectral(light.spectrum, light.illuminance_lux);
  const Region iris = make_region(rs.iris.half_planes(), 0.0, 0.0);
  const int lambdas = std::clamp(rs.raster_wavelengths, 1, 256);

  std::vector<Item> items;
  std::vector<RasterDemand> demand;
  auto item_lambdas = [&](std::size_t plan) {
    return lens.path(result.paths[plan].path).uses_wavelength ? lambdas : 1;
  };
  const double cull = std::max(rs.raster_cull, 0.0) * light.illuminance_lux;
  for (std::size_t k = 0; k < result.paths.size(); ++k) {
    const int n = item_lambdas(k);
    result.paths[k].raster_wavelengths = n;
    for (int l = 0; l < n; ++l) items.push_back({k, l});
    demand.push_back({result.paths[k].pilot_flux, n, full_grid(rs, result.paths[k])});
  }
  const std::vector<int> grids = budget_grids(demand, rs.raster_budget, rs.raster_min_grid);
  for (std::size_t k = 0; k < result.paths.size(); ++k) result.paths[k].raster_grid = grids[k];
  std::vector<Buffers> buffers(std::size_t(pool.size()));
  const std::size_t round = std::max<std::size_t>(kRoundItems, 8 * std::size_t(pool.size()));
  std::vector<ItemResult> slots(round);
  // Coarse film levels (RenderSettings::raster_coarse_px): pixels 1, 2 and 4 wide (place() below).
  const bool coarse = rs.raster_coarse_px > 0;
  const double coarse_peak = std::max(rs.raster_coarse_peak, 0.0) * light.illuminance_lux;
  std::vector<CoverageFilm> cover; // level 0, and the coarse levels once an item needs them
  auto add_level = [&] {
    const int l = int(cover.size());
    cover.emplace_back((film.width + (1 << l) - 1) >> l, (film.height + (1 << l) - 1) >> l);
  };
  add_level();
  // The level of an item: by its polygons' mean area on the film, if it is dim enough (its
  // brightest pixel with all of its path's wavelengths as bright); its vertices in that level's pixels.
  auto place = [&](ItemResult& res, int wavelengths) {
    if (!coarse || res.shapes == 0 || !(res.peak * wavelengths < coarse_peak)) return;
    const double side = std::sqrt(res.film_area / double(res.shapes));
    res.level = side >= 2 * rs.raster_coarse_px ? 2 : side >= rs.raster_coarse_px ? 1 : 0;
    if (res.level == 0) return;
    const float s = 1.0f / float(1 << res.level);
    for (float& v : res.xy) v *= s;
    for (Poly& p : res.polys) p.y0 *= s, p.y1 *= s;
    // A boundary density is per pixel²: the coarse pixel holds (1 / s)² of them.
    for (Edge& e : res.edges) e.x0 *= s, e.y0 *= s, e.x1 *= s, e.y1 *= s, e.density /= double(s) * s;
  };
  const double pixel_area = film.pixel_area_mm2();
  const int bands = 4 * pool.size();
  // The rows [row0, row1) of band b at a level of `height` rows.
  auto band_rows = [&](int b, int height) {
    return std::pair{int(std::int64_t(b) * height / bands), int(std::int64_t(b + 1) * height / bands)};
  };
  // Lists each shape in the bands whose rows it spans (y1 >= row0 and y0 < row1: a run of bands),
  // an edge wholly right of the frame in none.
  auto bucket = [&](ItemResult& res) {
    const int height = (film.height + (1 << res.level) - 1) >> res.level;
    const float width = float((film.width + (1 << res.level) - 1) >> res.level);
    std::vector<float> row0(static_cast<std::size_t>(bands));
    for (int b = 0; b < bands; ++b) row0[std::size_t(b)] = float(band_rows(b, height).first);
    auto span = [&](float y0, float y1) { // bands [b0, b1): row1(b) = row0(b + 1) > y0, row0(b) <= y1
      const int b0 = int(std::upper_bound(row0.begin() + 1, row0.end(), y0) - row0.begin()) - 1;
      const int b1 = y0 < float(height) ? int(std::upper_bound(row0.begin(), row0.end(), y1) - row0.begin()) : 0;
      return std::pair{b0, std::max(b0, b1)};
    };
    std::vector<std::pair<int, int>> spans;
    spans.reserve(res.polys.size() + res.edges.size());
    for (const Poly& p : res.polys) spans.push_back(span(p.y0, p.y1));
    for (const Edge& e : res.edges)
      spans.push_back(std::min(e.x0, e.x1) < width ? span(std::min(e.y0, e.y1), std::max(e.y0, e.y1))
                                                   : std::pair{0, 0});
    res.band_begin.assign(std::size_t(bands) + 1, 0);
    for (const auto& [b0, b1] : spans)
      for (int b = b0; b < b1; ++b) ++res.band_begin[std::size_t(b) + 1];
    for (int b = 0; b < bands; ++b) res.band_begin[std::size_t(b) + 1] += res.band_begin[std::size_t(b)];
    res.band_shapes.resize(res.band_begin.back());
    std::vector<std::uint32_t> next(res.band_begin.begin(), res.band_begin.end() - 1);
    for (std::size_t i = 0; i < spans.size(); ++i) {
      const std::uint32_t ref = i < res.polys.size() ? std::uint32_t(i)
                                                     : (std::uint32_t(i - res.polys.size()) | kEdgeBit);
      for (int b = spans[i].first; b < spans[i].second; ++b) res.band_shapes[next[std::size_t(b)]++] = ref;
    }
  };

  auto run_item = [&](const Item& it, ItemResult& res, Buffers& buf) {
    res = ItemResult{};
    const PathStats& st = result.paths[it.plan];
    const PathInfo& info = lens.path(st.path);
    const EntranceDisc d = rs.entrance ? *rs.entrance : lens.entrance(st.path);
    const Region disc = make_region(Iris(d.radius).half_planes(), d.center_x, d.center_y);
    double nm = spectral.midpoint_nm(), y = spectral.fixed_y(), k = 1;
    std::array<double, 3> rgb = spectral.fixed_rgb();
    if (info.uses_wavelength) {
      // One wavelength per equal-energy part of the spectrum, at its middle, carrying the part's
      // mean colour (so the colours sum to the spectrum's exactly, whatever the count).
      constexpr int kSub = 64;
      nm = spectral.sample((it.lambda + 0.5) / lambdas).nm, y = 0, rgb = {0, 0, 0};
      for (int q = 0; q < kSub; ++q) {
        const SpectralWeights::Entry e = spectral.sample((it.lambda + (q + 0.5) / kSub) / lambdas);
        y += e.y / kSub;
        for (int c = 0; c < 3; ++c) rgb[c] += e.rgb[c] / kSub;
      }
      k = lambdas;
    }
    for (double& c : rgb) c /= k * pixel_area;
    ItemRasterizer(lens, rs, light, st, disc, iris, info.stop_passes, info.margins, nm, rgb, y / k, buf, res).run();
  };

  for (std::size_t begin = 0; begin < items.size(); begin += round) {
    const std::size_t count = std::min(round, items.size() - begin);
    const double cpu0 = process_cpu_seconds();
    pool.run(count, [&](std::size_t k, int worker) {
      run_item(items[begin + k], slots[k], buffers[worker]);
      // Invisible: its brightest pixel, with every wavelength of the path as bright, below the
      // threshold. Its flux still counts in the statistics.
      const Item& it = items[begin + k];
      if (slots[k].peak * double(item_lambdas(it.plan)) < cull) {
        slots[k].culled = true;
        slots[k].polys.clear();
        slots[k].edges.clear();
      }
      place(slots[k], item_lambdas(it.plan));
      bucket(slots[k]);
    });
    const double cpu1 = process_cpu_seconds();
    result.raster_cpu.grids += cpu1 - cpu0;
    for (std::size_t k = 0; k < count; ++k)
      while (cover.size() <= std::size_t(slots[k].level)) add_level();
    pool.run(std::size_t(bands), [&](std::size_t b, int) {
      // A band is drawn by sub-bands of kSubBandBytes of film, so that the row steps of a round's
      // items find their rows in cache. The band's shapes are binned first, in item order, so
      // every pixel still receives its additions in the same order: the image does not depend
      // on the sub-band size.
      thread_local std::vector<std::vector<DrawRef>> bins;
      for (std::size_t l = 0; l < cover.size(); ++l) {
        CoverageFilm& c = cover[l];
        const auto [row0, row1] = band_rows(int(b), c.height());
        const int sub_rows = std::max(4, int(kSubBandBytes / c.row_bytes()));
        const int subs = std::max(1, (row1 - row0 + sub_rows - 1) / sub_rows);
        if (bins.size() < std::size_t(subs)) bins.resize(std::size_t(subs));
        for (int s = 0; s < subs; ++s) bins[std::size_t(s)].clear();
        // The sub-bands a shape spanning rows [y0, y1] touches.
        auto bin = [&](float y0, float y1, DrawRef ref) {
          if (!(y1 >= row0 && y0 < row1)) return;
          const int s0 = int((std::max(y0, float(row0)) - row0) / sub_rows);
          const int s1 = std::min(subs - 1, int((std::min(y1, float(row1 - 1)) - row0) / sub_rows));
          for (int s = s0; s <= s1; ++s) bins[std::size_t(s)].push_back(ref);
        };
        for (std::size_t k = 0; k < count; ++k) {
          const ItemResult& res = slots[k];
          if (std::size_t(res.level) != l || res.band_begin.empty()) continue;
          for (std::uint32_t q = res.band_begin[b]; q < res.band_begin[b + 1]; ++q) {
            const std::uint32_t ref = res.band_shapes[q], i = ref & ~kEdgeBit;
            if (ref & kEdgeBit) {
              const Edge& e = res.edges[i];
              bin(std::min(e.y0, e.y1), std::max(e.y0, e.y1), {std::uint32_t(k), i, false});
            } else {
              bin(res.polys[i].y0, res.polys[i].y1, {std::uint32_t(k), i, true});
            }
          }
        }
        for (int s = 0; s < subs; ++s) {
          const int r0 = row0 + s * sub_rows, r1 = std::min(row1, r0 + sub_rows);
          for (const DrawRef& ref : bins[std::size_t(s)]) {
            const ItemResult& res = slots[ref.item];
            if (ref.poly) {
              const Poly& p = res.polys[ref.index];
              c.add_polygon(&res.xy[2 * p.first], int(p.n), p.value, r0, r1);
            } else {
              const Edge& e = res.edges[ref.index];
              c.add_boundary(e.x0, e.y0, e.x1, e.y1,
                             {e.density * res.rgb[0], e.density * res.rgb[1], e.density * res.rgb[2]}, r0, r1);
            }
          }
        }
      }
    });
    result.raster_cpu.draw += process_cpu_seconds() - cpu1;
    for (std::size_t k = 0; k < count; ++k) {
      PathStats& st = result.paths[items[begin + k].plan];
      st.samples += slots[k].rays;
      st.rays += slots[k].rays;
      st.through += slots[k].lit;
      st.passed += slots[k].landed;
      st.flux += slots[k].flux;
      st.culled += slots[k].culled;
      result.rays += slots[k].rays;
    }
  }
  const double cpu2 = process_cpu_seconds();
  std::vector<Image> coarse_images;
  for (std::size_t l = 1; l < cover.size(); ++l) coarse_images.push_back(cover[l].resolve());
  result.image = Image(film.width, film.height);
  pool.run(std::size_t(bands), [&](std::size_t b, int) {
    const int row0 = int(std::int64_t(b) * film.height / bands), row1 = int(std::int64_t(b + 1) * film.height / bands);
    cover[0].resolve_rows(result.image, row0, row1);
    for (std::size_t l = 1; l < cover.size(); ++l)
      add_upsampled(result.image, coarse_images[l - 1], 1 << l, row0, row1);
  });
  result.raster_cpu.resolve = process_cpu_seconds() - cpu2;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

} // namespace polyc::flare
