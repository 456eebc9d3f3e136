#include "armap/tools/stage_timer.hpp"

#include <algorithm>
#include <cmath>

namespace armap::tools {
namespace {
double ms_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}
}  // namespace

void StageTimer::begin_sweep() { sweep_start_ = last_ = Clock::now(); }

void StageTimer::stage_done(odometry::Stage stage) {
  const auto now = Clock::now();
  stage_total_ms_[static_cast<std::size_t>(stage)] += ms_between(last_, now);
  last_ = now;
}

void StageTimer::end_sweep() { sweep_ms_.push_back(ms_between(sweep_start_, Clock::now())); }

double StageTimer::percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double rank = p / 100.0 * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(rank));
  const auto hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace armap::tools
