#include "experiment/trajectory_size.h"

#include <climits>

#include "experiment/memory_budget.h"
#include "experiment/trajectory_config.h"

namespace dircon::experiment {

std::optional<NlpSizeExcess> nlpSizeExcess(const TrajectoryProblem& p) { return nlpSizeExcess(p.model, p.modes); }

std::optional<NlpSizeExcess> nlpSizeExcess(const multibody::Model& m, const std::vector<transcription::ModeSpec>& modes) {
  const double nx = m.nx(), nu = m.nu(), dim = m.pointDim();
  MemoryEstimate mem;
  double variables = 0, largest = -1;
  NlpSizeExcess out;
  for (std::size_t i = 0; i < modes.size(); ++i) {
    const transcription::ModeSpec& mode = modes[i];
    const double forces = dim * (static_cast<double>(mode.contacts.size()) + static_cast<double>(m.loops.size()));
    double friction_rows = 0;
    for (const auto& [contact, f] : mode.friction)
      friction_rows += f.model == transcription::FrictionModel::kCone ? 1.0 : static_cast<double>(f.facets);
    // Per knot: state, input, forces (and the collocation point's λ̄, γ), h;
    // rows: the defects, the constraints φ, ψ, α and the friction rows.
    const double per_knot = nx + nu + 3 * forces + 1, rows = nx + 3 * forces + friction_rows;
    const double knots = mode.num_knots, mode_variables = knots * per_knot;
    variables += mode_variables;
    mem.add("mode '" + mode.name + "' Jacobian", knots * rows * 2 * per_knot, sizeof(double) + 2 * sizeof(int));
    if (mode_variables > largest) largest = mode_variables, out.mode = i;
  }
  const std::string mode_name = modes.empty() ? "" : modes[out.mode].name;
  if (variables > INT_MAX / 2) {
    out.what = "the NLP would have about " + std::to_string(static_cast<long long>(variables)) +
               " variables, more than Ipopt's int index allows; lower the knots (mode '" + mode_name + "' has the most)";
    return out;
  }
  const std::string excess = mem.excess();
  if (excess.empty()) return std::nullopt;
  out.what = "one sub-run " + excess + "; lower the knots (mode '" + mode_name + "' has the most variables)";
  return out;
}

}  // namespace dircon::experiment
