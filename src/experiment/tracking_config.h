#pragma once
// The tracking experiment's config (experiments/planar_biped_track.yaml,
// experiments/README.md "tracking"): a stored one-step plan of a periodic
// gait, how many steps to run, which control laws, the LQR weights, the
// control rate, the contact and fall settings. parseTrackingProblem reads
// and checks every key (the plan file included) before anything is solved
// or simulated: InputError naming the file and the key.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "experiment/closed_loop.h"
#include "experiment/config.h"
#include "lqr/weights.h"

namespace dircon::experiment {

const Schema& trackingSchema();

/// The basin sweep: seeded random start perturbations in the tangent plane
/// of the plan's first mode, of growing size.
struct BasinSweep {
  std::vector<double> sizes;  ///< ‖δx‖ of the perturbations, increasing, each > 0
  int trials = 0;             ///< per size
  double success_fraction = 0.9;
  ControllerKind controller = ControllerKind::kQp;
};

struct TrackingProblem {
  std::string robot, model_file;
  std::shared_ptr<const multibody::Model> model;
  std::filesystem::path plan_file;
  std::shared_ptr<const trajectory::Trajectory> plan;
  multibody::Terrain terrain = multibody::Terrain::flat();
  std::string forward_coordinate;
  int steps = 1;
  std::vector<ControllerKind> controllers;
  lqr::LqrWeights weights;
  ClosedLoopSetup setup;            ///< its controller is set per run
  std::vector<int> tracked;         ///< coordinate indices of the error metrics and the figure
  std::vector<std::string> tracked_names;
  double impact_window = 0.05;      ///< s
  double periodicity_tolerance = 1e-6;
  std::optional<BasinSweep> basin;
};

TrackingProblem parseTrackingProblem(const Config& cfg);

}  // namespace dircon::experiment
