#pragma once
// RAII owners and an Eigen view for the SUNDIALS objects that IDA
// (src/reference) and CVODE (src/lqr) share. Only for targets that link
// SUNDIALS (statically, see src/reference/CMakeLists.txt).
#include <memory>
#include <type_traits>

#include <Eigen/Core>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

namespace dircon::sundials {

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<_generic_N_Vector, VectorDeleter>;

/// The data of a serial vector as an Eigen vector (no copy).
inline Eigen::Map<Eigen::VectorXd> view(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<Eigen::Index>(N_VGetLength(v))};
}

}  // namespace dircon::sundials
