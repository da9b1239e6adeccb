// The assembled NLP's sparse constraint Jacobian and cost gradient against
// central finite differences, on the Atlas-like robots, every method.
#include <gtest/gtest.h>

#include <random>

#include "dircon/transcription.h"

using namespace dircon::transcription;
namespace mb = dircon::multibody;

namespace {

constexpr unsigned kSeed = 7041;

struct Mismatch {
  double worst = 0.0;  ///< max |AD − FD| / (1 + max |row|)
  std::string where;
};

Eigen::MatrixXd denseJacobian(const Problem& p, const Eigen::VectorXd& z) {
  std::vector<int> r, c;
  p.jacobianStructure(r, c);
  Eigen::VectorXd vals;
  p.jacobianValues(z, vals);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(p.numConstraints(), p.numVariables());
  for (size_t k = 0; k < r.size(); ++k) J(r[k], c[k]) += vals(k);
  return J;
}

/// Compares J with central differences of the constraint values.
Mismatch compare(const Problem& p, const Eigen::VectorXd& z, const Eigen::MatrixXd& J) {
  Mismatch m;
  const double step = 1e-6;
  Eigen::MatrixXd Jfd(J.rows(), J.cols());
  for (int j = 0; j < z.size(); ++j) {
    Eigen::VectorXd zp = z, zm = z, gp, gm;
    zp(j) += step;
    zm(j) -= step;
    p.constraints(zp, gp);
    p.constraints(zm, gm);
    Jfd.col(j) = (gp - gm) / (2 * step);
  }
  for (int i = 0; i < J.rows(); ++i) {
    const double scale = 1.0 + Jfd.row(i).cwiseAbs().maxCoeff();
    for (int j = 0; j < J.cols(); ++j) {
      const double e = std::abs(J(i, j) - Jfd(i, j)) / scale;
      if (e > m.worst) {
        m.worst = e;
        m.where = "row " + std::to_string(i) + ", " + p.variableName(j);
      }
    }
  }
  return m;
}

Eigen::VectorXd randomPoint(const Problem& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05);
  Eigen::VectorXd z = p.initialGuess();
  for (int i = 0; i < z.size(); ++i) z(i) += noise(rng);
  return z;
}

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
      const Mismatch m = compare(tr.problem(), z, denseJacobian(tr.problem(), z));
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
  EXPECT_GT(compare(tr.problem(), z, J).worst, 1e-4);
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
