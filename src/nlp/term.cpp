#include "nlp/term.h"

#include <stdexcept>

namespace dircon::nlp {

void Term::hessian(const Eigen::VectorXd&, const Eigen::VectorXd&, Eigen::MatrixXd&) const {
  throw std::logic_error("term '" + name() +
                         "' has no Hessian: use hessian_approximation limited-memory with it, or implement "
                         "Term::hessian");
}

}  // namespace dircon::nlp
