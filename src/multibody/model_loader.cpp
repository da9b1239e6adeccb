// Builds a Model from URDF (urdfdom) plus the model file (yaml-cpp).
// Every rejection names the file and the URDF element or YAML key.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include "common/error.h"
#include "multibody/model.h"

namespace dircon::multibody {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw InputError(source + ": " + what);
}

Eigen::Vector3d toEigen(const urdf::Vector3& v) { return {v.x, v.y, v.z}; }

Eigen::Matrix3d toEigen(const urdf::Rotation& r) {
  double x, y, z, w;
  r.getQuaternion(x, y, z, w);
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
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
  if (r.m <= 0.0) return r;
  r.c = (a.m * a.c + b.m * b.c) / r.m;
  auto shift = [&](const MassProps& p) {
    const Eigen::Vector3d d = p.c - r.c;
    return Eigen::Matrix3d(p.Ic + p.m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  r.Ic = shift(a) + shift(b);
  return r;
}

/// Checks and converts a link's <inertial>, expressed in the link frame L.
MassProps linkMassProps(const std::string& source, const urdf::Link& link) {
  const auto& in = link.inertial;
  const std::string where = "link '" + link.name + "' <inertial>";
  if (!std::isfinite(in->mass) || in->mass <= 0.0) {
    std::ostringstream os;
    os << where << ": mass must be positive and finite, got " << in->mass;
    fail(source, os.str());
  }
  Eigen::Matrix3d I;
  I << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
  if (!I.allFinite()) fail(source, where + ": inertia has a non-finite entry");
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  const Eigen::Vector3d e = es.eigenvalues();
  const double tol = 1e-12 * std::max(1.0, e.cwiseAbs().maxCoeff());
  if (e.minCoeff() <= 0.0) {
    std::ostringstream os;
    os << where << ": inertia is not positive definite (principal moments " << e.transpose() << ")";
    fail(source, os.str());
  }
  for (int i = 0; i < 3; ++i) {
    if (e(i) > e((i + 1) % 3) + e((i + 2) % 3) + tol) {
      std::ostringstream os;
      os << where << ": inertia violates the triangle inequality (principal moments " << e.transpose()
         << ")";
      fail(source, os.str());
    }
  }
  const Eigen::Matrix3d R = toEigen(in->origin.rotation);
  MassProps p;
  p.m = in->mass;
  p.c = toEigen(in->origin.position);
  p.Ic = R * I * R.transpose();
  return p;
}

class Builder {
 public:
  Builder(const std::string& source, const ModelOptions& opt) : source_(source), opt_(opt) {}

  Model build(const urdf::ModelInterface& urdf) {
    model_.name = urdf.getName();
    model_.source = source_;
    Body world;
    world.name = "world";
    model_.bodies.push_back(world);
    props_.push_back({});
    auto root = urdf.getRoot();
    if (!root) fail(source_, "URDF has no root link");

    int root_parent = 0;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    switch (opt_.floating_base) {
      case FloatingBase::kNone:
        break;
      case FloatingBase::kPlanar:
        root_parent = addVirtual("base_x", JointType::kPrismatic, Eigen::Vector3d::UnitX(), 0);
        root_parent = addVirtual("base_z", JointType::kPrismatic, Eigen::Vector3d::UnitZ(), root_parent);
        root_parent = addVirtual("base_pitch", JointType::kRevolute, Eigen::Vector3d::UnitY(), root_parent);
        break;
      case FloatingBase::kSpatial:
        root_parent = addVirtual("base_x", JointType::kPrismatic, Eigen::Vector3d::UnitX(), 0);
        root_parent = addVirtual("base_y", JointType::kPrismatic, Eigen::Vector3d::UnitY(), root_parent);
        root_parent = addVirtual("base_z", JointType::kPrismatic, Eigen::Vector3d::UnitZ(), root_parent);
        root_parent = addVirtual("base_roll", JointType::kRevolute, Eigen::Vector3d::UnitX(), root_parent);
        root_parent = addVirtual("base_pitch", JointType::kRevolute, Eigen::Vector3d::UnitY(), root_parent);
        root_parent = addVirtual("base_yaw", JointType::kRevolute, Eigen::Vector3d::UnitZ(), root_parent);
        break;
    }
    if (opt_.floating_base != FloatingBase::kNone) {
      // The root link is the last virtual body itself: it carries the root's mass.
      model_.bodies[root_parent].name = root->name;
      attachLink(*root, root_parent, R, p, /*is_root=*/true);
    } else {
      attachLink(*root, 0, R, p, /*is_root=*/true);
    }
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
    limits_.push_back({-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()});
    efforts_.push_back(0.0);
    damping_urdf_.push_back(0.0);
    return static_cast<int>(model_.bodies.size()) - 1;
  }

  // Adds `link` to body `body` at pose (R_BL, p_BL), then recurses into its children.
  void attachLink(const urdf::Link& link, int body, const Eigen::Matrix3d& R_BL, const Eigen::Vector3d& p_BL,
                  bool is_root) {
    if (model_.frames.count(link.name)) fail(source_, "link '" + link.name + "' appears twice");
    model_.frames[link.name] = Frame{body, R_BL, p_BL};
    if (link.inertial) {
      MassProps mp = linkMassProps(source_, link);
      mp.c = p_BL + R_BL * mp.c;
      mp.Ic = R_BL * mp.Ic * R_BL.transpose();
      props_[body] = combine(props_[body], mp);
    } else if (!(is_root && opt_.floating_base == FloatingBase::kNone) && !fixed_child_) {
      fail(source_, "link '" + link.name + "' has no <inertial> element (missing mass)");
    }
    for (const auto& joint : link.child_joints) {
      std::shared_ptr<urdf::Link> child_link;
      for (const auto& c : link.child_links)
        if (c->name == joint->child_link_name) child_link = c;
      if (!child_link) fail(source_, "joint '" + joint->name + "' names a missing child link");
      const Eigen::Matrix3d R_LJ = toEigen(joint->parent_to_joint_origin_transform.rotation);
      const Eigen::Vector3d p_LJ = toEigen(joint->parent_to_joint_origin_transform.position);
      const Eigen::Matrix3d R_BJ = R_BL * R_LJ;
      const Eigen::Vector3d p_BJ = p_BL + R_BL * p_LJ;
      switch (joint->type) {
        case urdf::Joint::FIXED: {
          const bool outer = fixed_child_;
          fixed_child_ = true;
          attachLink(*child_link, body, R_BJ, p_BJ, false);
          fixed_child_ = outer;
          break;
        }
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
        case urdf::Joint::PRISMATIC: {
          Body b;
          b.name = child_link->name;
          b.joint_name = joint->name;
          b.joint_type = joint->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
          b.parent = body;
          b.R_PJ = R_BJ;
          b.p_PJ = p_BJ;
          Eigen::Vector3d axis = toEigen(joint->axis);
          if (!axis.allFinite() || axis.norm() < 1e-12)
            fail(source_, "joint '" + joint->name + "' <axis>: must be a non-zero vector");
          b.axis_J = axis.normalized();
          double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
          double effort = 0.0;
          if (joint->type != urdf::Joint::CONTINUOUS && joint->limits) {
            lo = joint->limits->lower;
            hi = joint->limits->upper;
            if (lo > hi) {
              std::ostringstream os;
              os << "joint '" << joint->name << "' <limit>: lower " << lo << " is above upper " << hi;
              fail(source_, os.str());
            }
            if (lo == 0.0 && hi == 0.0) {  // urdfdom's default when lower/upper are absent
              lo = -std::numeric_limits<double>::infinity();
              hi = std::numeric_limits<double>::infinity();
            }
          }
          if (joint->limits) effort = joint->limits->effort;
          model_.bodies.push_back(b);
          props_.push_back({});
          limits_.push_back({lo, hi});
          efforts_.push_back(effort);
          damping_urdf_.push_back(joint->dynamics ? joint->dynamics->damping : 0.0);
          const int idx = static_cast<int>(model_.bodies.size()) - 1;
          // A moving link needs its own mass even below a fixed joint.
          const bool outer = fixed_child_;
          fixed_child_ = false;
          attachLink(*child_link, idx, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), false);
          fixed_child_ = outer;
          break;
        }
        default:
          fail(source_, "joint '" + joint->name +
                            "' has a type this project does not support (only revolute, continuous, "
                            "prismatic and fixed; floating bases are chosen in the model file)");
      }
    }
  }

  int bodyOfLink(const std::string& link, const std::string& what) const {
    auto it = model_.frames.find(link);
    if (it == model_.frames.end()) fail(source_, what + ": link '" + link + "' does not exist in the URDF");
    return it->second.body;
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
    const int n = model_.nq();
    for (int b = 1; b <= n; ++b) {
      auto& body = model_.bodies[b];
      body.mass = props_[b].m;
      body.com_B = props_[b].c;
      body.I_Bcm = props_[b].Ic;
    }
    if (model_.bodies.size() > 1 && n == 0) fail(source_, "model has no degrees of freedom");
    if (opt_.gravity_W) model_.gravity_W = *opt_.gravity_W;
    const bool planar = opt_.planar || opt_.floating_base == FloatingBase::kPlanar;
    model_.constraint_axes = planar ? std::vector<int>{0, 2} : std::vector<int>{0, 1, 2};
    model_.floating_base = opt_.floating_base;

    model_.q_lower.resize(n);
    model_.q_upper.resize(n);
    for (int i = 0; i < n; ++i) {
      model_.q_lower(i) = limits_[i].first;
      model_.q_upper(i) = limits_[i].second;
    }
    // Actuation.
    const int nu = static_cast<int>(opt_.actuated.size());
    model_.actuated = opt_.actuated;
    model_.B = Eigen::MatrixXd::Zero(n, nu);
    model_.torque_limit = Eigen::VectorXd::Constant(nu, std::numeric_limits<double>::infinity());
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
    // Passive springs and dampers.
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
    // Home configuration: zeros unless the model file lists a value.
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
    // Points and loop constraints.
    std::set<std::string> names;
    for (const auto& c : opt_.contacts) {
      if (c.name.empty()) fail(source_, "contacts: a contact has no name");
      if (!names.insert(c.name).second) fail(source_, "contacts: name '" + c.name + "' is used twice");
      model_.contacts.push_back(point(c, "contacts: '" + c.name + "'"));
    }
    for (const auto& l : opt_.loops) {
      if (!names.insert(l.name).second) fail(source_, "loops: name '" + l.name + "' is used twice");
      LoopConstraint lc;
      lc.name = l.name;
      lc.kind = l.kind;
      lc.a = point(l.a, "loops: '" + l.name + "'");
      if (l.kind == LoopConstraint::Kind::kPointToPoint) lc.b = point(l.b, "loops: '" + l.name + "' (b)");
      lc.anchor_W = l.anchor_W;
      lc.length = l.length;
      if (l.kind == LoopConstraint::Kind::kDistance && !(l.length > 0.0))
        fail(source_, "loops: '" + l.name + "' needs a positive length");
      model_.loops.push_back(lc);
    }
  }

  int jointIndexOrFail(const std::string& joint, const std::string& key) const {
    for (int b = 1; b < static_cast<int>(model_.bodies.size()); ++b)
      if (model_.bodies[b].joint_name == joint) return b - 1;
    fail(source_, key + ": joint '" + joint + "' does not exist (or is fixed) in the URDF");
  }

  std::string source_;
  const ModelOptions& opt_;
  Model model_;
  std::vector<MassProps> props_;
  std::vector<std::pair<double, double>> limits_;
  std::vector<double> efforts_;
  std::vector<double> damping_urdf_;
  bool fixed_child_ = false;
};

// ---------------------------------------------------------------- YAML ----

void checkKeys(const YAML::Node& node, const std::set<std::string>& allowed, const std::string& file,
               const std::string& where) {
  if (!node.IsMap()) fail(file, where + ": expected a mapping");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (!allowed.count(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(file, (where.empty() ? "" : where + ": ") + "unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
}

template <class T>
T get(const YAML::Node& node, const std::string& key, const std::string& file, const std::string& where) {
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception&) {
    fail(file, where + key + ": has the wrong type");
  }
}

double getFinite(const YAML::Node& node, const std::string& key, const std::string& file,
                 const std::string& where) {
  const double v = get<double>(node, key, file, where);
  if (!std::isfinite(v)) fail(file, where + key + ": must be a finite number");
  return v;
}

Eigen::Vector3d getVec3(const YAML::Node& node, const std::string& key, const std::string& file,
                        const std::string& where) {
  const auto v = get<std::vector<double>>(node, key, file, where);
  if (v.size() != 3) fail(file, where + key + ": expected 3 numbers");
  Eigen::Vector3d r(v[0], v[1], v[2]);
  if (!r.allFinite()) fail(file, where + key + ": must be finite");
  return r;
}

ModelOptions::PointSpec pointSpec(const YAML::Node& n, const std::string& link_key, const std::string& point_key,
                                  const std::string& file, const std::string& where) {
  ModelOptions::PointSpec s;
  if (!n[link_key]) fail(file, where + ": missing key '" + link_key + "'");
  s.link = get<std::string>(n, link_key, file, where + ".");
  if (n[point_key]) s.p_LC = getVec3(n, point_key, file, where + ".");
  return s;
}

}  // namespace

Model buildModel(const std::string& urdf_xml, const ModelOptions& options, const std::string& source_name) {
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    fail(source_name, std::string("URDF could not be parsed: ") + e.what());
  }
  if (!urdf) fail(source_name, "URDF could not be parsed (urdfdom rejected it; its reason is printed above)");
  return Builder(source_name, options).build(*urdf);
}

Model loadModel(const std::string& model_file) {
  namespace fs = std::filesystem;
  YAML::Node root;
  try {
    root = YAML::LoadFile(model_file);
  } catch (const YAML::BadFile&) {
    fail(model_file, "cannot open the model file");
  } catch (const YAML::Exception& e) {
    fail(model_file, std::string("malformed YAML: ") + e.what());
  }
  checkKeys(root,
            {"name", "urdf", "floating_base", "planar", "gravity", "actuated", "torque_limits", "springs",
             "contacts", "loops", "home", "description"},
            model_file, "");
  if (!root["urdf"]) fail(model_file, "missing key 'urdf'");
  ModelOptions opt;
  const std::string fb = root["floating_base"] ? get<std::string>(root, "floating_base", model_file, "") : "none";
  if (fb == "none") opt.floating_base = FloatingBase::kNone;
  else if (fb == "planar") opt.floating_base = FloatingBase::kPlanar;
  else if (fb == "spatial" || fb == "3d") opt.floating_base = FloatingBase::kSpatial;
  else fail(model_file, "floating_base: '" + fb + "' is not one of none, planar, spatial");
  if (root["planar"]) opt.planar = get<bool>(root, "planar", model_file, "");
  if (root["gravity"]) opt.gravity_W = getVec3(root, "gravity", model_file, "");
  if (root["actuated"]) opt.actuated = get<std::vector<std::string>>(root, "actuated", model_file, "");
  if (root["torque_limits"]) {
    for (const auto& kv : root["torque_limits"])
      opt.torque_limits[kv.first.as<std::string>()] =
          getFinite(root["torque_limits"], kv.first.as<std::string>(), model_file, "torque_limits.");
  }
  if (root["springs"]) {
    for (const auto& kv : root["springs"]) {
      const std::string j = kv.first.as<std::string>();
      const std::string where = "springs." + j;
      checkKeys(kv.second, {"stiffness", "damping", "rest"}, model_file, where);
      ModelOptions::Spring s;
      if (kv.second["stiffness"]) s.stiffness = getFinite(kv.second, "stiffness", model_file, where + ".");
      if (kv.second["damping"]) s.damping = getFinite(kv.second, "damping", model_file, where + ".");
      if (kv.second["rest"]) s.rest = getFinite(kv.second, "rest", model_file, where + ".");
      opt.springs[j] = s;
    }
  }
  if (root["contacts"]) {
    int i = 0;
    for (const auto& c : root["contacts"]) {
      const std::string where = "contacts[" + std::to_string(i++) + "]";
      checkKeys(c, {"name", "link", "point"}, model_file, where);
      auto s = pointSpec(c, "link", "point", model_file, where);
      if (!c["name"]) fail(model_file, where + ": missing key 'name'");
      s.name = get<std::string>(c, "name", model_file, where + ".");
      opt.contacts.push_back(s);
    }
  }
  if (root["loops"]) {
    int i = 0;
    for (const auto& c : root["loops"]) {
      const std::string where = "loops[" + std::to_string(i++) + "]";
      checkKeys(c, {"name", "kind", "link", "point", "link_b", "point_b", "anchor", "length"}, model_file, where);
      ModelOptions::LoopSpec l;
      if (!c["name"] || !c["kind"]) fail(model_file, where + ": needs 'name' and 'kind'");
      l.name = get<std::string>(c, "name", model_file, where + ".");
      const std::string kind = get<std::string>(c, "kind", model_file, where + ".");
      if (kind == "point_to_world") l.kind = LoopConstraint::Kind::kPointToWorld;
      else if (kind == "point_to_point") l.kind = LoopConstraint::Kind::kPointToPoint;
      else if (kind == "distance") l.kind = LoopConstraint::Kind::kDistance;
      else fail(model_file, where + ".kind: '" + kind + "' is not point_to_world, point_to_point or distance");
      l.a = pointSpec(c, "link", "point", model_file, where);
      l.a.name = l.name;
      if (l.kind == LoopConstraint::Kind::kPointToPoint) l.b = pointSpec(c, "link_b", "point_b", model_file, where);
      if (c["anchor"]) l.anchor_W = getVec3(c, "anchor", model_file, where + ".");
      if (c["length"]) l.length = getFinite(c, "length", model_file, where + ".");
      opt.loops.push_back(l);
    }
  }
  if (root["home"]) {
    if (!root["home"].IsMap()) fail(model_file, "home: expected a mapping joint -> value");
    for (const auto& kv : root["home"])
      opt.home[kv.first.as<std::string>()] = getFinite(root["home"], kv.first.as<std::string>(), model_file, "home.");
  }
  const fs::path urdf_path = fs::path(model_file).parent_path() / get<std::string>(root, "urdf", model_file, "");
  std::ifstream in(urdf_path);
  if (!in) fail(model_file, "urdf: cannot open '" + urdf_path.string() + "'");
  std::stringstream ss;
  ss << in.rdbuf();
  Model m;
  try {
    m = buildModel(ss.str(), opt, urdf_path.string());
  } catch (const InputError& e) {  // keys such as home/springs come from the model file: name it too
    fail(model_file, e.what());
  }
  if (root["name"]) m.name = get<std::string>(root, "name", model_file, "");
  m.source = model_file;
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
