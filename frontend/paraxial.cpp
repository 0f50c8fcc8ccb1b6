// y–nu paraxial ray trace: refraction n'u' = nu − y·(n' − n)·c, transfer y' = y + t·u'; the
// focal data of an object at infinity, and the ABCD matrices with everything derived from them.
#include "frontend/paraxial.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace polyc::frontend {
namespace {

// Paraxial curvature of a surface in a meridian.
double meridian_curvature(const Surface& s, Meridian m) {
  switch (s.shape) {
  case SurfaceShape::Flat: return 0;
  case SurfaceShape::CylinderX: return m == Meridian::Y ? s.curvature() : 0; // curved in y
  case SurfaceShape::CylinderY: return m == Meridian::X ? s.curvature() : 0; // curved in x
  case SurfaceShape::Spherical:
  case SurfaceShape::Asphere: return s.curvature();
  }
  return 0;
}

} // namespace

ParaxialRay trace_paraxial(const LensSystem& lens, ParaxialRay ray, int first, int last, int zoom, Meridian m,
                           double lambda_nm) {
  double n = lens.medium_before(first).index(lambda_nm);
  for (int i = first; i < last && i < int(lens.surfaces.size()); ++i) {
    const Surface& s = lens.surfaces[size_t(i)];
    if (i > first) ray.y += lens.surfaces[size_t(i) - 1].thickness_at(zoom) * ray.nu / n;
    const double n2 = s.medium.index(lambda_nm);
    ray.nu -= ray.y * (n2 - n) * meridian_curvature(s, m);
    n = n2;
  }
  return ray;
}

ParaxialData paraxial_data(const LensSystem& lens, int zoom, Meridian m, double lambda_nm) {
  ParaxialData d;
  const int count = int(lens.surfaces.size());
  if (count == 0) return d;
  const ParaxialRay out = trace_paraxial(lens, {1.0, 0.0}, 0, count, zoom, m, lambda_nm);
  const double n_image = lens.surfaces.back().medium.index(lambda_nm);
  const double u = out.nu / n_image;
  constexpr double inf = std::numeric_limits<double>::infinity();
  if (std::abs(u) < 1e-12) {
    d.afocal = true;
    d.efl = d.bfl = inf;
  } else {
    d.efl = -1.0 / u;
    d.bfl = -out.y / u;
  }
  // The entrance pupil: the axial ray height at the stop scales to the stop radius.
  if (lens.stop_index >= 0 && lens.stop_index < count) {
    ParaxialRay at = trace_paraxial(lens, {1.0, 0.0}, 0, lens.stop_index, zoom, m, lambda_nm);
    double y_stop = at.y;
    if (lens.stop_index > 0) {
      const double n_before = lens.medium_before(lens.stop_index).index(lambda_nm);
      y_stop += lens.surfaces[size_t(lens.stop_index) - 1].thickness_at(zoom) * at.nu / n_before;
    }
    if (std::abs(y_stop) > 1e-12) {
      d.entrance_pupil_radius = lens.surfaces[size_t(lens.stop_index)].semi_aperture / std::abs(y_stop);
      if (!d.afocal) d.f_number = std::abs(d.efl) / (2 * d.entrance_pupil_radius);
    }
  }
  return d;
}

Abcd transfer_matrix(const LensSystem& lens, int first, int last, int zoom, Meridian m, double lambda_nm,
                     bool to_next_vertex) {
  last = std::min(last, int(lens.surfaces.size()));
  const double n_in = lens.medium_before(first).index(lambda_nm);
  const double n_out = last > first ? lens.surfaces[size_t(last) - 1].medium.index(lambda_nm) : n_in;
  auto run = [&](ParaxialRay r) {
    r = trace_paraxial(lens, r, first, last, zoom, m, lambda_nm);
    if (to_next_vertex && last > first) r.y += lens.surfaces[size_t(last) - 1].thickness_at(zoom) * r.nu / n_out;
    return r;
  };
  const ParaxialRay height = run({1.0, 0.0}), angle = run({0.0, n_in}); // (x, dx) = (1, 0) and (0, 1)
  return {height.y, angle.y, height.nu / n_out, angle.nu / n_out};
}

MeridianData meridian_data(const Abcd& lens, const Abcd* front, const Abcd* rear, double stop_radius, double n_in,
                           double n_out) {
  const double inf = std::numeric_limits<double>::infinity();
  MeridianData m;
  m.matrix = lens;
  const double c = n_out * lens.c, d = n_out * lens.d / n_in; // reduced
  // A power below 1e-12 / mm (focal length beyond 10^12 mm) is afocal for every practical lens.
  m.afocal = std::abs(c) < 1e-12;
  if (m.afocal) {
    m.efl = m.bfd = m.ffd = m.front_principal = m.rear_principal = inf;
    m.rear_focal_length = m.front_focal_length = inf;
  } else {
    const double power = -c;
    m.efl = 1.0 / power;
    m.rear_focal_length = n_out / power;
    m.front_focal_length = -n_in / power;
    m.bfd = -n_out * lens.a / c;
    m.ffd = n_in * d / c;
    m.front_principal = m.ffd + n_in * m.efl;
    m.rear_principal = m.bfd - n_out * m.efl;
  }
  if (front && rear) {
    // Entrance pupil: the axial point whose rays all pass the stop centre, a_f z_E = b_f.
    if (front->a != 0.0) {
      m.entrance_pupil = front->b / front->a;
      m.entrance_pupil_radius = stop_radius / std::abs(front->a);
    } else {
      m.entrance_pupil = inf; // telecentric in object space
      m.entrance_pupil_radius = inf;
    }
    // Exit pupil: where rays from the stop centre cross the axis behind the last vertex; its size
    // from the stop → pupil magnification a_r + z_X c_r.
    if (rear->d != 0.0) {
      m.exit_pupil = -rear->b / rear->d;
      m.exit_pupil_radius = stop_radius * std::abs(rear->a + m.exit_pupil * rear->c);
    } else {
      m.exit_pupil = inf;
      m.exit_pupil_radius = inf;
    }
    m.f_number = m.afocal ? inf : std::abs(m.efl) / (2.0 * m.entrance_pupil_radius);
  }
  return m;
}

