#include "lqr/weights.h"

#include <sstream>

#include "common/check.h"

namespace dircon::lqr {

LqrWeights LqrWeights::uniform(int n, int m, double position_weight, double velocity_weight, double input_weight) {
  LqrWeights w;
  w.q_diag.resize(2 * n);
  w.q_diag << Eigen::VectorXd::Constant(n, position_weight), Eigen::VectorXd::Constant(n, velocity_weight);
  w.r_diag = Eigen::VectorXd::Constant(m, input_weight);
  w.qf_diag = w.q_diag;
  return w;
}

void LqrWeights::check(const char* where, int nx, int nu) const {
  checkSize(where, "weights.q_diag", q_diag.size(), nx);
  checkSize(where, "weights.qf_diag", qf_diag.size(), nx);
  checkSize(where, "weights.r_diag", r_diag.size(), nu);
  checkFinite(where, "weights.q_diag", q_diag);
  checkFinite(where, "weights.qf_diag", qf_diag);
  checkFinite(where, "weights.r_diag", r_diag);
  auto bad = [&](const char* name, Eigen::Index i, double value, const char* rule) {
    std::ostringstream os;
    os << where << ": argument 'weights." << name << "' entry " << i << " = " << value << " must be " << rule;
    throw ArgumentError(os.str());
  };
  for (Eigen::Index i = 0; i < nx; ++i) {
    if (q_diag(i) < 0) bad("q_diag", i, q_diag(i), ">= 0");
    if (qf_diag(i) < 0) bad("qf_diag", i, qf_diag(i), ">= 0");
  }
  for (Eigen::Index i = 0; i < nu; ++i)
    if (!(r_diag(i) > 0)) bad("r_diag", i, r_diag(i), "> 0");
}

}  // namespace dircon::lqr
