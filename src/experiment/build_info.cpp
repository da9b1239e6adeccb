// The git state of the source tree when this program was built. Only this
// file includes the generated header (cmake/write_build_info.cmake), so a
// new commit recompiles nothing else.
#include "experiment/provenance.h"

#include "dircon_build_info.h"

namespace dircon::experiment {

nlohmann::json buildCommit() {
  const int dirty = DIRCON_BUILD_DIRTY;
  return {{"commit", DIRCON_BUILD_COMMIT}, {"dirty", dirty < 0 ? nlohmann::json(nullptr) : nlohmann::json(dirty == 1)}};
}

}  // namespace dircon::experiment
