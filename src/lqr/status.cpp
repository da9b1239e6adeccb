#include "lqr/status.h"

#include <cvode/cvode.h>

namespace dircon::lqr {

const char* toString(LqrStatus status) {
  switch (status) {
    case LqrStatus::kSuccess: return "success";
    case LqrStatus::kTooMuchWork: return "too much work";
    case LqrStatus::kTooMuchAccuracy: return "too much accuracy requested";
    case LqrStatus::kErrorTestFailure: return "repeated error test failures";
    case LqrStatus::kConvergenceFailure: return "nonlinear convergence failure";
    case LqrStatus::kRhsFailure: return "right-hand side failure";
    case LqrStatus::kIllegalInput: return "illegal input";
    case LqrStatus::kOther: return "other failure";
  }
  return "unknown status";
}

LqrStatus statusFromCvodeFlag(int flag) {
  switch (flag) {
    case CV_SUCCESS:
    case CV_TSTOP_RETURN:
      return LqrStatus::kSuccess;
    case CV_TOO_MUCH_WORK:
      return LqrStatus::kTooMuchWork;
    case CV_TOO_MUCH_ACC:
      return LqrStatus::kTooMuchAccuracy;
    case CV_ERR_FAILURE:
      return LqrStatus::kErrorTestFailure;
    case CV_CONV_FAILURE:
    case CV_NLS_INIT_FAIL:
    case CV_NLS_SETUP_FAIL:
    case CV_NLS_FAIL:
      return LqrStatus::kConvergenceFailure;
    case CV_RHSFUNC_FAIL:
    case CV_FIRST_RHSFUNC_ERR:
    case CV_REPTD_RHSFUNC_ERR:
    case CV_UNREC_RHSFUNC_ERR:
      return LqrStatus::kRhsFailure;
    case CV_ILL_INPUT:
    case CV_BAD_T:
    case CV_BAD_K:
    case CV_BAD_DKY:
    case CV_MEM_NULL:
    case CV_NO_MALLOC:
    case CV_TOO_CLOSE:
      return LqrStatus::kIllegalInput;
    // No root functions, projection, linear solver or constraints are used:
    // those flags, like resource and internal errors, are reported as other.
    case CV_ROOT_RETURN:
    case CV_WARNING:
    case CV_LINIT_FAIL:
    case CV_LSETUP_FAIL:
    case CV_LSOLVE_FAIL:
    case CV_RTFUNC_FAIL:
    case CV_CONSTR_FAIL:
    case CV_MEM_FAIL:
    case CV_VECTOROP_ERR:
    case CV_PROJ_MEM_NULL:
    case CV_PROJFUNC_FAIL:
    case CV_REPTD_PROJFUNC_ERR:
    case CV_CONTEXT_ERR:
    case CV_UNRECOGNIZED_ERR:
    default:
      return LqrStatus::kOther;
  }
}

}  // namespace dircon::lqr
