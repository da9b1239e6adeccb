// Cross-validation of our multibody algorithms against an independent
// Simbody 3.7 model of the same system (src/reference/simbody_model.h):
// H, C, contact and loop point positions, Jacobians, J̇v, kinetic and
// potential energy, and constrained accelerations / forces (paper eqs. 2-5)
// for every robot found under DIRCON_ROBOTS_DIR at run time, plus synthetic
// models that exercise rotated joint frames, skew axes, prismatic joints,
// merged fixed links, springs, dampers and loops.
//
// Every quantity must agree to ‖a - b‖ ≤ 1e-9 · max(1, ‖b‖) (Frobenius norm,
// b = Simbody). The worst relative error per quantity is printed.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <map>
#include <random>
#include <set>

#include <Eigen/QR>

#include "multibody/dynamics.h"
#include "reference/simbody_model.h"

using namespace dircon::multibody;
using dircon::reference::SimbodyModel;

namespace {

constexpr double kTol = 1e-9;
constexpr int kStatesPerRobot = 20;

/// Worst relative error seen per quantity, with where it happened.
struct Worst {
  std::map<std::string, std::pair<double, std::string>> by_quantity;
  void print(const std::string& title) const {
    std::cout << "[ worst relative error vs Simbody: " << title << " ]\n";
    for (const auto& [q, e] : by_quantity)
      std::cout << "  " << std::left << std::setw(22) << q << std::scientific << std::setprecision(2) << e.first
                << "  (" << e.second << ")\n";
    std::cout << std::defaultfloat;
  }
};

/// Compares ours (a) with Simbody (b): ‖a - b‖ ≤ kTol · max(1, ‖b‖).
template <class A, class B>
void compare(Worst& worst, const std::string& quantity, const std::string& where, const A& a, const B& b) {
  ASSERT_EQ(a.rows(), b.rows()) << quantity << " at " << where;
  ASSERT_EQ(a.cols(), b.cols()) << quantity << " at " << where;
  const double rel = (a - b).norm() / std::max(1.0, b.norm());
  auto& w = worst.by_quantity[quantity];
  if (rel >= w.first) w = {rel, where};
  EXPECT_LE(rel, kTol) << quantity << " at " << where << "\nours:\n" << a << "\nsimbody:\n" << b;
}

void compareScalar(Worst& worst, const std::string& quantity, const std::string& where, double a, double b) {
  compare(worst, quantity, where, Eigen::Matrix<double, 1, 1>(a), Eigen::Matrix<double, 1, 1>(b));
}

/// FNV-1a of the robot name: a stable per-robot seed.
uint32_t nameSeed(const std::string& name) {
  uint32_t h = 2166136261u;
  for (unsigned char c : name) h = (h ^ c) * 16777619u;
  return h;
}

/// Base seed; DIRCON_CROSSVAL_SEED overrides it.
uint32_t baseSeed() {
  const char* s = std::getenv("DIRCON_CROSSVAL_SEED");
  return s ? static_cast<uint32_t>(std::strtoul(s, nullptr, 10)) : 20240601u;
}

/// Loops Simbody represents exactly only on the loop manifold (see
/// simbody_model.h): point-to-point (ancestor frame) and distance (Rod).
bool needsAssembledStates(const Model& model) {
  for (const auto& L : model.loops)
    if (L.kind != LoopConstraint::Kind::kPointToWorld) return true;
  return false;
}

/// Newton projection onto the loop manifold φ(q) = 0, then v onto J v = 0
/// (least-norm steps). Returns false if it does not converge.
bool projectOntoLoops(const Model& model, Eigen::VectorXd& q, Eigen::VectorXd& v) {
  Data<double> data(model);
  const ConstraintSet loops_only{};
  Eigen::VectorXd phi;
  Eigen::MatrixXd J;
  for (int it = 0; it < 60; ++it) {
    forwardKinematics(model, data, q);
    constraintKinematics<double>(model, data, loops_only, &phi, &J, nullptr);
    if (phi.norm() < 1e-14) {
      v -= J.completeOrthogonalDecomposition().solve(J * v);
      return true;
    }
    q -= J.completeOrthogonalDecomposition().solve(phi);
  }
  return false;
}

struct State {
  Eigen::VectorXd q, v, u;
};

/// Seeded random state: joint coordinates uniform in [-1.2, 1.2] ∩ limits,
/// base translations in [-1, 1], speeds in [-2, 2], inputs within the torque
/// limits (or ±5). The spatial base's pitch stays in [-1.2, 1.2], away from
/// the Euler singularity. States of models with point-to-point or distance
/// loops are projected onto the loop manifold, where Simbody's Ball (common
/// ancestor frame) and Rod (|r| - L) constraints equal ours.
State randomState(const Model& model, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int attempt = 0; attempt < 50; ++attempt) {
    State s{Eigen::VectorXd(model.nq()), Eigen::VectorXd(model.nv()), Eigen::VectorXd(model.nu())};
    for (int i = 0; i < model.nq(); ++i) {
      const double lo = std::max(model.q_lower(i), -1.2), hi = std::min(model.q_upper(i), 1.2);
      s.q(i) = lo < hi ? lo + (hi - lo) * 0.5 * (unit(rng) + 1.0) : 0.5 * (model.q_lower(i) + model.q_upper(i));
      s.v(i) = 2.0 * unit(rng);
    }
    for (int k = 0; k < model.nu(); ++k)
      s.u(k) = unit(rng) * (std::isfinite(model.torque_limit(k)) ? model.torque_limit(k) : 5.0);
    if (!needsAssembledStates(model) || projectOntoLoops(model, s.q, s.v)) return s;
  }
  ADD_FAILURE() << model.name << ": could not draw a state on the loop manifold";
  return {Eigen::VectorXd::Zero(model.nq()), Eigen::VectorXd::Zero(model.nv()), Eigen::VectorXd::Zero(model.nu())};
}

