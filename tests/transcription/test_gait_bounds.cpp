// Gait-quality bounds (transcription/gait_bounds.h): the touchdown-velocity and
// step-length terms against central differences and known values, where
// addGaitBounds binds them in the planar walk (the pre-impact knot), the
// cadence as a duration bound, and bad bounds.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.h"
#include "transcription/gait_bounds.h"
#include "paper_problems.h"
#include "multibody/data.h"
#include "multibody/kinematics.h"
#include "nlp_checks.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;

namespace {

mb::Model robot(const std::string& name) {
  return mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + name + "/model.yaml");
}

/// The home pose plus seeded noise, and random velocities.
Eigen::VectorXd randomState(const mb::Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.3);
  Eigen::VectorXd x(2 * model.nq());
  for (int i = 0; i < x.size(); ++i) x(i) = noise(rng);
  x.head(model.nq()) += model.q_home;
  return x;
}

using dircon::testing::planarWalk;

const Binding* findBinding(const Problem& p, const std::string& label) {
  for (const Binding& b : p.constraints())
    if (b.label == label) return &b;
  return nullptr;
}

}  // namespace

TEST(GaitBounds, TermJacobiansMatchCentralDifferences) {
  for (const char* name : {"planar_biped", "biped3d"}) {
    const mb::Model model = robot(name);
    const bool planar = model.planar();
    const std::vector<int> contacts = {model.contactIndex(planar ? "right_toe" : "right_heel_left"),
                                       model.contactIndex(planar ? "right_heel" : "right_toe_right")};
    const TouchdownVelocity touchdown(model, contacts);
    const StepLength step(model, model.bodyIndex("right_foot"), {model.bodyIndex("left_foot")});
    for (unsigned seed : {1u, 2u, 3u}) {
      const Eigen::VectorXd x = randomState(model, seed);
      EXPECT_LT(dircon::testing::termJacobianMismatch(touchdown, x), 1e-6) << name << " seed " << seed;
      EXPECT_LT(dircon::testing::termJacobianMismatch(step, x), 1e-6) << name << " seed " << seed;
      Eigen::VectorXd value, ref;
      Eigen::MatrixXd J, J_ref;
      touchdown.evaluate(x, value, &J);
      touchdown.evaluateAutodiff(x, ref, &J_ref);
      EXPECT_LT((J - J_ref).cwiseAbs().maxCoeff(), 1e-12);
    }
  }
}

TEST(GaitBounds, TermValuesOfATranslatingRobotAndItsFeet) {
  const mb::Model model = robot("planar_biped");
  const int n = model.nq();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * n);
  x.head(n) = model.q_home;
  x(model.jointIndex("left_hip")) += 0.3;  // swings the left foot back (pitch about +y)
  x(n + model.jointIndex("base_x")) = 0.5;
  x(n + model.jointIndex("base_z")) = -0.3;
  Eigen::VectorXd v;
  TouchdownVelocity(model, {model.contactIndex("right_toe"), model.contactIndex("right_heel")}).evaluate(x, v, nullptr);
  ASSERT_EQ(v.size(), 4);
  for (int c = 0; c < 2; ++c) {
    EXPECT_NEAR(v(2 * c), -0.3, 1e-12);      // n·ṗ (n = +z)
    EXPECT_NEAR(v(2 * c + 1), 0.25, 1e-12);  // |ṗ_t|² = 0.5²
  }
  mb::Data<double> data(model);
  mb::forwardKinematics(model, data, Eigen::VectorXd(x.head(n)));
  const int right = model.bodyIndex("right_foot"), left = model.bodyIndex("left_foot");
  StepLength(model, right, {left}).evaluate(x, v, nullptr);
  EXPECT_NEAR(v(0), data.p_WB[right].x() - data.p_WB[left].x(), 1e-12);
  EXPECT_GT(v(0), 0.05);  // the right foot ahead
}

TEST(GaitBounds, BindsAtThePreImpactKnotAndTheCadenceAsADurationBound) {
  const auto walk = planarWalk();
  auto tr = dircon::experiment::buildTranscription(walk, Method::kDircon);
  const int before = static_cast<int>(tr->problem().constraints().size());
  GaitBounds b;
  b.touchdown_normal_speed = 0.5;
  b.touchdown_tangential_speed = 0.4;
  b.step_length = std::make_pair(0.3, 0.5);
  b.cadence = std::make_pair(60.0, 120.0);
  EXPECT_EQ(countSteps(*tr, {}), 1);
  addGaitBounds(*tr, b);
  const Problem& p = tr->problem();
  EXPECT_EQ(static_cast<int>(p.constraints().size()), before + 3);
  // The right foot lands in the last mode: its toe and heel, at the last knot of the mode before.
  const int last = tr->numModes() - 1;
  const std::string into = tr->modeSpec(last).name;
  const ModeLayout& L = tr->layout(last - 1);
  const Binding* td = findBinding(p, into + ".touchdown_velocity");
  ASSERT_NE(td, nullptr);
  ASSERT_EQ(td->lower.size(), 4);
  EXPECT_EQ(td->vars.front(), L.x[L.K - 1]);
  EXPECT_EQ(static_cast<int>(td->vars.size()), 2 * L.n);
  EXPECT_EQ(td->lower(0), -0.5);
  EXPECT_EQ(td->upper(0), 0.5);
  EXPECT_NEAR(td->upper(1), 0.16, 1e-15);
  EXPECT_TRUE(std::isinf(td->lower(1)));
  const Binding* step = findBinding(p, into + ".step_length");
  ASSERT_NE(step, nullptr);
  EXPECT_EQ(step->lower(0), 0.3);
  EXPECT_EQ(step->upper(0), 0.5);
  // One step: 60 / 120 ≤ duration ≤ 60 / 60 s (every time step of the walk is free).
  const Binding* duration = findBinding(p, "duration");
  ASSERT_NE(duration, nullptr);
  EXPECT_NEAR(duration->lower(0), 0.5, 1e-12);
  EXPECT_NEAR(duration->upper(0), 1.0, 1e-12);
}

TEST(GaitBounds, RefusesBadBoundsAndBoundsWithoutAStep) {
  const auto walk = planarWalk();
  const mb::Model& model = walk.model;
  auto tr = dircon::experiment::buildTranscription(walk, Method::kDircon);
  GaitBounds b;
  b.touchdown_normal_speed = 0.0;
  EXPECT_THROW(addGaitBounds(*tr, b), dircon::ArgumentError);
  b = {};
  b.touchdown_tangential_speed = std::nan("");
  EXPECT_THROW(addGaitBounds(*tr, b), dircon::ArgumentError);
  b = {};
  b.step_length = std::make_pair(0.5, 0.3);
  EXPECT_THROW(addGaitBounds(*tr, b), dircon::ArgumentError);
  b = {};
  b.cadence = std::make_pair(0.0, 100.0);
  EXPECT_THROW(addGaitBounds(*tr, b), dircon::ArgumentError);
  // A single stance mode has no step: a step-length or cadence bound is refused, naming it.
  Transcription one(model, {walk.modes[1]}, {});
  b = {};
  b.cadence = std::make_pair(60.0, 100.0);
  try {
    addGaitBounds(one, b);
    ADD_FAILURE() << "no ArgumentError";
  } catch (const dircon::ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("cadence"), std::string::npos) << e.what();
  }
  b = {};
  b.feet = {"no_such_body"};
  b.step_length = std::make_pair(0.1, 0.3);
  EXPECT_THROW(addGaitBounds(*tr, b), dircon::ArgumentError);
}
