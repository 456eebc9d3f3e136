// A latency distribution kept in fixed 0.1 ms bins up to 1 s (the last bin takes the rest): adding
// a sample costs an increment and never allocates, so a stage can keep one per figure on its loop
// and print quantiles at the end of the run.
#pragma once

#include <array>
#include <cstdint>
#include <string>

namespace armap::daemon {

class LatencyHistogram {
 public:
  void add(double ms);
  std::uint64_t count() const { return count_; }
  double max_ms() const { return max_ms_; }
  // The bin's lower edge holding the q-quantile (0 when empty).
  double quantile_ms(double q) const;
  // "p50 4.1 ms, p99 12.0 ms, max 30.2 ms", or "none" when empty.
  std::string describe() const;

 private:
  static constexpr std::size_t kBins = 10001;
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double max_ms_ = 0;
};

}  // namespace armap::daemon
