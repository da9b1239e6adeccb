// The assembled NLP's sparse constraint Jacobian and cost gradient against
// central finite differences, on the Atlas-like robots, every method; and the
// impact rows at the impact map's solution (multibody/impact_map.h).
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "multibody/impact_map.h"
#include "transcription/periodic.h"
#include "transcription/transcription.h"
#include "hybrid_systems.h"
#include "nlp_checks.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;
using dircon::testing::compareWithCentralDifferences;
using dircon::testing::denseJacobian;
using dircon::testing::randomPoint;

namespace {

constexpr unsigned kSeed = 7041;

struct Case {
  const char* robot;
  std::vector<std::string> contacts;
};

}  // namespace

TEST(ProblemJacobian, MatchesCentralDifferencesOnAtlasLikeRobots) {
  std::cout << "seed " << kSeed << "\n";
  const std::vector<Case> cases = {
      {"planar_biped", {"left_toe", "left_heel", "right_toe", "right_heel"}},
      {"planar_climber", {"left_toe", "right_heel", "hand"}},
      {"biped3d", {}},  // filled below with one foot's four corners
  };
  for (Case c : cases) {
    const mb::Model model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + c.robot + "/model.yaml");
    if (c.contacts.empty())
      for (int i = 0; i < 4; ++i) c.contacts.push_back(model.contacts[i].name);
    for (Method method : {Method::kDircon, Method::kNaiveHermiteSimpson, Method::kBackwardEuler,
                          Method::kBaumgarteHermiteSimpson}) {
      if (std::string(c.robot) == "biped3d" && method != Method::kDircon) continue;  // keep the test short
      ModeSpec mode;
      mode.contacts = c.contacts;
      mode.num_knots = 2;
      mode.h = 0.1;
      mode.free_time_step = true;
      mode.q_nominal = model.q_home;
      TranscriptionOptions opt;
      opt.method = method;
      Transcription tr(model, {mode}, opt);
      const Eigen::VectorXd z = randomPoint(tr.problem(), kSeed);
      const auto m = compareWithCentralDifferences(tr.problem(), z, denseJacobian(tr.problem(), z));
      EXPECT_LT(m.worst, 1e-6) << c.robot << " " << toString(method) << ": worst at " << m.where;
    }
  }
}

TEST(ProblemJacobian, ComparisonDetectsAWrongEntry) {
  const mb::Model model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_biped/model.yaml");
  ModeSpec mode;
  mode.contacts = {"left_toe", "left_heel"};
  mode.num_knots = 2;
  mode.q_nominal = model.q_home;
  Transcription tr(model, {mode}, {});
  const Eigen::VectorXd z = randomPoint(tr.problem(), kSeed);
  Eigen::MatrixXd J = denseJacobian(tr.problem(), z);
  J(3, 7) += 1e-3 * (1.0 + J.row(3).cwiseAbs().maxCoeff());
  EXPECT_GT(compareWithCentralDifferences(tr.problem(), z, J).worst, 1e-4);
}

TEST(ProblemJacobian, CostGradientMatchesCentralDifferences) {
  const mb::Model model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_biped/model.yaml");
  ModeSpec mode;
  mode.contacts = {"left_toe", "left_heel"};
  mode.num_knots = 3;
  mode.free_time_step = true;
  mode.q_nominal = model.q_home;
  // Simpson (Hermite–Simpson transcriptions) and trapezoid (backward Euler) quadratures.
  for (Method method : {Method::kDircon, Method::kBackwardEuler}) {
    TranscriptionOptions opt;
    opt.method = method;
    Transcription tr(model, {mode}, opt);
    tr.addEffortCost(Eigen::VectorXd::Constant(model.nu(), 0.5));
    tr.addAccelerationCost(1e-4);
    tr.addForceRegularization(1e-6);
    const Eigen::VectorXd z = randomPoint(tr.problem(), kSeed + 1);
    Eigen::VectorXd grad;
    tr.problem().costGradient(z, grad);
    double worst = 0.0;
    for (int j = 0; j < z.size(); ++j) {
      Eigen::VectorXd zp = z, zm = z;
      zp(j) += 1e-6;
      zm(j) -= 1e-6;
      const double fd = (tr.problem().cost(zp) - tr.problem().cost(zm)) / 2e-6;
      worst = std::max(worst, std::abs(fd - grad(j)) / (1.0 + std::abs(fd)));
    }
    EXPECT_LT(worst, 1e-6) << toString(method);
  }
}

TEST(ProblemJacobian, HybridSequencesMatchCentralDifferences) {
  // Jumps with and without impact, guards, clearance, the average-speed
  // bound and mirrored periodicity, every method.
  std::cout << "seed " << kSeed << "\n";
  const mb::Model biped = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_biped/model.yaml");
  const mb::Model box = dircon::testing::boxWithLeg();
  for (Method method : {Method::kDircon, Method::kNaiveHermiteSimpson, Method::kBackwardEuler,
                        Method::kBaumgarteHermiteSimpson}) {
    TranscriptionOptions opt;
    opt.method = method;
    auto steps = dircon::testing::bipedStepModes(biped);
    steps[1].clearance["right_toe"] = 0.05;
    Transcription step(biped, steps, opt);
    step.addAverageSpeedBound("base_x", 0.3);
    addPeriodicity(step,
                   MirrorMap::fromNames(biped, {{"left_hip", "right_hip"}, {"left_knee", "right_knee"},
                                                {"left_ankle", "right_ankle"}}, {}),
                   {"base_x"});
    Transcription drop(box, dircon::testing::boxDropModes(3), opt);
    for (const Transcription* tr : {&step, &drop}) {
      const Eigen::VectorXd z = randomPoint(tr->problem(), kSeed);
      const auto m = compareWithCentralDifferences(tr->problem(), z, denseJacobian(tr->problem(), z));
      EXPECT_LT(m.worst, 1e-6) << tr->model().name << " " << toString(method) << ": worst at " << m.where;
    }
  }
}

