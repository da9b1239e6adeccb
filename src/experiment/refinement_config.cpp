#include "experiment/refinement_config.h"

#include "experiment/trajectory_config.h"
#include "experiment/trajectory_size.h"

namespace dircon::experiment {

ParamSpec refinementParamSpec() {
  return ParamSpec("refinement", ParamType::kMap,
                   "error-driven mesh refinement with continuation (transcription/mesh_refinement.h; absent: off)")
      .optional()
      .withFields({ParamSpec("position_tol", ParamType::kDouble, "[m|rad] largest per-segment estimate").positive(),
                   ParamSpec("velocity_tol", ParamType::kDouble, "[m/s|rad/s] largest per-segment estimate").positive(),
                   ParamSpec("max_rounds", ParamType::kInt, "refinement rounds after the coarse solve").positive(),
                   ParamSpec("max_knots", ParamType::kInt, "knots of any mode, at most").positive()});
}

std::optional<transcription::RefinementOptions> parseRefinement(const Config& cfg, const TrajectoryProblem& p) {
  if (!cfg.has("refinement")) return std::nullopt;
  const Config c = cfg.child("refinement");
  transcription::RefinementOptions o;
  o.position_tol = c.getDouble("position_tol", Sign::kPositive);
  o.velocity_tol = c.getDouble("velocity_tol", Sign::kPositive);
  o.max_rounds = c.getInt("max_rounds", Sign::kPositive);
  if (o.max_rounds > kMaxRefinementRounds)
    c.invalid("max_rounds", "", "at most " + std::to_string(kMaxRefinementRounds) + " (kMaxRefinementRounds)");
  o.max_knots = c.getInt("max_knots", Sign::kPositive);
  std::vector<transcription::ModeSpec> finest = p.modes;
  for (auto& mode : finest) {
    if (mode.num_knots > o.max_knots)
      c.invalid("max_knots", "", std::to_string(o.max_knots) + " is below the " + std::to_string(mode.num_knots) +
                                     " knots of mode '" + mode.name + "'");
    mode.num_knots = o.max_knots;
  }
  if (const auto big = nlpSizeExcess(p.model, finest))
    c.invalid("max_knots", "", "with every mode at " + std::to_string(o.max_knots) + " knots " + big->what);
  return o;
}

}  // namespace dircon::experiment
