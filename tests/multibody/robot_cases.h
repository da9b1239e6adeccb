#pragma once
// The test cases shared by the derivative suites: every robot, every active
// set of contactSets() and kStatesPerSet seeded random states per set, each
// with a SCOPED_TRACE naming the robot, set, seed and state (seed printed).
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "robot_samples.h"

namespace dircon::multibody::testing {

constexpr unsigned kBaseSeed = 20261213u;
constexpr int kStatesPerSet = 3;

/// Deterministic seed per (robot, set) so adding robots does not change the
/// states drawn for the others (FNV-1a of the label, mixed with kBaseSeed).
inline unsigned caseSeed(const std::string& label) {
  unsigned h = 2166136261u ^ kBaseSeed;
  for (unsigned char c : label) h = (h ^ c) * 16777619u;
  return h;
}

/// Calls body(model, named_set, state) for every robot, set and sampled
/// state, with a SCOPED_TRACE naming them and the seed printed.
template <class Body>
void forEveryCase(const Body& body) {
  const auto files = robotModelFiles();
  ASSERT_FALSE(files.empty()) << "no robots found under " << DIRCON_ROBOTS_DIR;
  ::testing::Test::RecordProperty("base_seed", std::to_string(kBaseSeed));
  for (const auto& file : files) {
    const Model model = loadModel(file);
    const std::string robot = robotName(file);
    for (const auto& ns : contactSets(model)) {
      const std::string label = robot + "/" + ns.label;
      const unsigned seed = caseSeed(label);
      std::cout << "[ case ] " << label << " seed " << seed << " (nv " << model.nv() << ", rows "
                << constraintRows(model, ns.set) << ")\n";
      std::mt19937 rng(seed);
      for (int k = 0; k < kStatesPerSet; ++k) {
        SCOPED_TRACE(label + " seed " + std::to_string(seed) + " state " + std::to_string(k));
        body(model, ns, sampleState(model, ns.set, rng));
      }
    }
  }
}

/// Calls body(model, named_set, state) for every robot and set at rest: the
/// home pose (projected onto the loops), v = 0, u = 0, λ = 0. Such states
/// have entries that are exactly 0 (the floating-base x row of B u − C, a
/// vertical link's gravity torque) while their derivatives are not, which
/// catches autodiff shortcuts keyed on values (e.g. Eigen's vector triangular
/// solve skipping a zero right-hand side entry).
template <class Body>
void forEveryRestCase(const Body& body) {
  const auto files = robotModelFiles();
  ASSERT_FALSE(files.empty()) << "no robots found under " << DIRCON_ROBOTS_DIR;
  for (const auto& file : files) {
    const Model model = loadModel(file);
    Data<double> data(model);
    SampleState s;
    s.q = model.q_home;
    projectOntoLoops(model, data, s.q);
    s.v = Eigen::VectorXd::Zero(model.nv());
    s.u = Eigen::VectorXd::Zero(model.nu());
    for (const auto& ns : contactSets(model)) {
      SCOPED_TRACE(robotName(file) + "/" + ns.label + " at rest");
      s.lambda = Eigen::VectorXd::Zero(constraintRows(model, ns.set));
      body(model, ns, s);
    }
  }
}

}  // namespace dircon::multibody::testing
