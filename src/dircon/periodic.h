#pragma once
// Periodic gaits: the state at the start of a cycle equals the mirrored
// state at its end, up to a forward translation (a left step followed by a
// right step is one stride's half, mirrored).
//   q_0,i = s_i q_end,π(i)   for every coordinate except the forward one(s)
//   v_0,i = s_i v_end,π(i)   for every coordinate
// with the mirror map M = (π, s): π a permutation of the coordinates (which
// joints swap, left <-> right) and s_i = ±1 (which flip sign). M must be an
// involution (mirroring twice is the identity): π(π(i)) = i and
// s_i s_π(i) = 1.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "dircon/transcription.h"

namespace dircon::transcription {

struct MirrorMap {
  std::vector<int> permutation;  ///< π, nq entries
  Eigen::VectorXd sign;          ///< s, nq entries of ±1

  /// From coordinate names: `swap` pairs (each listed once, either order) and
  /// the coordinates whose sign flips; all others map to themselves.
  /// Throws ArgumentError on an unknown name or a coordinate swapped twice.
  static MirrorMap fromNames(const multibody::Model& model, const std::map<std::string, std::string>& swap,
                             const std::vector<std::string>& flip);
  /// Throws ArgumentError (naming `where`) unless the map has nq entries, π is
  /// a permutation, every s_i is ±1 and the map is an involution.
  void validate(const multibody::Model& model, const std::string& where) const;
  /// M x for a state x = (q, v) (2 nq) or a configuration (nq).
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const;
};

/// Adds x_0 of the first mode = M x_end of the last mode, except the
/// position rows of `forward_coordinates` (e.g. {"base_x"}); a LinearTerm.
void addPeriodicity(Transcription& tr, const MirrorMap& mirror, const std::vector<std::string>& forward_coordinates);

}  // namespace dircon::transcription
