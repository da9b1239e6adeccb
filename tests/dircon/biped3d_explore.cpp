// Exploration driver for the biped3d walking problems (not a test): builds
// one problem from the command line, solves it single-threaded and prints
// status, iterations, CPU time, violation, speed and COT.
//   biped3d_explore [problem=ss|walk] [knots=5] [facets=4] [reg=1e-6]
//                   [speed=1.0] [seed=1] [cpu=120] [sigma=10] [effort=1e-3]
//                   [accel=1e-4] [friction=poly|cone] [print=0] [mem=6]
#include <cmath>
#include <iostream>
#include <map>
#include <sstream>

#include "biped3d_gaits.h"
#include "dircon/costs.h"
#include "dircon/initial_guess.h"
#include "explore_args.h"
#include "dircon/manifold_check.h"
#include "dircon/periodic.h"
#include "multibody/constraints.h"
#include "multibody/kinematics.h"
#include "multibody/kkt.h"
#include "multibody/model.h"

using namespace dircon::transcription;
namespace mb = dircon::multibody;

int main(int argc, char** argv) {
  std::map<std::string, std::string> a = {{"problem", "ss"}, {"knots", "5"}, {"facets", "4"}, {"reg", "1e-6"},
                                          {"speed", "1.0"},  {"seed", "1"},  {"cpu", "120"},  {"sigma", "10"},
                                          {"effort", "1e-3"}, {"accel", "1e-4"}, {"friction", "poly"},
                                          {"print", "0"}, {"mem", "6"}, {"clear", "0.05"}, {"mu", "1.0"},
                                          {"last", "2"}, {"hmin", "0.01"}, {"greg", "0"}, {"iter", "3000"}, {"hess", "limited-memory"}, {"fscale", "1"}, {"uscale", "1"}, {"tol", "1e-8"}, {"relax", "1e-8"}, {"hknots", "5"}, {"rest", "sub"}};
  if (!dircon::testing::parseExploreArgs(argc, argv, a)) return 2;
  const mb::Model model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/biped3d/model.yaml");
  dircon::testing::Biped3dOptions o;
  o.knots = std::stoi(a["knots"]);
  o.facets = std::stoi(a["facets"]);
  o.friction = a["friction"] == "cone" ? FrictionModel::kCone : FrictionModel::kPolyhedral;
  o.clearance = std::stod(a["clear"]);
  o.mu = std::stod(a["mu"]);
  o.h_min = std::stod(a["hmin"]);
  std::vector<ModeSpec> modes = a["problem"] == "ss" ? dircon::testing::biped3dSingleSupport(model, o)
                                                     
                                                     : dircon::testing::biped3dHalfCycle(model, o, std::stoi(a["last"]));
  Transcription tr(model, modes, {});
  tr.addEffortCost(Eigen::VectorXd::Ones(model.nu()), std::stod(a["effort"]));
  if (std::stod(a["accel"]) > 0) tr.addAccelerationCost(std::stod(a["accel"]));
  if (std::stod(a["reg"]) > 0) tr.addForceRegularization(std::stod(a["reg"]));
  if (std::stod(a["greg"]) > 0)
    for (int j = 0; j < tr.numModes(); ++j) {
      const ModeLayout& L = tr.layout(j);
      auto cost = std::make_shared<SquaredNormCost>(L.numSlack(), std::stod(a["greg"]), "gamma_regularization");
      for (int k = 0; k + 1 < L.K; ++k) {
        std::vector<int> v(L.numSlack());
        for (int i = 0; i < L.numSlack(); ++i) v[i] = L.gamma_c[k] + i;
        tr.problem().addCost(cost, v, "gamma_reg");
      }
    }
  addPeriodicity(tr, *model.mirror, {"base_x"});
  tr.addAverageSpeedBound("base_x", std::stod(a["speed"]));
  seedNominalGuess(tr, std::stoull(a["seed"]), std::stod(a["sigma"]), &std::cout);
  std::cout << "variables " << tr.problem().numVariables() << ", constraints " << tr.problem().numConstraints()
            << "\n";
  IpoptOptions ip;
  ip.bound_relax_factor = std::stod(a["relax"]);
  const SolveResult r = dircon::testing::exploreSolve(tr, a, ip);
  // Speed, duration, COT = (1/Mgd) ∫ Σ|u_i v_i| dt (Simpson over knots and collocation points).
  for (int i = 0; i < tr.problem().numVariables(); ++i) {
    const double lo = tr.problem().variableLower()(i), hi = tr.problem().variableUpper()(i);
    if (lo < hi && (r.z(i) - lo < 1e-6 * std::max(1.0, std::abs(lo)) || hi - r.z(i) < 1e-6 * std::max(1.0, std::abs(hi))))
      std::cout << "at bound: " << tr.problem().variableName(i) << " = " << r.z(i) << "\n";
  }
  const int ix = model.jointIndex("base_x");
  double T = 0.0, work = 0.0;
  const ModeTrajectory first = tr.extract(0, r.z);
  const ModeTrajectory last = tr.extract(tr.numModes() - 1, r.z);
  std::vector<int> act(model.nu());
  for (int k = 0; k < model.nu(); ++k) model.B.col(k).cwiseAbs().maxCoeff(&act[k]);
  for (int j = 0; j < tr.numModes(); ++j) {
    const ModeTrajectory m = tr.extract(j, r.z);
    auto power = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
      double p = 0.0;
      for (int k = 0; k < model.nu(); ++k) p += std::abs(u(k) * x(model.nq() + act[k]));
      return p;
    };
    for (int k = 0; k + 1 < m.x.cols(); ++k) {
      const Eigen::VectorXd uc = 0.5 * (m.u.col(k) + m.u.col(k + 1));
      work += m.h / 6.0 * (power(m.x.col(k), m.u.col(k)) + 4 * power(m.x_c.col(k), uc) +
                           power(m.x.col(k + 1), m.u.col(k + 1)));
    }
    T += m.h * (m.x.cols() - 1);
    std::cout << "mode " << tr.modeSpec(j).name << ": h " << m.h << " duration " << m.h * (m.x.cols() - 1) << "\n";
  }
  const double dist = last.x(ix, last.x.cols() - 1) - first.x(ix, 0);
  std::cout << "duration " << T << " distance " << dist << " speed " << dist / T
            << " COT " << work / (model.totalMass() * 9.81 * dist) << "\n";
  if (a["problem"] != "halt" || !isSuccess(r.status)) return isSuccess(r.status) ? 0 : 1;
  // The halt from mid-swing: the walk's state at the middle knot of left_stance.
  const ModeLayout& W = tr.layout(0);
  const int mid = W.K / 2;
  const Eigen::VectorXd x_mid = r.z.segment(W.x[mid], model.nx());
  std::cout << "halt from the walk's state at t = " << mid * first.h << " s (mid-swing knot " << mid << ")\n";
  dircon::testing::Biped3dOptions oh = o;
  oh.knots = std::stoi(a["hknots"]);
  TranscriptionOptions hopt;
  hopt.initial_state = x_mid;
  Transcription th(model, dircon::testing::biped3dHalt(model, oh), hopt);
  th.addEffortCost(Eigen::VectorXd::Ones(model.nu()), std::stod(a["effort"]));
  if (std::stod(a["accel"]) > 0) th.addAccelerationCost(std::stod(a["accel"]));
  if (std::stod(a["reg"]) > 0) th.addForceRegularization(std::stod(a["reg"]));
  seedNominalGuess(th, std::stoull(a["seed"]), std::stod(a["sigma"]), &std::cout);
  const ModeLayout& S = th.layout(1);
  if (a["rest"] == "all") {
    for (int i = model.nq(); i < model.nx(); ++i) th.problem().setBounds(S.x[S.K - 1] + i, 0.0, 0.0);
  } else {  // v = 0 only on coordinates complementary to the selected J rows (J v = 0 is imposed there)
    mb::Data<double> data(model);
    mb::forwardKinematics(model, data, model.q_home);
    Eigen::VectorXd phi;
    Eigen::MatrixXd J;
    mb::constraintKinematics<double>(model, data, S.set, &phi, &J, nullptr);
    Eigen::MatrixXd W(S.selected_rows.size() + model.nv(), model.nv());
    std::vector<int> base, cand;
    for (size_t i = 0; i < S.selected_rows.size(); ++i) {
      W.row(i) = J.row(S.selected_rows[i]);
      base.push_back(i);
    }
    W.bottomRows(model.nv()) = Eigen::MatrixXd::Identity(model.nv(), model.nv());
    for (int i = 0; i < model.nv(); ++i) cand.push_back(S.selected_rows.size() + i);
    for (int i : mb::independentRowsBeyond(W, base, cand)) {
      std::cout << "rest: v = 0 on " << model.coordinateNames()[i] << "\n";
      th.problem().setBounds(S.x[S.K - 1] + model.nq() + i, 0.0, 0.0);
    }
  }
  if (ip.variable_scaling.size()) ip.variable_scaling = th.variableScaling(std::stod(a["fscale"]), std::stod(a["uscale"]));
  ManifoldCheck hc;
  const SolveResult rh = solveAndCheck(th, ip, {}, &hc);
  std::cout << "halt status " << toString(rh.status) << " iterations " << rh.iterations << " cpu " << rh.cpu_total
            << " s violation " << rh.max_violation << " at " << rh.worst_constraint << " cost " << rh.cost << "\n"
            << "check: " << hc.summary() << "\n";
  double Th = 0.0;
  for (int j = 0; j < th.numModes(); ++j) {
    const ModeTrajectory m = th.extract(j, rh.z);
    Th += m.h * (m.x.cols() - 1);
    std::cout << "halt mode " << th.modeSpec(j).name << ": duration " << m.h * (m.x.cols() - 1) << "\n";
  }
  const ModeTrajectory hl = th.extract(1, rh.z);
  std::cout << "halt duration " << Th << " distance " << hl.x(ix, hl.x.cols() - 1) - x_mid(ix)
            << " (walk half cycle " << T << " s, " << dist << " m)\n";
  return isSuccess(rh.status) ? 0 : 1;
}
