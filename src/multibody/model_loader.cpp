// Builds a Model from URDF (urdfdom) plus the model-file options
// (ModelOptions; the YAML side is model_file.cpp). Every rejection names the
// file and the URDF element or option. The URDF tree is walked with an
// explicit stack, so a chain of any length loads without deep recursion.
#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <urdf_model/model.h>

#include "common/error.h"
#include "multibody/model.h"
#include "multibody/urdf_parse.h"

namespace dircon::multibody {
namespace {

using detail::LimitAttributes;
constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

Eigen::Vector3d toEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Eigen::Matrix3d toEigen(const urdf::Rotation& r) {
  double x, y, z, w;
  r.getQuaternion(x, y, z, w);
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

// ------------------------------------------------------ mass properties ----

/// "(a, b, c)" of principal moments, for messages.
std::string moments(const Eigen::Vector3d& e) {
  std::ostringstream os;
  os << "(" << e(0) << ", " << e(1) << ", " << e(2) << ")";
  return os.str();
}

/// Mass properties of one link or a lump of links, in some body frame B.
struct MassProps {
  double m = 0.0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d Ic = Eigen::Matrix3d::Zero();  // about c
};

MassProps combine(const MassProps& a, const MassProps& b) {
  MassProps r;
  r.m = a.m + b.m;
  if (r.m <= 0.0) {
    r.Ic = a.Ic + b.Ic;  // massless lumps: keep any (invalid) inertia for the body check
    return r;
  }
  r.c = (a.m * a.c + b.m * b.c) / r.m;
  auto shift = [&](const MassProps& p) {
    const Eigen::Vector3d d = p.c - r.c;
    return Eigen::Matrix3d(p.Ic + p.m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  r.Ic = shift(a) + shift(b);
  return r;
}

/// Checks the principal moments of a symmetric inertia: positive (or, for a
/// single link, which may be massless or a point mass, non-negative) and the
/// triangle inequality, which every physical inertia satisfies.
void checkInertia(const Eigen::Matrix3d& I, bool definite, const std::string& source, const std::string& where) {
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();
  const double tol = 1e-12 * std::max(1.0, e.cwiseAbs().maxCoeff());
  std::ostringstream os;
  if (definite ? !(e.minCoeff() > 0.0) : e.minCoeff() < -tol) {
    os << where << ": inertia is not positive " << (definite ? "definite" : "semi-definite")
       << " (principal moments " << moments(e) << ")";
    if (definite) os << "; a moving body needs a non-singular <inertial>";
    fail(source, os.str());
  }
  for (int i = 0; i < 3; ++i) {
    if (e(i) > e((i + 1) % 3) + e((i + 2) % 3) + tol) {
      os << where << ": inertia violates the triangle inequality (principal moments " << moments(e)
         << "); to load it with the least change of the moments that satisfies it, set `inertia_repair: balance` "
            "in the model file";
      fail(source, os.str());
    }
  }
}

/// `inertia_repair: balance`: if the principal moments e of I (positive
/// semi-definite) violate the triangle inequality, e_max > e_a + e_b by δ,
/// moves them to the nearest (Euclidean) moments that satisfy it: e_a and
/// e_b up by δ/3, e_max down by δ/3 (the projection onto the plane
/// e_a + e_b = e_max), keeping the principal axes. Returns the change, or
/// nothing if I already satisfies the inequality or is indefinite (that
/// stays an error).
std::optional<InertiaRepair> balanceInertia(Eigen::Matrix3d& I, const std::string& link) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  const Eigen::Vector3d e = eig.eigenvalues();  // ascending
  const double tol = 1e-12 * std::max(1.0, e.cwiseAbs().maxCoeff());
  const double deficit = e(2) - e(0) - e(1);
  if (e(0) < -tol || !(deficit > tol)) return std::nullopt;
  InertiaRepair r;
  r.link = link;
  r.before = e;
  r.after = e + deficit / 3.0 * Eigen::Vector3d(1.0, 1.0, -1.0);
  I = eig.eigenvectors() * r.after.asDiagonal() * eig.eigenvectors().transpose();
  I = (0.5 * (I + I.transpose())).eval();
  return r;
}

/// Checks and converts a link's <inertial>, expressed in the link frame L.
/// A single link may be massless or a point mass (sensor and tool frames):
/// it needs a mass >= 0 and a positive semi-definite inertia. Whether the
/// body it is merged into can move is checked on the whole body (finish()).
/// With `balance`, an inertia violating the triangle inequality is repaired
/// (balanceInertia) and the change appended to `repairs`.
MassProps linkMassProps(const std::string& source, const urdf::Link& link, bool balance,
                        std::vector<InertiaRepair>& repairs) {
  const auto& in = link.inertial;
  const std::string where = "link '" + link.name + "' <inertial>";
  if (!std::isfinite(in->mass) || in->mass < 0.0) {
    std::ostringstream os;
    os << where << ": mass must be non-negative and finite, got " << in->mass;
    fail(source, os.str());
  }
  Eigen::Matrix3d I;
  I << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
  if (!I.allFinite()) fail(source, where + ": inertia has a non-finite entry");
  if (balance) {
    if (auto r = balanceInertia(I, link.name)) repairs.push_back(*r);
  }
  checkInertia(I, /*definite=*/false, source, where);
  const Eigen::Vector3d c = toEigen(in->origin.position);
  if (!c.allFinite()) fail(source, where + " <origin>: non-finite coordinate");
  const Eigen::Matrix3d R = toEigen(in->origin.rotation);
  MassProps p;
  p.m = in->mass;
  p.c = c;
  p.Ic = R * I * R.transpose();
  return p;
}

// ------------------------------------------------------------ builder ----

class Builder {
 public:
  Builder(const std::string& source, const ModelOptions& opt, std::map<std::string, LimitAttributes> limit_attrs)
      : source_(source), opt_(opt), limit_attrs_(std::move(limit_attrs)) {}

  Model build(const urdf::ModelInterface& urdf) {
    if (opt_.floating_base == FloatingBase::kSpatial && opt_.planar)
      fail(source_, "planar: true with floating_base: spatial: a spatial base moves out of the x-z plane, so "
                    "planar (2-row) contacts would drop forces; use floating_base: planar or planar: false");
    model_.name = urdf.getName();
    model_.source = source_;
    Body world;
    world.name = "world";
    model_.bodies.push_back(world);
    props_.push_back({});
    body_link_.push_back("");
    auto root = urdf.getRoot();
    if (!root) fail(source_, "URDF has no root link");

    int root_body = 0;
    switch (opt_.floating_base) {
      case FloatingBase::kNone:
        break;
      case FloatingBase::kPlanar:
        root_body = addVirtual("base_x", JointType::kPrismatic, Eigen::Vector3d::UnitX(), 0);
        root_body = addVirtual("base_z", JointType::kPrismatic, Eigen::Vector3d::UnitZ(), root_body);
        root_body = addVirtual("base_pitch", JointType::kRevolute, Eigen::Vector3d::UnitY(), root_body);
        break;
      case FloatingBase::kSpatial:
        root_body = addVirtual("base_x", JointType::kPrismatic, Eigen::Vector3d::UnitX(), 0);
        root_body = addVirtual("base_y", JointType::kPrismatic, Eigen::Vector3d::UnitY(), root_body);
        root_body = addVirtual("base_z", JointType::kPrismatic, Eigen::Vector3d::UnitZ(), root_body);
        root_body = addVirtual("base_roll", JointType::kRevolute, Eigen::Vector3d::UnitX(), root_body);
        root_body = addVirtual("base_pitch", JointType::kRevolute, Eigen::Vector3d::UnitY(), root_body);
        root_body = addVirtual("base_yaw", JointType::kRevolute, Eigen::Vector3d::UnitZ(), root_body);
        break;
    }
    if (root_body > 0) {
      // The root link is the last virtual body itself: it carries the root's mass.
      model_.bodies[root_body].name = root->name;
      body_link_[root_body] = root->name;
    }
    walkTree(*root, root_body);
    finish();
    return std::move(model_);
  }

 private:
  int addVirtual(const std::string& joint, JointType type, const Eigen::Vector3d& axis, int parent) {
    Body b;
    b.name = joint + "_link";
    b.joint_name = joint;
    b.joint_type = type;
    b.parent = parent;
    b.axis_J = axis;
    model_.bodies.push_back(b);
    props_.push_back({});
    body_link_.push_back("");  // virtual: massless by design
    limits_.push_back({-kInf, kInf});
    velocities_.push_back(kInf);
    efforts_.push_back(0.0);
    damping_urdf_.push_back(0.0);
    return static_cast<int>(model_.bodies.size()) - 1;
  }

  /// A link waiting to be attached: `joint` (null for the root) connects it
  /// to body `parent_body`, whose frame holds the joint frame at (R_BJ, p_BJ).
  struct Pending {
    const urdf::Link* link;
    const urdf::Joint* joint;
    int parent_body;
    Eigen::Matrix3d R_BJ;
    Eigen::Vector3d p_BJ;
  };

  /// Depth-first walk with an explicit stack, children pushed in reverse so
  /// that bodies are numbered in the same pre-order as urdfdom's child order
  /// (the coordinate order of robots/README.md). A fixed joint merges its
  /// child into the parent's body; a moving one starts a new body.
  void walkTree(const urdf::Link& root, int root_body) {
    std::vector<Pending> stack{{&root, nullptr, root_body, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()}};
    while (!stack.empty()) {
      const Pending item = stack.back();
      stack.pop_back();
      int body = item.parent_body;
      Eigen::Matrix3d R_BL = item.R_BJ;
      Eigen::Vector3d p_BL = item.p_BJ;
      if (item.joint && item.joint->type != urdf::Joint::FIXED) {
        body = addJointBody(*item.joint, *item.link, item.parent_body, item.R_BJ, item.p_BJ);
        R_BL.setIdentity();
        p_BL.setZero();
      }
      attachLink(*item.link, body, R_BL, p_BL);
      const auto& joints = item.link->child_joints;
      for (auto it = joints.rbegin(); it != joints.rend(); ++it) {
        const urdf::Joint& joint = **it;
        const urdf::Link* child = nullptr;
        for (const auto& c : item.link->child_links)
          if (c->name == joint.child_link_name) child = c.get();
        if (!child) fail(source_, "joint '" + joint.name + "' names a missing child link");
        const Eigen::Matrix3d R_LJ = toEigen(joint.parent_to_joint_origin_transform.rotation);
        const Eigen::Vector3d p_LJ = toEigen(joint.parent_to_joint_origin_transform.position);
        if (!p_LJ.allFinite() || !R_LJ.allFinite())
          fail(source_, "joint '" + joint.name + "' <origin>: non-finite value");
        stack.push_back({child, &joint, body, R_BL * R_LJ, p_BL + R_BL * p_LJ});
      }
    }
  }

  /// Adds `link` to body `body` at pose (R_BL, p_BL).
  void attachLink(const urdf::Link& link, int body, const Eigen::Matrix3d& R_BL, const Eigen::Vector3d& p_BL) {
    if (model_.frames.count(link.name)) fail(source_, "link '" + link.name + "' appears twice");
    model_.frames[link.name] = Frame{body, R_BL, p_BL};
    if (!link.inertial) return;  // massless: fine if its body gets mass elsewhere (checked in finish)
    MassProps mp = linkMassProps(source_, link, opt_.inertia_repair == ModelOptions::InertiaRepairMode::kBalance,
                                 model_.inertia_repairs);
    mp.c = p_BL + R_BL * mp.c;
    mp.Ic = R_BL * mp.Ic * R_BL.transpose();
    props_[body] = combine(props_[body], mp);
  }

  /// The body moved by a revolute, continuous or prismatic joint.
  int addJointBody(const urdf::Joint& joint, const urdf::Link& child, int parent, const Eigen::Matrix3d& R_BJ,
                   const Eigen::Vector3d& p_BJ) {
    const std::string where = "joint '" + joint.name + "'";
    if (joint.type != urdf::Joint::REVOLUTE && joint.type != urdf::Joint::CONTINUOUS &&
        joint.type != urdf::Joint::PRISMATIC)
      fail(source_, where +
                        " has a type this project does not support (only revolute, continuous, "
                        "prismatic and fixed; floating bases are chosen in the model file)");
    if (joint.mimic) {
      const auto& mm = *joint.mimic;
      if (!std::isfinite(mm.multiplier) || !std::isfinite(mm.offset))
        fail(source_, where + " <mimic>: multiplier and offset must be finite numbers");
      // Its coordinate: the body pushed below is body bodies.size(), coordinate size() - 1.
      mimics_.push_back({static_cast<int>(model_.bodies.size()) - 1, joint.name, mm.joint_name, mm.multiplier,
                         mm.offset});
    }
    Body b;
    b.name = child.name;
    b.joint_name = joint.name;
    b.joint_type = joint.type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
    b.parent = parent;
    b.R_PJ = R_BJ;
    b.p_PJ = p_BJ;
    const Eigen::Vector3d axis = toEigen(joint.axis);
    if (!axis.allFinite() || axis.norm() < 1e-12) fail(source_, where + " <axis>: must be a non-zero vector");
    b.axis_J = axis.normalized();
    double lo = -kInf, hi = kInf, effort = 0.0, velocity = kInf;
    if (joint.limits) {
      std::ostringstream os;
      const auto& L = *joint.limits;
      if (std::isnan(L.lower) || std::isnan(L.upper) || !std::isfinite(L.effort)) {
        os << where << " <limit>: lower, upper and effort must be numbers (effort finite)";
        fail(source_, os.str());
      }
      if (L.effort < 0.0) {
        os << where << " <limit>: effort " << L.effort << " is negative (0 means no torque limit)";
        fail(source_, os.str());
      }
      effort = L.effort;
      if (std::isnan(L.velocity) || L.velocity < 0.0) {
        os << where << " <limit>: velocity " << L.velocity << " must be a number >= 0 (0 or absent: none)";
        fail(source_, os.str());
      }
      if (limit_attrs_[joint.name].velocity && L.velocity > 0.0) velocity = L.velocity;
      if (joint.type != urdf::Joint::CONTINUOUS) {
        lo = L.lower;
        hi = L.upper;
        if (lo > hi) {
          os << where << " <limit>: lower " << lo << " is above upper " << hi;
          fail(source_, os.str());
        }
        const LimitAttributes given = limit_attrs_[joint.name];
        if (lo == hi && (given.lower || given.upper)) {
          os << where << " <limit>: lower = upper = " << lo
             << ": the joint cannot move; make it a fixed joint (or omit lower and upper for no position limit)";
          fail(source_, os.str());
        }
        if (!given.lower && !given.upper) {  // urdfdom's 0, 0: no position limit (see robots/README.md)
          lo = -kInf;
          hi = kInf;
        }
      }
    }
    double damping = 0.0;
    if (joint.dynamics) {
      damping = joint.dynamics->damping;
      if (!std::isfinite(damping) || damping < 0.0)
        fail(source_, where + " <dynamics damping>: must be finite and >= 0");
      if (joint.dynamics->friction != 0.0 && !opt_.ignore_joint_friction) {
        std::ostringstream os;
        os << where << " <dynamics friction=\"" << joint.dynamics->friction
           << "\">: Coulomb joint friction is not modelled; set it to 0, or load the URDF without it "
              "(model file: ignore_joint_friction: true)";
        fail(source_, os.str());
      }
    }
    model_.bodies.push_back(b);
    props_.push_back({});
    body_link_.push_back(child.name);
    limits_.push_back({lo, hi});
    velocities_.push_back(velocity);
    efforts_.push_back(effort);
    damping_urdf_.push_back(damping);
    return static_cast<int>(model_.bodies.size()) - 1;
  }

  std::string bodyWhere(int b) const {
    return "link '" + body_link_[b] + "' (moved by joint '" + model_.bodies[b].joint_name + "')";
  }

  /// Every body that moves needs positive mass and a positive-definite
  /// inertia (else H is singular); links merged into it may have neither.
  void checkBodyMass(int b) const {
    const MassProps& p = props_[b];
    if (!(p.m > 0.0))
      fail(source_, bodyWhere(b) +
                        " has no mass: neither it nor a link fixed to it has an <inertial> with positive mass");
    checkInertia(p.Ic, /*definite=*/true, source_, bodyWhere(b) + " with its fixed links");
  }

  /// A planar model moves in the x-z plane: at q = 0 (and so at every q,
  /// since rotations about y keep y) each revolute axis must be ±y in the
  /// world and each prismatic axis must lie in the x-z plane; otherwise the
  /// 2-row contact Jacobians lose rank.
  void checkPlanarAxes() const {
    const int nb = static_cast<int>(model_.bodies.size());
    std::vector<Eigen::Matrix3d> R_WB(nb, Eigen::Matrix3d::Identity());
    for (int b = 1; b < nb; ++b) {
      const Body& body = model_.bodies[b];
      R_WB[b] = R_WB[body.parent] * body.R_PJ;
      const Eigen::Vector3d a_W = R_WB[b] * body.axis_J;
      const bool ok = body.joint_type == JointType::kRevolute ? std::abs(std::abs(a_W.y()) - 1.0) < 1e-9
                                                              : std::abs(a_W.y()) < 1e-9;
      if (!ok) {
        std::ostringstream os;
        os << "joint '" << body.joint_name << "' <axis>: the model is planar (x-z plane), but the "
           << (body.joint_type == JointType::kRevolute ? "revolute" : "prismatic") << " axis in the world at q = 0 is ("
           << a_W.transpose() << "); it must be "
           << (body.joint_type == JointType::kRevolute ? "along y" : "in the x-z plane");
        fail(source_, os.str());
      }
    }
  }

  /// Upper bounds, at q_home, on |p_WB| (the reach r) and on the diagonal of
  /// H (composite m (1 + r)^2 + |I| times (1 + r)^2). A model whose numbers
  /// overflow them (an <origin> at 1e200) would give a non-finite H that a
  /// Cholesky factorisation does not detect, so it is refused here, naming
  /// the first body (or point) where the bound overflows.
  void checkMagnitudes() const {
    const int nb = static_cast<int>(model_.bodies.size());
    std::vector<double> reach(nb, 0.0), composite(nb, 0.0);
    for (int b = 1; b < nb; ++b) {
      const Body& body = model_.bodies[b];
      reach[b] = reach[body.parent] + body.p_PJ.stableNorm() +
                 (body.joint_type == JointType::kPrismatic ? std::abs(model_.q_home(b - 1)) : 0.0);
      const double r = 1.0 + reach[b] + body.com_B.stableNorm();
      composite[b] = body.mass * r * r + body.I_Bcm.norm();
      if (!std::isfinite(composite[b])) {
        std::ostringstream os;
        os << bodyWhere(b) << ": its joint origins, inertial origin, mass or inertia are too large (reach "
           << reach[b] << " m, mass " << body.mass << " kg): the mass matrix would overflow";
        fail(source_, os.str());
      }
    }
    for (int b = nb - 1; b >= 1; --b) {
      const int p = model_.bodies[b].parent;
      const double r = 1.0 + reach[b];
      if (!std::isfinite(composite[b] * r * r))
        fail(source_, "joint '" + model_.bodies[b].joint_name +
                          "': the bodies it carries are too large or too far out: the mass matrix would overflow");
      if (p > 0) composite[p] += composite[b];
    }
    auto checkPoint = [&](const PointOnBody& c, const std::string& what) {
      const double r = reach[c.body] + c.p_BC.stableNorm();
      if (!std::isfinite(r * r))
        fail(source_, what + ": point '" + c.name + "' is too far out: its Jacobian would overflow");
    };
    for (const auto& c : model_.contacts) checkPoint(c, "contacts");
    for (const auto& l : model_.loops) {
      checkPoint(l.a, "loops: '" + l.name + "'");
      if (l.kind == LoopConstraint::Kind::kPointToPoint) checkPoint(l.b, "loops: '" + l.name + "' (b)");
    }
  }

  PointOnBody point(const ModelOptions::PointSpec& s, const std::string& what) const {
    auto it = model_.frames.find(s.link);
    if (it == model_.frames.end()) fail(source_, what + ": link '" + s.link + "' does not exist in the URDF");
    if (!s.p_LC.allFinite()) fail(source_, what + ": point has a non-finite coordinate");
    PointOnBody p;
    p.name = s.name;
    p.body = it->second.body;
    p.p_BC = it->second.p_BF + it->second.R_BF * s.p_LC;
    return p;
  }

  void finish() {
    setMassProperties();
    setFrame();
    setLimits();
    setActuation();
    setPassiveElements();
    setHome();
    resolveMimics();
    // Mirror map (periodic gaits): checked to be an involution on the coordinates.
    if (opt_.mirror) {
      try {
        model_.mirror = MirrorMap::fromNames(model_, opt_.mirror->swap, opt_.mirror->flip, "mirror");
      } catch (const ArgumentError& e) {
        fail(source_, e.what());
      }
    }
    // Points and loop constraints; their names are unique together.
    std::set<std::string> names;
    addContactsAndLoops(names);
    addMimicLoops(names);
    for (const auto& r : model_.inertia_repairs) {
      std::ostringstream os;
      os << source_ << ": link '" << r.link << "' <inertial>: principal moments " << moments(r.before)
         << " violate the triangle inequality; inertia_repair: balance changed them by "
         << moments(r.after - r.before) << " to " << moments(r.after);
      model_.warnings.push_back(os.str());
    }
    model_.inertia_repair =
        opt_.inertia_repair == ModelOptions::InertiaRepairMode::kBalance ? "balance" : "none";
    checkMagnitudes();
  }

  /// Mass, centre of mass and inertia of every body.
  void setMassProperties() {
    const int n = model_.nq();
    for (int b = 0; b <= n; ++b) {
      if (b > 0 && !body_link_[b].empty()) checkBodyMass(b);
      auto& body = model_.bodies[b];  // world: the links welded to it (fixed base), see model.h
      body.mass = props_[b].m;
      body.com_B = props_[b].c;
      body.I_Bcm = props_[b].Ic;
    }
  }

  /// A model with bodies has degrees of freedom; gravity, the constraint axes (planar or 3D), the floating base.
  void setFrame() {
    const int n = model_.nq();
    if (model_.bodies.size() > 1 && n == 0) fail(source_, "model has no degrees of freedom");
    if (opt_.gravity_W) model_.gravity_W = *opt_.gravity_W;
    const bool planar = opt_.planar || opt_.floating_base == FloatingBase::kPlanar;
    model_.constraint_axes = planar ? std::vector<int>{0, 2} : std::vector<int>{0, 1, 2};
    model_.floating_base = opt_.floating_base;
    if (planar) checkPlanarAxes();
  }

  /// Joint position, velocity and effort limits.
  void setLimits() {
    const int n = model_.nq();
    model_.q_lower.resize(n);
    model_.q_upper.resize(n);
    for (int i = 0; i < n; ++i) {
      model_.q_lower(i) = limits_[i].first;
      model_.q_upper(i) = limits_[i].second;
    }
    model_.velocity_limit = Eigen::Map<const Eigen::VectorXd>(velocities_.data(), n);
    model_.effort_limit = Eigen::Map<const Eigen::VectorXd>(efforts_.data(), n);
  }

  /// Actuation: B and the torque limits of the actuated joints.
  void setActuation() {
    const int n = model_.nq();
    const int nu = static_cast<int>(opt_.actuated.size());
    model_.actuated = opt_.actuated;
    model_.B = Eigen::MatrixXd::Zero(n, nu);
    model_.torque_limit = Eigen::VectorXd::Constant(nu, kInf);
    std::set<std::string> seen;
    for (int k = 0; k < nu; ++k) {
      const std::string& j = opt_.actuated[k];
      if (!seen.insert(j).second) fail(source_, "actuated: joint '" + j + "' is listed twice");
      const int i = jointIndexOrFail(j, "actuated");
      model_.B(i, k) = 1.0;
      if (efforts_[i] > 0.0) model_.torque_limit(k) = efforts_[i];
    }
    for (const auto& [j, lim] : opt_.torque_limits) {
      auto it = std::find(opt_.actuated.begin(), opt_.actuated.end(), j);
      if (it == opt_.actuated.end()) fail(source_, "torque_limits: joint '" + j + "' is not actuated");
      if (!(lim > 0.0)) fail(source_, "torque_limits: joint '" + j + "' needs a positive limit");
      model_.torque_limit(it - opt_.actuated.begin()) = lim;
    }
  }

  /// Passive springs and dampers.
  void setPassiveElements() {
    const int n = model_.nq();
    model_.stiffness = Eigen::VectorXd::Zero(n);
    model_.damping = Eigen::VectorXd::Zero(n);
    model_.q_rest = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) model_.damping(i) = damping_urdf_[i];
    for (const auto& [j, s] : opt_.springs) {
      const int i = jointIndexOrFail(j, "springs");
      if (!(s.stiffness >= 0.0) || !(s.damping >= 0.0) || !std::isfinite(s.rest))
        fail(source_, "springs: joint '" + j + "' needs stiffness >= 0, damping >= 0 and a finite rest");
      model_.stiffness(i) = s.stiffness;
      model_.damping(i) = s.damping;
      model_.q_rest(i) = s.rest;
    }
  }

  /// Home configuration: zeros unless the model file lists a value.
  void setHome() {
    const int n = model_.nq();
    model_.q_home = Eigen::VectorXd::Zero(n);
    for (const auto& [j, value] : opt_.home) {
      const int i = jointIndexOrFail(j, "home");
      if (!std::isfinite(value)) fail(source_, "home: joint '" + j + "' needs a finite value");
      if (value < model_.q_lower(i) || value > model_.q_upper(i)) {
        std::ostringstream os;
        os << "home: joint '" << j << "' value " << value << " is outside its limits [" << model_.q_lower(i)
           << ", " << model_.q_upper(i) << "]";
        fail(source_, os.str());
      }
      model_.q_home(i) = value;
    }
  }

  /// Contacts and loop constraints. A point on the world (a link welded to
  /// it) has J = 0: as a contact or as the only moving side of a loop it
  /// would add rows that constrain nothing.
  void addContactsAndLoops(std::set<std::string>& names) {
    for (const auto& c : opt_.contacts) {
      if (c.name.empty()) fail(source_, "contacts: a contact has no name");
      if (!names.insert(c.name).second) fail(source_, "contacts: name '" + c.name + "' is used twice");
      const std::string what = "contacts: '" + c.name + "'";
      model_.contacts.push_back(point(c, what));
      if (model_.contacts.back().body == 0)
        fail(source_, what + ": link '" + c.link + "' is fixed to the world, so the contact can never move");
    }
    for (const auto& l : opt_.loops) {
      if (!names.insert(l.name).second) fail(source_, "loops: name '" + l.name + "' is used twice");
      LoopConstraint lc;
      lc.name = l.name;
      lc.kind = l.kind;
      const std::string what = "loops: '" + l.name + "'";
      lc.a = point(l.a, what);
      if (l.kind == LoopConstraint::Kind::kPointToPoint) lc.b = point(l.b, what + " (b)");
      if (lc.a.body == 0 && (l.kind != LoopConstraint::Kind::kPointToPoint || lc.b.body == 0))
        fail(source_, what + ": every point of the loop is fixed to the world, so it constrains nothing");
      lc.anchor_W = l.anchor_W;
      lc.length = l.length;
      if (l.kind == LoopConstraint::Kind::kDistance && !(l.length > 0.0))
        fail(source_, what + " needs a positive length");
      model_.loops.push_back(lc);
    }
  }

  /// A joint-coupling loop per URDF <mimic>.
  void addMimicLoops(std::set<std::string>& names) {
    for (const Mimic& mm : mimics_) {
      if (!names.insert("mimic:" + mm.joint).second)
        fail(source_, "loops: name 'mimic:" + mm.joint + "' is taken by the joint's <mimic>");
      LoopConstraint lc;
      lc.name = "mimic:" + mm.joint;
      lc.kind = LoopConstraint::Kind::kJointCoupling;
      lc.coordinate = mm.coordinate;
      lc.leader = model_.jointIndex(mm.leader);
      lc.multiplier = mm.multiplier;
      lc.offset = mm.offset;
      model_.loops.push_back(lc);
    }
  }

  /// A URDF <mimic>: q_coordinate = multiplier * q_leader + offset.
  struct Mimic {
    int coordinate;
    std::string joint, leader;
    double multiplier, offset;
  };

  /// Checks every <mimic> (its leader a moving joint, no cycle) and sets the
  /// home value of each mimic joint the model file's `home:` does not list
  /// (q = multiplier * q_leader + offset, leaders first); a listed value
  /// must satisfy the coupling, and every value its limits. Chains of mimics
  /// are followed without recursion, each mimic visited once.
  void resolveMimics() {
    std::map<std::string, const Mimic*> by_joint;
    for (const Mimic& mm : mimics_) by_joint[mm.joint] = &mm;
    std::map<const Mimic*, bool> done;  // false: on the chain being resolved
    for (const Mimic& first : mimics_) {
      std::vector<const Mimic*> chain;  // first, its leader's mimic, ... up to a resolved or plain joint
      for (const Mimic* mm = &first; mm && !done.count(mm);) {
        jointIndexOrFail(mm->leader, "joint '" + mm->joint + "' <mimic joint='" + mm->leader + "'>: the leader");
        done[mm] = false;
        chain.push_back(mm);
        const auto it = by_joint.find(mm->leader);
        mm = it == by_joint.end() ? nullptr : it->second;
        if (mm && done.count(mm) && !done[mm])
          fail(source_, "joint '" + mm->joint + "' <mimic joint='" + mm->leader +
                            "'>: the mimic joints form a cycle (each would mimic itself)");
      }
      for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
        setMimicHome(**it);
        done[*it] = true;
      }
    }
  }

  void setMimicHome(const Mimic& mm) {
    const double value = mm.multiplier * model_.q_home(model_.jointIndex(mm.leader)) + mm.offset;
    const int i = mm.coordinate;
    std::ostringstream os;
    if (opt_.home.count(mm.joint) && std::abs(opt_.home.at(mm.joint) - value) > 1e-12 * (1.0 + std::abs(value)))
      os << "home: joint '" << mm.joint << "' value " << opt_.home.at(mm.joint) << " breaks its <mimic> of '"
         << mm.leader << "' (which gives " << value << "); omit it (it follows its leader)";
    else if (value < model_.q_lower(i) || value > model_.q_upper(i))
      os << "home: joint '" << mm.joint << "' follows its <mimic> of '" << mm.leader << "' to " << value
         << ", outside its limits [" << model_.q_lower(i) << ", " << model_.q_upper(i) << "]";
    if (!os.str().empty()) fail(source_, os.str());
    model_.q_home(i) = value;
  }

  int jointIndexOrFail(const std::string& joint, const std::string& key) const {
    for (int b = 1; b < static_cast<int>(model_.bodies.size()); ++b)
      if (model_.bodies[b].joint_name == joint) return b - 1;
    fail(source_, key + ": joint '" + joint + "' does not exist (or is fixed) in the URDF");
  }

  std::string source_;
  const ModelOptions& opt_;
  std::map<std::string, LimitAttributes> limit_attrs_;
  Model model_;
  std::vector<MassProps> props_;        ///< per body, in the body frame
  std::vector<std::string> body_link_;  ///< per body, the link that starts it ("" for world and virtual)
  std::vector<std::pair<double, double>> limits_;
  std::vector<double> velocities_;  ///< URDF <limit velocity>, +inf if none
  std::vector<double> efforts_;
  std::vector<double> damping_urdf_;
  std::vector<Mimic> mimics_;
};

}  // namespace

Model buildModel(const std::string& urdf_xml, const ModelOptions& options, const std::string& source_name) {
  detail::ParsedUrdf parsed = detail::parseUrdf(urdf_xml, source_name);
  Model m = Builder(source_name, options, detail::limitAttributes(urdf_xml)).build(*parsed.model);
  m.warnings.insert(m.warnings.begin(), parsed.warnings.begin(), parsed.warnings.end());
  for (const auto& w : m.warnings) std::cerr << "warning: " << w << "\n";
  return m;
}

// ------------------------------------------------------------ lookups ----

int Model::jointIndex(const std::string& joint) const {
  for (int b = 1; b < static_cast<int>(bodies.size()); ++b)
    if (bodies[b].joint_name == joint) return b - 1;
  throw ArgumentError(name + ": unknown joint '" + joint + "'");
}

int Model::contactIndex(const std::string& contact) const {
  for (size_t i = 0; i < contacts.size(); ++i)
    if (contacts[i].name == contact) return static_cast<int>(i);
  std::string list;
  for (const auto& c : contacts) list += (list.empty() ? "" : ", ") + c.name;
  throw ArgumentError(name + ": unknown contact '" + contact + "' (known: " + list + ")");
}

int Model::bodyIndex(const std::string& body) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == body) return static_cast<int>(i);
  throw ArgumentError(name + ": unknown body '" + body + "'");
}

std::vector<std::string> Model::coordinateNames() const {
  std::vector<std::string> r;
  for (size_t b = 1; b < bodies.size(); ++b) r.push_back(bodies[b].joint_name);
  return r;
}

double Model::totalMass() const {
  double m = 0.0;
  for (const auto& b : bodies) m += b.mass;
  return m;
}

}  // namespace dircon::multibody
