#include "nlp/hessian.h"

#include <unordered_map>

namespace dircon::nlp {

LagrangianHessian::LagrangianHessian(const Problem& problem) : problem_(problem) {
  std::unordered_map<long long, int> index;  // row·n + col -> slot
  const long long n = problem.numVariables();
  auto add = [&](const Binding& b, bool is_cost) {
    if (b.term->hessianIsZero()) return;
    const int nv = static_cast<int>(b.vars.size());
    Block blk{&b, is_cost, std::vector<int>(static_cast<size_t>(nv) * nv, -1)};
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nv; ++i) {
        const int r = b.vars[i], c = b.vars[j];
        if (r < c) continue;
        const auto [it, inserted] = index.emplace(r * n + c, static_cast<int>(rows_.size()));
        if (inserted) {
          rows_.push_back(r);
          cols_.push_back(c);
        }
        blk.slot[i + static_cast<size_t>(j) * nv] = it->second;
      }
    }
    blocks_.push_back(std::move(blk));
  };
  for (const Binding& b : problem.costs()) add(b, true);
  for (const Binding& b : problem.constraints()) add(b, false);
}

void LagrangianHessian::values(const Eigen::VectorXd& z, double obj_factor, const Eigen::VectorXd& lambda,
                               Eigen::VectorXd& values) const {
  values.setZero(nonzeros());
  Eigen::VectorXd w;
  Eigen::MatrixXd H;
  for (const Block& blk : blocks_) {
    const Binding& b = *blk.binding;
    w = blk.is_cost ? Eigen::VectorXd::Constant(1, obj_factor) : Eigen::VectorXd(lambda.segment(b.row_start, b.term->rows()));
    if ((w.array() == 0.0).all()) continue;
    b.term->hessian(problem_.gather(b, z), w, H);
    const Eigen::Index nv = H.rows();
    for (Eigen::Index k = 0; k < nv * nv; ++k) {
      const int s = blk.slot[k];
      if (s >= 0) values(s) += H.data()[k];
    }
  }
}

}  // namespace dircon::nlp
