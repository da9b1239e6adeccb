#pragma once
// Chunked forward-mode Jacobian of a templated vector function.
//
// f is any object with `template <class S> void operator()(const VecX<S>& z,
// VecX<S>& out) const`. Directions are seeded kMaxDirections at a time, so
// Jacobians of any width are exact and no AD pass allocates derivative
// storage on the heap.
#include "multibody/scalar.h"
#include "multibody/spatial.h"

namespace dircon::multibody {

template <class F>
void autodiffJacobian(const F& f, const Eigen::VectorXd& z, Eigen::VectorXd* value, Eigen::MatrixXd& jacobian) {
  const int nz = static_cast<int>(z.size());
  VecX<AD> zad(nz);
  VecX<AD> out;
  bool have_rows = false;
  for (int start = 0; start < std::max(nz, 1); start += kMaxDirections) {
    const int width = std::min(kMaxDirections, nz - start);
    for (int i = 0; i < nz; ++i) {
      zad(i).value() = z(i);
      zad(i).derivatives().setZero();
      if (i >= start && i < start + width) zad(i).derivatives()(i - start) = 1.0;
    }
    f(zad, out);
    if (!have_rows) {
      jacobian.setZero(out.size(), nz);
      if (value) {
        value->resize(out.size());
        for (Eigen::Index k = 0; k < out.size(); ++k) (*value)(k) = out(k).value();
      }
      have_rows = true;
    }
    for (Eigen::Index k = 0; k < out.size(); ++k) {
      jacobian.block(k, start, 1, width) = out(k).derivatives().head(width).transpose();
    }
    if (nz == 0) break;
  }
}

}  // namespace dircon::multibody
