// The validated lens model every later stage codes against: LensSystem (surfaces, media,
// stop, sensor, zoom positions) and Scene (what to model). Produced by frontend/load.h from
// the .lens DSL or an imported .fx / .dat / .zmx file. Lengths in mm, wavelengths in nm.
#pragma once

#include "frontend/dispersion.h"

#include <array>
#include <string>
#include <vector>

namespace polyc {

// Where something came from, for diagnostics. line/column are 1-based; 0 = unknown.
struct SourceLoc {
  std::string file;
  int line = 0, column = 0;
  bool operator==(const SourceLoc&) const = default;
};

// A medium between two surfaces.
struct Medium {
  // "air"; a catalog glass ("N-SF57", canonical spelling, catalog == true); the label a
  // prescription gave a model glass ("LAK9" with its own nd/Vd); or "" for an unnamed one.
  std::string name = "air";
  bool catalog = false;  // dispersion comes from a bundled catalog (frontend/glass_catalog.h) ...
  std::string maker;     // ... this maker's ("SCHOTT", "OHARA", ...); empty for other media
  Dispersion dispersion; // default: Constant 1.0 = air
  double nd() const { return index_at(dispersion, kLambdaD_nm); }
  double index(double lambda_nm) const { return index_at(dispersion, lambda_nm); }
  bool is_air() const { return dispersion.model == Dispersion::Model::Constant && dispersion.n_const == 1.0; }
  // For messages and dumps: the name, or "nd/Vd" for an unnamed model glass.
  std::string display_name() const;
  bool operator==(const Medium&) const = default;
};

// Surface shapes. z = sag(x, y), measured from the vertex along +z (towards the sensor).
//  Spherical : radius R (signed: centre of curvature at vertex + R, i.e. R > 0 is convex
//              towards the object).
//  Flat      : radius is 0.
//  CylinderX : the cylinder AXIS lies along x: straight in x, curved in y with radius R
//              (the paper's "cylinder oriented in x", Table 1 (c)/(d)).
//  CylinderY : the axis lies along y: curved in x only. NOTE: the Hanika .fx prefix `cx_`
//              means "curved in x", so `cx_` surfaces import as CylinderY.
//  Asphere   : even asphere, rotationally symmetric:
//              z = c h² / (1 + sqrt(1 − (1+k) c² h²)) + A4 h⁴ + A6 h⁶ + A8 h⁸ + A10 h¹⁰,
//              c = 1/R (0 when radius is 0), h² = x² + y².
enum class SurfaceShape { Spherical, Flat, CylinderX, CylinderY, Asphere };

struct Asphere {
  double conic = 0;             // k
  std::array<double, 4> a = {}; // A4, A6, A8, A10 (mm^-3, mm^-5, mm^-7, mm^-9)
  bool operator==(const Asphere&) const = default;
};

// One film of a multi-layer coating: refractive index (constant) and physical thickness.
struct CoatingFilm {
  double index = 1.38;
  double thickness_nm = 0;
  bool operator==(const CoatingFilm&) const = default;
};

// Anti-reflection coating: a single quarter-wave layer of `index` whose optical thickness is a
// quarter of design_wavelength_nm, or, when `layers` is not empty, that stack of films, listed
// from the air side to the glass (index and design_wavelength_nm then unused, at their defaults).
struct Coating {
  bool present = false;
  double index = 1.38; // MgF2
  double design_wavelength_nm = 550;
  std::vector<CoatingFilm> layers;
  bool operator==(const Coating&) const = default;
};

// The shape of the aperture stop's opening.
struct Iris {
  int blades = 0; // 0 = circular; otherwise a regular polygon with this many blades
  double rotation_deg = 0;
  bool operator==(const Iris&) const = default;
};

struct Surface {
  SurfaceShape shape = SurfaceShape::Spherical;
  double radius = 0;             // signed, mm; 0 for Flat (and for an asphere with c = 0)
  Asphere asphere;               // used when shape == Asphere
  std::vector<double> thickness; // mm to the next surface (or the sensor, for the last):
                                 // one value, or one per zoom position
  Medium medium;                 // the medium AFTER this surface
  double semi_aperture = 0;      // clear semi-aperture, mm (for the stop: its radius)
  Coating coating;
  bool is_stop = false; // the aperture stop (exactly one surface has it)
  Iris iris;            // shape of the stop opening (is_stop only)
  SourceLoc loc;        // where the surface was written (not compared)

