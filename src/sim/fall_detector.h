#pragma once
// A fall detector for simulated runs (issue 19): a robot has fallen when
//   - its pelvis body's frame origin is less than min_pelvis_height above the
//     terrain (Terrain::gap of the origin), or
//   - that body's z axis is tilted from world z by more than max_torso_angle
//     (acos of R_WB(2, 2)), or
//   - a point not on a foot touches the terrain (gap ≤ 0): any model contact
//     on a body outside foot_bodies, and every monitor point (points that are
//     watched, not simulated as contacts: knees, pelvis corners, hands).
// The Simulator checks it at every controller sample (SimOptions::fall) and
// ends the run there with SimResult::end_reason = kFell and the reason; a
// fall is an outcome, not a failure (status stays kSuccess).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/data.h"
#include "multibody/model.h"
#include "multibody/terrain.h"

namespace dircon::sim {

enum class FallReason { kNone, kPelvisLow, kTorsoTilted, kNonFootContact };
const char* toString(FallReason reason);

struct FallCriteria {
  std::string pelvis_body;                       ///< body whose height and tilt are watched
  double min_pelvis_height = 0.0;                ///< m above the terrain (-inf: not checked)
  double max_torso_angle = 1.0;                  ///< rad from world z (≥ π: not checked)
  std::vector<std::string> foot_bodies;          ///< bodies whose contacts may touch
  struct Point { std::string name, body; Eigen::Vector3d p_B = Eigen::Vector3d::Zero(); };
  std::vector<Point> monitor_points;             ///< extra points that must not touch
};

struct FallCheck {
  FallReason reason = FallReason::kNone;
  std::string detail;  ///< e.g. "pelvis 'pelvis' 0.41 m above the terrain < 0.5 m"
  bool fell() const { return reason != FallReason::kNone; }
};

class FallDetector {
 public:
  /// Keeps a reference to `model`. Throws ArgumentError naming the field (fall.pelvis_body,
  /// fall.foot_bodies[i], fall.monitor_points[i].body, a NaN threshold).
  FallDetector(const multibody::Model& model, const FallCriteria& criteria);

  /// The first criterion that fires at x = (q, v) (order: pelvis height,
  /// torso angle, non-foot contact), or kNone.
  FallCheck check(multibody::Data<double>& data, const multibody::Terrain& terrain, const Eigen::VectorXd& x) const;

 private:
  const multibody::Model& model_;
  int pelvis_ = 0;
  double min_height_ = 0.0, max_angle_ = 0.0;
  std::string pelvis_name_;
  std::vector<multibody::PointOnBody> watched_;  ///< non-foot contacts and monitor points
};

}  // namespace dircon::sim
