#include "transcription/fast_jacobians.h"
#include "transcription/manifold_constraints.h"

#include <cstdint>
#include <cstring>
#include <string_view>

#include "common/random.h"

namespace dircon::transcription {
namespace mb = multibody;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

/// ∂ẋ/∂(x, u, λ) = [0 I 0 0; D] added, times `scale`, into `out` at column `col`.
void addSlopeJacobian(const KnotDynamics& kd, int n, double scale, int col, MatrixXd& out) {
  for (int i = 0; i < n; ++i) out(i, col + n + i) += scale;
  out.block(n, col, n, kd.D.cols()) += scale * kd.D;
}

}  // namespace

MatrixXd accelerationResidualJacobian(const KnotDynamics& kd, const std::vector<RowTarget>& targets, double alpha) {
  const int n = static_cast<int>(kd.J.cols());
  MatrixXd R(static_cast<Eigen::Index>(targets.size()), 2 * n);
  for (Eigen::Index i = 0; i < R.rows(); ++i) {
    const RowTarget& t = targets[i];
    R.row(i) = kd.dalpha_dx.row(t.row);
    if (!(alpha > 0.0)) continue;
    if (t.free_position) R.row(i).head(n) += 2.0 * alpha * kd.dpsi_dq.row(t.row);  // ∂(2αJv)/∂q
    else R.row(i).head(n) += 2.0 * alpha * kd.dpsi_dq.row(t.row) + alpha * alpha * kd.J.row(t.row);  // + ∂(α²φ)/∂q
    R.row(i).tail(n) += 2.0 * alpha * kd.J.row(t.row);  // ∂(2αJv)/∂v
  }
  return R;
}

void knotDynamics(const mb::Model& model, mb::DerivativeWorkspace& ws, const mb::ConstraintSet& set,
                  const Eigen::Ref<const VectorXd>& z_knot, const VectorXd* gamma, bool rates,
                  KnotDynamics& out) {
  mb::dynamicsPointDerivatives(model, ws, set, z_knot, gamma, rates, out);
}

KnotDynamicsCache::KnotDynamicsCache(int capacity, int prefix_size)
    : slots_(std::max(capacity, 2)), prefix_size_(prefix_size) {
  for (int i = 0; i < static_cast<int>(slots_.size()); ++i) {
    lru_.push_back(i);
    slots_[i].lru = std::prev(lru_.end());
  }
}

std::size_t KnotDynamicsCache::hashOf(const Eigen::Ref<const VectorXd>& v) {
  // FNV-1a over the bytes of the values (exact keys: no tolerance).
  std::uint64_t h = kFnv1a64Offset;
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double x = v(i) == 0.0 ? 0.0 : v(i);  // −0 and +0 compare equal: hash them alike
    char bytes[sizeof(double)];
    std::memcpy(bytes, &x, sizeof(double));
    h = fnv1a64(std::string_view(bytes, sizeof(double)), h);
  }
  return static_cast<std::size_t>(h);
}

void KnotDynamicsCache::touch(int slot) { lru_.splice(lru_.begin(), lru_, slots_[slot].lru); }

void KnotDynamicsCache::forget(int slot) {
  Slot& s = slots_[slot];
  if (!s.used) return;
  auto erase = [slot](std::unordered_multimap<std::size_t, int>& map, std::size_t h) {
    for (auto [it, end] = map.equal_range(h); it != end; ++it)
      if (it->second == slot) {
        map.erase(it);
        return;
      }
  };
  erase(by_key_, s.key_hash);
  if (hasPrefix(s.key.size())) erase(by_prefix_, s.prefix_hash);
  s.used = false;
}

const KnotDynamics& KnotDynamicsCache::get(const mb::Model& model, mb::DerivativeWorkspace& ws,
                                           const mb::ConstraintSet& set,
                                           const Eigen::Ref<const VectorXd>& z_knot) {
  const std::size_t h = hashOf(z_knot);
  for (auto [it, end] = by_key_.equal_range(h); it != end; ++it) {
    Slot& s = slots_[it->second];
    if (s.key.size() == z_knot.size() && s.key == z_knot) {
      touch(it->second);
      return s.value;
    }
  }
  const int victim = lru_.back();  // least recently used (or never used)
  forget(victim);                   // stays empty if knotDynamics throws
  Slot& s = slots_[victim];
  knotDynamics(model, ws, set, z_knot, nullptr, true, s.value);
  s.key = z_knot;
  s.used = true;
  s.key_hash = h;
  by_key_.emplace(h, victim);
  if (hasPrefix(z_knot.size())) {
    s.prefix_hash = hashOf(z_knot.head(prefix_size_));
    by_prefix_.emplace(s.prefix_hash, victim);
  }
  touch(victim);
  return s.value;
}