FirstOrderData first_order_data(const LensSystem& lens, int zoom, double lambda_nm) {
  FirstOrderData p;
  p.lambda_nm = lambda_nm;
  const int count = int(lens.surfaces.size());
  if (count == 0) return p;
  p.n_object = lens.medium_before(0).index(lambda_nm);
  p.n_image = lens.surfaces.back().medium.index(lambda_nm);
  for (int k = 0; k + 1 < count; ++k) p.total_track += lens.surfaces[size_t(k)].thickness_at(zoom);
  p.sensor_distance = lens.surfaces.back().thickness_at(zoom);
  const int stop = lens.stop_index;
  p.has_stop = stop >= 0 && stop < count;
  if (p.has_stop) p.stop_radius = lens.surfaces[size_t(stop)].semi_aperture;
  for (Meridian m : {Meridian::X, Meridian::Y}) {
    const Abcd whole = transfer_matrix(lens, 0, count, zoom, m, lambda_nm);
    Abcd front, rear;
    if (p.has_stop) {
      front = transfer_matrix(lens, 0, stop, zoom, m, lambda_nm, true);
      rear = transfer_matrix(lens, stop, count, zoom, m, lambda_nm);
    }
    (m == Meridian::X ? p.x : p.y) = meridian_data(whole, p.has_stop ? &front : nullptr, p.has_stop ? &rear : nullptr,
                                                   p.stop_radius, p.n_object, p.n_image);
  }
  auto differ = [](double a, double b) { return std::abs(a - b) > 1e-9 * (1.0 + std::abs(a) + std::abs(b)); };
  p.anamorphic = differ(p.x.matrix.a, p.y.matrix.a) || differ(p.x.matrix.b, p.y.matrix.b) ||
                 differ(p.x.matrix.c, p.y.matrix.c) || differ(p.x.matrix.d, p.y.matrix.d);
  return p;
}

namespace {
std::string number(double v, int decimals = 4) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void print_meridian(std::ostringstream& out, const FirstOrderData& p, const MeridianData& m,
                    const std::string& indent) {
  const bool stop = p.has_stop;
  out << indent << "ABCD (x, dx), first -> last vertex: [" << number(m.matrix.a, 6) << " " << number(m.matrix.b, 6)
      << "; " << number(m.matrix.c, 8) << " " << number(m.matrix.d, 6) << "]\n";
  if (m.afocal) {
    out << indent << "afocal (no focal points)\n";
  } else {
    out << indent << "effective focal length: " << number(m.efl) << " mm\n";
    if (m.rear_focal_length != m.efl || m.front_focal_length != -m.efl)
      out << indent << "focal lengths:          f " << number(m.front_focal_length) << " mm, f' "
          << number(m.rear_focal_length) << " mm (media " << number(p.n_object, 4) << " / " << number(p.n_image, 4)
          << ")\n";
    out << indent << "back focal distance:    " << number(m.bfd) << " mm (from the last vertex)\n";
    out << indent << "front focal point:      " << number(m.ffd) << " mm (from the first vertex)\n";
    out << indent << "principal planes:       H " << number(m.front_principal) << " mm (from the first vertex), H' "
        << number(m.rear_principal) << " mm (from the last vertex)\n";
  }
  if (stop) {
    out << indent << "entrance pupil:         " << number(m.entrance_pupil) << " mm (from the first vertex), radius "
        << number(m.entrance_pupil_radius) << " mm\n";
    out << indent << "exit pupil:             " << number(m.exit_pupil) << " mm (from the last vertex), radius "
        << number(m.exit_pupil_radius) << " mm\n";
    if (!m.afocal) out << indent << "f-number:               f/" << number(m.f_number, 3) << "\n";
  }
}
} // namespace

std::string format_first_order(const FirstOrderData& p) {
  std::ostringstream out;
  out << "wavelength: " << number(p.lambda_nm, 2) << " nm\n";
  out << "total track: " << number(p.total_track) << " mm (first to last vertex)\n";
  out << "sensor distance: " << number(p.sensor_distance) << " mm (from the last vertex)\n";
  if (p.has_stop) out << "stop radius: " << number(p.stop_radius) << " mm\n";
  else out << "stop: none recorded (no pupils or f-number)\n";
  if (p.anamorphic) {
    out << "meridian x:\n";
    print_meridian(out, p, p.x, "  ");
    out << "meridian y:\n";
    print_meridian(out, p, p.y, "  ");
  } else {
    print_meridian(out, p, p.x, "");
  }
  return out.str();
}

int two_bounce_ghost_count(const LensSystem& lens) {
  int n = 0;
  for (int i = 0; i < int(lens.surfaces.size()); ++i)
    if (!lens.same_medium_across(i)) ++n;
  return n * (n - 1) / 2;
}

} // namespace polyc::frontend
