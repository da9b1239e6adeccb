// Swing-up of this project's own robot (lab_arm/model.yaml: a 0.5 kg, 0.6 m
// arm with |u| <= 5 N m) with the DIRCON transcription of the installed
// suite: from hanging still (q = 0) to upright still (q = π) in T = 2 s,
// minimising the effort h Σ u_k² (paper §IV), K = 21 knots.
//
// usage: swing_up <model.yaml>
// Exit status 0 if Ipopt solved it and the end state is upright to 1e-6;
// 1 otherwise (the solver status is printed, never hidden).
#include <cmath>
#include <iostream>

#include "nlp/ipopt_solver.h"
#include "transcription/transcription.h"
#include "multibody/model.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: swing_up <model.yaml>\n";
    return 2;
  }
  namespace mb = dircon::multibody;
  namespace tr = dircon::transcription;
  namespace nlp = dircon::nlp;
  try {
    const mb::Model model = mb::loadModel(argv[1]);
    tr::ModeSpec mode;
    mode.num_knots = 21;
    mode.h = 2.0 / (mode.num_knots - 1);
    tr::Transcription dircon(model, {mode}, tr::TranscriptionOptions{});
    Eigen::VectorXd hanging = Eigen::VectorXd::Zero(model.nx()), upright = hanging;
    upright(0) = M_PI;
    dircon.fixState(0, 0, hanging);
    dircon.fixState(0, mode.num_knots - 1, upright);
    for (int k = 0; k < mode.num_knots; ++k)  // straight-line guess
      dircon.setStateGuess(0, k, hanging + (upright - hanging) * k / (mode.num_knots - 1.0));
    dircon.addEffortCost(Eigen::VectorXd::Ones(model.nu()));
    nlp::IpoptOptions options;
    options.tol = 1e-9;
    const nlp::SolveResult result = nlp::solveWithIpopt(dircon.problem(), options);
    std::cout << model.name << ": nq = " << model.nq() << ", nu = " << model.nu() << "; Ipopt "
              << nlp::toString(result.status) << " after " << result.iterations << " iterations, effort "
              << result.cost << "\n";
    if (!nlp::isSuccess(result.status)) {
      std::cerr << "swing_up: no solution: " << result.message << "\n";
      return 1;
    }
    const tr::ModeTrajectory traj = dircon.extract(0, result.z);
    const double peak = traj.u.cwiseAbs().maxCoeff();
    const double miss = (traj.x.col(mode.num_knots - 1) - upright).cwiseAbs().maxCoeff();
    std::cout << "peak torque " << peak << " N m (limit 5), end-state error " << miss << "\n";
    return miss <= 1e-6 && peak <= 5.0 + 1e-6 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "swing_up: " << e.what() << "\n";
    return 1;
  }
}
