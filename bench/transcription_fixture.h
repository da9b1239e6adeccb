#pragma once
// The benchmarks' shared fixture: a one-mode transcription of a robot with
// effort and acceleration costs, at a seeded random point near its initial
// guess (and, if asked, seeded random constraint multipliers), built once
// per key and kept for the program's lifetime.
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "transcription/transcription.h"
#include "multibody/model.h"

namespace dircon::bench {

struct TranscriptionFixture {
  multibody::Model model;
  std::unique_ptr<transcription::Transcription> tr;
  Eigen::VectorXd z;       ///< initial guess + N(0, noise²) per entry
  Eigen::VectorXd lambda;  ///< N(0, noise²) per constraint; empty unless multipliers
};

struct FixtureOptions {
  double acceleration_weight = 1e-4;  ///< addAccelerationCost
  double noise = 0.02;                ///< standard deviation of the perturbations
  bool multipliers = false;           ///< also draw `lambda`
};

/// The fixture of `key` (built on first use): robots/<robot>/model.yaml,
/// one mode filled by set_mode(model, mode), unit effort weights (if the
/// robot has inputs) and the acceleration cost; the perturbations come from
/// std::mt19937 seeded with 42, z first, then lambda.
template <class Key>
TranscriptionFixture& transcriptionFixture(const Key& key, const std::string& robot,
                                           const std::function<void(const multibody::Model&,
                                                                    transcription::ModeSpec&)>& set_mode,
                                           const FixtureOptions& options) {
  static std::map<Key, std::unique_ptr<TranscriptionFixture>> cache;
  auto& f = cache[key];
  if (f) return *f;
  f = std::make_unique<TranscriptionFixture>();
  f->model = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml");
  transcription::ModeSpec mode;
  set_mode(f->model, mode);
  f->tr = std::make_unique<transcription::Transcription>(f->model, std::vector<transcription::ModeSpec>{mode},
                                                         transcription::TranscriptionOptions{});
  if (f->model.nu() > 0) f->tr->addEffortCost(Eigen::VectorXd::Ones(f->model.nu()));
  f->tr->addAccelerationCost(options.acceleration_weight);
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, options.noise);
  f->z = f->tr->problem().initialGuess();
  for (int i = 0; i < f->z.size(); ++i) f->z(i) += noise(rng);
  if (options.multipliers) {
    f->lambda.resize(f->tr->problem().numConstraints());
    for (int i = 0; i < f->lambda.size(); ++i) f->lambda(i) = noise(rng);
  }
  return *f;
}

}  // namespace dircon::bench
