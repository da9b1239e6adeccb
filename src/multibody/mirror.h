#pragma once
// The left/right mirror map of a robot's coordinates (model file `mirror:`,
// robots/README.md): which coordinates swap (left <-> right) and which
// change sign. For a state x = (q, v) it acts on q and v alike:
//   (M q)_i = s_i q_π(i)
// with π a permutation of the coordinates and s_i = ±1. M must be an
// involution (mirroring twice is the identity): π(π(i)) = i and
// s_i s_π(i) = 1. Periodic gaits (transcription/periodic.h) tie the start of a
// cycle to the mirrored end.
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace dircon::multibody {

struct Model;

struct MirrorMap {
  std::vector<int> permutation;  ///< π, nq entries
  Eigen::VectorXd sign;          ///< s, nq entries of ±1

  /// The identity on nq coordinates.
  static MirrorMap identity(int nq);
  /// From coordinate names: `swap` pairs (each coordinate in at most one
  /// pair) and the coordinates whose sign flips; all others map to
  /// themselves. Throws ArgumentError naming `where` and the entry
  /// ("<where>.swap[1][0]: unknown joint 'x'", "<where>.swap[2]: 'right_hip'
  /// is already swapped by <where>.swap[0]", "<where>.flip: 'left_hip' flips
  /// but its mirror 'right_hip' does not"): an unknown name, a coordinate
  /// swapped twice or with itself, or a flip that breaks the involution.
  static MirrorMap fromNames(const Model& model, const std::vector<std::pair<std::string, std::string>>& swap,
                             const std::vector<std::string>& flip, const std::string& where = "mirror");
  /// Throws ArgumentError (naming `where`) unless the map has nq entries, π is
  /// a permutation, every s_i is ±1 and the map is an involution.
  void validate(const Model& model, const std::string& where) const;
  bool isIdentity() const;
  /// M x for a state x = (q, v) (2 nq) or a configuration (nq).
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const;
};

}  // namespace dircon::multibody
