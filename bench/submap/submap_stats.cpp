// submap_stats ODOM_DIR [--length M] [--voxel M]: cuts an armap-odom output folder (scans/*.pcd,
// trajectory.tum) into submaps with SubmapBuilder and prints how many, their points after the
// voxel grid, the time per sweep to build them, and the loop candidates find_loop_candidates
// gives. The figures behind SubmapParams' defaults (core/submap/README.md).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "armap/eval/trajectory.hpp"
#include "armap/io/pcd.hpp"
#include "armap/submap/loop_candidates.hpp"
#include "armap/submap/submap_builder.hpp"
#include "odometry_folder.hpp"

namespace fs = std::filesystem;
using namespace armap;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: submap_stats ODOM_DIR [--length M] [--voxel M]\n");
    return 2;
  }
  const fs::path dir = argv[1];
  submap::SubmapParams params;
  for (int i = 2; i + 1 < argc; i += 2) {
    const std::string key = argv[i];
    if (key == "--length") params.max_length_m = std::atof(argv[i + 1]);
    if (key == "--voxel") params.voxel_m = std::atof(argv[i + 1]);
  }
  submap::SubmapBuilder builder(params);
  std::vector<submap::Submap> submaps;
  double build_s = 0;
  const std::size_t sweeps = bench::for_each_odometry_scan(dir, [&](const bench::OdometryFolderScan& s) {
    const Scan scan = bench::xyz_scan(*s.cloud);
    const auto t0 = std::chrono::steady_clock::now();
    auto closed = builder.add_scan(s.index, s.stamp_tst_us, s.T_map_base, scan);
    build_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (closed) submaps.push_back(std::move(*closed));
  });
  if (auto last = builder.finish()) submaps.push_back(std::move(*last));
  std::vector<std::size_t> sizes;
  for (const auto& s : submaps) sizes.push_back(s.points.size());
  std::sort(sizes.begin(), sizes.end());
  const auto candidates = submap::find_loop_candidates(submaps);
  std::printf("sweeps %zu, submaps %zu (length %.1f m, voxel %.2f m)\n", sweeps, submaps.size(), params.max_length_m,
              params.voxel_m);
  if (!sizes.empty()) {
    std::printf("points per submap: min %zu, median %zu, max %zu\n", sizes.front(), sizes[sizes.size() / 2],
                sizes.back());
  }
  std::printf("build: %.2f ms per sweep\n", sweeps > 0 ? build_s * 1e3 / static_cast<double>(sweeps) : 0.0);
  std::size_t pairs_with_newer = 0;
  std::vector<bool> has(submaps.size(), false);
  for (const auto& c : candidates) has[c.newer] = true;
  for (bool b : has) pairs_with_newer += b ? 1 : 0;
  std::printf("loop candidates: %zu pairs, %zu submaps with at least one\n", candidates.size(), pairs_with_newer);
  return 0;
}
