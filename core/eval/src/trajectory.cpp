#include "armap/eval/trajectory.hpp"

#include <cstdio>
#include <filesystem>
#include <string_view>

#include "armap/io/io_error.hpp"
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

std::string complete_trajectory_path(const std::string& path, bool allow_partial) {
  namespace fs = std::filesystem;
  constexpr std::string_view kPartial = ".partial";
  const bool is_partial = path.size() > kPartial.size() && path.ends_with(kPartial);
  const std::string partial = is_partial ? path : path + std::string(kPartial);
  if (!is_partial && fs::is_regular_file(path)) return path;
  if (!fs::is_regular_file(partial)) throw EvalError(path + ": no such file");
  if (allow_partial) return partial;
  std::uint64_t poses = 0;
  try {
    io::TumReader reader(partial);
    io::TumPose pose;
    while (reader.next(pose)) ++poses;
  } catch (const io::IoError&) {
    // the count is only for the message; the refusal stands either way
  }
  throw EvalError(partial + ": the odometry run did not complete (" + std::to_string(poses) +
                  " poses written before it stopped, no " + fs::path(partial).stem().string() +
                  "); pass --allow-partial to score it anyway");
}

}  // namespace armap::eval
