#include "armap/replay/lateness_histogram.hpp"

#include <algorithm>
#include <cmath>

namespace armap::replay {

std::size_t LatenessHistogram::bin_of(std::int64_t us) {
  if (us < 1000) return static_cast<std::size_t>(us);
  if (us < 10'000) return kFineBins + static_cast<std::size_t>((us - 1000) / 10);
  if (us < 1'000'000) return kFineBins + kMediumBins + static_cast<std::size_t>((us - 10'000) / 100);
  return kBins - 1;
}

std::int64_t LatenessHistogram::upper_edge_us(std::size_t bin) {
  if (bin < kFineBins) return static_cast<std::int64_t>(bin) + 1;
  if (bin < kFineBins + kMediumBins) return 1000 + (static_cast<std::int64_t>(bin - kFineBins) + 1) * 10;
  if (bin < kBins - 1) return 10'000 + (static_cast<std::int64_t>(bin - kFineBins - kMediumBins) + 1) * 100;
  return -1;  // the open bin: its edge is the maximum
}

void LatenessHistogram::add(std::chrono::nanoseconds lateness) {
  if (lateness.count() < 0) lateness = std::chrono::nanoseconds(0);
  ++bins_[bin_of(lateness.count() / 1000)];
  ++count_;
  max_ = std::max(max_, lateness);
}

std::chrono::nanoseconds LatenessHistogram::quantile(double q) const {
  if (count_ == 0) return std::chrono::nanoseconds(0);
  q = std::clamp(q, 0.0, 1.0);
  // Nearest rank: the smallest value with at least ceil(q * n) samples at or below it.
  const auto rank = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= rank) {
      const std::int64_t edge = upper_edge_us(b);
      // Never above the true maximum: the bin's edge can be, the samples in it cannot.
      return edge < 0 ? max_ : std::min(max_, std::chrono::nanoseconds(edge * 1000));
    }
  }
  return max_;
}

}  // namespace armap::replay
