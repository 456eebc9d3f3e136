#include "armap/eval/error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "armap/eval/trajectory.hpp"

namespace armap::eval {

ErrorStats error_stats(std::vector<double> values) {
  ErrorStats s;
  s.n = values.size();
  if (values.empty()) return s;
  double sum = 0;
  double sum_sq = 0;
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) throw EvalError("error_stats: value " + std::to_string(k) + " is not finite");
    sum += values[k];
    sum_sq += values[k] * values[k];
  }
  const double n = static_cast<double>(values.size());
  s.mean = sum / n;
  s.rmse = std::sqrt(sum_sq / n);
  double dev_sq = 0;  // two-pass: no cancellation when the errors are large and nearly equal
  for (const double v : values) dev_sq += (v - s.mean) * (v - s.mean);
  s.std_dev = std::sqrt(dev_sq / n);
  std::sort(values.begin(), values.end());
  s.min = values.front();
  s.max = values.back();
  const std::size_t mid = values.size() / 2;
  s.median = values.size() % 2 == 1 ? values[mid] : 0.5 * (values[mid - 1] + values[mid]);
  return s;
}

}  // namespace armap::eval
