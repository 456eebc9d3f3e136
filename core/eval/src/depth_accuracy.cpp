#include "armap/eval/depth_accuracy.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace armap::eval {

// The median of a histogram of 1 mm bins (the mean of the middle two for an even count).
static double median_of(const std::vector<std::size_t>& histogram_mm, std::size_t n) {
  if (n == 0) return 0.0;
  const std::size_t lo = (n - 1) / 2, hi = n / 2;
  std::size_t seen = 0;
  double lo_mm = -1.0, hi_mm = -1.0;
  for (std::size_t mm = 0; mm < histogram_mm.size(); ++mm) {
    seen += histogram_mm[mm];
    if (lo_mm < 0.0 && seen > lo) lo_mm = static_cast<double>(mm);
    if (seen > hi) {
      hi_mm = static_cast<double>(mm);
      break;
    }
  }
  return 0.0005 * (lo_mm + hi_mm);
}

void DepthAccuracyPool::add(std::span<const std::uint16_t> est, std::span<const std::uint16_t> truth) {
  if (est.size() != truth.size()) {
    throw std::invalid_argument("depth_accuracy: " + std::to_string(est.size()) + " estimated pixels against " +
                                std::to_string(truth.size()) + " true ones");
  }
  ++images_;
  sum_.pixels += est.size();
  for (std::size_t i = 0; i < est.size(); ++i) {
    const int e = est[i], t = truth[i];
    if (t > 0) ++sum_.truth_pixels;
    if (e > 0 && t == 0) ++sum_.invented;
    if (e == 0 && t > 0) ++sum_.missing;
    if (e == 0 || t == 0) continue;
    const int d = std::abs(e - t);
    ++sum_.both;
    abs_sum_m_ += 0.001 * d;
    ++histogram_mm_[static_cast<std::size_t>(d)];
    if (d <= 50) ++sum_.within_5cm;
    if (d <= 100) ++sum_.within_10cm;
  }
}

DepthAccuracy DepthAccuracyPool::total() const {
  DepthAccuracy a = sum_;
  a.mean_abs_m = a.both ? abs_sum_m_ / static_cast<double>(a.both) : 0.0;
  a.median_abs_m = median_of(histogram_mm_, a.both);
  return a;
}

DepthAccuracy depth_accuracy(std::span<const std::uint16_t> estimate_mm, std::span<const std::uint16_t> truth_mm) {
  DepthAccuracyPool pool;
  pool.add(estimate_mm, truth_mm);
  return pool.total();
}

}  // namespace armap::eval
