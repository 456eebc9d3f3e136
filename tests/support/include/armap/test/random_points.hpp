// Uniform random points in a cube, for the k-NN tests of core/registration and core/gicp.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

namespace armap::test {

// n points uniform in [-extent, extent]^3, the same for the same seed (std::mt19937 and
// uniform_real_distribution<float>: fixed within one standard library).
inline std::vector<Eigen::Vector3f> random_points(int n, float extent, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent, extent);
  std::vector<Eigen::Vector3f> pts;
  pts.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) pts.emplace_back(u(rng), u(rng), u(rng));
  return pts;
}

}  // namespace armap::test