/// Active sets to test: no constraints at all, the loops alone, each contact,
/// the contacts of each body (a foot's toe and heel), all contacts but one
/// body's (single support of a biped) and all contacts (double support).
std::vector<std::pair<std::string, ConstraintSet>> activeSets(const Model& model) {
  std::vector<std::pair<std::string, ConstraintSet>> sets;
  std::set<std::pair<bool, std::vector<int>>> seen;
  auto add = [&](bool loops, std::vector<int> contacts) {
    if (!seen.insert({loops, contacts}).second) return;
    std::string label = loops && !model.loops.empty() ? "loops" : "";
    for (int c : contacts) label += (label.empty() ? "" : "+") + model.contacts[c].name;
    ConstraintSet set;
    set.loops = loops;
    set.contacts = contacts;
    sets.emplace_back(label.empty() ? "free" : label, set);
  };
  const int nc = static_cast<int>(model.contacts.size());
  add(false, {});
  add(true, {});
  std::map<int, std::vector<int>> by_body;
  for (int c = 0; c < nc; ++c) {
    add(true, {c});
    by_body[model.contacts[c].body].push_back(c);
  }
  std::vector<int> all;
  for (int c = 0; c < nc; ++c) all.push_back(c);
  for (const auto& [body, cs] : by_body) {
    add(true, cs);
    std::vector<int> rest;
    for (int c : all)
      if (model.contacts[c].body != body) rest.push_back(c);
    if (!rest.empty()) add(true, rest);
  }
  if (!all.empty()) add(true, all);
  return sets;
}

/// Every point the model knows: contacts and both ends of each loop.
std::vector<PointOnBody> allPoints(const Model& model) {
  std::vector<PointOnBody> pts(model.contacts.begin(), model.contacts.end());
  for (const auto& L : model.loops) {
    pts.push_back(L.a);
    pts.back().name = L.name + ".a";
    if (L.kind == LoopConstraint::Kind::kPointToPoint) {
      pts.push_back(L.b);
      pts.back().name = L.name + ".b";
    }
  }
  return pts;
}

/// Constrained v̇, Jᵀλ and λ for one active set. A rank-deficient J (toe and
/// heel of a foot held in 3D, both feet of a planar biped) makes the
/// acceleration equations J v̇ = -J̇v consistent only when the held points do
/// not move, so there v is first projected onto J v = 0; ours then returns
/// its least-norm λ and Simbody its least-squares λ, which are compared for
/// information only (the unique quantities are v̇ and Jᵀλ).
void compareConstrained(const Model& model, SimbodyModel& sim, Data<double>& data, const ConstraintSet& set,
                        const State& s, const std::string& where, Worst& worst) {
  Eigen::MatrixXd J;
  forwardKinematics(model, data, s.q, s.v);
  constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
  Eigen::VectorXd v = s.v;
  bool full_rank = true;
  if (J.rows() > 0) {
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(J.transpose());
    qr.setThreshold(kRankTolerance);
    full_rank = qr.rank() == J.rows();
  }
  if (!full_rank) v -= J.completeOrthogonalDecomposition().solve(J * v);
  const auto ours = constrainedForwardDynamics(model, data, set, s.q, v, s.u);
  sim.setState(s.q, v);
  const auto ref = sim.constrainedDynamics(set, s.u);
  compare(worst, "constrained v̇", where, ours.vdot, ref.vdot);
  const Eigen::VectorXd JtLambda =
      J.rows() > 0 ? Eigen::VectorXd(J.transpose() * ours.lambda) : Eigen::VectorXd::Zero(model.nv());
  compare(worst, "Jᵀλ", where, JtLambda, ref.generalized_force);
  if (full_rank) {
    compare(worst, "λ (full-rank J)", where, ours.lambda, ref.lambda);
  } else {
    const double rel = (ours.lambda - ref.lambda).norm() / std::max(1.0, ref.lambda.norm());
    auto& w = worst.by_quantity["λ rank-deficient (info)"];
    if (rel >= w.first) w = {rel, where};
  }
}

