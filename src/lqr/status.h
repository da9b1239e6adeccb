#pragma once
// The outcome of an LQR integration; every CVODE return flag maps to one.
namespace dircon::lqr {

enum class LqrStatus {
  kSuccess,             ///< CV_SUCCESS, CV_TSTOP_RETURN
  kTooMuchWork,         ///< CV_TOO_MUCH_WORK
  kTooMuchAccuracy,     ///< CV_TOO_MUCH_ACC
  kErrorTestFailure,    ///< CV_ERR_FAILURE
  kConvergenceFailure,  ///< CV_CONV_FAILURE, CV_NLS_INIT_FAIL, CV_NLS_SETUP_FAIL, CV_NLS_FAIL
  kRhsFailure,          ///< CV_RHSFUNC_FAIL, CV_FIRST_RHSFUNC_ERR, CV_REPTD_RHSFUNC_ERR, CV_UNREC_RHSFUNC_ERR
                        ///< (also a non-finite right-hand side or an exception inside it)
  kIllegalInput,        ///< CV_ILL_INPUT, CV_BAD_T, CV_BAD_K, CV_BAD_DKY, CV_MEM_NULL, CV_NO_MALLOC, CV_TOO_CLOSE
  kOther,               ///< everything else (memory, vector ops, context, roots, projection, unrecognised)
};

/// "success", "too much work", …
const char* toString(LqrStatus status);

/// The status of a CVODE return flag (cvode/cvode.h).
LqrStatus statusFromCvodeFlag(int flag);

}  // namespace dircon::lqr

#include <stdexcept>
#include <string>

namespace dircon::lqr {

/// Thrown when a failed solution is asked for a gain or a cost-to-go.
class LqrFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dircon::lqr
