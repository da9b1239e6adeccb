// The multibody algorithms' listed specialisations on double, instantiated once
// for every TU that includes their headers (instantiations.h).
#include "multibody/dynamics.h"

namespace dircon::multibody {
DIRCON_MULTIBODY_ALL_INSTANTIATIONS(, double)
}  // namespace dircon::multibody