  double curvature() const { return radius == 0 ? 0.0 : 1.0 / radius; }
  // Axial thickness at a zoom position (a single value serves every position).
  double thickness_at(int zoom) const;
  // Sag z at radial height h in the meridian that sees the curvature (for cylinders: the
  // curved direction); returns NaN where the surface does not exist (|h| beyond the sphere).
  double sag(double h) const;
  // Everything but loc: two lenses are the same lens if their surfaces compare equal.
  bool operator==(const Surface& o) const;
};

struct Sensor {
  double width = 36, height = 24; // mm; full-frame by default
  bool operator==(const Sensor&) const = default;
};

struct LensSystem {
  std::string name, source;                // name and where the prescription is from (patent)
  std::vector<Surface> surfaces;           // front (object side) to back (sensor side)
  std::vector<std::string> zoom_positions; // names; empty = not a zoom lens (one position)
  int stop_index = -1;                     // index into surfaces of the aperture stop
  Sensor sensor;
  Medium object_medium; // in front of the first surface (air)

  int zoom_count() const { return zoom_positions.empty() ? 1 : int(zoom_positions.size()); }
  int zoom_index(const std::string& name) const;    // -1 if there is no such position
  double vertex_z(int surface, int zoom = 0) const; // first vertex at z = 0
  double sensor_z(int zoom = 0) const;              // after the last thickness
  // The medium in front of surface i (object_medium for i == 0).
  const Medium& medium_before(int surface) const;
  // Surface i has the same dispersion on both sides: a dummy surface (Zemax files are full of
  // them), or a stop that is only an aperture. Light crosses it unchanged and it reflects nothing
  // (a coating on it is ignored for reflections), so it is no ghost surface (compiler/paths).
  bool same_medium_across(int surface) const;
  bool operator==(const LensSystem&) const = default;
};

// What to model (used by the paths stage); the defaults make a bare lens compile.
struct Scene {
  int degree = 3;                                  // total degree of the Taylor expansion
  bool vary_wavelength = false;                    // λ is an input variable (over the band) ...
  double lambda_nm = 587.56;                       // ... otherwise the fixed wavelength
  double lambda_min_nm = 440, lambda_max_nm = 660; // the band when λ varies
  bool vary_zoom = false;                          // the zoom position is an input variable ...
  int zoom = 0;                                    // ... otherwise the fixed position (index)
  bool image_path = true;                          // model the primary image path
  bool ghosts = true;                              // model every two-bounce ghost path
  bool out_sensor_direction = false, out_stop_passes = true, out_transmittance = true,
       out_jacobian = false; // outputs besides the sensor position (always present)
  // Ghosts output T without their two reflectances and the cosines of incidence at them
  // (T_refract, cos_r1, cos_r2), for a host that evaluates coatings exactly (polyflare); no DSL item.
  bool out_reflections = false;
  double tolerance = 0;                   // prune terms whose contribution is below this (mm)
  double ghost_threshold = 0;             // cull ghosts whose estimated intensity is below this
  std::string parameterization = "pupil"; // where inputs live: "pupil" (entrance pupil)
                                          // or "vertex" (the first surface)
  // The direction inputs: "cosines" (dx, dy) or a field-angle map for wide fields, "equidistant",
  // "stereographic", "equisolid" (compiler/optics/field_map.h); no DSL item.
  std::string field_map = "cosines";
  bool operator==(const Scene&) const = default;
};

// A parsed file: the lens, the scene, and warnings that did not stop the load
// (rendered like errors: FILE:LINE:COL: warning: ...).
struct LensFile {
  LensSystem lens;
  Scene scene;
  std::vector<std::string> warnings;
};

} // namespace polyc
