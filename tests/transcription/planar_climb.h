#pragma once
#include <algorithm>
// The paper's multi-contact climb (§IV-B, Fig. 6): planar_climber climbs a
// step of 0.3 m with its hand and feet through five contact modes, from
// standing at rest on the ground before the step to standing statically
// stable on the step top, in under 3 s; minimum effort plus the 1e-4
// acceleration smoothing, swing clearance.
//
// Contact sequence (the design; the paper does not list it):
//   1 stand        both feet flat on the ground, starting statically at rest
//   2 reach        + the hand on the step top (impact of the hand)
//   3 swing_left   hand + right foot; the left foot swings up (lift-off, no impulse)
//   4 swing_right  hand + left foot flat on the step top (impact); the right
//                  foot lifts off at the same instant and swings up
//   5 stand_top    both feet flat on the step top (impact of the right foot, the
//                  hand releases), ending statically stable: v = 0 and v̇ = 0
// Every foot is its toe and heel point; a flat foot holds 3 independent rows
// (the two x rows coincide). Nominal poses (ModeSpec::q_nominal), one per
// mode and the states' constant seed in that mode (§V), are solved by
// poseWithContactsAt() so that the contacts touching down at a jump touch
// their surface there.
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/QR>

#include "common/error.h"
#include "transcription/costs.h"
#include "transcription/transcription.h"
#include "multibody/constraints.h"
#include "multibody/model.h"

