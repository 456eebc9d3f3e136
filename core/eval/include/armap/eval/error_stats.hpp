// Summary statistics of an error sequence, the set evo prints (rmse, mean, median, std, min, max).
#pragma once

#include <cstddef>
#include <vector>

namespace armap::eval {

struct ErrorStats {
  std::size_t n = 0;
  double rmse = 0, mean = 0, median = 0, std_dev = 0, min = 0, max = 0;
};

// std_dev is the population standard deviation (numpy.std, as evo). The median of an even count
// is the mean of the two middle values (numpy.median). No values: n = 0 and all zeros (callers
// show "n/a"); a non-finite value is an EvalError.
ErrorStats error_stats(std::vector<double> values);

}  // namespace armap::eval
