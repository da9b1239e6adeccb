#pragma once
// What the figures of a plan draw, computed here from the model and the plan
// (one source of truth: paper_figures/ only plots it). The plan's own
// interpolation is sampled — the cubic Hermite state, the first-order-hold
// input, the linear forces (trajectory.h) — and at each sample the world
// positions of the stick figure's points (body origins, welded link frames,
// contact points), the centre of mass and the active contacts' forces in
// world are evaluated with the multibody kinematics; the terrain is given as
// drawable geometry. `dircon kinematics` writes it as JSON (README.md,
// "Plan kinematics").
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "multibody/model.h"
#include "multibody/terrain.h"
#include "trajectory/trajectory.h"

namespace dircon::trajectory {

/// The budget of a kinematics export: evenly spaced samples per mode, and
/// samples in all (the modes' state breakpoints included).
inline constexpr int kDefaultKinematicsSamplesPerMode = 61;
inline constexpr int kMaxKinematicsSamplesPerMode = 2000;
inline constexpr int kMaxKinematicsSamples = 50000;

/// A point the stick figure is drawn through, fixed on a body.
struct DrawnPoint {
  enum class Kind { kBody, kFrame, kContact, kComTip };
  std::string name;               ///< the body, link or contact name
  Kind kind = Kind::kBody;
  multibody::PointOnBody point;   ///< its body and the offset p_BC
};
std::string toString(DrawnPoint::Kind kind);

/// The stick figure of a model. Each moving body (the world too for a fixed
/// base; not the floating base's virtual bodies) is a point at its origin,
/// joined to its parent's; a welded link whose frame is away from its body's
/// origin, and each contact point, is joined to its body's origin; two or
/// more contacts of one body are joined in order around their centroid (a
/// sole's corners as a polygon); a body with none of these (a torso) is drawn
/// from its origin through twice its centre of mass.
struct StickFigure {
  struct Segment {
    std::string link;  ///< the body it belongs to (for its colour)
    int from = 0, to = 0;  ///< indices into points
  };
  std::vector<DrawnPoint> points;
  std::vector<Segment> segments;
  std::vector<int> contact_points;  ///< points index of Model::contacts[k]
};
StickFigure stickFigure(const multibody::Model& model);

/// Number of floating-base coordinates leading q (0, 3 planar, 6 spatial).
int baseCoordinates(const multibody::Model& model);

/// The sample times of one mode: `per_mode` evenly spaced from its start to
/// its end, merged with its state breakpoints (knots and collocation points),
/// increasing.
std::vector<double> modeSampleTimes(const Mode& mode, int per_mode);

/// The contact forces of a mode's λ in world, one column per Model::contacts
/// entry: the rows of each active contact (after the loops' rows,
/// constraints.h) along the model's constraint axes; NaN for inactive ones.
Eigen::Matrix3Xd contactForces_W(const multibody::Model& model, const Mode& mode, const Eigen::VectorXd& lambda);

/// The terrain as drawable geometry over the horizontal box [x_lo, x_hi] x
/// [y_lo, y_hi] (the step's riser inside it): its horizontal surfaces, the
/// step as a box between the two levels, and its outline in the x-z plane.
struct TerrainGeometry {
  struct Surface {
    double z = 0, x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;
  };
  struct Box {
    Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();
  };
  std::vector<Surface> surfaces;
  std::vector<Box> boxes;
  std::vector<Eigen::Vector2d> profile_xz;
};
TerrainGeometry terrainGeometry(const multibody::Terrain& terrain, double x_lo, double x_hi, double y_lo,
                                double y_hi);

struct KinematicsRequest {
  int samples_per_mode = kDefaultKinematicsSamplesPerMode;
  multibody::Terrain terrain;
  std::string terrain_source;  ///< where the terrain came from (the file, a config, a default)
  std::string model_sha256;    ///< of the robot's model files (model_hash.h)
  std::string trajectory_file; ///< named in the output
};

/// The export (format in README.md): the robot's identity, coordinate and
/// input names, the stick figure, the modes with their impulses in world,
/// per sample t, mode, q, u, the points' and the centre of mass's world
/// positions and the contact forces, and the terrain. ArgumentError naming
/// the argument for samples_per_mode outside [2, kMaxKinematicsSamplesPerMode]
/// or more than kMaxKinematicsSamples samples in all, before any kinematics.
nlohmann::json planKinematics(const multibody::Model& model, const Trajectory& plan, const KinematicsRequest& request);

}  // namespace dircon::trajectory
