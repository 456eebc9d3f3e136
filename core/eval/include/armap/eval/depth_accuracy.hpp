// Dense depth maps against the truth, pixel by pixel (issue 11's targets): the absolute error over
// pixels where both have depth (mean, median, the shares within 5 and 10 cm), the share of pixels
// with depth where the truth has none (invented surface: sky, a doorway, beyond the truth's
// range) and the share of the truth's pixels the estimate leaves empty. Both images hold the same
// quantity in millimetres with 0 = none (the simulator's ground_truth/depth/ and armap-map's
// depth/ files: ray range).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace armap::eval {

struct DepthAccuracy {
  std::size_t pixels = 0;          // of the image
  std::size_t truth_pixels = 0;    // with true depth
  std::size_t both = 0;            // with depth in both: the error's pixels
  std::size_t invented = 0;        // estimate > 0 where the truth is 0
  std::size_t missing = 0;         // truth > 0 where the estimate is 0
  double mean_abs_m = 0.0, median_abs_m = 0.0;
  std::size_t within_5cm = 0, within_10cm = 0;
  // Shares: within_* of `both`; invented of all pixels (the share of pixels with depth where the
  // truth has none); missing of truth_pixels.
  double share_within_5cm() const { return both ? double(within_5cm) / double(both) : 0.0; }
  double share_within_10cm() const { return both ? double(within_10cm) / double(both) : 0.0; }
  double share_invented() const { return pixels ? double(invented) / double(pixels) : 0.0; }
  double share_missing() const { return truth_pixels ? double(missing) / double(truth_pixels) : 0.0; }
};

// std::invalid_argument when the two differ in size.
DepthAccuracy depth_accuracy(std::span<const std::uint16_t> estimate_mm, std::span<const std::uint16_t> truth_mm);

// Pools several images' figures (the median from the pooled per-image error histograms, 1 mm bins).
class DepthAccuracyPool {
 public:
  void add(std::span<const std::uint16_t> estimate_mm, std::span<const std::uint16_t> truth_mm);
  DepthAccuracy total() const;
  std::size_t images() const { return images_; }

 private:
  DepthAccuracy sum_;
  double abs_sum_m_ = 0.0;
  std::vector<std::size_t> histogram_mm_ = std::vector<std::size_t>(65536, 0);
  std::size_t images_ = 0;
};

}  // namespace armap::eval
