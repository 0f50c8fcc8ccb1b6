// The grid rasterizer (raster.h). Work items are (path, wavelength); each evaluates its vertex
// grid, clips its triangles and emits film polygons; a round of items is then drawn into the
// CoverageFilm by bands of rows, items in order, so every pixel sums in the same order.
#include "runtime/flare/raster.h"

#include "runtime/flare/coverage_film.h"
#include "runtime/flare/raster_budget.h"
#include "runtime/flare/raster_region.h"
#include "runtime/flare/spectral_weights.h"
#include "runtime/flare/worker_pool.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstring>
#include <numbers>

namespace polyc::flare {
namespace {

constexpr std::size_t kBatch = 4096; // rays per evaluator call

// The path's values at a grid of entrance points, stored per vertex.
struct VertexGrid {
  std::vector<float> ex, ey, fx, fy, w, sx[kMaxStopPasses], sy[kMaxStopPasses];
  std::vector<float> margin[kMaxMargins]; // PathOutputs::margin: >= 0 the ray survives
  std::vector<std::uint8_t> valid;
  std::vector<VertexSide> disc, iris[kMaxStopPasses]; // against the entrance disc, the iris at each pass
  // At least n vertices. Never shrinks: evaluate() writes every value a cell reads, so a grid
  // smaller than the last item's need not zero what a larger one then grows into again.
  void resize(std::size_t n, int margins) {
    auto grow = [n](auto& v) {
      if (v.size() < n) v.resize(n);
    };
    for (auto* v : {&ex, &ey, &fx, &fy, &w}) grow(*v);
    grow(disc);
    for (int p = 0; p < kMaxStopPasses; ++p) grow(sx[p]), grow(sy[p]), grow(iris[p]);
    for (int m = 0; m < margins; ++m) grow(margin[m]);
    grow(valid);
  }
};

// The parameter-space polygon of the triangle being clipped, in two buffers used in turn (a clip
// reads one and writes the other), so clipping allocates nothing once they have grown.
class ClipPolygon {
public:
  void start_triangle() { // (0,0), (1,0), (0,1)
    if (buf_[0].size() < 64) buf_[0].resize(64), buf_[1].resize(64);
    cur_ = 0, n_ = 3;
    double* p = buf_[0].data();
    p[0] = 0, p[1] = 0, p[2] = 1, p[3] = 0, p[4] = 0, p[5] = 1;
  }
  // Keeps the part where a·s + b·t + c <= 0 (clip_half_plane). Where every vertex is inside (half
  // of the clips on the anamorphic: an earlier plane cut the part this one would), the polygon
  // stays as it is, as the clip would leave it.
  void clip(double a, double b, double c) {
    if (f_.size() < n_) f_.resize(2 * n_);
    const double* p = buf_[cur_].data();
    double* f = f_.data();
    bool inside = true;
    for (std::size_t k = 0; k < n_; ++k) {
      f[k] = a * p[2 * k] + b * p[2 * k + 1] + c;
      inside = inside && f[k] <= 0;
    }
    if (inside) return;
    std::vector<double>& out = buf_[1 - cur_];
    if (out.size() < 4 * n_) out.resize(4 * n_);
    n_ = clip_half_plane(p, f, n_, out.data());
    cur_ = 1 - cur_;
  }
  int size() const { return int(n_); } // vertices
  const double* data() const { return buf_[cur_].data(); }

private:
  std::vector<double> buf_[2], f_ = std::vector<double>(64);
  int cur_ = 0;
  std::size_t n_ = 0;
};

// Cells of a grid the rasterizer subdivides (ItemRasterizer::run).
struct Refine {
  int i, j, s;
};

// A grid of cx × cy cells over [x0, x1] × [y0, y1] of the entrance plane.
struct Rect {
  double x0, y0, x1, y1;
  int cx, cy;
};

// Evaluator and grid buffers of one worker, kept from item to item: an item allocates nothing
// once they have grown.
struct Buffers {
  Buffers() {
    for (auto* v : {&x, &y, &dx, &dy, &lambda, &sx, &sy, &t, &s0x, &s0y, &s1x, &s1y, &s2x, &s2y, &irr})
      v->resize(kBatch);
    valid.resize(kBatch);
  }
  std::vector<float> x, y, dx, dy, lambda, sx, sy, t, s0x, s0y, s1x, s1y, s2x, s2y;
  std::vector<float> margin[kMaxMargins]; // sized on first use

