#pragma once
// Up-front memory estimates of a run, so that an absurd size in a config
// (N = 536870912, input_segments near INT_MAX) is refused with a message
// before anything is allocated, instead of overflowing an int or ending in
// bad_alloc. Counts are 64-bit and the bytes are summed in double, so the
// estimate itself cannot overflow.
#include <cstdint>
#include <string>
#include <vector>

namespace dircon::experiment {

/// The bound a single run's estimated memory must stay under: 4 GiB, a
/// sixth of the 24 GB CI machine shared by several jobs.
inline constexpr double kMaxRunBytes = 4.0 * 1024 * 1024 * 1024;

/// "1.5 GiB", "12 MiB", "800 B".
std::string formatBytes(double bytes);

/// A sum of named parts (count × bytes each).
class MemoryEstimate {
 public:
  /// Adds `count` items of `bytes_each` bytes, e.g. add("IDA reference", 2.0 * n_out * nx, 8).
  void add(std::string what, double count, double bytes_each);
  double bytes() const;
  /// "about 12 GiB (IDA reference 8 GiB, transcription 4 GiB)".
  std::string describe() const;
  /// Empty if within `bound`, else "would need about X (...), more than the bound of Y".
  std::string excess(double bound = kMaxRunBytes) const;

 private:
  struct Part {
    std::string what;
    double bytes;
  };
  std::vector<Part> parts_;
};

}  // namespace dircon::experiment
