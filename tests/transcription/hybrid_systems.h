#pragma once
// Small hybrid mode sequences for the tests.
#include <vector>

#include "transcription/transcription.h"
#include "test_systems.h"

namespace dircon::testing {

/// A flight mode (no contact) of the box with a leg, with a free time step.
inline transcription::ModeSpec boxFlight(const Eigen::Vector4d& q_nominal, int knots) {
  transcription::ModeSpec flight;
  flight.name = "flight";
  flight.num_knots = knots;
  flight.h = 0.05;
  flight.free_time_step = true;
  flight.h_min = 0.005;
  flight.h_max = 0.2;
  flight.q_nominal = q_nominal;
  return flight;
}

/// The box with a leg (test_systems.h) in flight, then landed on both box
/// corners (an impact into a rank-deficient active set: 4 rows, rank 3);
/// the foot is inactive throughout. Nominal pose: corners on the ground,
/// leg almost horizontal (hip 1.5 rad), foot 0.165 m up.
inline std::vector<transcription::ModeSpec> boxDropModes(int knots = 6) {
  using transcription::FrictionModel;
  const transcription::ModeSpec flight = boxFlight(Eigen::Vector4d(0.0, 0.2, 0.0, 1.5), knots);
  transcription::ModeSpec landed = flight;
  landed.name = "landed";
  landed.contacts = {"corner_front", "corner_back"};
  landed.free_time_step = false;
  landed.friction["corner_front"] = {0.8, FrictionModel::kCone, 4};
  landed.friction["corner_back"] = {0.8, FrictionModel::kPolyhedral, 4};
  return {flight, landed};
}

/// planar_biped: double support, left single support (right foot swings,
/// released without impulse), double support again (right foot strikes:
/// impact), every mode at the home pose, free time steps.
inline std::vector<transcription::ModeSpec> bipedStepModes(const multibody::Model& model, int knots = 3) {
  transcription::ModeSpec ds, ss, ds2;
  ds.name = "double";
  ds.contacts = {"left_toe", "left_heel", "right_toe", "right_heel"};
  ds.num_knots = knots;
  ds.h = 0.05;
  ds.free_time_step = true;
  ds.h_min = 0.01;
  ds.h_max = 0.1;
  ds.q_nominal = model.q_home;
  for (const auto& c : ds.contacts) ds.friction[c] = {1.0, transcription::FrictionModel::kCone, 4};
  ss = ds;
  ss.name = "left_stance";
  ss.contacts = {"left_toe", "left_heel"};
  ss.friction.erase("right_toe");
  ss.friction.erase("right_heel");
  ds2 = ds;
  ds2.name = "double_again";
  return {ds, ss, ds2};
}

/// The box with a leg dropping upright onto its foot (hip at 0, the leg
/// vertical under the box): flight, then standing on the foot (2 rows, full
/// rank); the box corners (0.3 m above the foot) stay inactive.
inline std::vector<transcription::ModeSpec> footDropModes(int knots = 6) {
  const transcription::ModeSpec flight = boxFlight(Eigen::Vector4d(0.0, 0.5, 0.0, 0.0), knots);
  transcription::ModeSpec stand = flight;
  stand.name = "stand";
  stand.contacts = {"foot"};
  stand.free_time_step = false;
  stand.friction["foot"] = {0.8, transcription::FrictionModel::kCone, 4};
  return {flight, stand};
}

}  // namespace dircon::testing
