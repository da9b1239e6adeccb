#pragma once
// The `gait:` and `gait_bounds:` keys of the trajectory-optimisation config
// (experiments/README.md), kept apart from trajectory_config.cpp:
//
//   gait:                               what the gait metrics of each best plan
//     feet: [left_foot, right_foot]     count as feet and ankles (trajectory/
//     ankle_joints: [left_ankle, ...]   gait_metrics.h; default: bodies with
//                                       >= 2 contacts, joints named *ankle*)
//   gait_bounds:                        constraints (transcription/gait_bounds.h)
//     touchdown_normal_speed: 0.5       |n·ṗ_C| <= b at the pre-impact knot [m/s]
//     touchdown_tangential_speed: 0.5   |ṗ_C,t| <= b there [m/s]
//     step_length: [0.2, 0.4]           foot origin ahead of the stance foot [m]
//     cadence: [60, 120]                60 steps / duration [steps/min]
// Every key is optional; without gait_bounds nothing is added to the NLP.
#include <string>
#include <vector>

#include "transcription/gait_bounds.h"
#include "experiment/config.h"
#include "multibody/model.h"

namespace dircon::experiment {

struct GaitConfig {
  std::vector<std::string> feet;          ///< body names (empty: the default)
  std::vector<std::string> ankle_joints;  ///< joint names (empty: the default)
  transcription::GaitBounds bounds;       ///< its feet are `feet`
};

/// The schema entries of `gait` and `gait_bounds`.
ParamSpec gaitParamSpec();
ParamSpec gaitBoundsParamSpec();

/// `gait:` and `gait_bounds:` of `cfg`: InputError naming the key for an
/// unknown body or joint, a bound <= 0, or a range other than [min, max]
/// with min <= max (cadence: min > 0).
GaitConfig parseGaitConfig(const Config& cfg, const multibody::Model& model);

}  // namespace dircon::experiment
