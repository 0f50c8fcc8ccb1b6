// Sampling the plausible input domain of a light path with the exact tracer.
#include "compiler/fit/path_sampling.h"

#include "compiler/fit/householder.h"
#include "compiler/fit/rng.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <string>
#include <thread>

namespace polyc::fit {
namespace {

constexpr std::size_t kChunk = 2048; // candidates per RNG stream: the unit of work and of determinism

struct Chunk {
  std::vector<double> inputs, values;
  SamplingStats stats;
};

Chunk trace_chunk(const paths::LightPath& path, const paths::ExpansionSetup& setup, std::uint64_t seed,
                  std::size_t index, const DomainOptions& d, std::size_t outputs) {
  Chunk c;
  Xoshiro256 rng(stream_seed(seed, index));
  const auto& L = setup.layout;
  const std::size_t V = setup.inputs.size();
  std::vector<double> u(V), p(V);
  const double m = d.position_margin * d.pupil_scale;
  for (std::size_t k = 0; k < kChunk; ++k) {
    ++c.stats.candidates;
    // Every candidate draws the same number of variates, so chunks stay aligned across options.
    for (std::size_t v = 0; v < V; ++v) u[v] = rng.uniform(-1.0, 1.0);
    u[L.x] *= m;
    u[L.y] *= m;
    bool inside = true;
    const optics::FieldMap map = setup.plane.field_map;
    if (map != optics::FieldMap::Cosines) {
      // Field coordinates over the box that holds the field; the domain stays the box (or disc)
      // of direction cosines, so every map samples the same rays (with another density).
      double ddx = 0, ddy = 0;
      const double a = u[L.dx] * setup.inputs[L.dx].scale, b = u[L.dy] * setup.inputs[L.dy].scale;
      const double fx = setup.plane.max_dx * d.field_scale, fy = setup.plane.max_dy * d.field_scale;
      inside = optics::direction_of_field_checked(map, a, b, ddx, ddy) &&
               (d.field == FieldShape::Disc ? ddx * ddx + ddy * ddy <= fx * fx + fy * fy
                                            : std::abs(ddx) <= fx && std::abs(ddy) <= fy);
    } else if (d.field == FieldShape::Disc) {
      // The disc through the frame corners, in normalized units of the box half-sizes.
      const double ax = setup.inputs[L.dx].scale, ay = setup.inputs[L.dy].scale;
      const double r = std::hypot(ax, ay);
      const double ddx = u[L.dx] * r, ddy = u[L.dy] * r; // physical, over the square of side 2r
      inside = ddx * ddx + ddy * ddy <= r * r;
      u[L.dx] = ddx / ax;
      u[L.dy] = ddy / ay;
    }
    if (map == optics::FieldMap::Cosines) {
      u[L.dx] *= d.field_scale;
      u[L.dy] *= d.field_scale;
    }
    if (!inside) {
      ++c.stats.outside;
      continue;
    }
    for (std::size_t v = 0; v < V; ++v) p[v] = setup.inputs[v].offset + setup.inputs[v].scale * u[v];
    if (L.zoom >= 0) p[L.zoom] = std::clamp(p[L.zoom], 0.0, 1.0);
    const paths::ExactOutputs e = paths::exact_outputs(path, setup, p.data());
    if (!e.status.ok()) {
      ++c.stats.failed;
      continue;
    }
    if (!e.status.vignetted.ok() && !d.keep_vignetted) {
      ++c.stats.vignetted;
      continue;
    }
    if (e.values.size() != outputs) {
      ++c.stats.failed; // a ghost whose stop passes differ from the path's count: not this path
      continue;
    }
    bool finite = true;
    for (double v : e.values) finite &= std::isfinite(v);
    if (!finite) {
      ++c.stats.failed;
      continue;
    }
    ++c.stats.accepted;
    c.inputs.insert(c.inputs.end(), p.begin(), p.end());
    c.values.insert(c.values.end(), e.values.begin(), e.values.end());
  }
  return c;
}

} // namespace

SampleSet sample_path(const paths::LightPath& path, const paths::ExpansionSetup& setup, std::size_t count,
                      std::uint64_t seed, const DomainOptions& domain, SamplingStats* stats) {
  const auto start = std::chrono::steady_clock::now();
  SampleSet s;
  for (const auto& v : setup.inputs) s.input_names.push_back(v.name);
  s.output_names = paths::output_names(setup, path.stop_passes);
  const std::size_t V = s.input_names.size(), K = s.output_names.size();
  SamplingStats total;
  auto finish = [&] {
    total.accepted = s.size();
    total.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (stats) *stats = total;
  };
  auto give_up = [&](const std::string& why) {
    finish();
    throw FitError("fit: only " + std::to_string(s.size()) + " of " + std::to_string(total.candidates) +
                   " candidate rays pass path '" + path.path.name + "' (" + std::to_string(count) + " wanted)" + why +
                   " (" + std::to_string(total.vignetted) + " vignetted, " + std::to_string(total.failed) +
                   " missed a surface)");
  };
  // The pass rate that finds `count` rays within `limit` candidates; below it, with 3 sigma to
  // spare after enough chunks, the domain will not deliver them there.
  auto hopeless = [&](std::size_t limit) {
    if (!domain.stop_early || total.candidates < 8 * kChunk) return false;
    const double expected = double(count) / double(std::max<std::size_t>(limit, 1)) * double(total.candidates);
    return double(s.size()) < expected - 3.0 * std::sqrt(expected);
  };
  const std::size_t cap = domain.max_candidates, budget = std::min(domain.budget, cap);
  const int threads = std::max(1, domain.threads);
  std::size_t next_chunk = 0;
  while (s.size() < count) {
    // A wave of chunks, traced in parallel, merged in chunk order.
    const std::size_t wave = std::size_t(threads) * 4;
    std::vector<Chunk> chunks(wave);
    std::vector<std::thread> pool;
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
      for (std::size_t i; (i = next++) < wave;) chunks[i] = trace_chunk(path, setup, seed, next_chunk + i, domain, K);
    };
    if (threads == 1) worker();
    else {
      for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
      for (auto& t : pool) t.join();
    }
    next_chunk += wave;
    for (const Chunk& c : chunks) {
      if (total.candidates >= cap)
        give_up(": the sampled domain barely meets the apertures within " + std::to_string(cap) + " candidates");
      if (hopeless(cap))
        give_up(": the domain passes too few rays to find them within " + std::to_string(cap) +
                " candidates, so sampling stopped early");
      if (total.candidates >= budget || hopeless(budget)) {
        total.over_budget = true;
        give_up(": the " + std::to_string(budget) + " candidates left of the measuring budget " +
                (total.candidates >= budget ? "ran out" : "would not find them, so sampling stopped early"));
      }
      total.candidates += c.stats.candidates;
      total.vignetted += c.stats.vignetted;
      total.failed += c.stats.failed;
      total.outside += c.stats.outside;
      const std::size_t n = c.inputs.size() / V;
      const std::size_t take = std::min(n, count - s.size());
      for (std::size_t i = 0; i < take; ++i) s.append(c.inputs.data() + i * V, c.values.data() + i * K);
      if (s.size() >= count) break;
    }
  }
  finish();
  return s;
}

} // namespace polyc::fit
