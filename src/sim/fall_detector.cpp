#include "sim/fall_detector.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.h"
#include "multibody/kinematics.h"

namespace dircon::sim {

const char* toString(FallReason reason) {
  switch (reason) {
    case FallReason::kNone: return "none";
    case FallReason::kPelvisLow: return "pelvis low";
    case FallReason::kTorsoTilted: return "torso tilted";
    case FallReason::kNonFootContact: return "non-foot contact";
  }
  return "unknown";
}

namespace {

int bodyOf(const multibody::Model& model, const std::string& name, const std::string& key) {
  try {
    return model.bodyIndex(name);
  } catch (const ArgumentError& e) {
    throw ArgumentError("FallDetector: argument '" + key + "': " + e.what());
  }
}

}  // namespace

FallDetector::FallDetector(const multibody::Model& model, const FallCriteria& c)
    : model_(model), min_height_(c.min_pelvis_height), max_angle_(c.max_torso_angle), pelvis_name_(c.pelvis_body) {
  pelvis_ = bodyOf(model, c.pelvis_body, "fall.pelvis_body");
  if (std::isnan(c.min_pelvis_height) || c.min_pelvis_height == INFINITY)
    throw ArgumentError("FallDetector: argument 'fall.min_pelvis_height' must be a number below +inf");
  if (!(c.max_torso_angle > 0.0))
    throw ArgumentError("FallDetector: argument 'fall.max_torso_angle' must be positive");
  std::vector<int> feet;
  for (size_t i = 0; i < c.foot_bodies.size(); ++i)
    feet.push_back(bodyOf(model, c.foot_bodies[i], "fall.foot_bodies[" + std::to_string(i) + "]"));
  for (const auto& p : model.contacts)
    if (std::find(feet.begin(), feet.end(), p.body) == feet.end()) watched_.push_back(p);
  for (size_t i = 0; i < c.monitor_points.size(); ++i) {
    const auto& p = c.monitor_points[i];
    const std::string key = "fall.monitor_points[" + std::to_string(i) + "]";
    if (!p.p_B.allFinite()) throw ArgumentError("FallDetector: argument '" + key + ".p_B' is not finite");
    watched_.push_back({p.name, bodyOf(model, p.body, key + ".body"), p.p_B});
  }
}

FallCheck FallDetector::check(multibody::Data<double>& data, const multibody::Terrain& terrain,
                              const Eigen::VectorXd& x) const {
  multibody::forwardKinematics(model_, data, x.head(model_.nq()));
  std::ostringstream os;
  os.precision(4);
  const double height = terrain.gap<double>(data.p_WB[pelvis_]);
  if (height < min_height_) {
    os << "pelvis '" << pelvis_name_ << "' " << height << " m above the terrain < " << min_height_ << " m";
    return {FallReason::kPelvisLow, os.str()};
  }
  const double angle = std::acos(std::clamp(data.R_WB[pelvis_](2, 2), -1.0, 1.0));
  if (angle > max_angle_) {
    os << "pelvis '" << pelvis_name_ << "' tilted " << angle << " rad from vertical > " << max_angle_ << " rad";
    return {FallReason::kTorsoTilted, os.str()};
  }
  for (const auto& p : watched_) {
    const double gap = terrain.gap<double>(multibody::pointPosition(data, p));
    if (gap <= 0.0) {
      os << "point '" << p.name << "' (not a foot) touches the terrain (gap " << gap << " m)";
      return {FallReason::kNonFootContact, os.str()};
    }
  }
  return {};
}

}  // namespace dircon::sim
