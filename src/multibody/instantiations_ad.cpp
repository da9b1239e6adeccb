// The multibody algorithms' listed specialisations on AD, instantiated once
// for every TU that includes their headers (instantiations.h).
#include "multibody/dynamics.h"

namespace dircon::multibody {
DIRCON_MULTIBODY_ALL_INSTANTIATIONS(, AD)
}  // namespace dircon::multibody
