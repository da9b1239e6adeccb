#pragma once
// RAII owners (context, vectors, matrices, linear and nonlinear solvers,
// integrator memory) and an Eigen view for the SUNDIALS objects that IDA
// (src/reference) and CVODE (src/lqr) use. Only for targets that link
// SUNDIALS (statically, see src/reference/CMakeLists.txt).
#include <memory>
#include <type_traits>

#include <Eigen/Core>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>

namespace dircon::sundials {

struct ContextDeleter {
  void operator()(SUNContext ctx) const { SUNContext_Free(&ctx); }
};
struct VectorDeleter {
  void operator()(_generic_N_Vector* v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* A) const { SUNMatDestroy(A); }
};
struct LinearSolverDeleter {
  void operator()(_generic_SUNLinearSolver* LS) const { SUNLinSolFree(LS); }
};
struct NonlinearSolverDeleter {
  void operator()(_generic_SUNNonlinearSolver* NLS) const { SUNNonlinSolFree(NLS); }
};
/// An integrator's memory block (IDA, CVODE), freed by its XFree(void**).
template <void (*Free)(void**)>
struct MemoryDeleter {
  void operator()(void* mem) const { Free(&mem); }
};
using ContextPtr = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using VectorPtr = std::unique_ptr<_generic_N_Vector, VectorDeleter>;
using MatrixPtr = std::unique_ptr<_generic_SUNMatrix, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<_generic_SUNLinearSolver, LinearSolverDeleter>;
using NonlinearSolverPtr = std::unique_ptr<_generic_SUNNonlinearSolver, NonlinearSolverDeleter>;
/// e.g. MemoryPtr<IDAFree>, MemoryPtr<CVodeFree>.
template <void (*Free)(void**)>
using MemoryPtr = std::unique_ptr<void, MemoryDeleter<Free>>;

/// The data of a serial vector as an Eigen vector (no copy).
inline Eigen::Map<Eigen::VectorXd> view(N_Vector v) {
  return {N_VGetArrayPointer(v), static_cast<Eigen::Index>(N_VGetLength(v))};
}

}  // namespace dircon::sundials
