#pragma once
// Robots and sample states shared by the multibody tests and benchmarks:
// every DIRCON_ROBOTS_DIR/<robot>/model.yaml present at run time, a few
// contact sets per robot, and seeded random states (q, v, u, λ) placed on
// (or near) the always-active loop-constraint manifold.
#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <Eigen/QR>

#include "multibody/constraints.h"
#include "multibody/kinematics.h"

namespace dircon::multibody::testing {

/// Paths of every robots/<name>/model.yaml, sorted by robot name.
inline std::vector<std::string> robotModelFiles(const std::string& robots_dir = DIRCON_ROBOTS_DIR) {
  namespace fs = std::filesystem;
  std::vector<std::string> files;
  if (!fs::is_directory(robots_dir)) return files;
  for (const auto& entry : fs::directory_iterator(robots_dir)) {
    const fs::path f = entry.path() / "model.yaml";
    if (entry.is_directory() && fs::is_regular_file(f)) files.push_back(f.string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Robot name from its model-file path (the directory name).
inline std::string robotName(const std::string& model_file) {
  return std::filesystem::path(model_file).parent_path().filename().string();
}

/// A named active set for a test or benchmark.
struct NamedSet {
  std::string label;
  ConstraintSet set;
};

/// Contact sets exercised per robot: no contacts (loops only); the first contact; the first
/// half of the contacts (one foot of a biped, when contacts are listed foot by
/// foot); and all contacts (both feet toe+heel on a planar biped, the 8 sole
/// corners of the 3D biped: rank-deficient J).
inline std::vector<NamedSet> contactSets(const Model& model) {
  std::vector<NamedSet> sets;
  sets.push_back({"no_contacts", ConstraintSet{}});  // loops stay active
  const int nc = static_cast<int>(model.contacts.size());
  auto firstK = [&](int k) {
    NamedSet s;
    for (int i = 0; i < k; ++i) {
      s.set.contacts.push_back(i);
      s.label += (s.label.empty() ? "" : "+") + model.contacts[i].name;
    }
    return s;
  };
  if (nc >= 1) sets.push_back(firstK(1));
  if (nc >= 4) sets.push_back(firstK(nc / 2));
  if (nc >= 2) {
    NamedSet all = firstK(nc);
    all.label = "all_" + std::to_string(nc) + "_contacts";
    sets.push_back(all);
  }
  return sets;
}

/// A state of the system and inputs.
struct SampleState {
  Eigen::VectorXd q, v, u, lambda;
};

/// Uniform draw for coordinate i: within ±0.6 of the model's home value and
/// inside the joint limits (if the two do not overlap, the first unit of the
/// limit interval). Continuous draws avoid exact singular poses such as the
/// straight leg.
inline double drawCoordinate(const Model& model, int i, std::mt19937& rng) {
  const double c = model.q_home.size() == model.nq() ? model.q_home(i) : 0.0;
  double lo = std::max(model.q_lower(i), c - 0.6), hi = std::min(model.q_upper(i), c + 0.6);
  if (lo >= hi) {
    lo = model.q_lower(i);
    hi = std::min(model.q_upper(i), lo + 1.0);
  }
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

/// Moves q onto the loop manifold φ_loops(q) = 0 by Gauss-Newton steps
/// q ← q - J⁺φ. Returns the final |φ|∞ (0 when the model has no loops).
inline double projectOntoLoops(const Model& model, Data<double>& data, Eigen::VectorXd& q) {
  if (model.loops.empty()) return 0.0;
  const ConstraintSet loops_only{};
  Eigen::VectorXd phi;
  Eigen::MatrixXd J;
  for (int it = 0; it < 50; ++it) {
    forwardKinematics(model, data, q);
    constraintKinematics<double>(model, data, loops_only, &phi, &J, nullptr);
    if (phi.lpNorm<Eigen::Infinity>() < 1e-13) break;
    q -= Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(J).solve(phi);
  }
  forwardKinematics(model, data, q);
  constraintKinematics<double>(model, data, loops_only, &phi, nullptr, nullptr);
  return phi.lpNorm<Eigen::Infinity>();
}

/// Seeded random state for `set`: q on the loop manifold (retrying draws
/// until Gauss-Newton converges), v in the null space of the active J (the
/// contact points do not slide, loops stay closed), u and λ uniform.
inline SampleState sampleState(const Model& model, const ConstraintSet& set, std::mt19937& rng) {
  Data<double> data(model);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  SampleState s;
  for (int attempt = 0; attempt < 20; ++attempt) {
    s.q.resize(model.nq());
    for (int i = 0; i < model.nq(); ++i) s.q(i) = drawCoordinate(model, i, rng);
    if (projectOntoLoops(model, data, s.q) < 1e-10) break;
  }
  s.v = Eigen::VectorXd::NullaryExpr(model.nv(), [&] { return unit(rng); });
  forwardKinematics(model, data, s.q);
  Eigen::MatrixXd J;
  constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
  if (J.rows() > 0) s.v -= Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(J).solve(J * s.v);
  s.u = 5.0 * Eigen::VectorXd::NullaryExpr(model.nu(), [&] { return unit(rng); });
  s.lambda = 20.0 * Eigen::VectorXd::NullaryExpr(J.rows(), [&] { return unit(rng); });
  return s;
}

}  // namespace dircon::multibody::testing