const KnotDynamics* KnotDynamicsCache::findByPrefix(const Eigen::Ref<const VectorXd>& prefix) {
  auto matches = [&](const Slot& s) {
    return s.used && s.key.size() >= prefix.size() && s.key.head(prefix.size()) == prefix;
  };
  if (prefix.size() == prefix_size_) {
    for (auto [it, end] = by_prefix_.equal_range(hashOf(prefix)); it != end; ++it)
      if (matches(slots_[it->second])) {
        touch(it->second);
        return &slots_[it->second].value;
      }
    return nullptr;
  }
  for (int i = 0; i < static_cast<int>(slots_.size()); ++i)
    if (matches(slots_[i])) {
      touch(i);
      return &slots_[i].value;
    }
  return nullptr;
}

void hermiteSegmentJacobian(const mb::Model& model, mb::DerivativeWorkspace& ws, const mb::ConstraintSet& set,
                            KnotDynamicsCache& cache, const VectorXd& z, double h, int h_col, const VectorXd* gamma,
                            bool rates, HermiteSegmentJacobian& out) {
  const int n = model.nv(), m = model.nu(), d = mb::constraintRows(model, set);
  const int K = 2 * n + m + d, nz = static_cast<int>(z.size());
  // The cache evicts least recently used, so k0 survives the second look-up.
  const KnotDynamics& k0 = cache.get(model, ws, set, z.segment(0, K));
  const KnotDynamics& k1 = cache.get(model, ws, set, z.segment(K, K));
  const auto x0 = z.segment(0, 2 * n);
  const auto x1 = z.segment(K, 2 * n);
  VectorXd xd0(2 * n), xd1(2 * n);
  xd0 << x0.tail(n), k0.vdot;
  xd1 << x1.tail(n), k1.vdot;
  out.x_c = 0.5 * (x0 + x1) + (h / 8.0) * (xd0 - xd1);
  out.xdot_s = (1.5 / h) * (x1 - x0) - 0.25 * (xd0 + xd1);
  out.u_c = 0.5 * (z.segment(2 * n, m) + z.segment(K + 2 * n, m));

  out.dx_c.setZero(2 * n, nz);
  out.dxdot_s.setZero(2 * n, nz);
  for (int i = 0; i < 2 * n; ++i) {
    out.dx_c(i, i) = 0.5;
    out.dx_c(i, K + i) = 0.5;
    out.dxdot_s(i, i) = -1.5 / h;
    out.dxdot_s(i, K + i) = 1.5 / h;
  }
  addSlopeJacobian(k0, n, h / 8.0, 0, out.dx_c);
  addSlopeJacobian(k1, n, -h / 8.0, K, out.dx_c);
  addSlopeJacobian(k0, n, -0.25, 0, out.dxdot_s);
  addSlopeJacobian(k1, n, -0.25, K, out.dxdot_s);
  if (h_col >= 0) {
    out.dx_c.col(h_col) = (xd0 - xd1) / 8.0;
    out.dxdot_s.col(h_col) = (-1.5 / (h * h)) * (x1 - x0);
  }

  // Midpoint dynamics f̄(x_c, u_c, λ̄), λ̄ = z[2K, 2K + d).
  VectorXd zc(K);
  zc << out.x_c, out.u_c, z.segment(2 * K, d);
  knotDynamics(model, ws, set, zc, gamma, rates, out.mid);
  const MatrixXd& Dc = out.mid.D;
  out.fbar_c = out.mid.vdot;
  out.dfbar_c.noalias() = Dc.leftCols(2 * n) * out.dx_c;
  out.dfbar_c.middleCols(2 * n, m) += 0.5 * Dc.middleCols(2 * n, m);
  out.dfbar_c.middleCols(K + 2 * n, m) += 0.5 * Dc.middleCols(2 * n, m);
  out.dfbar_c.middleCols(2 * K, d) += Dc.rightCols(d);
}

}  // namespace dircon::transcription
