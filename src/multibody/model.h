#pragma once
// The immutable description of a multibody system (Pinocchio style: Model is
// built once and shared; all mutable work lives in Data<Scalar>).
//
// Every body except the world (index 0) hangs from its parent by exactly one
// one-degree-of-freedom joint (revolute or prismatic); fixed URDF joints are
// merged into the parent at load time, and a floating base is a chain of such
// joints through massless virtual bodies. Hence nq = nv = bodies.size() - 1,
// joint i moves body i + 1, and q-dot = v (the paper's assumption, eq. 1).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/mirror.h"

namespace dircon::multibody {

enum class JointType { kRevolute, kPrismatic };
enum class FloatingBase { kNone, kPlanar, kSpatial };

/// A rigid body B with the joint that connects it to its parent P.
struct Body {
  std::string name;
  int parent = -1;                        ///< index of the parent body (world = 0)
  JointType joint_type = JointType::kRevolute;
  std::string joint_name;
  Eigen::Matrix3d R_PJ = Eigen::Matrix3d::Identity();  ///< joint frame in parent, rotation
  Eigen::Vector3d p_PJ = Eigen::Vector3d::Zero();      ///< joint frame in parent, origin
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitZ();   ///< unit joint axis in joint frame
  double mass = 0.0;                                   ///< kg (0 only for virtual bodies)
  Eigen::Vector3d com_B = Eigen::Vector3d::Zero();     ///< centre of mass in body frame
  Eigen::Matrix3d I_Bcm = Eigen::Matrix3d::Zero();     ///< inertia about the COM, body axes
};

/// A named frame rigidly attached to a body (every URDF link becomes one).
struct Frame {
  int body = 0;
  Eigen::Matrix3d R_BF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BF = Eigen::Vector3d::Zero();
};

/// A named point C fixed on body B, offset p_BC in body coordinates.
struct PointOnBody {
  std::string name;
  int body = 0;
  Eigen::Vector3d p_BC = Eigen::Vector3d::Zero();
};

/// A holonomic constraint that is always active (loop closures and the like).
struct LoopConstraint {
  enum class Kind {
    kPointToWorld,  ///< p_WA(q) - anchor_W = 0 (its world components per the model's axes)
    kPointToPoint,  ///< p_WA(q) - p_WB(q) = 0
    kDistance,      ///< (|p_WA(q) - anchor_W|^2 - length^2) / 2 = 0, one row
    /// q_coordinate - multiplier * q_leader - offset = 0, one row: a URDF
    /// <mimic> joint (src/multibody/README.md says why a row, not elimination).
    kJointCoupling,
  };
  std::string name;
  Kind kind = Kind::kPointToWorld;
  PointOnBody a;
  PointOnBody b;  ///< only for kPointToPoint
  Eigen::Vector3d anchor_W = Eigen::Vector3d::Zero();
  double length = 0.0;
  int coordinate = -1, leader = -1;  ///< only for kJointCoupling: indices into q
  double multiplier = 1.0, offset = 0.0;
};

/// A link whose principal moments the model file's `inertia_repair: balance`
/// changed so that they satisfy the triangle inequality (link frame axes).
struct InertiaRepair {
  std::string link;
  Eigen::Vector3d before = Eigen::Vector3d::Zero(), after = Eigen::Vector3d::Zero();  ///< principal moments
};

struct Model {
  std::string name;
  std::string source;  ///< file the model was loaded from (for error messages)
  /// bodies[0] is the world. With a fixed base it carries the links welded
  /// to the world (the URDF root and its fixed children): their mass, COM
  /// and inertia in world coordinates count in totalMass(), centerOfMass()
  /// and potentialEnergy(), never in H or C (they do not move).
  std::vector<Body> bodies;
  std::map<std::string, Frame> frames;
  FloatingBase floating_base = FloatingBase::kNone;
  /// World axes a point constraint acts along: {0, 2} (x, z) for planar
  /// systems, {0, 1, 2} for spatial ones.
  std::vector<int> constraint_axes{0, 1, 2};
  Eigen::Vector3d gravity_W{0.0, 0.0, -9.81};

