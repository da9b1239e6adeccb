#pragma once
// biped3d walking and halting problems (paper §IV-C, Fig. 7), small enough to
// build in tests and in the exploration driver (biped3d_explore.cpp).
//
// Contacts: the 8 sole corners <side>_{toe,heel}_{left,right}. A foot's
// corner groups: heel (2 corners), toe (2 corners), flat (all 4).
#include <string>
#include <vector>

#include "dircon/transcription.h"
#include "multibody/model.h"

namespace dircon::testing {

/// The corner contacts of one foot: part "flat" (4), "heel" (2) or "toe" (2).
inline std::vector<std::string> footCorners(const std::string& side, const std::string& part) {
  std::vector<std::string> out;
  for (const std::string p : {"toe", "heel"}) {
    if (part != "flat" && part != p) continue;
    for (const std::string lr : {"left", "right"}) out.push_back(side + "_" + p + "_" + lr);
  }
  return out;
}

struct Biped3dOptions {
  int knots = 5;                  ///< knots per mode
  double h = 0.04;                ///< initial time step
  double h_min = 0.01, h_max = 0.1;
  double mu = 1.0;
  transcription::FrictionModel friction = transcription::FrictionModel::kPolyhedral;
  int facets = 4;
  double clearance = 0.05;        ///< swing-foot corner clearance at a swing mode's middle knot [m]
};

/// One mode at the home pose with the given active contacts, friction on each.
inline transcription::ModeSpec biped3dMode(const multibody::Model& model, const std::string& name,
                                           const std::vector<std::string>& contacts, const Biped3dOptions& o) {
  transcription::ModeSpec s;
  s.name = name;
  s.contacts = contacts;
  s.num_knots = o.knots;
  s.h = o.h;
  s.free_time_step = true;
  s.h_min = o.h_min;
  s.h_max = o.h_max;
  s.q_nominal = model.q_home;
  for (const auto& c : contacts) s.friction[c] = {o.mu, o.friction, o.facets};
  return s;
}

inline void appendCorners(std::vector<std::string>& v, const std::string& side, const std::string& part) {
  const auto c = footCorners(side, part);
  v.insert(v.end(), c.begin(), c.end());
}

/// Smallest walking problem: left flat-foot single support alone (periodicity
/// then makes the right foot land at rest where the mirror puts it).
inline std::vector<transcription::ModeSpec> biped3dSingleSupport(const multibody::Model& model,
                                                                 const Biped3dOptions& o) {
  auto ss = biped3dMode(model, "left_stance", footCorners("left", "flat"), o);
  for (const auto& c : footCorners("right", "flat")) ss.clearance[c] = o.clearance;
  return {ss};
}

/// Half a walking cycle with heel-toe contact (mirrored by periodicity):
///   left_stance  left foot flat, right foot swings (clearance at mid-swing)
///   strike       right heel corners strike (impact), left heel lifts: the
///                rear (left) toe pushes off in double support
///   right_flat   right toe corners strike (impact), left toe lifts; a short
///                piece of right single support, the mirror of the start
///                of left_stance (x_0 = M x_end up to forward translation).
inline std::vector<transcription::ModeSpec> biped3dHalfCycle(const multibody::Model& model, const Biped3dOptions& o,
                                                             int last_knots = 2) {
  auto ss = biped3dSingleSupport(model, o).front();
  std::vector<std::string> ds_contacts;
  appendCorners(ds_contacts, "right", "heel");
  appendCorners(ds_contacts, "left", "toe");
  auto ds = biped3dMode(model, "strike", ds_contacts, o);
  auto rf = biped3dMode(model, "right_flat", footCorners("right", "flat"), o);
  rf.num_knots = last_knots;
  return {ss, ds, rf};
}

}  // namespace dircon::testing

namespace dircon::testing {

/// The halt from mid-swing (paper §IV-C, Fig. 7): the rest of the left flat
/// stance with the right foot swinging forward, then the right foot lands flat
/// (impact) while the left heel lifts, and the robot comes to rest on the
/// forward foot flat and the rear toe corners.
inline std::vector<transcription::ModeSpec> biped3dHalt(const multibody::Model& model, const Biped3dOptions& o) {
  auto swing = biped3dMode(model, "swing", footCorners("left", "flat"), o);
  std::vector<std::string> stop_contacts = footCorners("right", "flat");
  appendCorners(stop_contacts, "left", "toe");
  auto stop = biped3dMode(model, "stop", stop_contacts, o);
  return {swing, stop};
}

}  // namespace dircon::testing