void crossValidate(const Model& model, uint32_t seed, Worst& worst) {
  std::cout << "[ " << model.name << " ] seed " << seed << " (nv " << model.nv() << ", " << model.contacts.size()
            << " contacts, " << model.loops.size() << " loops)\n";
  SimbodyModel sim(model);
  Data<double> data(model);
  std::mt19937 rng(seed);
  const auto sets = activeSets(model);
  const auto points = allPoints(model);
  for (int k = 0; k < kStatesPerRobot; ++k) {
    const State s = randomState(model, rng);
    const std::string at = model.name + " state " + std::to_string(k);
    forwardKinematics(model, data, s.q, s.v);
    sim.setState(s.q, s.v);

    compare(worst, "H", at, massMatrix(model, data), sim.massMatrix());
    compare(worst, "C", at, biasForces(model, data, s.q, s.v), sim.biasForces());
    compareScalar(worst, "kinetic energy", at, kineticEnergy(model, data), sim.kineticEnergy());
    compareScalar(worst, "potential energy", at, potentialEnergy(model, data, s.q), sim.potentialEnergy());
    for (const auto& P : points) {
      const std::string where = at + " point " + P.name;
      Mat3X<double> J;
      pointJacobian(model, data, P, J);
      compare(worst, "point position", where, pointPosition(data, P), sim.pointPosition(P));
      compare(worst, "point Jacobian", where, J, sim.pointJacobian(P));
      compare(worst, "point J̇v", where, pointBiasAcceleration(data, P), sim.pointBiasAcceleration(P));
    }
    for (const auto& [label, set] : sets) compareConstrained(model, sim, data, set, s, at + " set " + label, worst);
  }
}

}  // namespace

TEST(SimbodyCrossValidation, EveryRobot) {
  namespace fs = std::filesystem;
  const fs::path dir = DIRCON_ROBOTS_DIR;
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  std::vector<fs::path> robots;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    // Skip tool caches such as __pycache__ or .git, never a robot name.
    if (e.is_directory() && name[0] != '.' && name[0] != '_') robots.push_back(e.path());
  }
  std::sort(robots.begin(), robots.end());
  ASSERT_FALSE(robots.empty()) << "no robot directories under " << dir;
  const uint32_t seed = baseSeed();
  RecordProperty("seed", std::to_string(seed));
  Worst worst;
  for (const auto& r : robots) {
    const fs::path file = r / "model.yaml";
    if (!fs::is_regular_file(file)) {
      ADD_FAILURE() << "robot directory " << r << " has no model.yaml";
      continue;
    }
    SCOPED_TRACE(file.string());
    const Model model = loadModel(file.string());
    crossValidate(model, seed ^ nameSeed(r.filename().string()), worst);
  }
  worst.print("robots");
}

// ----------------------------------------------------------- synthetic ----