namespace {
/// The impact map with one Jacobian entry off by 1e-3 of its row's scale.
class CorruptedImpactMap : public Term {
 public:
  explicit CorruptedImpactMap(std::shared_ptr<const ImpactMap> map) : map_(std::move(map)) {}
  std::string name() const override { return "corrupted_impact_map"; }
  int rows() const override { return map_->rows(); }
  int vars() const override { return map_->vars(); }
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    map_->evaluate(z, value, jac);
    if (jac) (*jac)(2, 1) += 1e-3 * (1.0 + jac->row(2).cwiseAbs().maxCoeff());
  }

 private:
  std::shared_ptr<const ImpactMap> map_;
};
}  // namespace

TEST(ProblemJacobian, ComparisonDetectsAWrongImpactMapDerivative) {
  const mb::Model box = dircon::testing::boxWithLeg();
  const auto set = mb::makeConstraintSet(box, {"corner_front", "corner_back"});
  auto map = std::make_shared<ImpactMap>(box, set);
  for (bool corrupt : {false, true}) {
    Problem p;
    Eigen::VectorXd z0(map->vars());
    z0 << 0.1, 0.3, 0.2, 1.4, 0.5, -2.0, 0.3, 1.0, 0.4, 0.1, -0.2, 0.7, 1.0, 2.0, -1.0, 3.0;
    p.addVariables("z", map->vars(), Eigen::VectorXd::Constant(map->vars(), -10),
                   Eigen::VectorXd::Constant(map->vars(), 10), z0);
    std::vector<int> vars(map->vars());
    for (int i = 0; i < map->vars(); ++i) vars[i] = i;
    if (corrupt)
      p.addEquality(std::make_shared<CorruptedImpactMap>(map), vars, "impact");
    else
      p.addEquality(map, vars, "impact");
    const auto m = compareWithCentralDifferences(p, z0, denseJacobian(p, z0));
    const int ipopt_errors = dircon::testing::checkDerivatives(p).derivative_errors;
    if (corrupt) {
      EXPECT_GT(m.worst, 1e-4);
      EXPECT_GT(ipopt_errors, 0);
    } else {
      EXPECT_LT(m.worst, 1e-7) << m.where;
      EXPECT_EQ(ipopt_errors, 0);
    }
  }
}

// The NLP's impact rows (ImpactMap: H(q⁻)(v⁺ − v⁻) − J(q⁻)ᵀΛ, eq. 16 as a
// residual) and its post-impact velocity rows (J v⁺) vanish at the impact
// map's solution (multibody/impact_map.h),
// also for any other Λ with the same Jᵀ Λ (two box corners: rank 3 of 4
// rows), and not at a v⁺ off by 1e-3 in one coordinate.
TEST(ImpactResidual, VanishesAtTheImpactMapsSolution) {
  const mb::Model box = dircon::testing::boxWithLeg();
  for (const std::vector<std::string>& contacts :
       {std::vector<std::string>{"foot"}, std::vector<std::string>{"corner_front", "corner_back"}}) {
    SCOPED_TRACE(contacts.front());
    const auto set = mb::makeConstraintSet(box, contacts);
    const ImpactMap residual(box, set);
    const int n = box.nv(), d = mb::constraintRows(box, set);
    Eigen::VectorXd q(n), v_minus(n);
    q << 0.1, 0.45, 0.2, -0.3;
    v_minus << 0.4, -2.0, 0.3, 1.0;
    mb::Data<double> data(box);
    const mb::ImpactMapResult<double> jump = mb::impactMap(box, data, set, q, v_minus);
    Eigen::VectorXd z(3 * n + d), value;
    z << q, v_minus, jump.v_plus, jump.impulse;
    residual.evaluate(z, value, nullptr);
    const double scale = std::max(1.0, jump.impulse.lpNorm<Eigen::Infinity>());
    EXPECT_LT(value.lpNorm<Eigen::Infinity>(), 1e-12 * scale);
    // The contacts stick after it: the NLP's post-impact rows ψ = J(q⁺)v⁺ (all d rows).
    std::vector<int> all_rows(d);
    for (int i = 0; i < d; ++i) all_rows[i] = i;
    Eigen::VectorXd x_plus(2 * n), psi;
    x_plus << q, jump.v_plus;
    VelocityConstraint(box, set, all_rows).evaluate(x_plus, psi, nullptr);
    EXPECT_LT(psi.lpNorm<Eigen::Infinity>(), 1e-12 * std::max(1.0, v_minus.lpNorm<Eigen::Infinity>()));
    if (jump.rank < d) {
      Eigen::MatrixXd J;
      mb::forwardKinematics(box, data, q);
      mb::constraintKinematics<double>(box, data, set, nullptr, &J, nullptr);
      const Eigen::VectorXd null_dir = Eigen::FullPivLU<Eigen::MatrixXd>(J.transpose()).kernel().col(0);
      z.tail(d) += null_dir;
      residual.evaluate(z, value, nullptr);
      EXPECT_LT(value.lpNorm<Eigen::Infinity>(), 1e-12 * scale) << "a Λ + null(Jᵀ) is the same impulse";
      z.tail(d) = jump.impulse;
    }
    z(2 * n + 1) += 1e-3;
    residual.evaluate(z, value, nullptr);
    EXPECT_GT(value.lpNorm<Eigen::Infinity>(), 1e-4);
  }
}