  std::vector<std::uint8_t> valid;
  ClipPolygon poly;
  std::vector<float> irr;
  std::vector<double> px, py;       // entrance coordinates of a grid's columns and rows
  VertexGrid grid, sub;             // an item's grid, and a refined cell's
  std::vector<double> rho, sub_rho; // their boundary densities (grid_edges)
  std::vector<Refine> refine;
  std::vector<Rect> rects;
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

  // Empty again, keeping the buffers' capacity (a slot serves one item per round).
  void reset() {
    std::vector<float> keep_xy = std::move(xy);
    std::vector<Poly> keep_polys = std::move(polys);
    std::vector<Edge> keep_edges = std::move(edges);
    std::vector<std::uint32_t> keep_begin = std::move(band_begin), keep_shapes = std::move(band_shapes);
    *this = ItemResult{};
    xy = std::move(keep_xy), polys = std::move(keep_polys), edges = std::move(keep_edges);
    band_begin = std::move(keep_begin), band_shapes = std::move(keep_shapes);
    xy.clear(), polys.clear(), edges.clear(), band_begin.clear(), band_shapes.clear();
  }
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
        nm_(float(nm)), rgb_(rgb), y_(y), pixel_area_(rs.film.pixel_area_mm2()), buf_(buf), out_(out) {}

