#include "experiment/gait_config.h"

#include "common/error.h"
#include "trajectory/gait_metrics.h"

namespace dircon::experiment {

ParamSpec gaitParamSpec() {
  return ParamSpec("gait", ParamType::kMap, "what the gait metrics count as feet and ankles (trajectory/gait_metrics.h)")
      .optional()
      .withFields({ParamSpec("feet", ParamType::kStrings, "foot bodies (default: bodies with >= 2 contacts)").optional(),
                   ParamSpec("ankle_joints", ParamType::kStrings, "ankle joints (default: names containing 'ankle')")
                       .optional()});
}

ParamSpec gaitBoundsParamSpec() {
  return ParamSpec("gait_bounds", ParamType::kMap, "touchdown speed, step length and cadence bounds (transcription/gait_bounds.h)")
      .optional()
      .withFields({ParamSpec("touchdown_normal_speed", ParamType::kDouble, "[m/s] of each landing contact").positive().optional(),
                   ParamSpec("touchdown_tangential_speed", ParamType::kDouble, "[m/s] of each landing contact")
                       .positive()
                       .optional(),
                   ParamSpec("step_length", ParamType::kDoubles, "[min, max] [m]").optional(),
                   ParamSpec("cadence", ParamType::kDoubles, "[min, max] [steps/min]").positive().optional()});
}

namespace {

std::pair<double, double> range(const Config& c, const std::string& key) {
  const auto b = c.getDoubles(key);
  if (b.size() != 2) c.invalid(key, "", "expected [min, max], got " + std::to_string(b.size()) + " numbers");
  if (b[0] > b[1]) c.invalid(key, "", "min " + std::to_string(b[0]) + " > max " + std::to_string(b[1]));
  return {b[0], b[1]};
}

}  // namespace

GaitConfig parseGaitConfig(const Config& cfg, const multibody::Model& model) {
  GaitConfig g;
  if (cfg.has("gait")) {
    const Config c = cfg.child("gait");
    if (c.has("feet")) {
      g.feet = c.getStrings("feet");
      try {
        trajectory::footBodies(model, g.feet);
      } catch (const ArgumentError& e) {
        c.invalid("feet", "", e.what());
      }
    }
    if (c.has("ankle_joints")) {
      g.ankle_joints = c.getStrings("ankle_joints");
      for (size_t i = 0; i < g.ankle_joints.size(); ++i) try {
          model.jointIndex(g.ankle_joints[i]);
        } catch (const ArgumentError& e) {
          c.invalid("ankle_joints", "[" + std::to_string(i) + "]", e.what());
        }
    }
  }
  g.bounds.feet = g.feet;
  if (!cfg.has("gait_bounds")) return g;
  const Config b = cfg.child("gait_bounds");
  if (b.has("touchdown_normal_speed")) g.bounds.touchdown_normal_speed = b.getDouble("touchdown_normal_speed", Sign::kPositive);
  if (b.has("touchdown_tangential_speed"))
    g.bounds.touchdown_tangential_speed = b.getDouble("touchdown_tangential_speed", Sign::kPositive);
  if (b.has("step_length")) g.bounds.step_length = range(b, "step_length");
  if (b.has("cadence")) {
    b.getDoubles("cadence", Sign::kPositive);  // InputError naming the key for a value <= 0
    g.bounds.cadence = range(b, "cadence");
  }
  return g;
}

}  // namespace dircon::experiment
