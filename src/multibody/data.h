#pragma once
// Mutable workspace for the multibody algorithms, one per thread and scalar.
#include <vector>

#include "multibody/model.h"
#include "multibody/spatial.h"

namespace dircon::multibody {

template <class S>
struct Data {
  explicit Data(const Model& model)
      : q(VecX<S>::Zero(model.nq())),
        R_WB(model.bodies.size(), Mat3<S>::Identity()),
        p_WB(model.bodies.size(), Vec3<S>::Zero()),
        S_W(model.bodies.size(), Vec6<S>::Zero()),
        I_W(model.bodies.size()),
        V_W(model.bodies.size(), Vec6<S>::Zero()),
        cbias_W(model.bodies.size(), Vec6<S>::Zero()),
        Abias_W(model.bodies.size(), Vec6<S>::Zero()),
        A_W(model.bodies.size(), Vec6<S>::Zero()),
        F_W(model.bodies.size(), Vec6<S>::Zero()),
        Ic_W(model.bodies.size()),
        H(model.nv(), model.nv()),
        tau(model.nv()) {}

  // Filled by forwardKinematics(q):
  VecX<S> q;  ///< the configuration itself (joint-coupling constraints read it)
  std::vector<Mat3<S>> R_WB;  ///< orientation of body B in W
  std::vector<Vec3<S>> p_WB;  ///< origin of body B in W
  std::vector<Vec6<S>> S_W;   ///< joint motion subspace of body B's joint, in W
  std::vector<SpatialInertia<S>> I_W;  ///< body inertia about the world origin
  // Filled by forwardKinematics(q, v):
  std::vector<Vec6<S>> V_W;   ///< spatial velocity of body B
  std::vector<Vec6<S>> cbias_W;  ///< (V_B x S_B) v_B, joint velocity-product term
  std::vector<Vec6<S>> Abias_W;  ///< body acceleration with v̇ = 0 and no gravity
  // Scratch for the dynamics algorithms:
  std::vector<Vec6<S>> A_W;   ///< spatial acceleration (RNEA)
  std::vector<Vec6<S>> F_W;   ///< spatial force transmitted by B's joint
  std::vector<SpatialInertia<S>> Ic_W;  ///< composite inertia (CRBA)
  MatX<S> H;    ///< mass matrix, nv x nv
  VecX<S> tau;  ///< generalized forces, nv
};

}  // namespace dircon::multibody
