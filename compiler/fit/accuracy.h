// Measured accuracy of a PolySystem against exact sample values: per output the maximum and RMS
// absolute error, and for systems with sensor outputs x and y the Euclidean position error. These
// are the figures reported per compiled path (fit report, `polyc fit`, `polyc stats --fit`).
#pragma once
#include "compiler/fit/samples.h"
#include "compiler/poly/poly_system.h"

#include <functional>
#include <string>
#include <vector>

namespace polyc::fit {

struct OutputError {
  std::string name;
  double max_abs = 0, rms = 0;  // output units (mm for positions)
  std::size_t worst_sample = 0; // index of the sample with the largest error
};

struct Accuracy {
  std::vector<OutputError> outputs;          // in the system's output order (outputs the samples lack: skipped)
  bool has_position = false;                 // outputs "x" and "y" both present
  double position_max = 0, position_rms = 0; // |(Δx, Δy)|, mm
  std::size_t samples = 0;
  const OutputError* find(const std::string& name) const;
};

// The figures a PolySystem carries: the position error of `measured` (not measured when the
// system has no x and y outputs or no sample was measured), labelled with `method`.
poly::Accuracy path_accuracy(const Accuracy& measured, std::string method);

// Evaluates `system` (poly::evaluate, the reference semantics) at every sample. Throws
// std::invalid_argument when the sample set's inputs do not match the system's.
Accuracy measure(const poly::PolySystem& system, const SampleSet& samples);

// The same for any evaluator: `evaluate(physical_inputs, outputs)` writes one value per name
// of `outputs`; `inputs` are checked against the samples' input names.
Accuracy measure(const std::function<void(const double*, double*)>& evaluate, const std::vector<std::string>& inputs,
                 const std::vector<std::string>& outputs, const SampleSet& samples);

} // namespace polyc::fit