  std::vector<std::string> actuated;   ///< names of actuated joints, in input order
  Eigen::MatrixXd B;                   ///< actuation matrix, nv x nu
  Eigen::VectorXd torque_limit;        ///< nu, symmetric |u_i| <= limit_i
  Eigen::VectorXd q_lower, q_upper;    ///< nq joint position limits (+-inf if none)
  /// nv joint speed limits |v_i| <= velocity_limit_i from URDF <limit velocity>
  /// (+inf if none, 0 in the URDF, or a base coordinate).
  Eigen::VectorXd velocity_limit;
  Eigen::VectorXd effort_limit;        ///< nv URDF <limit effort> (0 if none)
  Eigen::VectorXd stiffness, damping, q_rest;  ///< nv passive joint springs/dampers
  /// nq nominal configuration from the model file's `home:` map (a standing
  /// pose, a closed loop configuration, ...); unlisted coordinates are 0.
  Eigen::VectorXd q_home;

  /// The left/right mirror map of the coordinates from the model file's
  /// `mirror:` section (mirror.h); empty if the file declares none.
  std::optional<MirrorMap> mirror;

  std::vector<PointOnBody> contacts;   ///< named contact points
  std::vector<LoopConstraint> loops;   ///< always-active constraints (mimic joints included)

  /// What the loader accepted but changed or ignored (a visual element
  /// urdfdom cannot parse, an inertia repaired by opt-in, urdfdom's own
  /// warnings), each naming the file and link. Printed to stderr on load.
  std::vector<std::string> warnings;
  /// The model file's `inertia_repair:` ("none" or "balance") and what it changed.
  std::string inertia_repair = "none";
  std::vector<InertiaRepair> inertia_repairs;

  int nq() const { return static_cast<int>(bodies.size()) - 1; }
  int nv() const { return nq(); }
  int nx() const { return 2 * nq(); }
  int nu() const { return static_cast<int>(B.cols()); }
  bool planar() const { return constraint_axes.size() == 2; }
  /// Number of rows of one point constraint (2 planar, 3 spatial).
  int pointDim() const { return static_cast<int>(constraint_axes.size()); }

  /// Index of the coordinate moved by the named joint; throws ArgumentError.
  int jointIndex(const std::string& joint) const;
  /// Index of the named contact point; throws ArgumentError.
  int contactIndex(const std::string& contact) const;
  /// Index of the named body; throws ArgumentError.
  int bodyIndex(const std::string& body) const;
  /// Joint names, one per generalized coordinate.
  std::vector<std::string> coordinateNames() const;
  /// Total mass, including the links welded to the world (bodies[0]).
  double totalMass() const;
};

/// Loads a model file (YAML, see robots/README.md) and the URDF it names.
/// Throws InputError naming the file and the element on any bad input.
Model loadModel(const std::string& model_file);

/// Builds a model from URDF text plus the model-file options, for tests.
struct ModelOptions {
  FloatingBase floating_base = FloatingBase::kNone;
  bool planar = false;  ///< implied by FloatingBase::kPlanar; refused with kSpatial
  /// Load URDF joints with <dynamics friction> != 0 without the friction
  /// (Coulomb friction is not modelled); otherwise they are refused.
  bool ignore_joint_friction = false;
  /// Inertias violating the triangle inequality: refused (kNone) or, with
  /// kBalance (`inertia_repair: balance`), their principal moments moved by
  /// the least change (Euclidean) that makes the inequality hold.
  enum class InertiaRepairMode { kNone, kBalance } inertia_repair = InertiaRepairMode::kNone;
  std::vector<std::string> actuated;
  std::map<std::string, double> torque_limits;
  struct Spring { double stiffness = 0, damping = 0, rest = 0; };
  std::map<std::string, Spring> springs;
  struct PointSpec { std::string name, link; Eigen::Vector3d p_LC = Eigen::Vector3d::Zero(); };
  std::vector<PointSpec> contacts;
  struct LoopSpec {
    std::string name;
    LoopConstraint::Kind kind = LoopConstraint::Kind::kPointToWorld;
    PointSpec a, b;
    Eigen::Vector3d anchor_W = Eigen::Vector3d::Zero();
    double length = 0;
  };
  std::vector<LoopSpec> loops;
  std::optional<Eigen::Vector3d> gravity_W;
  std::map<std::string, double> home;  ///< joint (or base_*) name -> q_home value
  /// `mirror:` of the model file: joint pairs that swap, joints whose sign flips.
  struct MirrorSpec {
    std::vector<std::pair<std::string, std::string>> swap;
    std::vector<std::string> flip;
  };
  std::optional<MirrorSpec> mirror;
};
Model buildModel(const std::string& urdf_xml, const ModelOptions& options,
                 const std::string& source_name);

}  // namespace dircon::multibody
