#include "armap/daemon/latency_histogram.hpp"

#include <algorithm>
#include <cstdio>

namespace armap::daemon {

void LatencyHistogram::add(double ms) {
  const auto bin = static_cast<std::size_t>(std::clamp(ms * 10.0, 0.0, static_cast<double>(kBins - 1)));
  ++bins_[bin];
  ++count_;
  max_ms_ = count_ == 1 ? ms : std::max(max_ms_, ms);
}

double LatencyHistogram::quantile_ms(double q) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_ - 1));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen > rank) return static_cast<double>(i) / 10.0;
  }
  return static_cast<double>(kBins - 1) / 10.0;
}

std::string LatencyHistogram::describe() const {
  if (count_ == 0) return "none";
  char text[96];
  std::snprintf(text, sizeof text, "p50 %.1f ms, p99 %.1f ms, max %.1f ms", quantile_ms(0.5), quantile_ms(0.99),
                max_ms_);
  return text;
}

}  // namespace armap::daemon
