// Exploration driver for the planar climb (not a test; builder in
// planar_climb.h): builds the climb from the command line, solves it
// single-threaded and prints status, iterations, CPU time, violation, the
// manifold check and the mode durations.
//   climb_explore [modes=5] [knots=6] [swing_knots=0] [seed=1] [sigma=1] [cpu=300]
//                 [iter=3000] [hess=limited-memory] [fscale=1e-3] [uscale=1e-2] [tol=1e-6]
//                 [h=0.1] [hmin=0.02] [hmax=0.3] [reg=1e-5] [greg=0] [effort=1e-3] [accel=1e-2]
//                 [clear=0.05] [cb=all|none|knees|arm] [final=bounds|none] [pin=feet|base_x]
//                 [print=0] [out=ipopt.log] [mem=6] [dump=<mode index>]
// (fscale = uscale = 1: no variable scaling.)
#include <iostream>
#include <map>
#include <string>

#include "transcription/initial_guess.h"
#include "explore_args.h"
#include "transcription/manifold_check.h"
#include "planar_climb.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;

int main(int argc, char** argv) {
  std::map<std::string, std::string> a = {
      {"modes", "5"},  {"knots", "6"},   {"swing_knots", "0"}, {"seed", "1"},    {"sigma", "1"},
      {"cpu", "300"},  {"iter", "3000"}, {"hess", "limited-memory"},            {"fscale", "1e-3"},
      {"uscale", "1e-2"}, {"tol", "1e-6"},  {"hmin", "0.02"},     {"hmax", "0.3"}, {"reg", "1e-5"},
      {"greg", "0"},   {"print", "0"},       {"mem", "6"},    {"effort", "1e-3"},
      {"out", ""}, {"dump", ""}, {"accel", "1e-2"}, {"cb", "all"}, {"poses", "0"}, {"hip_lo", ""}, {"hip_hi", "0.8"}, {"pin", "feet"}, {"final", "bounds"}, {"clear", "0.05"},     {"h", "0.1"}};
  if (!dircon::testing::parseExploreArgs(argc, argv, a)) return 2;
  const mb::Model model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_climber/model.yaml");
  dircon::testing::ClimbOptions o;
  o.num_modes = std::stoi(a["modes"]);
  o.knots = std::stoi(a["knots"]);
  o.swing_knots = std::stoi(a["swing_knots"]);
  o.h = std::stod(a["h"]);
  o.h_min = std::stod(a["hmin"]);
  o.h_max = std::stod(a["hmax"]);
  o.force_regularization = std::stod(a["reg"]);
  o.gamma_regularization = std::stod(a["greg"]);
  o.effort_weight = std::stod(a["effort"]);
  o.acceleration_weight = std::stod(a["accel"]);
  o.clearance = std::stod(a["clear"]);
  if (a["poses"] == "1") {  // the nominal poses as q_nominal entries (experiments/planar_climb.yaml)
    const auto q = dircon::testing::climbPoses(model, o);
    const auto names = model.coordinateNames();
    std::cout.precision(17);
    for (const auto& qi : q) {
      std::cout << "q_nominal: {";
      for (int i = 0; i < model.nq(); ++i) std::cout << (i ? ", " : "") << names[i] << ": " << qi(i);
      std::cout << "}\n";
    }
    return 0;
  }
  if (!a["hip_lo"].empty())
    for (const char* hip : {"left_hip", "right_hip"}) o.coordinate_bounds[hip] = {std::stod(a["hip_lo"]), std::stod(a["hip_hi"])};
  if (a["cb"] == "none") o.coordinate_bounds.clear();
  if (a["cb"] == "knees") o.coordinate_bounds.erase("elbow"), o.coordinate_bounds.erase("shoulder");
  if (a["cb"] == "arm") o.coordinate_bounds.erase("left_knee"), o.coordinate_bounds.erase("right_knee");
  if (a["final"] == "none") o.final_bounds.clear(), o.final_pelvis_height = -10.0;
  o.pin_feet = a["pin"] == "feet";
  auto tr = dircon::testing::buildClimb(model, o);
  seedNominalGuess(*tr, std::stoull(a["seed"]), std::stod(a["sigma"]), &std::cout);
  std::cout << "variables " << tr->problem().numVariables() << ", constraints " << tr->problem().numConstraints()
            << "\n";
  IpoptOptions ip;
  ip.bound_relax_factor = 0.0;
  ip.output_file = a["out"];
  const SolveResult r = dircon::testing::exploreSolve(*tr, a, ip);
  double T = 0.0;
  for (int j = 0; j < tr->numModes(); ++j) {
    const ModeTrajectory m = tr->extract(j, r.z);
    T += m.h * (m.x.cols() - 1);
    std::cout << "mode " << tr->modeSpec(j).name << ": h " << m.h << " duration " << m.h * (m.x.cols() - 1) << "\n";
  }
  std::cout << "duration " << T << "\n";
  if (a["dump"] != "") {
    const int j = std::stoi(a["dump"]);
    const ModeTrajectory m = tr->extract(j, r.z);
    Eigen::IOFormat f(6, 0, " ", " ");
    std::cout << "mode " << tr->modeSpec(j).name << " coordinates:";
    for (const auto& n : model.coordinateNames()) std::cout << " " << n;
    std::cout << "\n";
    for (int k = 0; k < m.x.cols(); ++k)
      std::cout << "k " << k << "\n  q " << m.x.col(k).head(model.nq()).transpose().format(f) << "\n  v "
                << m.x.col(k).tail(model.nv()).transpose().format(f) << "\n  u " << m.u.col(k).transpose().format(f)
                << "\n  lambda " << m.lambda.col(k).transpose().format(f) << "\n";
    for (int k = 0; k + 1 < m.x.cols(); ++k) {
      std::cout << "segment " << k << " contact points at q_c:";
      for (const auto& c : tr->modeSpec(j).contacts)
        std::cout << " " << c << " " << dircon::testing::contactPoint(model, m.x_c.col(k).head(model.nq()), c).transpose().format(f);
      std::cout << "\n  knot " << k << ":";
      for (const auto& c : tr->modeSpec(j).contacts)
        std::cout << " " << c << " " << dircon::testing::contactPoint(model, m.x.col(k).head(model.nq()), c).transpose().format(f);
      std::cout << "\n";
    }
    for (int k = 0; k + 1 < m.x.cols(); ++k)
      std::cout << "c " << k << " gamma " << m.gamma_c.col(k).transpose().format(f) << " lambda_c "
                << m.lambda_c.col(k).transpose().format(f) << "\n";
  }
  return isSuccess(r.status) ? 0 : 1;
}
