#include "multibody/impact_map.h"

#include "common/check.h"
#include "multibody/jacobian.h"

namespace dircon::multibody {
namespace {

/// Δ(x) = (q, v⁺(q, v)) of a set, for autodiffJacobian.
struct ResetMap {
  const Model& model;
  const ConstraintSet& set;
  Data<AD>& data;
  void operator()(const VecX<AD>& x, VecX<AD>& out) const {
    const int nq = model.nq(), nv = model.nv();
    out.resize(nq + nv);
    out.head(nq) = x.head(nq);
    out.tail(nv) = impactMap<AD>(model, data, set, x.head(nq), x.tail(nv)).v_plus;
  }
};

}  // namespace

void impactMapJacobian(const Model& model, const ConstraintSet& set, const Eigen::VectorXd& x_minus,
                       Eigen::VectorXd* x_plus, Eigen::MatrixXd& Pi_x) {
  checkSize("impactMapJacobian", "x_minus", x_minus.size(), model.nq() + model.nv());
  Data<AD> data(model);
  autodiffJacobian(ResetMap{model, set, data}, x_minus, x_plus, Pi_x);
}

}  // namespace dircon::multibody