  void run() {
    const int g = std::max(1, st_.raster_grid);
    VertexGrid& grid = buf_.grid;
    std::vector<Rect>& rects = buf_.rects;
    rects.assign(1, {st_.rect_x0, st_.rect_y0, st_.rect_x1, st_.rect_y1, g, g});
    evaluate(grid, rects);
    std::vector<Refine>& refine = buf_.refine;
    refine.clear();
    out_.rgb = rgb_;
    const bool shared = rs_.raster_shared_edges;
    std::vector<double>&rho = buf_.rho, &sub_rho = buf_.sub_rho;
    rho.assign(shared ? 2 * std::size_t(g) * g : 0, 0.0);
    // A path the budget made coarser refines only cells that would be large at its full grid
    // too: refinement must not undo the budget.
    const double coarse = double(full_grid(rs_, st_)) / g;
    const double limit = std::max(rs_.raster_refine_px, 1e-3) * coarse * coarse;
    for (int j = 0; j < g; ++j)
      for (int i = 0; i < g; ++i) {
        const int v00 = j * (g + 1) + i, v10 = v00 + 1, v01 = v00 + g + 1, v11 = v01 + 1;
        if (!(grid.valid[v00] && grid.valid[v10] && grid.valid[v01] && grid.valid[v11])) continue;
        ++out_.cells;
        // Inside every region (the common case: nothing to clip); otherwise, every vertex outside
        // one half-plane: the clipping of its triangles would leave nothing.
        const bool inside = inside_all(grid, {v00, v10, v11, v01});
        if (!inside && !may_pass(grid, {v00, v10, v11, v01})) continue;
        const double a1 = signed_area(grid, v00, v10, v11), a2 = signed_area(grid, v00, v11, v01);
        if (rs_.raster_max_refine > 1) {
          const double area = std::abs(a1) + std::abs(a2);
          const bool fold = (a1 > 0) != (a2 > 0) && std::min(std::abs(a1), std::abs(a2)) > 1e-3;
          if ((area > limit || fold) && near_frame(grid, {v00, v10, v11, v01})) {
            const int s = std::clamp(static_cast<int>(std::ceil(std::sqrt(area / limit))), 2, rs_.raster_max_refine);
            refine.push_back({i, j, s});
            continue;
          }
        }
        cell(grid, v00, v10, v11, v01, a1, a2, inside, shared ? &rho[2 * (std::size_t(j) * g + i)] : nullptr);
      }
    if (shared) grid_edges(grid, g, g, rho);
    const double cw = (st_.rect_x1 - st_.rect_x0) / g, ch = (st_.rect_y1 - st_.rect_y0) / g;
    // Every refined cell's sub-grid in one evaluation, then drawn cell by cell as before.
    VertexGrid& sub = buf_.sub;
    rects.clear();
    for (const Refine& r : refine) {
      const double x0 = st_.rect_x0 + r.i * cw, y0 = st_.rect_y0 + r.j * ch;
      rects.push_back({x0, y0, x0 + cw, y0 + ch, r.s, r.s});
    }
    if (!refine.empty()) evaluate(sub, rects);
    int base = 0; // the sub-grid's first vertex
    for (const Refine& r : refine) {
      if (shared) sub_rho.assign(2 * std::size_t(r.s) * r.s, 0.0);
      for (int j = 0; j < r.s; ++j)
        for (int i = 0; i < r.s; ++i) {
          const int v00 = base + j * (r.s + 1) + i, v10 = v00 + 1, v01 = v00 + r.s + 1, v11 = v01 + 1;
          if (!(sub.valid[v00] && sub.valid[v10] && sub.valid[v01] && sub.valid[v11])) continue;
          const bool inside = inside_all(sub, {v00, v10, v11, v01});
          if (!inside && !may_pass(sub, {v00, v10, v11, v01})) continue;
          cell(sub, v00, v10, v11, v01, signed_area(sub, v00, v10, v11), signed_area(sub, v00, v11, v01), inside,
               shared ? &sub_rho[2 * (std::size_t(j) * r.s + i)] : nullptr);
        }
      if (shared) grid_edges(sub, r.s, r.s, sub_rho, base);
      base += (r.s + 1) * (r.s + 1);
    }
  }

private:
  // Vertices (cx + 1) × (cy + 1) over [x0, x1] × [y0, y1] of each rectangle, one grid after the
  // other in `grid` (row-major each), in as few evaluator calls
  // as kBatch allows: a refined cell's few vertices share the calls of all the item's others.
  // (A ray's values do not depend on its batch: the kernels' tail runs the same vector body.)
  void evaluate(VertexGrid& grid, const std::vector<Rect>& rects) {
    std::size_t total = 0;
    for (const Rect& r : rects) total += std::size_t(r.cx + 1) * std::size_t(r.cy + 1);
    grid.resize(total, margins_);
    // Every vertex's entrance point.
    std::vector<double>&vx = buf_.px, &vy = buf_.py;
    if (vx.size() < total) vx.resize(total), vy.resize(total);
    std::size_t at = 0;
    for (const Rect& r : rects) {
      double* row_x = vx.data() + at; // the first row's coordinates, then copied down
      for (int i = 0; i <= r.cx; ++i) row_x[i] = r.x0 + (r.x1 - r.x0) * double(i) / r.cx;
      for (int j = 0; j <= r.cy; ++j) {
        const double py = r.y0 + (r.y1 - r.y0) * double(j) / r.cy;
        if (j > 0) std::copy(row_x, row_x + r.cx + 1, vx.data() + at);
        std::fill(vy.data() + at, vy.data() + at + r.cx + 1, py);
        at += std::size_t(r.cx) + 1;
      }
    }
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
    // The light's ray once where it is the same everywhere (a light at infinity).
    const bool parallel = light_.distance_mm <= 0;
    const Light::EntranceRay ray0 = light_.ray_at(0, 0);
    const double pitch = film.pitch_mm(), half_width = 0.5 * film.width, half_height = 0.5 * film.height;
    for (std::size_t begin = 0; begin < total; begin += kBatch) {
      const std::size_t n = std::min(kBatch, total - begin);
      std::vector<float>& irr = buf_.irr;
      for (std::size_t k = 0; k < n; ++k) {
        const double px = vx[begin + k], py = vy[begin + k];
        const Light::EntranceRay r = parallel ? ray0 : light_.ray_at(px, py);
        buf_.x[k] = float(px), buf_.y[k] = float(py), buf_.dx[k] = float(r.dx), buf_.dy[k] = float(r.dy);
        buf_.lambda[k] = nm_;
        irr[k] = float(r.irradiance_factor);
      }
      lens_.evaluate(st_.path, {n, buf_.x.data(), buf_.y.data(), buf_.dx.data(), buf_.dy.data(), buf_.lambda.data()},
                     o);
      // Stream by stream (raw pointers: the byte stores of `valid` would make the compiler
      // reload every vector's pointer per vertex).
      const std::size_t bytes = n * sizeof(float);
      std::memcpy(grid.ex.data() + begin, buf_.x.data(), bytes);
      std::memcpy(grid.ey.data() + begin, buf_.y.data(), bytes);
      float *fx = grid.fx.data() + begin, *fy = grid.fy.data() + begin, *w = grid.w.data() + begin;
      const float *sensor_x = o.sensor_x, *sensor_y = o.sensor_y, *trans = o.transmittance, *ir = irr.data();
      for (std::size_t k = 0; k < n; ++k) {
        // FilmGeometry::column and row, with the pitch divided out once per item.
        fx[k] = float(half_width + double(sensor_x[k]) / pitch);
        fy[k] = float(half_height + double(sensor_y[k]) / pitch);
        w[k] = std::max(0.0f, trans[k]) * ir[k];
      }
      for (int p = 0; p < passes_; ++p) {
        std::memcpy(grid.sx[p].data() + begin, o.stop_x[p], bytes);
        std::memcpy(grid.sy[p].data() + begin, o.stop_y[p], bytes);
      }
      for (int m = 0; m < margins_; ++m) std::memcpy(grid.margin[m].data() + begin, o.margin[m], bytes);
      std::uint8_t* valid = grid.valid.data() + begin;
      for (std::size_t k = 0; k < n; ++k) {
        bool ok = o.valid[k] && std::isfinite(fx[k]) && std::isfinite(fy[k]) && std::isfinite(w[k]);
        for (int p = 0; p < passes_; ++p) ok = ok && std::isfinite(o.stop_x[p][k]) && std::isfinite(o.stop_y[p][k]);
        valid[k] = ok;
      }
      VertexSide* disc = grid.disc.data() + begin;
      const float *ex = grid.ex.data() + begin, *ey = grid.ey.data() + begin;
      for (std::size_t k = 0; k < n; ++k)
        if (valid[k]) disc[k] = side_of(disc_, ex[k], ey[k]);
      for (int p = 0; p < passes_; ++p) {
        VertexSide* side = grid.iris[p].data() + begin;
        const float *sx = o.stop_x[p], *sy = o.stop_y[p];
        for (std::size_t k = 0; k < n; ++k)
          if (valid[k]) side[k] = side_of(iris_, sx[k], sy[k]);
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
      for (int k : v)
        if (side[std::size_t(k)].inside) return true; // inside every plane
      const PlaneSet set = common_planes(r, side, v.data(), int(v.size()));
      bool out = false;
      set.for_each(int(r.planes.size()), [&](int c) {
        if (out) return;
        const Iris::HalfPlane& h = r.planes[std::size_t(c)];
        bool all = true;
        for (int k : v) all = all && h.nx * px[k] + h.ny * py[k] > h.offset;
        out = all;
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
  void grid_edges(const VertexGrid& g, int cx, int cy, const std::vector<double>& rho, int base = 0) {
    auto r = [&](int i, int j, int t) {
      return i < 0 || j < 0 || i >= cx || j >= cy ? 0.0 : rho[2 * (std::size_t(j) * cx + i) + t];
    };
    auto edge = [&](int a, int b, double d) {
      a += base, b += base;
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
  // a1, a2: the triangles' signed film areas; inside: inside_all.
  void cell(const VertexGrid& g, int v00, int v10, int v11, int v01, double a1, double a2, bool inside, double* rho) {
    if ((a1 > 0) == (a2 > 0) && inside) {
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
    out_.peak = std::max(out_.peak, energy * y_ / (std::max(area, 1.0) * pixel_area_));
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
      buf_.poly.clip(fb - fa, fc - fa, fa);
      clipped_ = true;
      if (buf_.poly.size() < 3) alive = false;
    });
    return alive;
  }

  // With `rho`, a triangle nothing clips (drawn whole) leaves its boundary density there.
  void triangle(const VertexGrid& g, int a, int b, int c, double* rho) {
    buf_.poly.start_triangle();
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
      buf_.poly.clip(fb - fa, fc - fa, fa);
      clipped_ = true;
      if (buf_.poly.size() < 3) return;
    }
    const double* q = buf_.poly.data();
    const int n = buf_.poly.size();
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
  double y_, pixel_area_;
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
  auto level_size = [](int n, int level) { return (n + (1 << level) - 1) >> level; }; // pixels 2^level wide
  auto add_level = [&] {
    const int l = int(cover.size());
    cover.emplace_back(level_size(film.width, l), level_size(film.height, l));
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
    const int height = level_size(film.height, res.level);
    const float width = float(level_size(film.width, res.level));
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

  // Each path's entrance disc as a Region (256 half-planes), once for all its wavelengths.
  std::vector<Region> discs(result.paths.size());
  {
    const double cpu0 = process_cpu_seconds();
    pool.run(discs.size(), [&](std::size_t k, int) {
      const EntranceDisc d = rs.entrance ? *rs.entrance : lens.entrance(result.paths[k].path);
      discs[k] = make_region(Iris(d.radius).half_planes(), d.center_x, d.center_y);
    });
    result.raster_cpu.grids += process_cpu_seconds() - cpu0;
  }

  // An item's wavelength, luminance and colour: index `lambdas` for a path that does not depend
  // on the wavelength, 0..lambdas-1 for one wavelength per equal-energy part of the spectrum, at
  // its middle, carrying the part's mean colour (so the colours sum to the spectrum's exactly,
  // whatever the count). The same for every path: made once.
  struct SpectralPart {
    double nm, y;
    std::array<double, 3> rgb;
  };
  std::vector<SpectralPart> parts(std::size_t(lambdas) + 1);
  for (int l = 0; l <= lambdas; ++l) {
    double nm = spectral.midpoint_nm(), y = spectral.fixed_y(), k = 1;
    std::array<double, 3> rgb = spectral.fixed_rgb();
    if (l < lambdas) {
      constexpr int kSub = 64;
      nm = spectral.sample((l + 0.5) / lambdas).nm, y = 0, rgb = {0, 0, 0};
      for (int q = 0; q < kSub; ++q) {
        const SpectralWeights::Entry e = spectral.sample((l + (q + 0.5) / kSub) / lambdas);
        y += e.y / kSub;
        for (int c = 0; c < 3; ++c) rgb[c] += e.rgb[c] / kSub;
      }
      k = lambdas;
    }
    for (double& c : rgb) c /= k * pixel_area;
    parts[std::size_t(l)] = {nm, y / k, rgb};
  }

  auto run_item = [&](const Item& it, ItemResult& res, Buffers& buf) {
    res.reset();
    const PathStats& st = result.paths[it.plan];
    const PathInfo& info = lens.path(st.path);
    const Region& disc = discs[it.plan];
    const SpectralPart& p = parts[std::size_t(info.uses_wavelength ? it.lambda : lambdas)];
    ItemRasterizer(lens, rs, light, st, disc, iris, info.stop_passes, info.margins, p.nm, p.rgb, p.y, buf, res).run();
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
          if (std::size_t(res.level) != l) continue;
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
    const auto [row0, row1] = band_rows(int(b), film.height);
    cover[0].resolve_rows(result.image, row0, row1);
    for (std::size_t l = 1; l < cover.size(); ++l)
      add_upsampled(result.image, coarse_images[l - 1], 1 << l, row0, row1);
  });
  result.raster_cpu.resolve = process_cpu_seconds() - cpu2;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

} // namespace polyc::flare