namespace {

/// Inertial block with a full (non-diagonal) inertia about a shifted COM.
std::string inertial(double m, const std::string& xyz, const std::string& rpy) {
  return "<inertial><origin xyz='" + xyz + "' rpy='" + rpy + "'/><mass value='" + std::to_string(m) +
         "'/><inertia ixx='0.05' ixy='0.004' ixz='-0.003' iyy='0.04' iyz='0.002' izz='0.03'/></inertial>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& xyz, const std::string& rpy, const std::string& axis,
                  double damping = 0.0) {
  return "<joint name='" + name + "' type='" + type + "'><parent link='" + parent + "'/><child link='" + child +
         "'/><origin xyz='" + xyz + "' rpy='" + rpy + "'/><axis xyz='" + axis + "'/>" +
         (type == "fixed" ? "" : "<limit lower='-3' upper='3' effort='10' velocity='10'/>") +
         (damping > 0 ? "<dynamics damping='" + std::to_string(damping) + "'/>" : "") + "</joint>";
}

/// A 3D tree on a spatial floating base: skew axes, rotated joint frames, a
/// prismatic joint, a merged fixed link, springs, dampers and a loop between
/// the two branch tips (their common ancestor is the torso, not ground).
Model spatialTree() {
  const std::string urdf =
      "<robot name='spatial_tree'>"
      "<link name='torso'>" + inertial(5.0, "0.02 -0.01 0.1", "0.1 0.2 0.3") + "</link>"
      "<link name='arm'>" + inertial(1.2, "0 0.05 -0.2", "0 0 0") + "</link>"
      "<link name='slide'>" + inertial(0.7, "0.03 0 -0.1", "0.3 0 0") + "</link>"
      "<link name='leg'>" + inertial(2.0, "0 0 -0.25", "0 0.1 0") + "</link>"
      "<link name='foot'>" + inertial(0.5, "0.05 0 -0.02", "0 0 0.2") + "</link>" +
      joint("shoulder", "revolute", "torso", "arm", "0.1 0.2 0.3", "0.3 -0.2 0.5", "0.3 -0.5 0.8", 0.2) +
      joint("extend", "prismatic", "arm", "slide", "0 0.05 -0.4", "0.1 0.1 0", "1 0 1") +
      joint("hip", "continuous", "torso", "leg", "0 -0.2 -0.1", "-0.4 0.1 0.2", "0 1 0") +
      joint("ankle", "fixed", "leg", "foot", "0 0 -0.5", "0.2 0 0", "1 0 0") + "</robot>";
  ModelOptions opt;
  opt.floating_base = FloatingBase::kSpatial;
  opt.actuated = {"shoulder", "extend", "hip"};
  opt.springs["hip"] = {30.0, 0.5, 0.2};
  opt.springs["extend"] = {80.0, 0.0, -0.1};
  opt.contacts = {{"toe", "foot", {0.1, 0.02, -0.03}}, {"heel", "foot", {-0.05, -0.02, -0.03}},
                  {"hand", "slide", {0.0, 0.0, -0.2}}};
  ModelOptions::LoopSpec loop;
  loop.name = "tip_to_tip";
  loop.kind = LoopConstraint::Kind::kPointToPoint;
  loop.a = {"", "slide", {0.0, 0.0, -0.2}};
  loop.b = {"", "foot", {0.1, 0.1, 0.0}};
  opt.loops = {loop};
  return buildModel(urdf, opt, "synthetic spatial_tree");
}

/// A planar chain on a planar floating base with springs, a distance loop to
/// the world and contacts; joint frames shifted but axes along y.
Model planarChain() {
  const std::string urdf =
      "<robot name='planar_chain'>"
      "<link name='body'>" + inertial(4.0, "0.05 0 0.1", "0 0.4 0") + "</link>"
      "<link name='thigh'>" + inertial(1.5, "0 0 -0.2", "0 0 0") + "</link>"
      "<link name='shin'>" + inertial(1.0, "0.01 0 -0.2", "0 0.3 0") + "</link>" +
      joint("hip", "continuous", "body", "thigh", "0.1 0 -0.2", "0 0.3 0", "0 1 0", 0.1) +
      joint("knee", "revolute", "thigh", "shin", "0 0 -0.4", "0 -0.2 0", "0 -1 0") + "</robot>";
  ModelOptions opt;
  opt.floating_base = FloatingBase::kPlanar;
  opt.actuated = {"hip", "knee"};
  opt.springs["knee"] = {25.0, 0.3, 0.4};
  opt.springs["base_pitch"] = {5.0, 0.1, 0.1};
  opt.contacts = {{"foot", "shin", {0.0, 0.0, -0.4}}, {"knee_cap", "shin", {0.05, 0.0, 0.0}},
                  {"nose", "body", {0.2, 0.0, 0.1}}};
  ModelOptions::LoopSpec loop;
  loop.name = "tether";
  loop.kind = LoopConstraint::Kind::kDistance;
  loop.a = {"", "body", {0.0, 0.0, 0.2}};
  loop.anchor_W = {0.3, 0.0, 1.5};
  loop.length = 1.3;
  ModelOptions::LoopSpec loop2;
  loop2.name = "hand_to_body";
  loop2.kind = LoopConstraint::Kind::kPointToPoint;
  loop2.a = {"", "shin", {0.0, 0.0, -0.3}};
  loop2.b = {"", "body", {0.0, 0.0, -0.5}};
  opt.loops = {loop, loop2};
  return buildModel(urdf, opt, "synthetic planar_chain");
}

/// A fixed-base spatial chain with skew axes and a point-to-world loop.
Model fixedChain() {
  const std::string urdf =
      "<robot name='fixed_chain'><link name='base'/>"
      "<link name='l1'>" + inertial(1.0, "0.1 0 0", "0.2 0 0") + "</link>"
      "<link name='l2'>" + inertial(0.8, "0.2 0.05 0", "0 0 0.3") + "</link>"
      "<link name='l3'>" + inertial(0.6, "0.15 0 0.02", "0 0 0") + "</link>" +
      joint("j1", "revolute", "base", "l1", "0 0 0.5", "0 0 0.3", "0 0 1") +
      joint("j2", "revolute", "l1", "l2", "0.3 0 0", "0.5 0 0", "0 1 1") +
      joint("j3", "prismatic", "l2", "l3", "0.4 0 0", "0 0 -0.4", "1 0.2 0") + "</robot>";
  ModelOptions opt;
  opt.actuated = {"j1", "j2", "j3"};
  opt.springs["j2"] = {10.0, 0.2, -0.3};
  opt.contacts = {{"tip", "l3", {0.3, 0.0, 0.0}}};
  ModelOptions::LoopSpec loop;
  loop.name = "pin";
  loop.kind = LoopConstraint::Kind::kPointToWorld;
  loop.a = {"", "l2", {0.2, 0.0, 0.0}};
  loop.anchor_W = {0.3, 0.2, 0.6};
  opt.loops = {loop};
  opt.gravity_W = Eigen::Vector3d(0.5, -1.0, -9.0);
  return buildModel(urdf, opt, "synthetic fixed_chain");
}

}  // namespace

