// Stable printed forms of series and systems: human-readable text (one term per line) and
// machine-readable CSV / JSON of (path, output, exponents, coefficient), plus the CSV reader.
#pragma once
#include "compiler/poly/poly_system.h"
#include "compiler/poly/tps_system.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace polyc::poly {

// Default names u0, u1, ... when `names` is shorter than the variable count.
std::vector<std::string> variable_names(int variables, const std::vector<std::string>& names = {});

// One term per line in graded order: `+1.000000000000000e+00 x^1 dx^2` (exact zeros omitted;
// the zero series prints `0`).
std::string to_text(const Tps& series, const std::vector<std::string>& names = {});

// Sparse system from dense series: exact zeros dropped, graded order kept.
PolySystem to_poly_system(const TpsSystem& system, std::string name, std::vector<Variable> inputs,
                          const std::vector<std::string>& output_names);

// One line, errors in µm: "minimax: max 0.8499 um, rms 0.4507 um over 20000 test rays", or
// "taylor, not measured" (what the text form, `polyc stats` notes and the C header say).
std::string to_text(const Accuracy& accuracy);
// The header line shows the accuracy when it is measured (or the method is not Taylor).
std::string to_text(const PolySystem& system);
// CSV with header `path,output,<input names...>,coefficient`; coefficients with 17 digits so that
// reading them back is exact. After the term rows, comment lines: one per input whose scaling is
// not the identity, and one per system whose accuracy is measured (or whose method is not Taylor):
//   # input,<path>,<name>,<offset>,<scale>
//   # accuracy,<path>,<method>,<max_error_mm>,<rms_error_mm>,<rays>
void write_csv(std::ostream& out, const std::vector<PolySystem>& systems, bool header = true);
// One object per system: path, degree, inputs, accuracy (errors null when not measured), outputs.
void write_json(std::ostream& out, const std::vector<PolySystem>& systems);
// Reads what write_csv writes. Other lines starting with '#' are comments; a file without input
// or accuracy lines (older polyc) loads with offsets 0, scales 1 and every system "taylor, not
// measured". Throws std::runtime_error naming `filename:line` on
// malformed input.
std::vector<PolySystem> read_csv(std::istream& in, const std::string& filename);

} // namespace polyc::poly
