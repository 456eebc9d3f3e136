// How late the replayer's sends were against their schedule, kept as a histogram so an hour-long
// bundle (millions of records) costs a fixed few kilobytes: 1 µs bins below 1 ms, 10 µs bins up to
// 10 ms, 100 µs bins up to 1 s, everything later in one bin (the maximum is kept exactly).
// Quantiles are nearest-rank and report the upper edge of their bin, so they never understate.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>

namespace armap::replay {

class LatenessHistogram {
 public:
  void add(std::chrono::nanoseconds lateness);  // negative counts as 0 (on time)

  std::uint64_t count() const { return count_; }
  // q in [0, 1]; 0 when empty.
  std::chrono::nanoseconds quantile(double q) const;
  std::chrono::nanoseconds max() const { return max_; }

 private:
  static constexpr std::size_t kFineBins = 1000;    // 0 .. 1 ms by 1 µs
  static constexpr std::size_t kMediumBins = 900;   // 1 .. 10 ms by 10 µs
  static constexpr std::size_t kCoarseBins = 9900;  // 10 ms .. 1 s by 100 µs
  static constexpr std::size_t kBins = kFineBins + kMediumBins + kCoarseBins + 1;

  static std::size_t bin_of(std::int64_t us);
  static std::int64_t upper_edge_us(std::size_t bin);

  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::chrono::nanoseconds max_{0};
};

}  // namespace armap::replay
