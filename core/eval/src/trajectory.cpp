#include "armap/eval/trajectory.hpp"

#include <cstdio>

#include "armap/io/tum.hpp"

namespace armap::eval {

double path_length_m(std::span<const StampedPose> poses) {
  double length_m = 0;
  for (std::size_t k = 1; k < poses.size(); ++k) {
    length_m += (poses[k].pose.translation() - poses[k - 1].pose.translation()).norm();
  }
  return length_m;
}

std::vector<double> reference_distance_m(std::span<const PosePair> pairs) {
  std::vector<double> dist_m(pairs.size(), 0.0);
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    dist_m[k] = dist_m[k - 1] + (pairs[k].ref.translation() - pairs[k - 1].ref.translation()).norm();
  }
  return dist_m;
}

std::vector<StampedPose> load_tum_trajectory(const std::string& path) {
  const std::vector<io::TumPose> tum = io::read_tum(path);
  if (tum.empty()) throw EvalError(path + ": no poses (empty trajectory file)");
  std::vector<StampedPose> out;
  out.reserve(tum.size());
  for (std::size_t k = 0; k < tum.size(); ++k) {
    if (k > 0 && !(tum[k].t_s > tum[k - 1].t_s)) {
      char buf[160];
      std::snprintf(buf, sizeof(buf), ": pose %zu at t=%.9f s is not later than pose %zu at t=%.9f s", k + 1,
                    tum[k].t_s, k, tum[k - 1].t_s);
      throw EvalError(path + buf);
    }
    out.push_back({tum[k].t_s, tum[k].pose});
  }
  return out;
}

}  // namespace armap::eval
