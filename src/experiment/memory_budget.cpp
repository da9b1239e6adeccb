#include "experiment/memory_budget.h"

#include <cstdio>

namespace dircon::experiment {

std::string formatBytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  int u = 0;
  while (bytes >= 1024 && u < 6) bytes /= 1024, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.3g %s", bytes, units[u]);
  return buf;
}

void MemoryEstimate::add(std::string what, double count, double bytes_each) {
  parts_.push_back({std::move(what), count * bytes_each});
}

double MemoryEstimate::bytes() const {
  double sum = 0;
  for (const auto& p : parts_) sum += p.bytes;
  return sum;
}

std::string MemoryEstimate::describe() const {
  std::string s = "about " + formatBytes(bytes()) + " (";
  for (size_t i = 0; i < parts_.size(); ++i) s += (i ? ", " : "") + parts_[i].what + " " + formatBytes(parts_[i].bytes);
  return s + ")";
}

std::string MemoryEstimate::excess(double bound) const {
  if (bytes() <= bound) return "";
  return "would need " + describe() + ", more than the bound of " + formatBytes(bound) +
         " per run (kMaxRunBytes, src/experiment/memory_budget.h)";
}

}  // namespace dircon::experiment
