#include "dircon/walking.h"

#include "common/error.h"
#include "dircon/periodic.h"

namespace dircon::transcription {

std::vector<ModeSpec> planarWalkModes(const multibody::Model& model, const PlanarWalkSpec& spec) {
  ModeSpec ds;
  ds.name = "double";
  ds.contacts = {"left_toe", "left_heel", "right_toe", "right_heel"};
  ds.num_knots = spec.double_support_knots;
  ds.free_time_step = true;
  ds.h = spec.double_support_h;
  ds.h_min = spec.double_support_h_min;
  ds.h_max = spec.double_support_h_max;
  ds.q_nominal = model.q_home;
  for (const auto& c : ds.contacts) ds.friction[c] = {spec.mu, spec.friction, 4};
  ModeSpec ss = ds;
  ss.name = "left_stance";
  ss.contacts = {"left_toe", "left_heel"};
  ss.friction.erase("right_toe");
  ss.friction.erase("right_heel");
  ss.num_knots = spec.single_support_knots;
  ss.h = spec.single_support_h;
  ss.h_min = spec.single_support_h_min;
  ss.h_max = spec.single_support_h_max;
  if (spec.clearance > 0.0) ss.clearance = {{"right_toe", spec.clearance}, {"right_heel", spec.clearance}};
  ModeSpec ds2 = ds;
  ds2.name = "double_again";
  return {ds, ss, ds2};
}

std::unique_ptr<Transcription> planarWalkTranscription(const multibody::Model& model, const PlanarWalkSpec& spec,
                                                       const TranscriptionOptions& options) {
  if (!model.mirror)
    throw ArgumentError("planarWalkTranscription: robot '" + model.name + "' declares no mirror map (`mirror:`)");
  auto tr = std::make_unique<Transcription>(model, planarWalkModes(model, spec), options);
  addPeriodicity(*tr, *model.mirror, {"base_x"});
  tr->addAverageSpeedBound("base_x", spec.min_average_speed);
  tr->addEffortCost(Eigen::VectorXd::Ones(model.nu()), spec.effort_weight);
  if (spec.acceleration_weight > 0.0) tr->addAccelerationCost(spec.acceleration_weight);
  return tr;
}

IpoptOptions walkingIpoptOptions() {
  IpoptOptions o;
  o.tol = 1e-6;
  o.bound_relax_factor = 0.0;
  return o;
}

}  // namespace dircon::transcription
