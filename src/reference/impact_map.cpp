#include "reference/impact_map.h"

#include "common/check.h"
#include "multibody/dynamics.h"
#include "integration/ida_stepper.h"

namespace dircon::reference {
using integration::HeldRows;
using integration::HeldSolution;
using integration::StepperMode;

ImpactResult impactMap(const multibody::Model& m, const multibody::ConstraintSet& set, const Eigen::VectorXd& x_minus) {
  checkSize("impactMap", "x_minus", x_minus.size(), 2 * m.nq());
  multibody::Data<double> d(m);
  const Eigen::VectorXd q = x_minus.head(m.nq()), v = x_minus.tail(m.nv());
  multibody::forwardKinematics(m, d, q);
  const Eigen::MatrixXd H = multibody::massMatrix(m, d);
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(m, d, set, nullptr, &J, nullptr);
  StepperMode mode;
  mode.set = set;
  const HeldRows held = heldRows(m, mode, J);
  const HeldSolution sol = solveHeld(H, held, H * v, Eigen::VectorXd::Zero(held.G.rows()));
  ImpactResult r;
  r.x_plus = x_minus;
  r.x_plus.tail(m.nv()) = sol.x;
  r.impulse = fullForces(m, mode, held, sol.force);
  return r;
}

}  // namespace dircon::reference