TEST(SimbodyCrossValidation, SyntheticModels) {
  const uint32_t seed = baseSeed();
  RecordProperty("seed", std::to_string(seed));
  Worst worst;
  for (const Model& model : {spatialTree(), planarChain(), fixedChain()}) {
    SCOPED_TRACE(model.name);
    crossValidate(model, seed ^ nameSeed(model.name), worst);
  }
  worst.print("synthetic models");
}

TEST(SimbodyCrossValidation, RejectsSpringOnSpatialBase) {
  Model model = spatialTree();
  model.stiffness(3) = 1.0;  // base_roll
  EXPECT_THROW(SimbodyModel{model}, dircon::ArgumentError);
}

// The comparison is sharp: a Simbody model built from a slightly different
// model (1e-7 relative mass, 1e-6 rad axis tilt, 1e-7 m contact offset, 1e-6
// relative stiffness) must disagree with ours by far more than the tolerance.
TEST(SimbodyCrossValidation, DetectsSmallModelDifferences) {
  const Model model = spatialTree();
  std::mt19937 rng(baseSeed());
  const State s = randomState(model, rng);
  Data<double> data(model);
  forwardKinematics(model, data, s.q, s.v);
  const Eigen::MatrixXd H = massMatrix(model, data);
  const Eigen::VectorXd C = biasForces(model, data, s.q, s.v);
  const PointOnBody& toe = model.contacts[model.contactIndex("toe")];
  const Eigen::Vector3d p_toe = pointPosition(data, toe);
  auto relH = [&](const Model& other) {
    SimbodyModel sim(other);
    sim.setState(s.q, s.v);
    return (H - sim.massMatrix()).norm() / std::max(1.0, H.norm());
  };
  Model heavier = model;
  heavier.bodies[model.bodyIndex("leg")].mass *= 1.0 + 1e-7;
  EXPECT_GT(relH(heavier), 10 * kTol);
  Model tilted = model;
  auto& axis = tilted.bodies[model.bodyIndex("leg")].axis_J;
  axis = (axis + 1e-6 * axis.unitOrthogonal()).normalized();
  EXPECT_GT(relH(tilted), 10 * kTol);
  Model stiffer = model;
  stiffer.stiffness(model.jointIndex("hip")) *= 1.0 + 1e-6;
  SimbodyModel sim_stiffer(stiffer);
  sim_stiffer.setState(s.q, s.v);
  EXPECT_GT((C - sim_stiffer.biasForces()).norm() / std::max(1.0, C.norm()), kTol);
  SimbodyModel sim(model);
  sim.setState(s.q, s.v);
  PointOnBody moved = toe;
  moved.p_BC.x() += 1e-7;
  EXPECT_GT((p_toe - sim.pointPosition(moved)).norm() / std::max(1.0, p_toe.norm()), 10 * kTol);
}