namespace dircon::testing {

struct ClimbOptions {
  double step_x = 0.35;       ///< m, the riser (terrain step)
  double step_height = 0.3;   ///< m (paper: 0.3)
  double toe_to_riser = 0.08; ///< m, the toes stand this far before the riser at the start
  double hand_x = 0.25;       ///< m, where the hand lands on the step top, beyond the riser
  double left_foot_x = 0.10;  ///< m, the left (first) foot's heel beyond the riser on the step top
  int knots = 6;              ///< K per mode
  int swing_knots = 0;        ///< K of swing_left and swing_right (0: knots)
  double h = 0.1, h_min = 0.02, h_max = 0.3;  ///< free time step per mode [s]
  double max_duration = 3.0;  ///< s (paper: "less than 3 seconds")
  double mu = 1.0;            ///< friction coefficient, feet and hand
  double clearance = 0.05;    ///< m, swing toe and heel at mid-swing above the terrain under them
  double effort_weight = 1e-3;        ///< w in w ∫ uᵀu dt
  /// w of paper §IV-A's smoothing term w ∫|v̇|² dt. Measured (K = 6, seed
  /// 1, forces ×1e-3 and torques ×1e-2 variable scaling): 1e-4 (the paper's
  /// value beside an effort weight of 1) Solved in 2073 iterations but off
  /// the manifold between knots (the hand 1.4 mm off the step top in the last
  /// segment of swing_right, where the arm and the right leg are thrown at
  /// 8–17 rad/s into the impact); 1e-3: 401 iterations, still off (2.7 mm);
  /// 1e-2: 235–749 iterations, 4–18 s CPU, seeds 1–6 all pass, but in the
  /// config's 10 seeds (experiments/planar_climb.yaml) 4 reach a second
  /// optimum whose stance foot leaves the ground by 2.08 mm between the last
  /// knots of swing_left (bound 1.99 mm); 3e-2: 10 of 10 pass (the duration
  /// bound of 3 s is then active).
  double acceleration_weight = 3e-2;
  /// TranscriptionOptions::collocation_guards (issue 18). Measured (K = 5,
  /// seed 1): with them the five-mode climb's optimum (410 iterations) fails
  /// the manifold check between knots (|phi| 2.3 cm in swing_left segment 0),
  /// as the quick tier's do (src/trajectory/README.md); off by default here.
  bool collocation_guards = false;
  double force_regularization = 1e-5;  ///< w ∫|λ|² dt + w|Λ|²: least-norm forces of the flat feet
  double gamma_regularization = 0.0;  ///< w Σ_k |γ̄_k|² (diagnosis)
  transcription::Rest start_rest = transcription::Rest::kStatic, end_rest = transcription::Rest::kStatic;
  /// Coordinate bounds at every knot: the knees stay bent (a straight knee is a
  /// singular leg Jacobian, where DIRCON's γ̄ grows without bound), the arm
  /// within one turn, the hips within [-2.6, 0.8] (else the optimum swings
  /// the left leg up over the head, hip -3.5 rad: the joints are continuous).
  std::map<std::string, std::pair<double, double>> coordinate_bounds = {
      {"left_knee", {0.2, 2.6}}, {"right_knee", {0.2, 2.6}}, {"shoulder", {-3.14, 3.14}}, {"elbow", {-2.6, 0.0}},
      {"left_hip", {-2.6, 0.8}}, {"right_hip", {-2.6, 0.8}}};
  /// Bounds at the very last knot: standing upright on the step top.
  std::map<std::string, std::pair<double, double>> final_bounds = {{"base_pitch", {-0.2, 0.2}}};
  double final_pelvis_height = 0.8;  ///< m above the step top, lower bound at the last knot
  /// true: the feet's start positions are pinned (their anchors in mode 1);
  /// false: only the pelvis's start x (base_x at the first knot), as
  /// experiments/planar_climb.yaml does with initial_state.q.
  bool pin_feet = true;
  int num_modes = 5;          ///< solve only the first modes (the last one then ends static), for diagnosis
};

/// A configuration q near `q_guess` whose contact points sit at the given
/// world (x, z) targets: Gauss-Newton with the least-norm step
/// Δq = J⁺(p* − p) on the coordinates not listed in `frozen`, to 1e-12 m.
/// Throws ArgumentError naming the contacts if it does not converge in 100 steps.
inline Eigen::VectorXd poseWithContactsAt(const multibody::Model& model, Eigen::VectorXd q_guess,
                                          const std::map<std::string, Eigen::Vector2d>& targets,
                                          const std::vector<std::string>& frozen = {}) {
  std::vector<std::string> names;
  Eigen::VectorXd p_star(2 * targets.size());
  for (const auto& [name, p] : targets) {
    p_star.segment<2>(2 * names.size()) = p;
    names.push_back(name);
  }
  const multibody::ConstraintSet set = multibody::makeConstraintSet(model, names, false);
  std::vector<int> free;
  for (int i = 0; i < model.nq(); ++i) {
    bool f = false;
    for (const auto& c : frozen) f = f || model.jointIndex(c) == i;
    if (!f) free.push_back(i);
  }
  multibody::Data<double> data(model);
  Eigen::VectorXd phi;
  Eigen::MatrixXd J;
  for (int it = 0; it < 100; ++it) {
    multibody::forwardKinematics(model, data, q_guess);
    multibody::constraintKinematics<double>(model, data, set, &phi, &J, nullptr);
    const Eigen::VectorXd r = p_star - phi;
    if (r.cwiseAbs().maxCoeff() < 1e-12) return q_guess;
    Eigen::MatrixXd Jf(J.rows(), free.size());
    for (size_t i = 0; i < free.size(); ++i) Jf.col(i) = J.col(free[i]);
    const Eigen::VectorXd dq = Jf.completeOrthogonalDecomposition().solve(r);
    for (size_t i = 0; i < free.size(); ++i) q_guess(free[i]) += dq(i);
  }
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw ArgumentError("poseWithContactsAt: no configuration puts [" + list + "] at their targets");
}

/// World (x, z) of a contact at q.
inline Eigen::Vector2d contactPoint(const multibody::Model& model, const Eigen::VectorXd& q, const std::string& name) {
  multibody::Data<double> data(model);
  multibody::forwardKinematics(model, data, q);
  const Eigen::Vector3d p = multibody::pointPosition(data, model.contacts[model.contactIndex(name)]);
  return {p.x(), p.z()};
}

/// The five nominal poses of the climb (see the file comment).
inline std::vector<Eigen::VectorXd> climbPoses(const multibody::Model& model, const ClimbOptions& o) {
  auto idx = [&](const char* c) { return model.jointIndex(c); };
  const double top = o.step_height;
  // 1: the home pose (standing, feet flat at z = 0), moved so the toes are toe_to_riser before the riser.
  Eigen::VectorXd stand = model.q_home;
  stand(idx("base_x")) += o.step_x - o.toe_to_riser - contactPoint(model, stand, "left_toe").x();
  const Eigen::Vector2d lt = contactPoint(model, stand, "left_toe"), lh = contactPoint(model, stand, "left_heel");
  const Eigen::Vector2d rt = contactPoint(model, stand, "right_toe"), rh = contactPoint(model, stand, "right_heel");
  const Eigen::Vector2d hand(o.step_x + o.hand_x, top);
  // 2, 3: bent forward, the hand on the step top, the feet where they stood.
  Eigen::VectorXd guess = stand;
  guess(idx("base_pitch")) = 0.6;
  guess(idx("shoulder")) = -1.2;
  guess(idx("elbow")) = -0.3;
  const Eigen::VectorXd reach = poseWithContactsAt(
      model, guess, {{"left_toe", lt}, {"left_heel", lh}, {"right_toe", rt}, {"right_heel", rh}, {"hand", hand}});
  // 4: the left foot flat on the step top, hand and right foot in place.
  const double foot = lt.x() - lh.x();
  const Eigen::Vector2d lh4(o.step_x + o.left_foot_x, top), lt4(o.step_x + o.left_foot_x + foot, top);
  guess = reach;
  guess(idx("left_hip")) -= 1.0;
  guess(idx("left_knee")) += 1.2;
  const Eigen::VectorXd left_up = poseWithContactsAt(
      model, guess, {{"left_toe", lt4}, {"left_heel", lh4}, {"right_toe", rt}, {"right_heel", rh}, {"hand", hand}});
  // 5: the home pose on the step top, feet side by side where the left foot landed.
  Eigen::VectorXd on_top = model.q_home;
  on_top(idx("base_x")) += lh4.x() - contactPoint(model, on_top, "left_heel").x();
  on_top(idx("base_z")) += top;
  return {stand, reach, reach, left_up, on_top};
}

inline std::vector<transcription::ModeSpec> climbModes(const multibody::Model& model, const ClimbOptions& o) {
  using transcription::ModeSpec;
  const std::vector<Eigen::VectorXd> q = climbPoses(model, o);
  const std::vector<std::string> left = {"left_toe", "left_heel"}, right = {"right_toe", "right_heel"};
  auto mode = [&](const std::string& name, std::vector<std::string> contacts, const Eigen::VectorXd& q_nom) {
    ModeSpec s;
    s.name = name;
    s.contacts = std::move(contacts);
    s.num_knots = o.knots;
    s.h = o.h;
    s.free_time_step = true;
    s.h_min = o.h_min;
    s.h_max = o.h_max;
    s.q_nominal = q_nom;
    for (const auto& c : s.contacts) s.friction[c] = {o.mu, transcription::FrictionModel::kPolyhedral, 2};
    return s;
  };
  auto join = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  std::vector<ModeSpec> modes;
  modes.push_back(mode("stand", join(left, right), q[0]));
  modes.back().start_rest = o.start_rest;
  modes.push_back(mode("reach", join(join(left, right), {"hand"}), q[1]));
  modes.push_back(mode("swing_left", join(right, {"hand"}), q[2]));
  for (const auto& c : left) modes.back().clearance[c] = o.clearance;
  if (o.swing_knots > 0) modes.back().num_knots = o.swing_knots;
  modes.push_back(mode("swing_right", join(left, {"hand"}), q[3]));
  for (const auto& c : right) modes.back().clearance[c] = o.clearance;
  if (o.swing_knots > 0) modes.back().num_knots = o.swing_knots;
  modes.push_back(mode("stand_top", join(left, right), q[4]));
  modes.resize(std::min<size_t>(modes.size(), std::max(1, o.num_modes)));
  modes.back().end_rest = o.end_rest;
  return modes;
}

/// The climb's NLP: modes, terrain step, duration bound, costs. The feet's
/// start positions are pinned (their anchors in mode 1); the start posture is
/// free but static.
inline std::unique_ptr<transcription::Transcription> buildClimb(const multibody::Model& model, const ClimbOptions& o) {
  transcription::TranscriptionOptions opt;
  opt.terrain = multibody::Terrain::step(o.step_x, o.step_height);
  opt.collocation_guards = o.collocation_guards;
  auto tr = std::make_unique<transcription::Transcription>(model, climbModes(model, o), opt);
  const transcription::ModeLayout& L = tr->layout(0);
  if (o.pin_feet) {
    for (int a : L.anchor_vars) {
      const double x = tr->problem().initialGuess()(a);
      tr->problem().setBounds(a, x, x);
    }
  } else {
    const int i = L.x[0] + model.jointIndex("base_x");
    tr->problem().setBounds(i, tr->problem().initialGuess()(i), tr->problem().initialGuess()(i));
  }
  for (int j = 0; j < tr->numModes(); ++j)
    for (int k = 0; k < tr->layout(j).K; ++k)
      for (const auto& [name, b] : o.coordinate_bounds)
        tr->problem().setBounds(tr->layout(j).x[k] + model.jointIndex(name), b.first, b.second);
  if (o.num_modes >= 5) {
    const transcription::ModeLayout& F = tr->layout(tr->numModes() - 1);
    const int x_end = F.x[F.K - 1];
    for (const auto& [name, b] : o.final_bounds) tr->problem().setBounds(x_end + model.jointIndex(name), b.first, b.second);
    tr->problem().setBounds(x_end + model.jointIndex("base_z"), o.step_height + o.final_pelvis_height,
                            std::numeric_limits<double>::infinity());
  }
  tr->addDurationBound(0.0, o.max_duration);
  tr->addEffortCost(Eigen::VectorXd::Ones(model.nu()), o.effort_weight);
  tr->addAccelerationCost(o.acceleration_weight);
  if (o.force_regularization > 0.0) tr->addForceRegularization(o.force_regularization);
  if (o.gamma_regularization > 0.0)
    for (int j = 0; j < tr->numModes(); ++j) {
      const transcription::ModeLayout& M = tr->layout(j);
      auto cost = std::make_shared<transcription::SquaredNormCost>(M.numSlack(), o.gamma_regularization,
                                                                   "gamma_regularization");
      for (int k = 0; k + 1 < M.K; ++k)
        if (M.gamma_c[k] >= 0) {
          std::vector<int> v(M.numSlack());
          for (int i = 0; i < M.numSlack(); ++i) v[i] = M.gamma_c[k] + i;
          tr->problem().addCost(cost, v, "gamma_regularization");
        }
    }
  return tr;
}

}  // namespace dircon::testing
